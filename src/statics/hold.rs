//! Force-displacement curves and the ability to hold (Eqs. 2, 18-19).
//!
//! The object is displaced from its stable grasp along e_u = (cos W, sin W), W measured from the
//! palm surface, and is free along e_v = (−sin W, cos W): at every u it sits at the stable root of
//! F_c·e_v = 0 (Eq. 18), continued from the previous v, or on the palm when the fingers press it
//! there. The disturbing force is F = −(F_c + N e_y)·e_u (Eq. 19 sign: positive means the fingers
//! pull the object back), N the palm reaction. The curve is followed with adaptive steps that land
//! on every sample point; contact changes are located by bisection to `event_tol_m`, and the end
//! (no stable equilibrium with feasible fingers) by step halving to the same tolerance.

use super::finger::Policy;
use super::grasp::Grasp;
use super::roots::{brent, golden_max};
use super::{HandState, NoEquilibrium, StaticModel, Vec2};
use rayon::prelude::*;

/// Settings of a hold curve.
#[derive(Clone, Copy, Debug)]
pub struct HoldOptions {
    /// Distance between the recorded samples (m). Table 3 uses 1 mm.
    pub sample_step_m: f64,
    /// Stop after this displacement (m).
    pub max_travel_m: f64,
    /// Precision of the located contact events and of the curve's end (m).
    pub event_tol_m: f64,
}

impl Default for HoldOptions {
    fn default() -> Self {
        HoldOptions {
            sample_step_m: 1e-3,
            max_travel_m: 1.0,
            event_tol_m: 1e-9,
        }
    }
}

/// What a curve point is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PointKind {
    /// The stable grasp, u = 0 (also a sample).
    Start,
    /// A point on the sample grid u = k · sample_step.
    Sample,
    /// A contact change (the state just before it).
    Event,
    /// The last equilibrium of the curve.
    End,
}

/// One point of a force-displacement curve.
#[derive(Clone, Copy, Debug)]
pub struct CurvePoint {
    /// Displacement along e_u from the grasp (m).
    pub u_m: f64,
    /// Displacement along e_v (m).
    pub v_m: f64,
    /// Both fingers; the object centre is `state.position`.
    pub state: HandState,
    /// Palm reaction along +y (N), zero when the object is free of the palm.
    pub palm_reaction_n: f64,
    /// The disturbing force F = −(F_c + N e_y)·e_u (N).
    pub force_n: f64,
    pub kind: PointKind,
}

impl CurvePoint {
    /// Contact label including the palm, e.g. "L2/R2" or "L123/R123/P".
    pub fn contacts_label(&self) -> String {
        let mut s = self.state.contacts_label();
        if self.palm_reaction_n > 0.0 {
            s.push_str("/P");
        }
        s
    }
}

/// A located change of contact along a curve.
#[derive(Clone, Debug)]
pub struct ContactEvent {
    pub u_m: f64,
    pub force_n: f64,
    pub position: Vec2,
    pub before: String,
    pub after: String,
    /// E.g. ["L1 lost", "R1 lost"].
    pub changes: Vec<String>,
}

/// Why a curve ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CurveEnd {
    /// Past this point a finger has no feasible configuration: a contact reached a fingertip or
    /// every contact was lost (the paper's asterisk).
    NoFingerEquilibrium,
    /// The stable equilibrium across the pull direction vanished (a fold in v).
    Fold,
    /// The object would have to enter the palm.
    Palm,
    /// The configured maximum travel was reached.
    MaxTravel,
}

impl CurveEnd {
    pub fn as_str(self) -> &'static str {
        match self {
            CurveEnd::NoFingerEquilibrium => "no_finger_equilibrium",
            CurveEnd::Fold => "fold",
            CurveEnd::Palm => "palm",
            CurveEnd::MaxTravel => "max_travel",
        }
    }
}

/// A force-displacement curve along one pull direction.
#[derive(Clone, Debug)]
pub struct HoldCurve {
    /// W (rad).
    pub angle_rad: f64,
    /// Start, samples, events and the end, in order of u.
    pub points: Vec<CurvePoint>,
    pub events: Vec<ContactEvent>,
    pub end: CurveEnd,
    pub u_end_m: f64,
    /// F_h as the paper computes it: the largest force on the sample grid (Eq. 19).
    pub f_h_sampled_n: f64,
    pub u_peak_sampled_m: f64,
    /// The true peak: the largest force over samples, events and the end, refined where it is
    /// a smooth maximum.
    pub f_h_refined_n: f64,
    pub u_peak_refined_m: f64,
}

impl HoldCurve {
    /// The points on the sample grid (including u = 0).
    pub fn samples(&self) -> impl Iterator<Item = &CurvePoint> {
        self.points
            .iter()
            .filter(|p| matches!(p.kind, PointKind::Start | PointKind::Sample))
    }

    /// The force at displacement `u_m`, linearly interpolated between the curve's points; `None`
    /// outside [0, u_end].
    pub fn force_at(&self, u_m: f64) -> Option<f64> {
        super::roots::interpolate(&self.points, u_m, |p| (p.u_m, p.force_n))
    }
}

/// The straight line the object is pulled along.
struct PullLine<'a> {
    model: &'a StaticModel,
    origin: Vec2,
    eu: Vec2,
    ev: Vec2,
    palm: f64,
    fscale: f64,
}

enum TrackError {
    NoEquilibrium(NoEquilibrium),
    Fold,
}

struct Tracked {
    v: f64,
    state: HandState,
    palm_n: f64,
}

impl PullLine<'_> {
    fn position(&self, u: f64, v: f64) -> Vec2 {
        self.origin + self.eu * u + self.ev * v
    }

    /// g(v) = F_c·e_v at (u, v).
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
        })
    }

    /// The stable equilibrium across the pull direction at displacement u, searched from
    /// `v_guess` no further than `window`.
    fn track(
        &self,
        u: f64,
        v_guess: f64,
        window: f64,
        hint: &HandState,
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
            return Ok(Tracked {
                v: v0,
                state: s0,
                palm_n: 0.0,
            });
        }
        if let Some(t) = self.secant(u, v0, g0, &s0, v_guess, window, (vmin, vmax)) {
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

    /// Fast path of [`Self::track`]: secant iterations from the predicted v. Accepted only when
    /// they converge inside the window and the domain onto a root where g decreases (stable).
    #[allow(clippy::too_many_arguments)]
    fn secant(
        &self,
        u: f64,
        v0: f64,
        g0: f64,
        s0: &HandState,
        v_guess: f64,
        window: f64,
        (vmin, vmax): (f64, f64),
    ) -> Option<Tracked> {
        let length = self.model.hand().finger_length_m();
        let tiny = 1e-12 * self.fscale;
        let (mut va, mut ga) = (v0, g0);
        let mut vb = v0 + 1e-6 * length * if g0 > 0.0 { 1.0 } else { -1.0 };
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
                });
            }
        }
        None
    }

    fn point(&self, u: f64, t: &Tracked, kind: PointKind) -> CurvePoint {
        let total = t.state.force + Vec2::new(0.0, t.palm_n);
        CurvePoint {
            u_m: u,
            v_m: t.v,
            state: t.state,
            palm_reaction_n: t.palm_n,
            force_n: -total.dot(&self.eu),
            kind,
        }
    }
}

fn same_contacts(a: &Tracked, b: &Tracked) -> bool {
    a.state.same_contacts(&b.state) && (a.palm_n > 0.0) == (b.palm_n > 0.0)
}

fn describe_changes(before: &CurvePoint, after: &CurvePoint) -> Vec<String> {
    let mut out = Vec::new();
    for (name, b, a) in [
        ("L", &before.state.left, &after.state.left),
        ("R", &before.state.right, &after.state.right),
    ] {
        for j in 0..b.n {
            match (b.set.contains(j), a.set.contains(j)) {
                (true, false) => out.push(format!("{name}{} lost", j + 1)),
                (false, true) => out.push(format!("{name}{} gained", j + 1)),
                _ => {}
            }
        }
    }
    match (before.palm_reaction_n > 0.0, after.palm_reaction_n > 0.0) {
        (true, false) => out.push("palm lost".into()),
        (false, true) => out.push("palm gained".into()),
        _ => {}
    }
    out
}

/// The force-displacement curve of the grasped object pulled along W = `angle_rad` (Eqs. 18-19).
pub fn hold_curve(
    model: &StaticModel,
    grasp: &Grasp,
    angle_rad: f64,
    opts: &HoldOptions,
) -> HoldCurve {
    let line = PullLine {
        model,
        origin: grasp.state.position,
        eu: Vec2::new(angle_rad.cos(), angle_rad.sin()),
        ev: Vec2::new(-angle_rad.sin(), angle_rad.cos()),
        palm: model.palm_height_m(),
        fscale: model.hand().force_scale_n(),
    };
    let length = model.hand().finger_length_m();
    let tol = opts.event_tol_m;
    let ds = opts.sample_step_m;
    let window = |du: f64, dv_pred: f64| 3e-3 * length + 5.0 * du + 2.0 * dv_pred.abs();

    let mut cur = Tracked {
        v: 0.0,
        state: grasp.state,
        palm_n: grasp.palm_reaction_n,
    };
    let mut u = 0.0;
    let mut points = vec![line.point(0.0, &cur, PointKind::Start)];
    let mut events = Vec::new();
    let mut dvdu = 0.0;
    let mut k_next = 1u64;
    let mut du = ds;
    let end = loop {
        if u >= opts.max_travel_m {
            break CurveEnd::MaxTravel;
        }
        let next_sample = ds * k_next as f64;
        let target = (u + du).min(next_sample).min(opts.max_travel_m);
        let h = target - u;
        let guess = cur.v + dvdu * h;
        match line.track(target, guess, window(h, dvdu * h), &cur.state) {
            Ok(new) if same_contacts(&new, &cur) => {
                dvdu = (new.v - cur.v) / h;
                u = target;
                cur = new;
                if (u - next_sample).abs() <= 1e-15 * length {
                    points.push(line.point(u, &cur, PointKind::Sample));
                    k_next += 1;
                }
                du = (du * 2.0).min(ds);
            }
            Ok(new) => {
                // A contact change in (u, target]: bisect for it.
                let (mut lo, mut hi) = (u, target);
                let mut lo_t = Tracked { ..cur };
                let mut hi_t = new;
                while hi - lo > tol {
                    let mid = 0.5 * (lo + hi);
                    let g = lo_t.v + dvdu * (mid - lo);
                    match line.track(mid, g, window(mid - lo, dvdu * (mid - lo)), &lo_t.state) {
                        Ok(t) if same_contacts(&t, &cur) => {
                            lo = mid;
                            lo_t = t;
                        }
                        Ok(t) => {
                            hi = mid;
                            hi_t = t;
                        }
                        Err(_) => hi = mid,
                    }
                }
                let before = line.point(lo, &lo_t, PointKind::Event);
                let after = line.point(hi, &hi_t, PointKind::Event);
                events.push(ContactEvent {
                    u_m: lo,
                    force_n: before.force_n,
                    position: before.state.position,
                    before: before.contacts_label(),
                    after: after.contacts_label(),
                    changes: describe_changes(&before, &after),
                });
                points.push(before);
                if hi - lo > 0.0 {
                    dvdu = (hi_t.v - lo_t.v) / (hi - lo);
                    dvdu = dvdu.clamp(-1e3, 1e3);
                }
                u = hi;
                cur = hi_t;
                if (u - next_sample).abs() <= 1e-15 * length {
                    points.push(line.point(u, &cur, PointKind::Sample));
                    k_next += 1;
                }
                du = ds;
            }
            Err(e) => {
                if h <= tol {
                    break match e {
                        TrackError::Fold => CurveEnd::Fold,
                        TrackError::NoEquilibrium(NoEquilibrium::BelowPalm { .. }) => {
                            CurveEnd::Palm
                        }
                        TrackError::NoEquilibrium(_) => CurveEnd::NoFingerEquilibrium,
                    };
                }
                du = 0.5 * h;
            }
        }
    };
    points.push(line.point(u, &cur, PointKind::End));

    let (mut f_s, mut u_s) = (f64::NEG_INFINITY, 0.0);
    let (mut f_r, mut u_r, mut i_r) = (f64::NEG_INFINITY, 0.0, 0usize);
    for (i, p) in points.iter().enumerate() {
        if matches!(p.kind, PointKind::Start | PointKind::Sample) && p.force_n > f_s {
            f_s = p.force_n;
            u_s = p.u_m;
        }
        if p.force_n > f_r {
            f_r = p.force_n;
            u_r = p.u_m;
            i_r = i;
        }
    }
    // A maximum at a sample between two points of the same contacts is smooth: refine it.
    if i_r > 0 && i_r + 1 < points.len() && points[i_r].kind == PointKind::Sample {
        let (a, b) = (points[i_r - 1], points[i_r + 1]);
        let mid = points[i_r];
        if a.state.same_contacts(&mid.state) && b.state.same_contacts(&mid.state) {
            let hint = mid;
            let f = |uu: f64| {
                let g = hint.v_m + (b.v_m - a.v_m) / (b.u_m - a.u_m) * (uu - hint.u_m);
                line.track(uu, g, window(ds, 0.0), &hint.state)
                    .ok()
                    .map(|t| line.point(uu, &t, PointKind::Sample).force_n)
            };
            if let Some((uu, ff)) = golden_max(f, a.u_m, b.u_m, tol.max(1e-12)) {
                if ff > f_r {
                    f_r = ff;
                    u_r = uu;
                }
            }
        }
    }
    HoldCurve {
        angle_rad,
        points,
        events,
        end,
        u_end_m: u,
        f_h_sampled_n: f_s,
        u_peak_sampled_m: u_s,
        f_h_refined_n: f_r,
        u_peak_refined_m: u_r,
    }
}

/// F_h and Q_hold over a set of directions (Eq. 2).
#[derive(Clone, Debug)]
pub struct HoldSummary {
    pub curves: Vec<HoldCurve>,
    /// min_W F_h / (T_a / L) with the sampled F_h, as in Table 3.
    pub q_hold: f64,
    /// The same with the refined F_h.
    pub q_hold_refined: f64,
}

/// Hold curves for `angles_rad` and Q_hold (Eq. 2).
pub fn hold_summary(
    model: &StaticModel,
    grasp: &Grasp,
    angles_rad: &[f64],
    opts: &HoldOptions,
) -> HoldSummary {
    let curves: Vec<HoldCurve> = angles_rad
        .iter()
        .map(|&w| hold_curve(model, grasp, w, opts))
        .collect();
    let scale = model.hand().force_scale_n();
    let q_hold = curves
        .iter()
        .map(|c| c.f_h_sampled_n)
        .fold(f64::INFINITY, f64::min)
        / scale;
    let q_hold_refined = curves
        .iter()
        .map(|c| c.f_h_refined_n)
        .fold(f64::INFINITY, f64::min)
        / scale;
    HoldSummary {
        curves,
        q_hold,
        q_hold_refined,
    }
}

/// The direction in which the object is easiest to pull out.
#[derive(Clone, Debug)]
pub struct WeakestDirection {
    /// W (rad), refined between the grid's neighbours.
    pub angle_rad: f64,
    /// The refined F_h there (N).
    pub f_h_refined_n: f64,
    /// F_h / (T_a / L).
    pub q_hold: f64,
    /// (W, refined F_h) on the search grid.
    pub grid: Vec<(f64, f64)>,
}

/// Search W over `grid_rad` for the smallest refined F_h, then refine the angle by golden
/// section between the grid neighbours of the minimum to `angle_tol_rad`.
pub fn weakest_direction(
    model: &StaticModel,
    grasp: &Grasp,
    grid_rad: &[f64],
    angle_tol_rad: f64,
    opts: &HoldOptions,
) -> Option<WeakestDirection> {
    let f_h = |w: f64| hold_curve(model, grasp, w, opts).f_h_refined_n;
    // The directions are independent: sweep them in parallel (order and values deterministic).
    let task = crate::progress::start("weakest direction", grid_rad.len() as u64);
    let grid: Vec<(f64, f64)> = grid_rad
        .par_iter()
        .map(|&w| {
            let r = (w, f_h(w));
            task.inc(1);
            r
        })
        .collect();
    task.finish();
    let (i_min, &(w_min, f_min)) = grid
        .iter()
        .enumerate()
        .min_by(|a, b| a.1 .1.total_cmp(&b.1 .1))?;
    let lo = if i_min > 0 { grid[i_min - 1].0 } else { w_min };
    let hi = if i_min + 1 < grid.len() {
        grid[i_min + 1].0
    } else {
        w_min
    };
    let (mut w_best, mut f_best) = (w_min, f_min);
    if hi > lo {
        if let Some((w, negf)) = golden_max(|w| Some(-f_h(w)), lo, hi, angle_tol_rad) {
            if -negf < f_best {
                w_best = w;
                f_best = -negf;
            }
        }
    }
    Some(WeakestDirection {
        angle_rad: w_best,
        f_h_refined_n: f_best,
        q_hold: f_best / model.hand().force_scale_n(),
        grid,
    })
}
