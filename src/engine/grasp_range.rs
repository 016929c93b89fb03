//! The ability to grasp measured by the rig (section 2, Eq. 1): the rig closes on objects of a
//! range of radii, on the paper's 1 mm grid, and each is judged by what a person at a real rig
//! would see:
//!
//! 1. **settle**: the grasp stage of the pull ([`settle_grasp`]): the object placed just above
//!    the palm, the fingers start from the static model's pose there (as the pull does) or
//!    straight and open, and close on the free object until it is calm;
//! 2. **touch**: which phalanges (and the palm) hold it then;
//! 3. **nudge**: a sideways push of [`NUDGE_REL`] · T_a / L for [`NUDGE_S`], then released: a
//!    stable grasp takes the object back to where it was (within [`RETURN_TOLERANCE_M`]), or,
//!    with friction, holds it calm where the push left it (within [`FRICTION_HOLD_M`]).
//!
//! The rig's Q_grasp (Eq. 1) is over the radii it holds in an enveloping, stable grasp, counted
//! like the static model's: the unbroken run of held radii around the scenario's own.

use crate::math::Vec2;
use crate::model::{ContactSet, Contacts, RigSpec, Scenario};
use crate::rig::{settle_grasp, PullSetup, RigError, RigWorld};
use crate::statics::{radius_search, RadiusSearch};
use rayon::prelude::*;

/// The sideways push that tests a settled grasp's stability, relative to T_a / L.
pub const NUDGE_REL: f64 = 0.2;
/// How long the push lasts (s).
pub const NUDGE_S: f64 = 0.3;
/// How long the grasp has to recover after the push (s).
pub const RECOVER_S: f64 = 1.5;
/// A settled object further than this from the symmetry axis is held off it (m).
pub const OFF_AXIS_M: f64 = 1e-3;
/// A grasp held by friction may keep the nudged object where the push left it, calm, if that is
/// within this distance of where it settled (m).
pub const FRICTION_HOLD_M: f64 = 3e-3;
/// The longest grasp stage (s): closing from open fingers takes longer than the pull's start
/// from the static pose.
pub const GRASP_MAX_TIME_S: f64 = 10.0;
/// The object counts as settled under this speed (m/s): a grasp that holds the object need not
/// be as calm as the pull's start (a slow drift along the frictionless palm is still a hold; the
/// nudge then judges it).
pub const SETTLE_SPEED_M_PER_S: f64 = 2e-4;
/// The grasp stage judges the object calm by its net displacement over this window (s), not by
/// rapier's velocity: an object wedged between the palm and the fingers jitters by micrometres
/// at mm/s while it stays where it is (measured at r = 30 mm: rapier's speed 0.4-5 mm/s for
/// seconds, X within 3 µm).
pub const SETTLE_WINDOW_S: f64 = 0.5;
/// A stable grasp returns the object this close to where it settled (m).
pub const RETURN_TOLERANCE_M: f64 = 0.5e-3;

/// What the rig did with an object.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case", tag = "verdict")]
pub enum Verdict {
    /// A settled grasp that touches more than the distal phalanges (or the palm), and recovers
    /// from the nudge: a stable grasp.
    Held,
    /// Settled and stable, but only the distal phalanges touch it: a pinch, not a grasp.
    PinchOnly,
    /// Settled and stable, but off the symmetry axis by more than [`OFF_AXIS_M`] (pushed
    /// against one finger, often on the palm): a hold the static model, which searches the
    /// symmetry axis, does not count.
    OffAxis {
        /// The settled X (mm).
        x_mm: f64,
    },
    /// Settled, but the nudge moved it away for good (by `moved_mm`) or out of the hand.
    Unstable {
        /// How far from its settled position the object ended (mm).
        moved_mm: f64,
    },
    /// The fingers pushed it out, or never held it: no phalanx touches it after the grasp stage.
    Ejected,
    /// The grasp stage did not come to rest.
    NotSettled {
        /// The object's speed at the end of the grasp stage (mm/s).
        speed_mm_per_s: f64,
    },
    /// The simulation failed (a blow-up), with its message.
    Failed {
        /// The rig's error.
        error: String,
    },
}

/// Where the fingers start before they close on the object.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
#[value(rename_all = "snake_case")]
pub enum Start {
    /// Around the object as the static model poses them there (the pull's start).
    StaticPose,
    /// Straight and open.
    Open,
    /// The static pose, and where that does not hold the object, open fingers again: as an
    /// experimenter places an object a second time.
    Both,
}

/// One radius on the grid.
#[derive(Clone, Debug, serde::Serialize)]
pub struct RadiusTrial {
    /// r_obj (mm).
    pub r_mm: f64,
    /// The start the verdict is from.
    pub start: Start,
    /// What the rig did.
    #[serde(flatten)]
    pub verdict: Verdict,
    /// The touching phalanges after settling ("L12/R12"), when it settled.
    pub contacts: Option<String>,
    /// Where the object settled (mm), when it did.
    pub settled_mm: Option<[f64; 2]>,
}

/// The rig's ability to grasp.
#[derive(Clone, Debug)]
pub struct RigGraspRange {
    /// Each radius of the grid, smallest first.
    pub trials: Vec<RadiusTrial>,
    /// Smallest and largest held radius of the unbroken run around the scenario's (m).
    pub r_min_m: Option<f64>,
    /// See [`RigGraspRange::r_min_m`].
    pub r_max_m: Option<f64>,
    /// Eq. 1 over that run.
    pub q_grasp: f64,
    /// r_min, r_max (m) and Q_grasp of the unbroken run when every stable hold counts: pinches
    /// (with friction a pinch can hold; frictionless it cannot) and holds off the symmetry axis.
    pub any_hold: (Option<f64>, Option<f64>, f64),
    /// The static model's radius search on the same grid.
    pub static_search: RadiusSearch,
}

/// The grid: 1 mm (the scenario's radius step) from `margin_m` below the static model's r_min
/// to `margin_m` above its r_max, within (0, span/π]; or `[from, to]` when given (m).
pub fn grid(s: &Scenario, search: &RadiusSearch, range_m: Option<[f64; 2]>) -> Vec<f64> {
    let step = s.analysis.radius_step_m;
    let margin = 5.0 * step;
    let [lo, hi] = range_m.unwrap_or([
        search.r_min_m.unwrap_or(s.object_radius_m) - margin,
        search.r_max_m.unwrap_or(s.object_radius_m) + margin,
    ]);
    let hi = hi.min(s.hand.span_m() / std::f64::consts::PI);
    // On the grid through the scenario's radius, as the static search is.
    let k0 = ((s.object_radius_m - lo) / step).floor() as i64;
    let k1 = ((hi - s.object_radius_m) / step).floor() as i64;
    (-k0..=k1)
        .map(|k| s.object_radius_m + k as f64 * step)
        .filter(|&r| r >= 0.5 * step)
        .collect()
}

/// The rig's ability to grasp of `s`'s hand over the radii of [`grid`], in parallel.
pub fn rig_grasp_range(s: &Scenario, range_m: Option<[f64; 2]>, start: Start) -> RigGraspRange {
    let step = s.analysis.radius_step_m;
    let static_search = radius_search(&s.hand, s.object_radius_m, step);
    let radii = grid(s, &static_search, range_m);
    let trials: Vec<RadiusTrial> = radii.par_iter().map(|&r| trial_from(s, r, start)).collect();
    let own = trials
        .iter()
        .position(|t| (t.r_mm * 1e-3 - s.object_radius_m).abs() < 0.25 * step);
    let held = |t: &RadiusTrial| t.verdict == Verdict::Held;
    let any = |t: &RadiusTrial| {
        matches!(
            t.verdict,
            Verdict::Held | Verdict::PinchOnly | Verdict::OffAxis { .. }
        )
    };
    let (r_min_m, r_max_m, q_grasp) = run_around(s, &trials, own, held);
    let any_hold = run_around(s, &trials, own, any);
    RigGraspRange {
        trials,
        r_min_m,
        r_max_m,
        q_grasp,
        any_hold,
        static_search,
    }
}

/// The unbroken run of trials that satisfy `ok` around index `own` (the scenario's radius):
/// its smallest and largest radius (m) and Q_grasp over it (Eq. 1).
fn run_around(
    s: &Scenario,
    trials: &[RadiusTrial],
    own: Option<usize>,
    ok: impl Fn(&RadiusTrial) -> bool,
) -> (Option<f64>, Option<f64>, f64) {
    let Some(i) = own.filter(|&i| ok(&trials[i])) else {
        return (None, None, 0.0);
    };
    let lo = (0..=i)
        .rev()
        .take_while(|&k| ok(&trials[k]))
        .last()
        .unwrap_or(i);
    let hi = (i..trials.len())
        .take_while(|&k| ok(&trials[k]))
        .last()
        .unwrap_or(i);
    let (a, b) = (trials[lo].r_mm * 1e-3, trials[hi].r_mm * 1e-3);
    // Eq. 1: Q_grasp = π Δr_obj / S_hand.
    (
        Some(a),
        Some(b),
        std::f64::consts::PI * (b - a) / s.hand.span_m(),
    )
}

/// One radius from `start`: with [`Start::Both`], the static pose first and open fingers where
/// that does not hold (or pinch) the object.
pub fn trial_from(s: &Scenario, radius_m: f64, start: Start) -> RadiusTrial {
    let holds = |t: &RadiusTrial| {
        matches!(
            t.verdict,
            Verdict::Held | Verdict::PinchOnly | Verdict::OffAxis { .. }
        )
    };
    match start {
        Start::Both => {
            let first = trial(s, radius_m, Start::StaticPose);
            if holds(&first) {
                return first;
            }
            let second = trial(s, radius_m, Start::Open);
            if holds(&second) {
                second
            } else {
                first
            }
        }
        one => trial(s, radius_m, one),
    }
}

/// The rig of a trial: the scenario's, with the grasp stage's longer time, looser calm (judged
/// by displacement) and the fingertips stopping at the palm (Eq. 15).
fn trial_spec(rig: &RigSpec) -> RigSpec {
    RigSpec {
        grasp_max_time_s: rig.grasp_max_time_s.max(GRASP_MAX_TIME_S),
        settle_speed_m_per_s: rig.settle_speed_m_per_s.max(SETTLE_SPEED_M_PER_S),
        settle_window_s: Some(SETTLE_WINDOW_S),
        fingertip_floor: true,
        // Measured at the finer step (the guide's chapter on the engine studies).
        coarse_step_hand: false,
        ..rig.clone()
    }
}

/// One radius from the static pose or open fingers: settle, touch, nudge.
fn trial(s: &Scenario, radius_m: f64, start: Start) -> RadiusTrial {
    let closed_start = start == Start::StaticPose;
    let mut out = RadiusTrial {
        // On the grid: no trace of the metres' rounding in the report.
        r_mm: (radius_m * 1e9).round() / 1e6,
        start,
        verdict: Verdict::Ejected,
        contacts: None,
        settled_mm: None,
    };
    let setup = PullSetup::new(
        &s.name,
        &s.hand,
        radius_m,
        &s.pull,
        std::f64::consts::FRAC_PI_2,
    );
    let spec = trial_spec(&s.rig);
    let mut rig = match settle_grasp(&setup, &spec, closed_start) {
        Ok((rig, _)) => rig,
        // Calm but untouched: the fingers closed past it or pushed it away.
        Err(RigError::NotSettled { contacts: 0, .. }) => return out,
        Err(RigError::NotSettled { speed_m_per_s, .. }) => {
            out.verdict = Verdict::NotSettled {
                speed_mm_per_s: speed_m_per_s * 1e3,
            };
            return out;
        }
        Err(e) => {
            out.verdict = Verdict::Failed {
                error: e.to_string(),
            };
            return out;
        }
    };
    let settled = rig.object_position();
    out.settled_mm = Some([settled.x * 1e3, settled.y * 1e3]);
    let threshold = s.rig.touch_on_rel * s.hand.force_scale_n();
    let contacts = touching(&rig, threshold);
    out.contacts = Some(contacts.to_string());
    if contacts.fingers.iter().all(|f| f.count() == 0) {
        return out;
    }
    let friction = !s.rig.static_model_is_reference();
    out.verdict = match nudge(&mut rig, s, settled) {
        Err(e) => Verdict::Failed {
            error: e.to_string(),
        },
        Ok((moved, speed)) if moved > RETURN_TOLERANCE_M => {
            let held_by_friction =
                friction && moved < FRICTION_HOLD_M && speed < spec.settle_speed_m_per_s;
            if held_by_friction {
                Verdict::Held
            } else {
                Verdict::Unstable {
                    moved_mm: moved * 1e3,
                }
            }
        }
        Ok(_)
            if touching(&rig, threshold)
                .fingers
                .iter()
                .all(|f| f.count() == 0) =>
        {
            Verdict::Ejected
        }
        Ok(_) if pinch_only(&contacts) => Verdict::PinchOnly,
        Ok(_) if settled.x.abs() > OFF_AXIS_M => Verdict::OffAxis {
            x_mm: settled.x * 1e3,
        },
        Ok(_) => Verdict::Held,
    };
    out
}

/// The touching phalanges and the palm, with contact forces above `threshold_n`.
fn touching(rig: &RigWorld, threshold_n: f64) -> Contacts {
    let (c, palm) = rig.contacts();
    let flags = |f: usize| {
        c[f].iter()
            .map(|p| p.force_n > threshold_n)
            .collect::<Vec<_>>()
    };
    Contacts::new(
        rig.phalanges(),
        ContactSet::from_flags(&flags(0)),
        ContactSet::from_flags(&flags(1)),
        palm.norm() > threshold_n,
    )
}

/// Only distal phalanges touch, and not the palm.
fn pinch_only(c: &Contacts) -> bool {
    let distal = c.n - 1;
    !c.palm
        && c.fingers
            .iter()
            .all(|f| (0..distal).all(|j| !f.contains(j)))
}

/// Push the settled object sideways, release it, let the grasp recover (the object damped as in
/// the grasp stage); how far from `settled` it ends (m) and its speed then (m/s).
fn nudge(rig: &mut RigWorld, s: &Scenario, settled: Vec2) -> Result<(f64, f64), RigError> {
    let dt = s.rig.time_step();
    let push = NUDGE_REL * s.hand.force_scale_n();
    rig.set_object_force(Vec2::new(push, 0.0));
    let steps = |t: f64| (t / dt).round() as u64;
    for _ in 0..steps(NUDGE_S) {
        rig.apply_joint_torques();
        rig.step();
    }
    rig.set_object_force(Vec2::zeros());
    for k in 1..=steps(RECOVER_S) {
        rig.apply_joint_torques();
        rig.step();
        if let Some(what) = rig.non_finite() {
            // The time counts from the end of the push.
            let after_nudge = format!("{what} after the nudge");
            return Err(RigError::non_finite(
                &s.name,
                k as f64 * dt,
                0.0,
                &after_nudge,
            ));
        }
    }
    Ok(((rig.object_position() - settled).norm(), rig.object_speed()))
}
