//! Following the object along one pull line: at each displacement u, the stable root across the
//! pull direction (Eq. 18), or the object on the palm, and the disturbing force there (Eq. 19).

use super::{HoldPoint, PointKind};
use crate::math::{brent, Vec2};
use crate::model::Side;
use crate::statics::finger::Policy;
use crate::statics::grasp::Grasp;
use crate::statics::{mirror, HandState, NoEquilibrium, StaticModel};

/// The straight line the object is pulled along.
pub(super) struct PullLine<'a> {
    model: &'a StaticModel,
    origin: Vec2,
    pub(super) eu: Vec2,
    ev: Vec2,
    palm: f64,
    fscale: f64,
    /// Whether a root where the guess is must be stable across the pull (measured).
    sideways: bool,
}

pub(super) enum TrackError {
    NoEquilibrium(NoEquilibrium),
    Fold,
    /// The root where the guess is, on the symmetry axis at 90°, is unstable across the pull.
    Sideways,
}

#[derive(Clone, Copy)]
pub(super) struct Tracked {
    pub(super) v: f64,
    pub(super) state: HandState,
    pub(super) palm_n: f64,
    /// dg/dv at the root, from the secant that found it (NaN when not known): the next track
    /// nearby starts with a Newton step on it.
    pub(super) dg_dv: f64,
}

impl<'a> PullLine<'a> {
    /// The line through the grasp along W = `angle_rad`.
    /// With `sideways`, a root on the symmetry axis must be stable across the pull.
    pub(super) fn new(
        model: &'a StaticModel,
        grasp: &Grasp,
        angle_rad: f64,
        sideways: bool,
    ) -> PullLine<'a> {
        // The pull straight out of the palm, W = 90°, along e_y exactly (cos(π/2) is 6e-17 in
        // floats): a grasp on the symmetry axis then stays on it, the across root at v = 0 by
        // symmetry, and each hand solve there is one finger's (`StaticModel::solve`).
        let (sin, cos) = match angle_rad == std::f64::consts::FRAC_PI_2 {
            true => (1.0, 0.0),
            false => angle_rad.sin_cos(),
        };
        PullLine {
            model,
            origin: grasp.state.position,
            eu: Vec2::new(cos, sin),
            ev: Vec2::new(-sin, cos),
            palm: model.palm_height_m(),
            fscale: model.hand().force_scale_n(),
            sideways,
        }
    }

    /// The model the line is in.
    pub(super) fn model(&self) -> &'a StaticModel {
        self.model
    }

    /// The object centre at displacement u along e_u and v across it.
    fn position(&self, u: f64, v: f64) -> Vec2 {
        self.origin + self.eu * u + self.ev * v
    }

    /// g(v) = F_c·e_v at (u, v): Eq. 18 asks for its stable root.
    fn g(&self, u: f64, v: f64, hint: &HandState) -> Result<(f64, HandState), TrackError> {
        let s = self
            .model
            .solve(self.position(u, v), Some(hint), Policy::Continue)
            .map_err(TrackError::NoEquilibrium)?;
        Ok((s.force.dot(&self.ev), s))
    }

    /// The v-range the palm allows at displacement u.
    fn v_domain(&self, u: f64) -> (f64, f64) {
        let ey = self.ev.y;
        let y0 = self.origin.y + self.eu.y * u;
        if ey.abs() < 1e-12 {
            (f64::NEG_INFINITY, f64::INFINITY)
        } else {
            let vp = (self.palm - y0) / ey;
            if ey > 0.0 {
                (vp, f64::INFINITY)
            } else {
                (f64::NEG_INFINITY, vp)
            }
        }
    }

    fn palm_equilibrium(&self, v: f64, g: f64, state: HandState) -> Option<Tracked> {
        // (F_c + N e_y)·e_v = 0 with N ≥ 0 (Eqs. 16-17 along the free direction).
        let n = -g / self.ev.y;
        (n >= 0.0).then_some(Tracked {
            v,
            state,
            palm_n: n,
            dg_dv: f64::NAN,
        })
    }

    /// The stable equilibrium across the pull direction at displacement u, searched from
    /// `v_guess` no further than `window`; `slope_hint` is dg/dv near there, if known (NaN if
    /// not).
    pub(super) fn track(
        &self,
        u: f64,
        v_guess: f64,
        window: f64,
        hint: &HandState,
        slope_hint: f64,
    ) -> Result<Tracked, TrackError> {
        let (vmin, vmax) = self.v_domain(u);
        if vmin > vmax {
            return Err(TrackError::NoEquilibrium(NoEquilibrium::BelowPalm {
                y_m: self.origin.y + self.eu.y * u,
                palm_m: self.palm,
            }));
        }
        let v0 = v_guess.clamp(vmin, vmax);
        let (g0, s0) = self.g(u, v0, hint)?;
        let tiny = 1e-12 * self.fscale;
        if g0.abs() <= tiny {
            return self.root_at_guess(u, v0, s0, slope_hint);
        }
        if let Some(t) = self.secant(u, (v0, g0, &s0), slope_hint, v_guess, window, (vmin, vmax)) {
            return Ok(t);
        }
        let dir = if g0 > 0.0 { 1.0 } else { -1.0 };
        let bound = if dir > 0.0 { vmax } else { vmin };
        if v0 == bound {
            return self.palm_equilibrium(v0, g0, s0).ok_or(TrackError::Fold);
        }
        let mut a = v0;
        let mut fa = g0;
        let mut sa = s0;
        let mut step = (window / 64.0).max(1e-9);
        loop {
            let mut b = a + dir * step;
            let at_bound = if dir > 0.0 { b >= bound } else { b <= bound };
            if at_bound {
                b = bound;
            }
            let (fb, sb) = self.g(u, b, &sa)?;
            if fb.signum() != fa.signum() || fb.abs() <= tiny {
                let hint_state = sa;
                let f = |v: f64| self.g(u, v, &hint_state).ok().map(|(g, _)| g);
                let root = brent(f, a, b, fa, fb, 1e-13 * self.model.hand().finger_length_m())
                    .ok_or(TrackError::Fold)?;
                let (_, s) = self.g(u, root, &hint_state)?;
                return Ok(Tracked {
                    v: root,
                    state: s,
                    palm_n: 0.0,
                    dg_dv: f64::NAN,
                });
            }
            if at_bound {
                return self.palm_equilibrium(b, fb, sb).ok_or(TrackError::Fold);
            }
            if (b - v_guess).abs() >= window {
                return Err(TrackError::Fold);
            }
            a = b;
            fa = fb;
            sa = sb;
            step *= 2.0;
        }
    }

    /// A root where the guess is: on the symmetry axis at 90°, every state's, by symmetry. Its
    /// stability across the pull is not known from a secant: a pitchfork turns the symmetric
    /// equilibrium into a saddle, from which the object slips sideways (Eq. 18 asks for the
    /// stable root), so dg/dv is measured (unless the line follows the symmetric path).
    fn root_at_guess(
        &self,
        u: f64,
        v: f64,
        state: HandState,
        slope_hint: f64,
    ) -> Result<Tracked, TrackError> {
        let slope = match self.sideways {
            true => self.across_slope(u, v, &state),
            false => slope_hint,
        };
        if self.sideways && slope >= 0.0 {
            return Err(TrackError::Sideways);
        }
        Ok(Tracked {
            v,
            state,
            palm_n: 0.0,
            dg_dv: slope,
        })
    }

    /// dg/dv at the root (u, v) with state `state` (where g = 0), by differences of 10⁻⁶ L that
    /// follow its contacts: central, one-sided where one side has no equilibrium, NaN where
    /// neither has. The two sides are a mirror pair on the 90° line (one finger solve per side
    /// when the state is its own mirror image).
    fn across_slope(&self, u: f64, v: f64, state: &HandState) -> f64 {
        let d = 1e-6 * self.model.hand().finger_length_m();
        let (at_plus, at_minus) = (self.position(u, v + d), self.position(u, v - d));
        let (plus, minus) = match mirror(at_plus) == at_minus {
            true => {
                let [p, m] = self
                    .model
                    .solve_mirror_pair(at_plus, state, Policy::Continue);
                (p.ok(), m.ok())
            }
            false => (
                self.g(u, v + d, state).ok().map(|(_, s)| s),
                self.g(u, v - d, state).ok().map(|(_, s)| s),
            ),
        };
        let g = |s: &HandState| s.force.dot(&self.ev);
        match (plus, minus) {
            (Some(p), Some(m)) => (g(&p) - g(&m)) / (2.0 * d),
            (Some(p), None) => g(&p) / d,
            (None, Some(m)) => -g(&m) / d,
            (None, None) => f64::NAN,
        }
    }

    /// Fast path of [`Self::track`]: secant iterations from the predicted v, the first step a
    /// Newton step on `slope_hint` when it is a stable slope, else a small finite difference.
    /// Accepted only when they converge inside the window and the domain onto a root where g
    /// decreases (stable).
    fn secant(
        &self,
        u: f64,
        (v0, g0, s0): (f64, f64, &HandState),
        slope_hint: f64,
        v_guess: f64,
        window: f64,
        (vmin, vmax): (f64, f64),
    ) -> Option<Tracked> {
        let length = self.model.hand().finger_length_m();
        let tiny = 1e-12 * self.fscale;
        let (mut va, mut ga) = (v0, g0);
        let fd = v0 + 1e-6 * length * if g0 > 0.0 { 1.0 } else { -1.0 };
        let newton = v0 - g0 / slope_hint;
        let mut vb = if slope_hint < 0.0
            && (newton - v0).abs() > 1e-12 * length
            && (newton - v_guess).abs() <= window
        {
            newton
        } else {
            fd
        };
        if vb < vmin || vb > vmax {
            return None;
        }
        let (mut gb, mut sb) = self.g(u, vb, s0).ok()?;
        for _ in 0..8 {
            let slope = (gb - ga) / (vb - va);
            if slope.is_nan() || slope >= 0.0 {
                return None;
            }
            if gb.abs() <= tiny {
                return Some(Tracked {
                    v: vb,
                    state: sb,
                    palm_n: 0.0,
                    dg_dv: slope,
                });
            }
            let vc = vb - gb / slope;
            if (vc - v_guess).abs() > window || vc < vmin || vc > vmax {
                return None;
            }
            let (gc, sc) = self.g(u, vc, &sb).ok()?;
            if !sc.same_contacts(&sb) {
                return None;
            }
            let converged = (vc - vb).abs() < 1e-12 * length;
            va = vb;
            ga = gb;
            vb = vc;
            gb = gc;
            sb = sc;
            if converged || gb.abs() <= tiny {
                let slope = (gb - ga) / (vb - va);
                return (slope < 0.0 || gb.abs() <= tiny).then_some(Tracked {
                    v: vb,
                    state: sb,
                    palm_n: 0.0,
                    dg_dv: slope,
                });
            }
        }
        None
    }

    /// How far a tracked state is from changing its contacts, as a relative margin: the least
    /// of both fingers' feasibility margins ([`crate::statics::FingerSolver::margin`]) and the
    /// palm's (the reaction on it, or the object's height above it). Non-negative for every
    /// state the tracker returns (to the feasibility tolerance), and zero where a contact is
    /// about to change: the indicator that places [`crate::math::locate_switch`]'s probes.
    pub(super) fn margin(&self, t: &Tracked) -> f64 {
        let right = self.model.finger_on(Side::Right).margin(&t.state.right);
        let left = self.model.finger_on(Side::Left).margin(&t.state.left);
        let palm = if t.palm_n > 0.0 {
            t.palm_n / self.fscale
        } else {
            (t.state.position.y - self.palm) / self.model.hand().finger_length_m()
        };
        right.min(left).min(palm)
    }

    /// The curve point of a tracked state: the disturbing force F = −(F_c + N e_y)·e_u (Eq. 19),
    /// positive when the fingers pull the object back.
    pub(super) fn point(&self, u: f64, t: &Tracked, kind: PointKind) -> HoldPoint {
        let total = t.state.force + Vec2::new(0.0, t.palm_n); // Eq. 19
        HoldPoint {
            u_m: u,
            v_m: t.v,
            state: t.state,
            palm_reaction_n: t.palm_n,
            force_n: -total.dot(&self.eu),
            kind,
        }
    }
}

/// Whether two tracked states have the same contacts, the palm included.
pub(super) fn same_contacts(a: &Tracked, b: &Tracked) -> bool {
    a.state.same_contacts(&b.state) && (a.palm_n > 0.0) == (b.palm_n > 0.0)
}
