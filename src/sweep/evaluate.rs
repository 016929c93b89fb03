//! One design's numbers: Q_grasp with r_min and r_max (the radius search of `handrig static`),
//! the refined F_h per direction and Q_hold, and a status; a design that fails is a result with
//! its reason, never a panic of the sweep.

use super::Sweep;
use crate::math::tidy;
use crate::model::Scenario;
use crate::progress::Silent;
use crate::statics::analysis::{grasp_and_hold, GraspAndHold};
use crate::statics::NoGrasp;

/// What became of a design.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Evaluated: it grasps the object.
    Ok,
    /// The design grasps some radii of the grid (its Q_grasp, r_min and r_max are given) but
    /// not the reference object, so it has no hold curves and no Q_hold.
    ReferenceNotGrasped,
    /// The design is not a valid scenario (e.g. a negative length).
    InvalidDesign,
    /// No grasp: [`NoGrasp::OnlyUnstable`].
    NoGraspOnlyUnstable,
    /// No grasp: [`NoGrasp::NoEquilibrium`].
    NoGraspNoEquilibrium,
    /// No grasp: [`NoGrasp::OutOfReach`].
    NoGraspOutOfReach,
    /// No grasp: [`NoGrasp::FingersDoNotReach`].
    NoGraspFingersDoNotReach,
    /// The static model panicked on it (a bug; please report the design).
    Panicked,
}

impl Status {
    /// The status as written in the `status` column.
    pub fn as_str(&self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::ReferenceNotGrasped => "reference_not_grasped",
            Status::InvalidDesign => "invalid_design",
            Status::NoGraspOnlyUnstable => "no_grasp_only_unstable",
            Status::NoGraspNoEquilibrium => "no_grasp_no_equilibrium",
            Status::NoGraspOutOfReach => "no_grasp_out_of_reach",
            Status::NoGraspFingersDoNotReach => "no_grasp_fingers_do_not_reach",
            Status::Panicked => "panicked",
        }
    }

    /// The status of a design without a grasp.
    pub fn of(reason: &NoGrasp) -> Status {
        match reason {
            NoGrasp::OnlyUnstable { .. } => Status::NoGraspOnlyUnstable,
            NoGrasp::NoEquilibrium => Status::NoGraspNoEquilibrium,
            NoGrasp::OutOfReach => Status::NoGraspOutOfReach,
            NoGrasp::FingersDoNotReach { .. } => Status::NoGraspFingersDoNotReach,
        }
    }
}

/// The static model's numbers of one scenario, as `handrig static --json` reports them.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignMetrics {
    /// r_min (mm); `None` when no radius of the grid has a grasp.
    pub r_min_mm: Option<f64>,
    /// r_max (mm).
    pub r_max_mm: Option<f64>,
    /// Q_grasp (Eq. 1) over the whole grid of radii; 0 when no radius has a grasp.
    pub q_grasp: f64,
    /// The refined F_h per direction (N); empty without a grasp.
    pub f_h_refined_n: Vec<f64>,
    /// min over the directions of the refined F_h / (F_a / L) (the JSON's `q_hold_refined`).
    pub q_hold: Option<f64>,
    /// Why the object has no grasp, if it has none.
    pub no_grasp: Option<NoGrasp>,
    /// The weakest direction, when asked for and the object is grasped.
    pub weakest: Option<Weakest>,
}

/// The weakest pull direction of a design, as `handrig static` finds it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Weakest {
    /// W (degrees), refined.
    pub angle_deg: f64,
    /// The refined F_h there (N).
    pub f_h_refined_n: f64,
    /// F_h / (T_a / L): Q_hold over every direction of the search.
    pub q_hold: f64,
}

/// Q_grasp, r_min, r_max, the refined F_h in `directions_deg` and Q_hold of a scenario, and
/// with `weakest` the weakest direction (it costs a curve per degree): the same calls, and so the
/// same numbers, as `handrig static`.
pub fn evaluate_scenario(
    scenario: &Scenario,
    directions_deg: &[f64],
    weakest: bool,
) -> DesignMetrics {
    let found = grasp_and_hold(scenario, directions_deg);
    let weakest = weakest
        .then(|| found.weakest(scenario, false, &Silent))
        .flatten()
        .map(|w| Weakest {
            angle_deg: tidy(w.angle_rad.to_degrees()),
            f_h_refined_n: w.f_h_refined_n,
            q_hold: w.q_hold,
        });
    let GraspAndHold {
        radii, hold, grasp, ..
    } = found;
    // In mm as `handrig static --json` writes them: binary noise rounded away.
    let mm = |m: f64| tidy(m * 1e3);
    DesignMetrics {
        r_min_mm: radii.r_min_m.map(mm),
        r_max_mm: radii.r_max_m.map(mm),
        q_grasp: radii.q_grasp,
        f_h_refined_n: hold.as_ref().map_or_else(Vec::new, |h| {
            h.curves.iter().map(|c| c.f_h_refined_n).collect()
        }),
        q_hold: hold.map(|h| h.q_hold_refined),
        no_grasp: grasp.err(),
        weakest,
    }
}

/// One row of a sweep's output.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignResult {
    /// The design's index in the sweep's deterministic order.
    pub design_id: u64,
    /// Its inputs, in [`Sweep::input_columns`] order.
    pub inputs: Vec<super::Input>,
    /// The numbers; `None` when the design is invalid or panicked.
    pub metrics: Option<DesignMetrics>,
    /// What became of it.
    pub status: Status,
    /// Why it is not `ok`: the scenario's located problems, the no-grasp reason or the panic.
    pub error: Option<String>,
}

impl Sweep {
    /// Evaluate design `id`.
    pub fn evaluate(&self, id: u64) -> DesignResult {
        let inputs = self.inputs(id);
        let run = std::panic::catch_unwind(|| {
            let scenario = self.scenario(id)?;
            Ok::<_, crate::model::ScenarioError>(evaluate_scenario(
                &scenario,
                &self.directions_deg,
                self.weakest,
            ))
        });
        let (metrics, status, error) = match run {
            Ok(Ok(m)) => match m.no_grasp {
                Some(reason) if m.r_min_mm.is_some() => {
                    let why = format!("the reference object: {reason}");
                    (Some(m), Status::ReferenceNotGrasped, Some(why))
                }
                Some(reason) => (Some(m), Status::of(&reason), Some(reason.to_string())),
                None => (Some(m), Status::Ok, None),
            },
            Ok(Err(e)) => (None, Status::InvalidDesign, Some(e.to_string())),
            Err(panic) => {
                let what = panic
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| panic.downcast_ref::<String>().cloned())
                    .unwrap_or_default();
                (None, Status::Panicked, Some(format!("panicked: {what}")))
            }
        };
        DesignResult {
            design_id: id,
            inputs,
            metrics,
            status,
            error,
        }
    }
}
