//! Force-displacement curves and the ability to hold (Eqs. 2, 18-19).
//!
//! The object is displaced from its stable grasp along e_u = (cos W, sin W), W measured from the
//! palm surface, and is free along e_v = (−sin W, cos W): at every u it sits at the stable root of
//! F_c·e_v = 0 (Eq. 18), continued from the previous v, or on the palm when the fingers press it
//! there. The disturbing force is F = −(F_c + N e_y)·e_u (Eq. 19 sign: positive means the fingers
//! pull the object back), N the palm reaction. The curve is followed with adaptive steps that land
//! on every sample point; contact changes are located to `event_tol_m` by a bracket search that
//! places its probes where the feasibility margins extrapolate to zero
//! ([`crate::math::locate_switch`]), and the end (no stable equilibrium with feasible fingers)
//! by step halving to the same tolerance.

mod share;
mod summary;
mod track;

pub use share::right_finger_only;
pub use summary::{
    hold_summary, weakest_direction, weakest_grid_rad, BoundaryLimit, HoldSummary, WeakestDirection,
};

use super::grasp::Grasp;
use super::{HandState, NoEquilibrium, StaticModel};
use crate::math::{golden_max, interpolate, locate_switch, peak, Probe, Probed};
use crate::model::{ContactEvent, Contacts, Scenario};
use track::{same_contacts, PullLine, TrackError, Tracked};

/// Settings of a hold curve.
#[derive(Clone, Copy, Debug)]
pub struct HoldOptions {
    /// Distance between the recorded samples (m). Table 3 uses 1 mm.
    pub sample_step_m: f64,
    /// Stop after this displacement (m).
    pub max_travel_m: f64,
    /// Precision of the located contact events and of the curve's end (m).
    pub event_tol_m: f64,
    /// Follow the curve only until a point's force passes this (N): for a search that needs
    /// only to know that F_h exceeds it (the weakest direction's grid). The curve then ends
    /// [`CurveEnd::AboveBound`] and its F_h is a lower bound. `None`: to its end.
    pub stop_above_n: Option<f64>,
    /// Follow the 90° pull's symmetric equilibrium past the point where it turns unstable
    /// sideways ([`CurveEnd::Sideways`]), as the paper's Fig. 5 curves do: to the fingertip, the
    /// fingers straight at the end. By default the curve ends there: Eq. 18 asks for the stable
    /// root across the pull.
    pub past_sideways_instability: bool,
}

impl HoldOptions {
    /// The options a scenario asks for: its `[analysis]` sample step and its `[pull]` travel.
    pub fn for_scenario(s: &Scenario) -> HoldOptions {
        HoldOptions {
            sample_step_m: s.analysis.sample_step_m,
            max_travel_m: s.pull.max_travel_m,
            ..HoldOptions::default()
        }
    }
}

impl Default for HoldOptions {
    fn default() -> Self {
        HoldOptions {
            sample_step_m: 1e-3,
            max_travel_m: 1.0,
            event_tol_m: 1e-9,
            stop_above_n: None,
            past_sideways_instability: false,
        }
    }
}

/// What a curve point is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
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

impl std::fmt::Display for PointKind {
    /// The serde name: `start`, `sample`, `event`, `end`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        crate::model::write_serde_name(self, f)
    }
}

/// One point of a static force-displacement curve: the whole hand state there. (A
/// curve point of the `curve` module is what any curve, static or measured, has of it.)
#[derive(Clone, Copy, Debug)]
pub struct HoldPoint {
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
    /// What the point is.
    pub kind: PointKind,
}

impl HoldPoint {
    /// The touching phalanges and the palm, shown as e.g. "L2/R2" or "L123/R123/P".
    pub fn contacts(&self) -> Contacts {
        Contacts {
            palm: self.palm_reaction_n > 0.0,
            ..self.state.contacts()
        }
    }
}

/// Why a curve ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CurveEnd {
    /// Past this point a finger has no feasible configuration: a contact reached a fingertip or
    /// every contact was lost (the paper's asterisk).
    NoFingerEquilibrium,
    /// The stable equilibrium across the pull direction vanished (a fold in v).
    Fold,
    /// The equilibrium on the symmetry axis, pulled straight out at 90°, turned unstable across
    /// the pull (a pitchfork: dF_c,x/dX changed sign), so the object slips sideways. A perfectly
    /// symmetric rig has nothing to break the symmetry and may go on along the axis.
    Sideways,
    /// The object would have to enter the palm.
    Palm,
    /// The configured maximum travel was reached.
    MaxTravel,
    /// The equilibrium keeps jumping between finger configurations, each losing feasibility
    /// within nanometres of being entered: [`CHATTER_CHANGES`] contact changes in a row, each
    /// within [`CHATTER_SPAN`] event tolerances of the last. A snap-through that a quasi-static
    /// curve cannot follow; the walk would otherwise creep on by nanometres. The curve ends where
    /// it was found.
    Chatter,
    /// A point's force passed [`HoldOptions::stop_above_n`]: F_h is above it, and the rest of
    /// the curve was not followed.
    AboveBound,
}

/// A step this short (m) that fails is not retried: from 1 µm on, the prediction is good enough
/// that a failure is the curve's end, not a step too long for the tracking, so the end is
/// bisected (one track per halving, where stepping to the failure again took two more).
pub const TRUSTED_FAILURE_M: f64 = 1e-6;

/// The end a failed track means.
fn end_of(e: &TrackError) -> CurveEnd {
    match e {
        TrackError::Fold => CurveEnd::Fold,
        TrackError::Sideways => CurveEnd::Sideways,
        TrackError::NoEquilibrium(NoEquilibrium::BelowPalm { .. }) => CurveEnd::Palm,
        TrackError::NoEquilibrium(_) => CurveEnd::NoFingerEquilibrium,
    }
}

/// How many contact changes in a row, each close to the last, end a curve as
/// [`CurveEnd::Chatter`].
pub const CHATTER_CHANGES: u32 = 16;

/// How close (in event tolerances) a contact change must follow the last to count towards
/// [`CHATTER_CHANGES`]: 1 µm at the default 1e-9 m.
pub const CHATTER_SPAN: f64 = 1e3;

impl std::fmt::Display for CurveEnd {
    /// The serde name: `fold`, `sideways`, `no_finger_equilibrium`, `palm`, `max_travel`, `chatter`,
    /// `above_bound`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        crate::model::write_serde_name(self, f)
    }
}

/// A force-displacement curve along one pull direction.
#[derive(Clone, Debug)]
pub struct HoldCurve {
    /// W (rad).
    pub angle_rad: f64,
    /// Start, samples, events and the end, in order of u.
    pub points: Vec<HoldPoint>,
    /// The located contact changes, in order of u.
    pub events: Vec<ContactEvent>,
    /// Why the curve ends.
    pub end: CurveEnd,
    /// Where it ends (m).
    pub u_end_m: f64,
    /// F_h as the paper computes it: the largest force on the sample grid (Eq. 19).
    pub f_h_sampled_n: f64,
    /// Where the sampled F_h is (m).
    pub u_peak_sampled_m: f64,
    /// The true peak: the largest force over samples, events and the end, refined where it is
    /// a smooth maximum.
    pub f_h_refined_n: f64,
    /// Where the refined F_h is (m).
    pub u_peak_refined_m: f64,
}

impl HoldCurve {
    /// The points on the sample grid (including u = 0).
    pub fn samples(&self) -> impl Iterator<Item = &HoldPoint> {
        self.points
            .iter()
            .filter(|p| matches!(p.kind, PointKind::Start | PointKind::Sample))
    }

    /// The force at displacement `u_m`, linearly interpolated between the curve's points; `None`
    /// outside [0, u_end].
    pub fn force_at(&self, u_m: f64) -> Option<f64> {
        interpolate(&self.points, u_m, |p| (p.u_m, p.force_n))
    }
}

/// The force-displacement curve of the grasped object pulled along W = `angle_rad` (Eqs. 18-19).
/// The stages: follow the stable equilibrium from the grasp in adaptive steps that land on every
/// sample point, locating each contact change to `event_tol_m` and the end by step halving; then the
/// sampled and refined peaks.
pub fn hold_curve(
    model: &StaticModel,
    grasp: &Grasp,
    angle_rad: f64,
    opts: &HoldOptions,
) -> HoldCurve {
    // From the settled grasp on, an elastic or locked cable holds its take-up.
    let model = &model.for_pull(&grasp.state);
    let line = PullLine::new(model, grasp, angle_rad, !opts.past_sideways_instability);
    let mut walk = Walk::start(&line, grasp, opts);
    let end = loop {
        if let Some(end) = walk.advance() {
            break end;
        }
    };
    walk.finish(angle_rad, end)
}

/// The state of a curve being followed.
struct Walk<'a> {
    line: &'a PullLine<'a>,
    opts: &'a HoldOptions,
    length: f64,
    cur: Tracked,
    u: f64,
    points: Vec<HoldPoint>,
    events: Vec<ContactEvent>,
    /// dv/du of the last step, to predict the next v.
    dvdu: f64,
    /// The next sample is at k_next · sample_step.
    k_next: u64,
    /// The step to try next (m).
    du: f64,
    /// Where the last contact change was located (m).
    last_change_m: Option<f64>,
    /// How many changes in a row followed the one before within [`CHATTER_SPAN`] tolerances.
    close_changes: u32,
    /// The nearest u ahead where a step of at most [`TRUSTED_FAILURE_M`] failed, and the end
    /// it means: the curve's end is bisected towards it, never stepped past.
    failed_at: Option<(f64, CurveEnd)>,
}

impl<'a> Walk<'a> {
    fn start(line: &'a PullLine<'a>, grasp: &Grasp, opts: &'a HoldOptions) -> Walk<'a> {
        let cur = Tracked {
            v: 0.0,
            state: grasp.state,
            palm_n: grasp.palm_reaction_n,
            dg_dv: f64::NAN,
        };
        Walk {
            line,
            opts,
            length: line.model().hand().finger_length_m(),
            points: vec![line.point(0.0, &cur, PointKind::Start)],
            cur,
            u: 0.0,
            events: Vec::new(),
            dvdu: 0.0,
            k_next: 1,
            du: opts.sample_step_m,
            last_change_m: None,
            close_changes: 0,
            failed_at: None,
        }
    }

    /// How far from the predicted v the equilibrium is searched after a step `du`.
    fn window(&self, du: f64, dv_pred: f64) -> f64 {
        3e-3 * self.length + 5.0 * du + 2.0 * dv_pred.abs()
    }

    /// One step: onwards with the same contacts, across a located contact change, or a halved
    /// step after a failure. `Some` when the curve ends.
    fn advance(&mut self) -> Option<CurveEnd> {
        if let (Some(bound), Some(last)) = (self.opts.stop_above_n, self.points.last()) {
            if last.force_n > bound {
                return Some(CurveEnd::AboveBound);
            }
        }
        if self.u >= self.opts.max_travel_m {
            return Some(CurveEnd::MaxTravel);
        }
        if let Some((f, end)) = self.failed_at {
            if f - self.u <= self.opts.event_tol_m {
                return Some(end);
            }
        }
        let next_sample = self.opts.sample_step_m * self.k_next as f64;
        let target = (self.u + self.du)
            .min(next_sample)
            .min(self.opts.max_travel_m);
        let h = target - self.u;
        let guess = self.cur.v + self.dvdu * h;
        let window = self.window(h, self.dvdu * h);
        match self
            .line
            .track(target, guess, window, &self.cur.state, self.cur.dg_dv)
        {
            Ok(new) if same_contacts(&new, &self.cur) => {
                self.dvdu = (new.v - self.cur.v) / h;
                self.moved(target, new, next_sample);
                self.du = (self.du * 2.0).min(self.opts.sample_step_m);
                if let Some((f, _)) = self.failed_at.filter(|(f, _)| self.u + self.du >= *f) {
                    // Bisect towards the trusted failure instead of stepping to it again.
                    self.du = 0.5 * (f - self.u);
                }
                None
            }
            Ok(new) => {
                let (lo, lo_t, hi, hi_t) = self.locate_event(target, new);
                if self.chatters(lo) {
                    return Some(CurveEnd::Chatter);
                }
                self.record_event(lo, &lo_t, hi, &hi_t);
                if hi - lo > 0.0 {
                    self.dvdu = ((hi_t.v - lo_t.v) / (hi - lo)).clamp(-1e3, 1e3);
                }
                self.moved(hi, hi_t, next_sample);
                self.du = self.opts.sample_step_m;
                None
            }
            Err(e) if h > self.opts.event_tol_m => {
                self.du = 0.5 * h;
                if h <= TRUSTED_FAILURE_M {
                    self.failed_at = Some((target, end_of(&e)));
                }
                None
            }
            Err(e) => Some(end_of(&e)),
        }
    }

    /// Whether the change located at `lo` completes a run of [`CHATTER_CHANGES`] changes, each
    /// within [`CHATTER_SPAN`] event tolerances of the one before.
    fn chatters(&mut self, lo: f64) -> bool {
        let close = self
            .last_change_m
            .is_some_and(|u| lo - u <= CHATTER_SPAN * self.opts.event_tol_m);
        self.close_changes = if close { self.close_changes + 1 } else { 0 };
        self.last_change_m = Some(lo);
        self.close_changes >= CHATTER_CHANGES
    }

    /// The object is at `u` in state `t`; a sample point when `u` is the next sample.
    fn moved(&mut self, u: f64, t: Tracked, next_sample: f64) {
        self.u = u;
        self.cur = t;
        if (u - next_sample).abs() <= 1e-15 * self.length {
            self.points
                .push(self.line.point(u, &self.cur, PointKind::Sample));
            self.k_next += 1;
        }
    }

    /// A contact change lies in (u, target], where `new` has other contacts: shrink the bracket
    /// to `event_tol_m` for the last u with the current contacts (lo) and the first without
    /// (hi), each probe's side decided by its contacts, its place by the states' margins
    /// ([`locate_switch`]).
    fn locate_event(&self, target: f64, new: Tracked) -> (f64, Tracked, f64, Tracked) {
        let line = self.line;
        let before = Probed {
            x: self.u,
            value: self.cur,
            s: Some(line.margin(&self.cur)),
        };
        let after = Probed {
            x: target,
            value: new,
            s: Some(-line.margin(&new)),
        };
        let (lo, hi) = locate_switch(before, after, self.opts.event_tol_m, |mid, lo| {
            let h = mid - lo.x;
            let guess = lo.value.v + self.dvdu * h;
            let window = self.window(h, self.dvdu * h);
            match line.track(mid, guess, window, &lo.value.state, lo.value.dg_dv) {
                Ok(t) if same_contacts(&t, &self.cur) => Probe::Before(t, line.margin(&t)),
                Ok(t) => Probe::After(Some(t), Some(-line.margin(&t))),
                Err(_) => Probe::After(None, None),
            }
        });
        (lo.x, lo.value, hi.x, hi.value)
    }

    /// Keep the located change: the event, and the state just before it as a curve point.
    fn record_event(&mut self, lo: f64, lo_t: &Tracked, hi: f64, hi_t: &Tracked) {
        let before = self.line.point(lo, lo_t, PointKind::Event);
        let after = self.line.point(hi, hi_t, PointKind::Event);
        if before.contacts() == after.contacts() {
            // A change the contact vocabulary does not name (a contact rolling onto the tip
            // corner): located, but not an event.
            return;
        }
        self.events.push(ContactEvent {
            u_m: lo,
            force_n: before.force_n,
            before: before.contacts(),
            after: after.contacts(),
            object_m: Some(before.state.position),
            t_s: None,
        });
        self.points.push(before);
        // The state just after the change too where the force jumps there (a palm grasp pulled
        // straight out leaves the palm at once): the curve's largest force can be this point.
        // A jump: 10⁻⁴ of T_a / L, far above what the force's slope gives over the located
        // bracket (event_tol_m, 1 nm by default).
        let jump = 1e-4 * self.line.model().hand().force_scale_n();
        if (after.force_n - before.force_n).abs() > jump {
            self.points.push(after);
        }
    }

    /// The curve with its end point and its peaks: F_h as the paper computes it (the largest
    /// sample) and the true peak over every point, refined where it is a smooth maximum.
    fn finish(mut self, angle_rad: f64, end: CurveEnd) -> HoldCurve {
        self.points
            .push(self.line.point(self.u, &self.cur, PointKind::End));
        let samples = self
            .points
            .iter()
            .filter(|p| matches!(p.kind, PointKind::Start | PointKind::Sample));
        let (u_s, f_s) =
            peak(samples.map(|p| (p.u_m, p.force_n))).unwrap_or((0.0, f64::NEG_INFINITY));
        let (mut u_r, mut f_r) = peak(self.points.iter().map(|p| (p.u_m, p.force_n)))
            .unwrap_or((0.0, f64::NEG_INFINITY));
        if let Some((uu, ff)) = self.refine_peak(f_r).filter(|&(_, ff)| ff > f_r) {
            (u_r, f_r) = (uu, ff);
        }
        HoldCurve {
            angle_rad,
            points: self.points,
            events: self.events,
            end,
            u_end_m: self.u,
            f_h_sampled_n: f_s,
            u_peak_sampled_m: u_s,
            f_h_refined_n: f_r,
            u_peak_refined_m: u_r,
        }
    }

    /// A largest force `f_max` at a sample between two points of the same contacts is a smooth
    /// maximum: golden section between the neighbours finds the true peak.
    fn refine_peak(&self, f_max: f64) -> Option<(f64, f64)> {
        let points = &self.points;
        let i = points.iter().position(|p| p.force_n == f_max)?;
        if i == 0 || i + 1 >= points.len() || points[i].kind != PointKind::Sample {
            return None;
        }
        let (a, mid, b) = (points[i - 1], points[i], points[i + 1]);
        if !(a.state.same_contacts(&mid.state) && b.state.same_contacts(&mid.state)) {
            return None;
        }
        let window = self.window(self.opts.sample_step_m, 0.0);
        let f = |uu: f64| {
            let g = mid.v_m + (b.v_m - a.v_m) / (b.u_m - a.u_m) * (uu - mid.u_m);
            self.line
                .track(uu, g, window, &mid.state, f64::NAN)
                .ok()
                .map(|t| self.line.point(uu, &t, PointKind::Sample).force_n)
        };
        golden_max(f, a.u_m, b.u_m, self.opts.event_tol_m.max(1e-12))
    }
}

#[cfg(test)]
mod tests;
