//! The work field (Eq. 12) and the contact-type map over object positions (Figs. 7 and 9), and
//! the unstable pinch equilibrium (the saddle of the field).

use super::finger::Policy;
use super::grasp::{stiffness, Grasp};
use super::{HandState, StaticModel};
use crate::math::{brent, Vec2};
use crate::progress::{Progress, Task};
use rayon::prelude::*;

/// A regular grid of object positions (m).
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// X of the columns (m), increasing.
    pub x_m: Vec<f64>,
    /// Y of the rows (m), increasing.
    pub y_m: Vec<f64>,
}

impl Grid {
    /// `nx` × `ny` points spanning [x0, x1] × [y0, y1].
    pub fn new(x0: f64, x1: f64, nx: usize, y0: f64, y1: f64, ny: usize) -> Grid {
        let lin = |a: f64, b: f64, n: usize| -> Vec<f64> {
            (0..n)
                .map(|i| a + (b - a) * i as f64 / (n.max(2) - 1) as f64)
                .collect()
        };
        Grid {
            x_m: lin(x0, x1, nx),
            y_m: lin(y0, y1, ny),
        }
    }

    /// The default window of a model: X within ±L/2 around the axis, Y from the palm to the
    /// fingers' reach.
    pub fn for_model(model: &StaticModel, nx: usize, ny: usize) -> Grid {
        let half = 0.5 * model.hand().finger_length_m();
        Grid::new(
            -half,
            half,
            nx,
            model.palm_height_m(),
            model.reach_height_m(),
            ny,
        )
    }
}

/// No equilibrium at a grid point.
pub const NO_CONTACTS: u64 = u64::MAX;

/// The work field and contact types on a grid (row-major: index = iy * nx + ix).
#[derive(Clone, Debug)]
pub struct WorkField {
    /// The positions.
    pub grid: Grid,
    /// Work needed to move the object from the stable grasp to the point (J), Eq. 12; NaN where
    /// the hand has no equilibrium.
    pub work_j: Vec<f64>,
    /// Contact type at each point: (left set << 32) | right set, or [`NO_CONTACTS`].
    pub contacts: Vec<u64>,
}

impl WorkField {
    /// The work at column `ix`, row `iy` (J).
    pub fn at(&self, ix: usize, iy: usize) -> f64 {
        self.work_j[iy * self.grid.x_m.len() + ix]
    }
}

/// Counts a row as done when dropped.
struct Done<'a>(&'a dyn Task);

impl Drop for Done<'_> {
    fn drop(&mut self) {
        self.0.inc(1);
    }
}

fn key(s: &HandState) -> u64 {
    ((s.left.set.0 as u64) << 32) | s.right.set.0 as u64
}

/// The work field over `grid` (Eq. 12: W = V − V_grasp with V = −T_a Σ R_j θ_j): the work along
/// quasi-static paths from the stable grasp — up and down the column nearest the axis, then out
/// along each row (rows in parallel) — so that every point is on the branch the object reaches
/// from the grasp. Rows done are reported to `progress`.
pub fn work_field(
    model: &StaticModel,
    grasp: &Grasp,
    grid: &Grid,
    progress: &dyn Progress,
) -> WorkField {
    let v0 = model.potential_j(&grasp.state);
    let nx = grid.x_m.len();
    let ny = grid.y_m.len();
    let centre = (0..nx)
        .min_by(|&a, &b| grid.x_m[a].abs().total_cmp(&grid.x_m[b].abs()))
        .unwrap_or(0);
    let xc = grid.x_m[centre];
    let yg = grasp.state.position.y;
    // The centre column, marching away from the grasp in both directions.
    let mut column: Vec<Option<HandState>> = vec![None; ny];
    let first_up = grid.y_m.partition_point(|&y| y < yg);
    for (range, mut hint) in [
        ((first_up..ny).collect::<Vec<_>>(), Some(grasp.state)),
        ((0..first_up).rev().collect::<Vec<_>>(), Some(grasp.state)),
    ] {
        for iy in range {
            let Some(h) = hint else { break };
            hint = model
                .solve(Vec2::new(xc, grid.y_m[iy]), Some(&h), Policy::Continue)
                .ok();
            column[iy] = hint;
        }
    }
    let task = progress.start("work field", ny as u64);
    let rows: Vec<(Vec<f64>, Vec<u64>)> = (0..ny)
        .into_par_iter()
        .map(|iy| {
            let _done = Done(&*task);
            let y = grid.y_m[iy];
            let mut w = vec![f64::NAN; nx];
            let mut c = vec![NO_CONTACTS; nx];
            let start = column[iy];
            if let Some(s) = &start {
                w[centre] = model.potential_j(s) - v0;
                c[centre] = key(s);
            }
            for dir in [1isize, -1] {
                let mut hint = start;
                let mut ix = centre as isize + dir;
                while ix >= 0 && (ix as usize) < nx {
                    let Some(h) = hint else { break };
                    let p = Vec2::new(grid.x_m[ix as usize], y);
                    hint = model.solve(p, Some(&h), Policy::Continue).ok();
                    if let Some(s) = &hint {
                        w[ix as usize] = model.potential_j(s) - v0;
                        c[ix as usize] = key(s);
                    }
                    ix += dir;
                }
            }
            (w, c)
        })
        .collect();
    task.finish();
    let mut work_j = Vec::with_capacity(nx * ny);
    let mut contacts = Vec::with_capacity(nx * ny);
    for (w, c) in rows {
        work_j.extend(w);
        contacts.extend(c);
    }
    WorkField {
        grid: grid.clone(),
        work_j,
        contacts,
    }
}

/// The unstable pinch equilibrium on the symmetry axis above the stable grasp (the saddle of the
/// work field, Fig. 7's 'o'): F_c,y turns from pulling the object in to pushing it out.
pub fn pinch_equilibrium(model: &StaticModel, grasp: &Grasp) -> Option<HandState> {
    let top = model.reach_height_m();
    let step = model.hand().finger_length_m() / 320.0;
    let mut prev: Option<HandState> = None;
    let mut y = grasp.state.position.y + step;
    while y <= top {
        let cur = model
            .solve(Vec2::new(0.0, y), prev.as_ref(), Policy::MostClosed)
            .ok();
        if let (Some(p), Some(c)) = (prev, cur) {
            if p.force.y < 0.0 && c.force.y >= 0.0 {
                let f = |yy: f64| {
                    model
                        .solve(Vec2::new(0.0, yy), Some(&p), Policy::MostClosed)
                        .ok()
                        .map(|s| s.force.y)
                };
                let root = brent(f, p.position.y, y, p.force.y, c.force.y, 1e-13)?;
                let s = model
                    .solve(Vec2::new(0.0, root), Some(&p), Policy::MostClosed)
                    .ok()?;
                let k = stiffness(model, &s)?;
                // A saddle: one direction stable, the other not.
                if k.determinant() < 0.0 {
                    return Some(s);
                }
            }
        }
        prev = cur;
        y += step;
    }
    None
}

/// Parabolic refinement of an extremum at index i of equally spaced samples.
fn parabola(v: &[f64], i: usize) -> f64 {
    if i == 0 || i + 1 >= v.len() {
        return 0.0;
    }
    let (a, b, c) = (v[i - 1], v[i], v[i + 1]);
    let den = a - 2.0 * b + c;
    if den.abs() < 1e-300 || !den.is_finite() {
        0.0
    } else {
        (0.5 * (a - c) / den).clamp(-1.0, 1.0)
    }
}

/// The minimum of the field (the stable grasp as the field shows it), refined between grid
/// points by parabolas along each axis (m).
pub fn field_minimum(f: &WorkField) -> Option<(f64, f64)> {
    let nx = f.grid.x_m.len();
    let (i, _) = f
        .work_j
        .iter()
        .enumerate()
        .filter(|(_, w)| w.is_finite())
        .min_by(|a, b| a.1.total_cmp(b.1))?;
    let (ix, iy) = (i % nx, i / nx);
    let row: Vec<f64> = (0..nx).map(|k| f.at(k, iy)).collect();
    let col: Vec<f64> = (0..f.grid.y_m.len()).map(|k| f.at(ix, k)).collect();
    let dx = f.grid.x_m.get(1).map_or(0.0, |x1| x1 - f.grid.x_m[0]);
    let dy = f.grid.y_m.get(1).map_or(0.0, |y1| y1 - f.grid.y_m[0]);
    Some((
        f.grid.x_m[ix] + parabola(&row, ix) * dx,
        f.grid.y_m[iy] + parabola(&col, iy) * dy,
    ))
}

/// The saddle of the field on the symmetry axis (the pinch grasp as the field shows it): the
/// first local maximum of the work up the column nearest X = 0, above the minimum (m).
pub fn field_axis_saddle(f: &WorkField) -> Option<(f64, f64)> {
    let ix = (0..f.grid.x_m.len())
        .min_by(|&a, &b| f.grid.x_m[a].abs().total_cmp(&f.grid.x_m[b].abs()))?;
    let col: Vec<f64> = (0..f.grid.y_m.len()).map(|k| f.at(ix, k)).collect();
    let (imin, _) = col
        .iter()
        .enumerate()
        .filter(|(_, w)| w.is_finite())
        .min_by(|a, b| a.1.total_cmp(b.1))?;
    let dy = f.grid.y_m.get(1).map_or(0.0, |y1| y1 - f.grid.y_m[0]);
    (imin + 1..col.len().saturating_sub(1))
        .find(|&k| col[k].is_finite() && col[k] >= col[k - 1] && col[k] > col[k + 1])
        .map(|k| (f.grid.x_m[ix], f.grid.y_m[k] + parabola(&col, k) * dy))
}
