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
    let mut prev: Option<HandState> = seed.copied();
    let mut prev2: Option<HandState> = None;
    let mut first_unstable: Option<f64> = None;
    let mut reach = Reach::default();
    let (mut y, mut last_y, mut i) = (palm, None, 0usize);
    loop {
        let cur = model
            .solve(Vec2::new(0.0, y), prev.as_ref(), Policy::MostClosed)
            .ok();
        reach.see(cur.as_ref());
        // At the palm, the seed is no sample.
        let before = prev.filter(|_| i > 0);
        let found = axis_sample(model, (before.as_ref(), prev2.as_ref()), (y, cur), last_y);
        match found {
            Some(Ok(g)) => return Ok(g),
            Some(Err(y_unstable)) => {
                first_unstable.get_or_insert(y_unstable);
            }
            None => {}
        }
        if y >= top {
            break;
        }
        last_y = Some(y);
        i += 1;
        y = (palm + step * i as f64).min(top);
        prev2 = before;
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

/// What the axis walk finds at the sample `cur` = (Y, state) after `before` (and the one before
/// it; both `None` at the palm), the previous sample at `last_y` (`None` at the palm): the palm
/// grasp at the palm
/// (Eqs. 16-17), a free
/// equilibrium where F_c,y changes sign from pushing up to pulling down (Eq. 13, stable or its
/// Y), or where it dips towards zero between samples. Where the fingers' equilibria begin or
/// end between two samples, the edge is a sample too: F_c,y may change sign between it and the
/// feasible sample (a root the samples alone would skip, the first feasible sample already
/// pulling down).
fn axis_sample(
    model: &StaticModel,
    (before, before2): (Option<&HandState>, Option<&HandState>),
    (y, cur): (f64, Option<HandState>),
    last_y: Option<f64>,
) -> Option<Result<Grasp, f64>> {
    let top = model.reach_height_m();
    let first = last_y.is_none();
    let edge = match (before, cur, last_y) {
        (None, Some(c), Some(last_y)) => Some(feasible_edge(model, (y, &c), last_y)),
        (Some(p), None, _) => Some(feasible_edge(model, (p.position.y, p), y)),
        _ => None,
    };
    match (edge, before, cur) {
        (Some(e), None, Some(c)) if e.force.y > 0.0 && c.force.y <= 0.0 => {
            return free_grasp(model, &e, &c, top);
        }
        (Some(e), Some(p), None) if p.force.y > 0.0 && e.force.y <= 0.0 => {
            return free_grasp(model, p, &e, top);
        }
        _ => {}
    }
    match (cur, before) {
        (Some(s), _) if first && s.force.y <= 0.0 => Some(palm_grasp(model, &s).ok_or(y)),
        (Some(s), Some(p)) if p.force.y > 0.0 && s.force.y <= 0.0 => free_grasp(model, p, &s, top),
        // F_c,y dips towards zero between samples without changing sign: near the largest
        // graspable radius the stable and the unstable equilibrium lie within one step.
        (Some(s), Some(p)) if p.force.y > 0.0 && s.force.y > p.force.y => before2
            .filter(|q| q.force.y > p.force.y)
            .and_then(|q| dip_grasp(model, q, p, &s, top)),
        _ => None,
    }
}

/// The last feasible hand state on the axis between the feasible sample `good` = (Y, state) and
/// the infeasible height `bad_y`, by bisection to 1e-9 of the finger length: the edge of the
/// sample's own branch (each probe continues the nearest feasible state).
fn feasible_edge(model: &StaticModel, good: (f64, &HandState), bad_y: f64) -> HandState {
    let (mut g, mut gs) = (good.0, *good.1);
    let mut b = bad_y;
    let tol = 1e-9 * model.hand().finger_length_m();
    while (b - g).abs() > tol {
        let mid = 0.5 * (g + b);
        match model.solve(Vec2::new(0.0, mid), Some(&gs), Policy::Continue) {
            Ok(s) => (g, gs) = (mid, s),
            Err(_) => b = mid,
        }
    }
    gs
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

/// The result of the radius grid search (section 4.2, Eq. 1) over the whole domain of radii.
#[derive(Clone, Debug)]
pub struct RadiusSearch {
    /// The reference radius: the grid's anchor, and the object of the pull test (m).
    pub start_m: f64,
    /// Grid step (m): 1 mm as in the paper.
    pub step_m: f64,
    /// The grid's radii: `start_m + k step_m` within (½ step, S_hand / π] (m), increasing.
    pub radii_m: Vec<f64>,
    /// Whether each radius of `radii_m` has a stable grasp, or why not.
    pub outcomes: Vec<Result<(), NoGrasp>>,
    /// The runs of graspable radii on the grid, as (first, last) (m), increasing. More than one
    /// when the graspable radii have holes.
    pub intervals_m: Vec<(f64, f64)>,
    /// Smallest radius on the grid with a stable grasp (m), `None` if none has one.
    pub r_min_m: Option<f64>,
    /// Largest radius on the grid with a stable grasp (m).
    pub r_max_m: Option<f64>,
    /// Q_grasp = π (r_max − r_min) / (2L + 2B) (Eq. 1); 0 when no radius is graspable.
    pub q_grasp: f64,
    /// The grid radius below r_min without a grasp, and why (m); `None` at the grid's end.
    pub below: Option<(f64, NoGrasp)>,
    /// The grid radius above r_max without a grasp, and why (m).
    pub above: Option<(f64, NoGrasp)>,
}

impl RadiusSearch {
    /// Whether the reference radius (`start_m`) has a stable grasp.
    pub fn reference_graspable(&self) -> bool {
        self.radii_m
            .iter()
            .zip(&self.outcomes)
            .any(|(&r, o)| r == self.start_m && o.is_ok())
    }

    /// Whether some radius of the grid has a stable grasp.
    pub fn any_graspable(&self) -> bool {
        self.r_min_m.is_some()
    }
}

/// The grid of the radius search: `start_m + k step_m` for every integer k with the radius in
/// (½ `step_m`, `limit_m`], increasing; the index of `start_m` in it. When the start is a
/// multiple of the step (65 mm on the 1 mm grid), each radius is its own multiple, `n step_m`,
/// so that the grid's radii, bit for bit, do not depend on the reference radius.
fn radius_grid(start_m: f64, step_m: f64, limit_m: f64) -> (Vec<f64>, usize) {
    let below = ((start_m - 0.5 * step_m) / step_m).ceil() as i64 - 1;
    let above = ((limit_m - start_m) / step_m).floor() as i64;
    let n0 = (start_m / step_m).round();
    let multiple = (start_m - n0 * step_m).abs() <= 1e-9 * step_m;
    let mut radii = Vec::new();
    for k in -below.max(0)..=above.max(0) {
        let r = match (k, multiple) {
            (0, _) => start_m,
            (_, true) => (n0 + k as f64) * step_m,
            (_, false) => start_m + step_m * k as f64,
        };
        if r > 0.5 * step_m && (r <= limit_m || k == 0) {
            radii.push(r);
        }
    }
    let at = radii.iter().position(|&r| r == start_m).unwrap_or(0);
    (radii, at)
}

/// Grid search for the graspable radii over the whole domain (0, S_hand / π] in steps of
/// `step_m`, anchored at `start_m` (section 4.2).
pub fn radius_search(hand: &Hand, start_m: f64, step_m: f64) -> RadiusSearch {
    let start = find_grasp(&StaticModel::new(hand, start_m));
    radius_search_from(hand, start_m, step_m, &start)
}

/// [`radius_search`] given the grasp outcome `start` of the start radius (what
/// [`find_grasp`] gives for a model of `hand` with an object of radius `start_m`), so that a
/// caller who has it does not search it twice. Every radius of the grid is searched: the
/// reference radius only anchors the grid, so a hand that cannot grasp it still gets its range.
/// The radii below and above the start are two chains, run in parallel; along each, a radius is
/// seeded by the last grasp found before it, so the numbers do not depend on the threads.
pub fn radius_search_from(
    hand: &Hand,
    start_m: f64,
    step_m: f64,
    start: &GraspOutcome,
) -> RadiusSearch {
    let limit = hand.span_m() / std::f64::consts::PI;
    let (radii, at) = radius_grid(start_m, step_m, limit);
    let seed = start.as_ref().ok().map(|g| g.state);
    let (mut down, up) = rayon::join(
        || scan_radii(hand, radii[..at].iter().rev(), seed),
        || scan_radii(hand, radii[at + 1..].iter(), seed),
    );
    down.reverse();
    let mut outcomes = down;
    outcomes.push(start.as_ref().map(|g| g.state).map_err(|e| *e));
    outcomes.extend(up);
    widen_from_edges(hand, &radii, &mut outcomes);
    let outcomes = outcomes.into_iter().map(|o| o.map(|_| ())).collect();
    summarise(hand, start_m, step_m, radii, outcomes)
}

/// A chain that comes from radii without a grasp reaches the first graspable one with no
/// seed, and the cold search may miss a grasp that the neighbour's grasp leads straight to
/// (the equilibrium varies smoothly with the radius). Every radius without a grasp next to
/// one with a grasp is searched again, seeded by that neighbour's grasp, until no edge
/// moves: the intervals' ends do not depend on the side a chain came from.
fn widen_from_edges(hand: &Hand, radii: &[f64], outcomes: &mut [Result<HandState, NoGrasp>]) {
    let mut tried = vec![false; radii.len()];
    loop {
        let mut moved = false;
        for i in 0..radii.len() {
            if outcomes[i].is_ok() || tried[i] {
                continue;
            }
            let seeds: Vec<HandState> = [i.checked_sub(1), Some(i + 1)]
                .into_iter()
                .flatten()
                .filter_map(|j| outcomes.get(j).and_then(|o| o.as_ref().ok()).copied())
                .collect();
            if seeds.is_empty() {
                continue;
            }
            tried[i] = true;
            let model = StaticModel::new(hand, radii[i]);
            if let Some(g) = seeds
                .iter()
                .find_map(|seed| find_grasp_seeded(&model, Some(seed)).ok())
            {
                outcomes[i] = Ok(g.state);
                moved = true;
            }
        }
        if !moved {
            return;
        }
    }
}

/// The intervals, r_min, r_max, Q_grasp (Eq. 1) and the failures next to the range of a grid's
/// outcomes.
fn summarise(
    hand: &Hand,
    start_m: f64,
    step_m: f64,
    radii_m: Vec<f64>,
    outcomes: Vec<Result<(), NoGrasp>>,
) -> RadiusSearch {
    let mut intervals_m: Vec<(f64, f64)> = Vec::new();
    let mut open: Option<f64> = None;
    for (i, (&r, o)) in radii_m.iter().zip(&outcomes).enumerate() {
        match (o.is_ok(), open) {
            (true, None) => open = Some(r),
            (false, Some(first)) => {
                intervals_m.push((first, radii_m[i - 1]));
                open = None;
            }
            _ => {}
        }
    }
    if let (Some(first), Some(&last)) = (open, radii_m.last()) {
        intervals_m.push((first, last));
    }
    let r_min_m = intervals_m.first().map(|i| i.0);
    let r_max_m = intervals_m.last().map(|i| i.1);
    let failure_at = |r: Option<f64>, side: isize| -> Option<(f64, NoGrasp)> {
        let i = radii_m.iter().position(|&x| Some(x) == r)? as isize + side;
        let i = usize::try_from(i).ok()?;
        Some((*radii_m.get(i)?, *outcomes[i].as_ref().err()?))
    };
    let (below, above) = match (r_min_m, r_max_m) {
        (Some(_), Some(_)) => (failure_at(r_min_m, -1), failure_at(r_max_m, 1)),
        // Nothing graspable: the reference radius's reason on both sides.
        _ => {
            let why = radii_m
                .iter()
                .zip(&outcomes)
                .find(|(&r, _)| r == start_m)
                .and_then(|(_, o)| o.as_ref().err().copied());
            (why.map(|w| (start_m, w)), why.map(|w| (start_m, w)))
        }
    };
    let q_grasp = match (r_min_m, r_max_m) {
        // Eq. 1: Q_grasp = π Δr_obj / S_hand.
        (Some(lo), Some(hi)) => std::f64::consts::PI * (hi - lo) / hand.span_m(),
        _ => 0.0,
    };
    RadiusSearch {
        start_m,
        step_m,
        radii_m,
        outcomes,
        intervals_m,
        r_min_m,
        r_max_m,
        q_grasp,
        below,
        above,
    }
}

/// One chain of the radius grid search: each radius of `radii` in turn, seeded by the last grasp
/// found along the chain (`seed` before the first); each grasp's state, or why there is none.
fn scan_radii<'a>(
    hand: &Hand,
    radii: impl Iterator<Item = &'a f64>,
    mut seed: Option<HandState>,
) -> Vec<Result<HandState, NoGrasp>> {
    radii
        .map(
            |&r| match find_grasp_seeded(&StaticModel::new(hand, r), seed.as_ref()) {
                Ok(g) => {
                    seed = Some(g.state);
                    Ok(g.state)
                }
                Err(e) => Err(e),
            },
        )
        .collect()
}
