//! Grasp equilibrium and stability (Eqs. 13-17) and the ability to grasp (Eq. 1).
//!
//! The hand is symmetric, so equilibria are searched on the symmetry axis X = 0 (F_c,x vanishes
//! there by Eq. 4): from the palm upwards, the first stable equilibrium found is the grasp. On the
//! palm (Eqs. 16-17) the object is in equilibrium when the fingers press it into the palm.

use super::finger::Policy;
use super::{HandState, StaticModel};
use crate::math::{brent, golden_max, Vec2};
use crate::model::Hand;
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
    OnlyUnstable {
        /// Y of the lowest unstable equilibrium on the axis (m).
        first_unstable_y_m: f64,
    },
    /// No position on the symmetry axis between the palm and the fingers' reach has F_c = 0.
    NoEquilibrium,
    /// The fingers cannot reach an object of this size on the symmetry axis at all.
    OutOfReach,
    /// The return springs hold the fingers open against the cable: at no position on the axis
    /// does a finger touch the object.
    FingersDoNotReach {
        /// θ_1 of the finger's rest pose, where the springs balance the cable (rad).
        proximal_angle_rad: f64,
        /// θ_N of that pose (rad).
        distal_angle_rad: f64,
        /// The least gap between the fingers and the object anywhere on the axis (m).
        clearance_m: f64,
    },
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
            NoGrasp::FingersDoNotReach {
                proximal_angle_rad,
                distal_angle_rad,
                clearance_m,
            } => write!(
                f,
                "the fingers do not reach the object: the return springs balance the cable with the finger at θ_1 = {:.2}°, θ_N = {:.2}°, and it stays at least {:.2} mm from the object anywhere on the symmetry axis",
                proximal_angle_rad.to_degrees(),
                distal_angle_rad.to_degrees(),
                clearance_m * 1e3
            ),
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
    // X ± d: a mirror pair (one solve per finger when the state is its own mirror image).
    let [plus, minus] =
        model.solve_mirror_pair(state.position + Vec2::new(d, 0.0), state, Policy::Continue);
    let fx = (plus.ok()?.force - minus.ok()?.force) / (2.0 * d);
    let fy = (f(Vec2::new(0.0, d))? - f(Vec2::new(0.0, -d))?) / (2.0 * d);
    Some(Matrix2::new(fx.x, fy.x, fx.y, fy.y))
}

fn palm_stiffness_xx(model: &StaticModel, state: &HandState) -> Option<f64> {
    let d = 1e-6 * model.hand().finger_length_m();
    let [plus, minus] =
        model.solve_mirror_pair(state.position + Vec2::new(d, 0.0), state, Policy::Continue);
    Some((plus.ok()?.force.x - minus.ok()?.force.x) / (2.0 * d))
}

/// The stable grasp of the model's object (Eqs. 13-17), searched on the symmetry axis from the
/// palm upwards.
pub fn find_grasp(model: &StaticModel) -> GraspOutcome {
    find_grasp_seeded(model, None)
}

/// [`find_grasp`] with the finger angles of a nearby state (e.g. the grasp of a slightly
/// different radius) seeding the first finger solves; a cold search runs where they find nothing.
/// Walks up the symmetry axis in steps: on the palm, the palm grasp (Eqs. 16-17); at every sign
/// change of F_c,y from pushing up to pulling down, a free equilibrium (Eq. 13) and its
/// stability (Eq. 17). The first stable one is the grasp.
pub fn find_grasp_seeded(model: &StaticModel, seed: Option<&HandState>) -> GraspOutcome {
    let palm = model.palm_height_m();
    let top = model.reach_height_m();
    if top <= palm {
        return Err(NoGrasp::OutOfReach);
    }
    // 2 mm for the paper's hands; never more than 10 000 points.
    let step = (model.hand().finger_length_m() / 80.0).max((top - palm) / 1e4);
    let count = ((top - palm) / step).ceil() as usize;
    let mut prev: Option<HandState> = seed.copied();
    let mut prev2: Option<HandState> = None;
    let mut first_unstable: Option<f64> = None;
    let mut reach = Reach::default();
    for i in 0..=count {
        let y = (palm + step * i as f64).min(top);
        let cur = model
            .solve(Vec2::new(0.0, y), prev.as_ref(), Policy::MostClosed)
            .ok();
        reach.see(cur.as_ref());
        let found = match (cur, prev.filter(|_| i > 0)) {
            (Some(s), _) if i == 0 && s.force.y <= 0.0 => Some(palm_grasp(model, &s).ok_or(y)),
            (Some(s), Some(p)) if p.force.y > 0.0 && s.force.y <= 0.0 => {
                free_grasp(model, &p, &s, top)
            }
            // F_c,y dips towards zero between samples without changing sign: near the largest
            // graspable radius the stable and the unstable equilibrium lie within one step.
            (Some(s), Some(p)) if p.force.y > 0.0 && s.force.y > p.force.y => prev2
                .filter(|q| q.force.y > p.force.y)
                .and_then(|q| dip_grasp(model, &q, &p, &s, top)),
            _ => None,
        };
        match found {
            Some(Ok(g)) => return Ok(g),
            Some(Err(y_unstable)) => {
                first_unstable.get_or_insert(y_unstable);
            }
            None => {}
        }
        prev2 = prev.filter(|_| i > 0);
        prev = cur;
    }
    if let Some(no_reach) = reach.never_touched() {
        return Err(no_reach);
    }
    Err(match first_unstable {
        Some(y) => NoGrasp::OnlyUnstable {
            first_unstable_y_m: y,
        },
        None => NoGrasp::NoEquilibrium,
    })
}

/// Whether the fingers touch the object anywhere on the axis, and how near they come if not.
#[derive(Default)]
struct Reach {
    touched: bool,
    closest: Option<(f64, HandState)>,
}

impl Reach {
    fn see(&mut self, state: Option<&HandState>) {
        let Some(s) = state else { return };
        if s.left.set.count() + s.right.set.count() > 0 {
            self.touched = true;
            return;
        }
        let gap = (0..s.right.n)
            .map(|j| s.right.gap[j].min(s.left.gap[j]))
            .fold(f64::INFINITY, f64::min);
        if self.closest.as_ref().is_none_or(|(g, _)| gap < *g) {
            self.closest = Some((gap, *s));
        }
    }

    /// [`NoGrasp::FingersDoNotReach`] when no solved state touched the object.
    fn never_touched(&self) -> Option<NoGrasp> {
        let (gap, s) = self.closest.as_ref().filter(|_| !self.touched)?;
        Some(NoGrasp::FingersDoNotReach {
            proximal_angle_rad: s.right.theta[0],
            distal_angle_rad: s.right.theta[s.right.n - 1],
            clearance_m: *gap,
        })
    }
}

/// A local minimum of F_c,y > 0 at the sample `p` between `q` and `s`: the minimum refined by
/// golden section; where it reaches F_c,y ≤ 0 the axis crosses zero twice between the samples,
/// and the lower crossing is the free equilibrium of [`free_grasp`].
fn dip_grasp(
    model: &StaticModel,
    q: &HandState,
    p: &HandState,
    s: &HandState,
    top: f64,
) -> Option<Result<Grasp, f64>> {
    let solve = |yy: f64| model.solve(Vec2::new(0.0, yy), Some(p), Policy::MostClosed);
    let minus_fy = |yy: f64| solve(yy).ok().map(|st| -st.force.y);
    let (y_min, neg) = golden_max(minus_fy, q.position.y, s.position.y, 1e-9 * top)?;
    if -neg > 0.0 {
        return None;
    }
    free_grasp(model, q, &solve(y_min).ok()?, top)
}

/// The object on the palm, pressed into it (Eq. 16): a grasp when it is stable along the palm,
/// dF_c,x/dX < 0 (Eq. 17).
fn palm_grasp(model: &StaticModel, s: &HandState) -> Option<Grasp> {
    let kxx = palm_stiffness_xx(model, s).filter(|&k| k < 0.0)?;
    Some(Grasp {
        state: *s,
        on_palm: true,
        palm_reaction_n: -s.force.y,
        stiffness: Matrix2::new(kxx, 0.0, 0.0, 0.0),
    })
}

/// The free equilibrium F_c,y = 0 between `p` (pushing up) and `s` (pulling down) on the axis:
/// `Some(Ok)` when it is stable, `Some(Err(y))` when it is an unstable equilibrium at y, `None`
/// when the sign change is a jump across a switch of contact set and not a root.
fn free_grasp(
    model: &StaticModel,
    p: &HandState,
    s: &HandState,
    top: f64,
) -> Option<Result<Grasp, f64>> {
    let fscale = model.hand().force_scale_n();
    let solve = |yy: f64| model.solve(Vec2::new(0.0, yy), Some(p), Policy::MostClosed);
    let fy = |yy: f64| solve(yy).ok().map(|st| st.force.y);
    let yr = brent(
        fy,
        p.position.y,
        s.position.y,
        p.force.y,
        s.force.y,
        1e-13 * top,
    )?;
    let eq = solve(yr).ok()?;
    if eq.force.norm() >= 1e-8 * fscale {
        return None;
    }
    Some(match stiffness(model, &eq) {
        Some(k) if stable_2x2(&k) => Ok(Grasp {
            state: eq,
            on_palm: false,
            palm_reaction_n: 0.0,
            stiffness: k,
        }),
        _ => Err(yr),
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
    /// The first radius below r_min without a grasp, and why (m).
    pub below: Option<(f64, NoGrasp)>,
    /// The first radius above r_max without a grasp, and why (m).
    pub above: Option<(f64, NoGrasp)>,
}

/// Grid search for the smallest and largest graspable radii from `start_m` in steps of `step_m`.
pub fn radius_search(hand: &Hand, start_m: f64, step_m: f64) -> RadiusSearch {
    let start = find_grasp(&StaticModel::new(hand, start_m));
    radius_search_from(hand, start_m, step_m, &start)
}

/// [`radius_search`] given the grasp outcome `start` of the start radius (what
/// [`find_grasp`] gives for a model of `hand` with an object of radius `start_m`), so that a
/// caller who has it does not search it twice. The downward and the upward scans are
/// independent and run in parallel; each is the same sequence of grasp searches as one after
/// the other, so the numbers are too.
pub fn radius_search_from(
    hand: &Hand,
    start_m: f64,
    step_m: f64,
    start: &GraspOutcome,
) -> RadiusSearch {
    let mut out = RadiusSearch {
        start_m,
        step_m,
        r_min_m: None,
        r_max_m: None,
        q_grasp: 0.0,
        below: None,
        above: None,
    };
    let start = match start {
        Ok(g) => g.state,
        Err(e) => {
            out.below = Some((start_m, *e));
            out.above = Some((start_m, *e));
            return out;
        }
    };
    let limit = hand.span_m() / std::f64::consts::PI;
    let ((r_min, below), (r_max, above)) = rayon::join(
        || scan_radii(hand, (start_m, &start), -step_m, |r| r > 0.5 * step_m),
        || scan_radii(hand, (start_m, &start), step_m, |r| r <= limit),
    );
    out.below = below;
    out.above = above;
    out.r_min_m = Some(r_min);
    out.r_max_m = Some(r_max);
    // Eq. 1: Q_grasp = π Δr_obj / S_hand.
    out.q_grasp = std::f64::consts::PI * (r_max - r_min) / hand.span_m();
    out
}

/// One direction of the radius grid search: from the graspable `start` (radius, grasp state)
/// in steps of `step_m` (negative: downwards) while `within` the grid's bounds, each radius
/// seeded by its neighbour's grasp; the last graspable radius and the first that is not, with
/// the reason.
fn scan_radii(
    hand: &Hand,
    (start_m, start): (f64, &HandState),
    step_m: f64,
    within: impl Fn(f64) -> bool,
) -> (f64, Option<(f64, NoGrasp)>) {
    let mut last = start_m;
    let mut seed = *start;
    for k in 1.. {
        let r = start_m + step_m * k as f64;
        if !within(r) {
            break;
        }
        match find_grasp_seeded(&StaticModel::new(hand, r), Some(&seed)) {
            Ok(g) => {
                last = r;
                seed = g.state;
            }
            Err(e) => return (last, Some((r, e))),
        }
    }
    (last, None)
}
