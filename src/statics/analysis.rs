//! Everything the static model says about one scenario at once (Table 3 and beyond): the grasp,
//! the ability to grasp, the hold curves, Q_hold, the weakest direction and the pinch saddle.

use super::field::pinch_equilibrium;
use super::grasp::{find_grasp, radius_search_from, GraspOutcome, RadiusSearch};
use super::hold::{
    hold_summary, weakest_direction, weakest_grid_rad, HoldOptions, HoldSummary, WeakestDirection,
};
use super::{HandState, StaticModel};
use crate::model::Scenario;
use crate::progress::{silent, Progress, SharedProgress};

/// How precisely the weakest direction is refined between its grid neighbours (rad): 0.001°.
/// At a smooth minimum F_h misses the least value by ½ F_h'' δ², about 3e-8 N for the paper
/// hands' curvature (≈ 0.05 N/deg²) at δ = 0.001°: below the curves' own precision (events to
/// 1e-9 m move F_h by up to ~4e-7 N), so a finer angle would refine only noise.
pub const WEAKEST_ANGLE_TOL_RAD: f64 = 1e-3 * std::f64::consts::PI / 180.0;

/// What to compute besides the grasp.
#[derive(Clone, Debug)]
pub struct StaticRequest {
    /// Pull directions (degrees); the scenario's when `None`.
    pub directions_deg: Option<Vec<f64>>,
    /// Search the weakest direction over (0°, 180°).
    pub weakest: bool,
    /// Follow every curve of the weakest direction's grid to its end, for the whole F_h(W)
    /// (`--full-grid`); by default a grid curve stops once it passes the smallest F_h of the
    /// directions above ([`weakest_direction`]'s bound: the same weakest direction).
    pub full_grid: bool,
    /// Where the weakest-direction sweep reports its progress.
    pub progress: SharedProgress,
}

impl Default for StaticRequest {
    fn default() -> Self {
        StaticRequest {
            directions_deg: None,
            weakest: true,
            full_grid: false,
            progress: silent(),
        }
    }
}

/// Everything the static model says about a scenario.
#[derive(Clone, Debug)]
pub struct StaticAnalysis {
    /// The scenario analysed.
    pub scenario: Scenario,
    /// Its static model.
    pub model: StaticModel,
    /// The stable grasp of its object, or why there is none.
    pub grasp: GraspOutcome,
    /// The ability to grasp: the radius search and Q_grasp.
    pub radii: RadiusSearch,
    /// `None` when the object has no stable grasp.
    pub hold: Option<HoldSummary>,
    /// The pull directions of the hold curves (degrees).
    pub directions_deg: Vec<f64>,
    /// The weakest direction, when searched and graspable.
    pub weakest: Option<WeakestDirection>,
    /// The unstable pinch equilibrium above the grasp (the work field's saddle), if any.
    pub pinch: Option<HandState>,
}

/// The grasp, the ability to grasp and the hold curves of one scenario: Table 3's numbers, what
/// [`analyse`] and a design sweep's rows share.
#[derive(Clone, Debug)]
pub struct GraspAndHold {
    /// The scenario's static model.
    pub model: StaticModel,
    /// The stable grasp of its object, or why there is none.
    pub grasp: GraspOutcome,
    /// The radius search and Q_grasp.
    pub radii: RadiusSearch,
    /// The hold curves in the requested directions; `None` without a grasp.
    pub hold: Option<HoldSummary>,
}

/// Grasp, radius search and hold curves in `directions_deg` (degrees) of a scenario. The radius
/// search starts from the scenario's grasp; it and the hold curves are independent and run in
/// parallel.
pub fn grasp_and_hold(scenario: &Scenario, directions_deg: &[f64]) -> GraspAndHold {
    let model = StaticModel::new(&scenario.hand, scenario.object_radius_m);
    let grasp = find_grasp(&model);
    let (radii, hold) = rayon::join(
        || {
            radius_search_from(
                &scenario.hand,
                scenario.object_radius_m,
                scenario.analysis.radius_step_m,
                &grasp,
            )
        },
        || {
            grasp.as_ref().ok().map(|g| {
                let rad: Vec<f64> = directions_deg.iter().map(|d| d.to_radians()).collect();
                hold_summary(&model, g, &rad, &HoldOptions::for_scenario(scenario))
            })
        },
    );
    GraspAndHold {
        model,
        grasp,
        radii,
        hold,
    }
}

impl GraspAndHold {
    /// The weakest pull direction of `scenario` (this grasp's), as `handrig static` and the
    /// sweeps search it: the 1° grid bounded by the smallest F_h of the hold curves, unless
    /// `full_grid` asks for every grid curve to its end. `None` without a grasp.
    pub fn weakest(
        &self,
        scenario: &Scenario,
        full_grid: bool,
        progress: &dyn Progress,
    ) -> Option<WeakestDirection> {
        let grasp = self.grasp.as_ref().ok()?;
        let bound = self.hold.as_ref().and_then(|h| h.weakest_bound_n());
        weakest_direction(
            &self.model,
            grasp,
            &weakest_grid_rad(&scenario.analysis),
            WEAKEST_ANGLE_TOL_RAD,
            &HoldOptions::for_scenario(scenario),
            bound.filter(|_| !full_grid),
            progress,
        )
    }
}

/// Run the static model on a scenario: grasp, radius search, hold curves, weakest direction.
pub fn analyse(scenario: &Scenario, req: &StaticRequest) -> StaticAnalysis {
    let directions_deg = req
        .directions_deg
        .clone()
        .unwrap_or_else(|| scenario.pull.directions_deg.clone());
    let found = grasp_and_hold(scenario, &directions_deg);
    let weakest = req
        .weakest
        .then(|| found.weakest(scenario, req.full_grid, &*req.progress))
        .flatten();
    let GraspAndHold {
        model,
        grasp,
        radii,
        hold,
    } = found;
    let pinch = grasp
        .as_ref()
        .ok()
        .and_then(|g| pinch_equilibrium(&model, g));
    StaticAnalysis {
        pinch,
        scenario: scenario.clone(),
        model,
        grasp,
        radii,
        hold,
        directions_deg,
        weakest,
    }
}
