//! Grasp equilibrium and stability (Eqs. 13-17) and the ability to grasp (Eq. 1).
//!
//! The hand is symmetric, so equilibria are searched on the symmetry axis X = 0 (F_c,x vanishes
//! there by Eq. 4): from the palm upwards, the first stable equilibrium found is the grasp. On the
//! palm (Eqs. 16-17) the object is in equilibrium when the fingers press it into the palm.

use super::finger::Policy;
use super::roots::brent;
use super::{HandState, StaticModel, Vec2};
use crate::hand::Hand;
use nalgebra::Matrix2;

/// A stable grasp equilibrium of one object.
#[derive(Clone, Copy, Debug)]
pub struct Grasp {
    /// The hand state at equilibrium (object position in `state.position`).
    pub state: HandState,
    /// Whether the object rests on the palm (Eq. 16).
    pub on_palm: bool,
    /// The palm's reaction force on the object along +y (N); zero when free.
    pub palm_reaction_n: f64,
    /// K = dF_c/d(X, Y) at equilibrium (N/m), numerical. On the palm only K_xx is meaningful.
    pub stiffness: Matrix2<f64>,
}

/// Why there is no stable grasp of an object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NoGrasp {
    /// Equilibria exist but none is stable (e.g. a pinch grasp by the distal phalanges only,
    /// which is a saddle of the work field).
    OnlyUnstable { first_unstable_y_m: f64 },
    /// No position on the symmetry axis between the palm and the fingers' reach has F_c = 0.
    NoEquilibrium,
    /// The fingers cannot reach an object of this size on the symmetry axis at all.
    OutOfReach,
}

impl std::fmt::Display for NoGrasp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NoGrasp::OnlyUnstable { first_unstable_y_m } => write!(
                f,
                "only unstable equilibria (first at Y = {:.2} mm)",
                first_unstable_y_m * 1e3
            ),
            NoGrasp::NoEquilibrium => write!(f, "no grasp equilibrium"),
            NoGrasp::OutOfReach => write!(f, "the fingers cannot reach the object"),
        }
    }
}

/// The outcome of a grasp search: a stable grasp or the reason there is none.
pub type GraspOutcome = Result<Grasp, NoGrasp>;

/// Real parts of the eigenvalues of a 2×2 matrix all negative: trace < 0 and det > 0.
fn stable_2x2(k: &Matrix2<f64>) -> bool {
    k.trace() < 0.0 && k.determinant() > 0.0
}

/// K = dF_c/d(X, Y) by central differences, following the equilibrium's contact sets.
pub fn stiffness(model: &StaticModel, state: &HandState) -> Option<Matrix2<f64>> {
    let d = 1e-6 * model.hand().finger_length_m();
    let f = |dp: Vec2| -> Option<Vec2> {
        model
            .solve(state.position + dp, Some(state), Policy::Continue)
            .ok()
            .map(|s| s.force)
    };
    let fx = (f(Vec2::new(d, 0.0))? - f(Vec2::new(-d, 0.0))?) / (2.0 * d);
    let fy = (f(Vec2::new(0.0, d))? - f(Vec2::new(0.0, -d))?) / (2.0 * d);
    Some(Matrix2::new(fx.x, fy.x, fx.y, fy.y))
}

fn palm_stiffness_xx(model: &StaticModel, state: &HandState) -> Option<f64> {
    let d = 1e-6 * model.hand().finger_length_m();
    let f = |dx: f64| -> Option<f64> {
        model
            .solve(
                state.position + Vec2::new(dx, 0.0),
                Some(state),
                Policy::Continue,
            )
            .ok()
            .map(|s| s.force.x)
    };
    Some((f(d)? - f(-d)?) / (2.0 * d))
}

/// The stable grasp of the model's object (Eqs. 13-17), searched on the symmetry axis from the
/// palm upwards.
pub fn find_grasp(model: &StaticModel) -> GraspOutcome {
    find_grasp_seeded(model, None)
}

/// [`find_grasp`] with the finger angles of a nearby state (e.g. the grasp of a slightly
/// different radius) seeding the first finger solves; a cold search runs where they find nothing.
pub fn find_grasp_seeded(model: &StaticModel, seed: Option<&HandState>) -> GraspOutcome {
    let palm = model.palm_height_m();
    let top = model.reach_height_m();
    if top <= palm {
        return Err(NoGrasp::OutOfReach);
    }
    let fscale = model.hand().force_scale_n();
    // 2 mm for the paper's hands; never more than 10 000 points.
    let step = (model.hand().finger_length_m() / 80.0).max((top - palm) / 1e4);
    let count = ((top - palm) / step).ceil() as usize;
    let mut prev: Option<HandState> = seed.copied();
    let mut first_unstable: Option<f64> = None;
    for i in 0..=count {
        let y = (palm + step * i as f64).min(top);
        let cur = model
            .solve(Vec2::new(0.0, y), prev.as_ref(), Policy::MostClosed)
            .ok();
        if let Some(s) = cur {
            if i == 0 && s.force.y <= 0.0 {
                // Eqs. 16-17: resting on the palm, pressed into it.
                if let Some(kxx) = palm_stiffness_xx(model, &s) {
                    if kxx < 0.0 {
                        return Ok(Grasp {
                            state: s,
                            on_palm: true,
                            palm_reaction_n: -s.force.y,
                            stiffness: Matrix2::new(kxx, 0.0, 0.0, 0.0),
                        });
                    }
                }
                first_unstable.get_or_insert(y);
            }
            if let Some(p) = prev.filter(|_| i > 0) {
                if p.force.y > 0.0 && s.force.y <= 0.0 {
                    let fy = |yy: f64| {
                        model
                            .solve(Vec2::new(0.0, yy), Some(&p), Policy::MostClosed)
                            .ok()
                            .map(|st| st.force.y)
                    };
                    let root = brent(fy, p.position.y, y, p.force.y, s.force.y, 1e-13 * top);
                    if let Some(yr) = root {
                        if let Ok(eq) =
                            model.solve(Vec2::new(0.0, yr), Some(&p), Policy::MostClosed)
                        {
                            // A sign change across a switch of contact set is a jump, not a root.
                            if eq.force.norm() < 1e-8 * fscale {
                                match stiffness(model, &eq) {
                                    Some(k) if stable_2x2(&k) => {
                                        return Ok(Grasp {
                                            state: eq,
                                            on_palm: false,
                                            palm_reaction_n: 0.0,
                                            stiffness: k,
                                        })
                                    }
                                    _ => {
                                        first_unstable.get_or_insert(yr);
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
        prev = cur;
    }
    Err(match first_unstable {
        Some(y) => NoGrasp::OnlyUnstable {
            first_unstable_y_m: y,
        },
        None => NoGrasp::NoEquilibrium,
    })
}

/// The result of the radius grid search (section 4.2, Eq. 1).
#[derive(Clone, Debug)]
pub struct RadiusSearch {
    /// The radius the search started from (m).
    pub start_m: f64,
    /// Grid step (m): 1 mm as in the paper.
    pub step_m: f64,
    /// Smallest radius on the grid with a stable grasp (m), `None` if the start has none.
    pub r_min_m: Option<f64>,
    /// Largest radius on the grid with a stable grasp (m).
    pub r_max_m: Option<f64>,
    /// Q_grasp = π (r_max − r_min) / (2L + 2B) (Eq. 1).
    pub q_grasp: f64,
    /// What stopped the search below r_min and above r_max.
    pub below: Option<(f64, NoGrasp)>,
    pub above: Option<(f64, NoGrasp)>,
}

/// Grid search for the smallest and largest graspable radii from `start_m` in steps of `step_m`.
pub fn radius_search(hand: &Hand, start_m: f64, step_m: f64) -> RadiusSearch {
    let graspable =
        |r: f64, seed: Option<&HandState>| find_grasp_seeded(&StaticModel::new(hand, r), seed);
    let mut out = RadiusSearch {
        start_m,
        step_m,
        r_min_m: None,
        r_max_m: None,
        q_grasp: 0.0,
        below: None,
        above: None,
    };
    let start = match graspable(start_m, None) {
        Ok(g) => g.state,
        Err(e) => {
            out.below = Some((start_m, e));
            out.above = Some((start_m, e));
            return out;
        }
    };
    let mut r_min = start_m;
    let mut seed = start;
    for k in 1.. {
        let r = start_m - step_m * k as f64;
        if r <= 0.5 * step_m {
            break;
        }
        match graspable(r, Some(&seed)) {
            Ok(g) => {
                r_min = r;
                seed = g.state;
            }
            Err(e) => {
                out.below = Some((r, e));
                break;
            }
        }
    }
    let mut r_max = start_m;
    let mut seed = start;
    let limit = hand.span_m() / std::f64::consts::PI;
    for k in 1.. {
        let r = start_m + step_m * k as f64;
        if r > limit {
            break;
        }
        match graspable(r, Some(&seed)) {
            Ok(g) => {
                r_max = r;
                seed = g.state;
            }
            Err(e) => {
                out.above = Some((r, e));
                break;
            }
        }
    }
    out.r_min_m = Some(r_min);
    out.r_max_m = Some(r_max);
    // Eq. 1: Q_grasp = π Δr_obj / S_hand.
    out.q_grasp = std::f64::consts::PI * (r_max - r_min) / hand.span_m();
    out
}
