//! F_h over a set of directions and Q_hold (Eq. 2), and the weakest pull direction.

use super::{hold_curve, CurveEnd, HoldCurve, HoldOptions};
use crate::math::{golden_max_par, Vec2};
use crate::model::{AnalysisSpec, Contacts};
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

impl HoldSummary {
    /// The smallest refined F_h of these directions, a bound for the weakest direction's grid
    /// ([`weakest_direction`]); `None` without directions.
    pub fn weakest_bound_n(&self) -> Option<f64> {
        self.curves
            .iter()
            .map(|c| c.f_h_refined_n)
            .filter(|f| f.is_finite())
            .min_by(f64::total_cmp)
    }
}

/// Hold curves for `angles_rad` and Q_hold (Eq. 2). The curves are independent and are
/// followed in parallel (in the order asked, each the same numbers as alone).
pub fn hold_summary(
    model: &StaticModel,
    grasp: &Grasp,
    angles_rad: &[f64],
    opts: &HoldOptions,
) -> HoldSummary {
    let curves: Vec<HoldCurve> = angles_rad
        .par_iter()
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
    /// (W, refined F_h) on the search grid; `None` where the direction's curve passed
    /// `grid_bound_n` and was not followed further (F_h is above the bound, so it is not the
    /// weakest).
    pub grid: Vec<(f64, Option<f64>)>,
    /// The bound the grid's curves were stopped at (N): the smallest F_h of the directions
    /// already computed; `None` when every grid curve was followed to its end.
    pub grid_bound_n: Option<f64>,
    /// The infimum of F_h over the open interval (0°, 180°) (N): the smallest F_h the search
    /// computed (the refined minimum, or a direction of the approach to a boundary below it), or
    /// the limit at a boundary when F_h keeps falling towards it.
    pub infimum_n: f64,
    /// Where the infimum was found (rad): the refined minimum's W, an approach direction's, or
    /// the boundary (0 or π) when it is the limit there.
    pub infimum_angle_rad: f64,
    /// The infimum / (T_a / L): Q_hold over every direction.
    pub q_hold_infimum: f64,
    /// The infimum is a limit at the boundary (W → 0⁺ or W → 180°⁻), not attained inside.
    pub at_boundary: bool,
    /// The limit at the boundary next to the grid's minimum, when the minimum is the grid's
    /// first or last point.
    pub boundary: Option<BoundaryLimit>,
}

/// F_h as W approaches a boundary of (0, π): the curve pulled exactly along the palm, and F_h on
/// the way there.
#[derive(Clone, Debug)]
pub struct BoundaryLimit {
    /// The boundary, 0 or π (rad).
    pub angle_rad: f64,
    /// The refined F_h of the curve pulled along the palm (N).
    pub f_h_refined_n: f64,
    /// (W, refined F_h) at the grid's end point and at 1/10, 1/100 and 1/1000 of its distance
    /// to the boundary.
    pub approach: Vec<(f64, f64)>,
    /// F_h falls monotonically along `approach` towards the boundary's value.
    pub monotone: bool,
    /// The touching contacts where the boundary curve peaks.
    pub peak_contacts: Contacts,
    /// The object centre there (m).
    pub peak_position_m: Vec2,
}

/// The limit at the boundary `edge` (0 or π) from the grid's end point `w_end`.
fn boundary_limit(
    f_h: &(dyn Fn(f64) -> HoldCurve + Sync),
    edge: f64,
    w_end: (f64, f64),
) -> BoundaryLimit {
    // The three approach curves and the boundary's own are independent: in parallel.
    let angles: Vec<f64> = [10.0, 100.0, 1000.0]
        .iter()
        .map(|k| edge + (w_end.0 - edge) / k)
        .chain([edge])
        .collect();
    let mut curves: Vec<HoldCurve> = angles.par_iter().map(|&w| f_h(w)).collect();
    let c = curves.pop().expect("the boundary's curve");
    let mut approach = vec![w_end];
    approach.extend(
        angles
            .iter()
            .zip(&curves)
            .map(|(&w, c)| (w, c.f_h_refined_n)),
    );
    let monotone = approach.windows(2).all(|p| p[1].1 <= p[0].1 + 1e-12)
        && c.f_h_refined_n <= approach.last().map_or(f64::INFINITY, |p| p.1) + 1e-12;
    let peak = c
        .points
        .iter()
        .max_by(|a, b| a.force_n.total_cmp(&b.force_n))
        .copied();
    BoundaryLimit {
        angle_rad: edge,
        f_h_refined_n: c.f_h_refined_n,
        approach,
        monotone,
        peak_contacts: peak.map(|p| p.contacts()).unwrap_or_default(),
        peak_position_m: peak.map_or(Vec2::zeros(), |p| p.state.position),
    }
}

/// Search W over `grid_rad` for the smallest refined F_h, then refine the angle between the grid
/// neighbours of the minimum to `angle_tol_rad` by golden section. With `bound_n` (an F_h already
/// known, such as the smallest of the scenario's directions) a grid direction's curve is followed
/// only until its force passes the bound: such a direction cannot be the weakest. The result is
/// the same; only the grid's values above the bound are left out (`None` in the grid).
/// Directions done are reported to `progress`.
pub fn weakest_direction(
    model: &StaticModel,
    grasp: &Grasp,
    grid_rad: &[f64],
    angle_tol_rad: f64,
    opts: &HoldOptions,
    bound_n: Option<f64>,
    progress: &dyn Progress,
) -> Option<WeakestDirection> {
    let f_h = |w: f64| hold_curve(model, grasp, w, opts).f_h_refined_n;
    let (grid, grid_bound_n) = bounded_grid((model, grasp), grid_rad, opts, bound_n, progress);
    let (i_min, w_min, f_min) = grid_minimum(&grid)?;
    let curve = |w: f64| hold_curve(model, grasp, w, opts);
    let edge = match i_min {
        0 => Some(0.0),
        i if i + 1 == grid.len() => Some(std::f64::consts::PI),
        _ => None,
    };
    let boundary = edge.map(|e| boundary_limit(&curve, e, (w_min, f_min)));
    // The refined search brackets the grid minimum by its neighbours. At the first or last grid
    // point, when F_h does not keep falling towards the open end (a stop, say, holds it up
    // there), the minimum may lie between the grid point and the end: the bracket extends there.
    let open_end = boundary.as_ref().is_some_and(|b| !b.monotone);
    let lo = match (i_min, open_end) {
        (0, true) => w_min * 1e-3,
        (0, false) => w_min,
        _ => grid[i_min - 1].0,
    };
    let hi = match (i_min + 1 < grid.len(), open_end) {
        (true, _) => grid[i_min + 1].0,
        (false, true) => std::f64::consts::PI - (std::f64::consts::PI - w_min) * 1e-3,
        (false, false) => w_min,
    };
    let (w_best, f_best) = refine_minimum(&f_h, (lo, hi), (w_min, f_min), angle_tol_rad);
    let scale = model.hand().force_scale_n();
    let at_boundary = boundary
        .as_ref()
        .is_some_and(|b| b.monotone && b.f_h_refined_n < f_best);
    let (infimum_angle_rad, infimum_n) = match &boundary {
        Some(b) if at_boundary => (b.angle_rad, b.f_h_refined_n),
        // F_h(W) need not be unimodal between the grid's end and the boundary (the three-phalanx
        // hand's is rough there): a direction of the approach may lie below the refined minimum,
        // and the infimum is never above an F_h the search computed.
        Some(b) => b
            .approach
            .iter()
            .fold((w_best, f_best), |m, &p| if p.1 < m.1 { p } else { m }),
        None => (w_best, f_best),
    };
    Some(WeakestDirection {
        angle_rad: w_best,
        f_h_refined_n: f_best,
        q_hold: f_best / scale,
        grid,
        grid_bound_n,
        infimum_n,
        infimum_angle_rad,
        q_hold_infimum: infimum_n / scale,
        at_boundary,
        boundary,
    })
}

/// The grid's smallest value: its index, W and F_h; `None` for a grid without values.
fn grid_minimum(grid: &[(f64, Option<f64>)]) -> Option<(usize, f64, f64)> {
    grid.iter()
        .enumerate()
        .filter_map(|(i, &(w, f))| f.map(|f| (i, w, f)))
        .min_by(|a, b| a.2.total_cmp(&b.2))
}

/// F_h on the grid, each direction's curve stopped once its force passes `bound_n`
/// ([`HoldOptions::stop_above_n`]; `None` in the grid there), and the bound used. A curve not
/// stopped is followed to its end, so its value is exact even where it ends above the bound.
/// Every stopped direction's F_h is above the bound, so when the smallest exact value is at most
/// the bound it is the grid's minimum; otherwise (no direction at or below the bound, as can
/// happen when the bound's direction is off the grid) the grid is followed again without it.
fn bounded_grid(
    (model, grasp): (&StaticModel, &Grasp),
    grid_rad: &[f64],
    opts: &HoldOptions,
    bound_n: Option<f64>,
    progress: &dyn Progress,
) -> (Vec<(f64, Option<f64>)>, Option<f64>) {
    let mirrors = model.mirrors(&grasp.state);
    if let Some(bound) = bound_n {
        let bounded = HoldOptions {
            stop_above_n: Some(bound),
            ..*opts
        };
        let f_h = |w: f64| {
            let c = hold_curve(model, grasp, w, &bounded);
            (c.end != CurveEnd::AboveBound).then_some(c.f_h_refined_n)
        };
        let grid = grid_f_h(&f_h, mirrors, grid_rad, progress);
        if grid_minimum(&grid).is_some_and(|(_, _, f)| f <= bound) {
            return (grid, Some(bound));
        }
    }
    let f_h = |w: f64| Some(hold_curve(model, grasp, w, opts).f_h_refined_n);
    (grid_f_h(&f_h, mirrors, grid_rad, progress), None)
}

/// Refined F_h at each grid direction, the independent curves followed in parallel (order and
/// values deterministic). When the grasp `mirrors` ([`StaticModel::mirrors`]: the object on the
/// symmetry line, the two fingers alike), the pull along π − W is the mirror image of the pull
/// along W and F_h(π − W) = F_h(W): a direction past 90° whose mirror is on the grid takes its
/// value, and only W ≤ 90° is followed. (`tests/the_weakest_direction_is_a_limit.rs` checks the
/// mirrored values against the curves themselves.)
fn grid_f_h(
    f_h: &(dyn Fn(f64) -> Option<f64> + Sync),
    mirrors: bool,
    grid_rad: &[f64],
    progress: &dyn Progress,
) -> Vec<(f64, Option<f64>)> {
    let pi = std::f64::consts::PI;
    let mirror_of = |w: f64| -> Option<usize> {
        if !mirrors || w <= 0.5 * pi {
            return None;
        }
        grid_rad
            .iter()
            .position(|&m| m <= 0.5 * pi && (m - (pi - w)).abs() <= 1e-12)
    };
    let mirrors: Vec<Option<usize>> = grid_rad.iter().map(|&w| mirror_of(w)).collect();
    let own = mirrors.iter().filter(|m| m.is_none()).count();
    let task = progress.start("weakest direction", own as u64);
    let followed: Vec<Option<Option<f64>>> = grid_rad
        .par_iter()
        .zip(&mirrors)
        .map(|(&w, m)| {
            m.is_none().then(|| {
                let f = f_h(w);
                task.inc(1);
                f
            })
        })
        .collect();
    task.finish();
    grid_rad
        .iter()
        .zip(&mirrors)
        .zip(&followed)
        .map(|((&w, m), f)| match (m, f) {
            (_, Some(f)) => (w, *f),
            (Some(j), None) => (w, followed[*j].expect("a mirror direction is followed")),
            (None, None) => unreachable!("every direction without a mirror is followed"),
        })
        .collect()
}

/// The smallest F_h in `(lo, hi)` below the grid's minimum `(w_min, f_min)`, to `tol_rad`, by
/// golden section (two directions at a time, [`golden_max_par`]). F_h(W) is taken to be unimodal
/// in the bracket, as golden section assumes; where the grid point is the bracket's end, one
/// direction `tol_rad` inside then tells whether F_h falls away from it at all: if not, the grid
/// point is the minimum, without a search that could only converge onto it.
fn refine_minimum(
    f_h: &(dyn Fn(f64) -> f64 + Sync),
    (lo, hi): (f64, f64),
    (w_min, f_min): (f64, f64),
    tol_rad: f64,
) -> (f64, f64) {
    if hi - lo <= tol_rad {
        return (w_min, f_min);
    }
    if w_min <= lo || w_min >= hi {
        let inside = if w_min <= lo {
            lo + tol_rad
        } else {
            hi - tol_rad
        };
        if f_h(inside) >= f_min {
            return (w_min, f_min);
        }
    }
    match golden_max_par(|w| Some(-f_h(w)), lo, hi, tol_rad) {
        Some((w, negf)) if -negf < f_min => (w, -negf),
        _ => (w_min, f_min),
    }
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
