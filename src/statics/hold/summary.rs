//! F_h over a set of directions and Q_hold (Eq. 2), and the weakest pull direction.

use super::{hold_curve, HoldCurve, HoldOptions};
use crate::math::golden_max;
use crate::model::AnalysisSpec;
use crate::progress::Progress;
use crate::statics::grasp::Grasp;
use crate::statics::StaticModel;
use rayon::prelude::*;

/// F_h and Q_hold over a set of directions (Eq. 2).
#[derive(Clone, Debug)]
pub struct HoldSummary {
    /// One curve per direction, in the order asked.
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
/// section between the grid neighbours of the minimum to `angle_tol_rad`. Directions done are
/// reported to `progress`.
pub fn weakest_direction(
    model: &StaticModel,
    grasp: &Grasp,
    grid_rad: &[f64],
    angle_tol_rad: f64,
    opts: &HoldOptions,
    progress: &dyn Progress,
) -> Option<WeakestDirection> {
    let f_h = |w: f64| hold_curve(model, grasp, w, opts).f_h_refined_n;
    // The directions are independent: sweep them in parallel (order and values deterministic).
    let task = progress.start("weakest direction", grid_rad.len() as u64);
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

/// The weakest-direction grid of an analysis: (0°, 180°) exclusive in its step (1° by default).
pub fn weakest_grid_rad(a: &AnalysisSpec) -> Vec<f64> {
    let step = a.weakest_step_rad;
    let n = (std::f64::consts::PI / step).ceil() as usize;
    (1..n)
        .map(|k| k as f64 * step)
        .filter(|&w| w < std::f64::consts::PI)
        .collect()
}
