//! One finger's equilibrium on an object at a fixed position (paper Eqs. 3-10).
//!
//! Conventions (the extracted text lost the signs; these are the ones that reproduce Table 3, see
//! the module's README):
//! - the right finger is computed; its proximal joint is J_1 = (+B, 0);
//! - θ_j are relative joint angles, flexion positive (counter-clockwise), θ = 0 straight along +x;
//!   φ_j = θ_1 + … + θ_j, phalanx direction e_j = (cos φ_j, sin φ_j), contact-side normal
//!   n_j = (−sin φ_j, cos φ_j);
//! - loop closure (Eq. 3 with the sign of the object term corrected so that the disc sits on the
//!   contact side): C = J_j + p_j e_j + (t + ε_j + r) n_j;
//! - a free phalanx's gap ε_j is the signed distance of C from the phalanx's infinite line minus
//!   (r + t);
//! - contact forces (Eq. 6, general form; Eqs. 24-26 for N = 3):
//!   T_a R_k = Σ_{touching j ≥ k} F_j e_j·(C − J_k), solved from the distal phalanx inwards;
//!   a free joint k has no contact force and this sum must balance T_a R_k by itself.
//!
//! The finger is the constrained minimiser of its potential U (the cable potential
//! −T_a Σ R_j θ_j, plus the springs' and the elastic cable's energy), and the contact forces are
//! its KKT multipliers; the resultant on the object is F_c = −∇W.
//!
//! Real fingers (beyond the paper's section 4, which "ignores the return springs or mechanical
//! stops"): joint k's torque balance is, in general,
//! T r_k − k_k (θ_k − θ_0,k) + λ_k = Σ_{touching j ≥ k} F_j e_j·(C − J_k),
//! with T the cable tension ([`CableLaw`]) and λ_k the stop reaction, a unilateral multiplier like
//! the contact forces (λ_k ≥ 0 at the lower stop, ≤ 0 at the upper, zero between). A phalanx that
//! touches and rests on its stop has its angle fixed by the stop, its contact force becomes an
//! unknown, and its tangency (ε_k = 0) the equation that determines it.

use crate::math::{brent, solve_linear, Vec2};
use crate::model::{Actuation, ContactSet, Hand, Joint, Stops, MAX_PHALANGES};

/// The cable tension law during a pull: constant, or an elastic cable whose actuator holds its
/// position from the settled grasp on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CableLaw {
    /// T = F_a.
    Constant,
    /// T = max(0, F_a − k (s − s_0)), s = Σ r_j θ_j the cable the finger's flexion takes up.
    Elastic {
        /// k (N/m).
        stiffness_n_per_m: f64,
        /// s_0 = Σ r_j θ_j at the settled grasp (m).
        settled_take_up_m: f64,
    },
}

/// θ, the angle from direction `e_prev` to direction `e` (flexion positive): one formula for a
/// pose and for the angles a residual-only pose completes later, so both give the same bits.
fn relative_angle(e_prev: Vec2, e: Vec2) -> f64 {
    (e_prev.x * e.y - e_prev.y * e.x).atan2(e_prev.dot(&e))
}

/// The angle joint `j` is held at when `stops` puts it on a stop.
fn stop_angle(stops: &Stops, j: usize, joint: &Joint) -> Option<f64> {
    if stops.at_min.contains(j) {
        Some(joint.min_rad)
    } else if stops.at_max.contains(j) {
        Some(joint.max_rad)
    } else {
        None
    }
}

/// A solved finger: angles, contact positions, gaps and forces (right-finger frame, SI units).
#[derive(Clone, Copy, Debug)]
pub struct FingerConfig {
    /// Number of phalanges N.
    pub n: usize,
    /// The touching phalanges.
    pub set: ContactSet,
    /// θ_j, relative joint angles (rad), flexion positive.
    pub theta: [f64; MAX_PHALANGES],
    /// φ_j = θ_1 + … + θ_j (rad).
    pub phi: [f64; MAX_PHALANGES],
    /// p_j: position of the contact along phalanx j from its joint (m). For a free phalanx: the
    /// foot of the perpendicular from the object centre.
    pub p: [f64; MAX_PHALANGES],
    /// F_ph,j: normal contact force of phalanx j on the object (N); zero for free phalanges.
    pub force: [f64; MAX_PHALANGES],
    /// ε_j: gap between a free phalanx and the object (m); zero for touching ones.
    pub gap: [f64; MAX_PHALANGES],
    /// Joint positions J_1..J_N, then the fingertip (centre line) (m).
    pub joints: [Vec2; MAX_PHALANGES + 1],
    /// Largest torque residual at the free joints, relative to T_a.
    pub residual: f64,
    /// The joints resting on a stop.
    pub stops: Stops,
    /// λ_j: the stop reaction at joint j (N·m, flexion positive; zero off the stops).
    pub stop_torque: [f64; MAX_PHALANGES],
    /// The return spring's torque at joint j, −k_j (θ_j − θ_0,j) (N·m, flexion positive).
    pub spring_torque: [f64; MAX_PHALANGES],
    /// T: the cable tension (N).
    pub tension_n: f64,
    /// The distal phalanx touches with the corner of its square tip (its contact at p = l),
    /// not its flat face.
    pub tip: bool,
    /// For a tip contact: the direction of the contact force on the object, (C − K)/|C − K|
    /// with K the corner.
    pub tip_normal: Vec2,
}

impl FingerConfig {
    fn empty(n: usize, set: ContactSet) -> Self {
        FingerConfig {
            n,
            set,
            theta: [0.0; MAX_PHALANGES],
            phi: [0.0; MAX_PHALANGES],
            p: [0.0; MAX_PHALANGES],
            force: [0.0; MAX_PHALANGES],
            gap: [0.0; MAX_PHALANGES],
            joints: [Vec2::zeros(); MAX_PHALANGES + 1],
            residual: 0.0,
            stops: Stops::NONE,
            stop_torque: [0.0; MAX_PHALANGES],
            spring_torque: [0.0; MAX_PHALANGES],
            tension_n: 0.0,
            tip: false,
            tip_normal: Vec2::zeros(),
        }
    }

    /// Whether `other` is this configuration, bit for bit.
    pub fn is_the_same(&self, other: &FingerConfig) -> bool {
        let bits = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
        let points = |a: &[Vec2], b: &[Vec2]| {
            a.iter()
                .zip(b)
                .all(|(p, q)| bits(p.as_slice(), q.as_slice()))
        };
        self.n == other.n
            && self.mode() == other.mode()
            && bits(&self.theta, &other.theta)
            && bits(&self.phi, &other.phi)
            && bits(&self.p, &other.p)
            && bits(&self.force, &other.force)
            && bits(&self.gap, &other.gap)
            && bits(&self.stop_torque, &other.stop_torque)
            && bits(&self.spring_torque, &other.spring_torque)
            && bits(
                &[self.residual, self.tension_n],
                &[other.residual, other.tension_n],
            )
            && points(&self.joints, &other.joints)
            && points(&[self.tip_normal], &[other.tip_normal])
    }

    /// The finger's mode: its touching phalanges, its joints on stops, and whether the cable is
    /// slack. A change of mode along a pull is an event.
    pub fn mode(&self) -> (ContactSet, Stops, bool, bool) {
        (self.set, self.stops, self.tension_n <= 0.0, self.tip)
    }

    /// Whether the cable is slack (T = 0).
    pub fn slack(&self) -> bool {
        self.tension_n <= 0.0
    }

    /// e_j, the direction of phalanx j.
    pub fn dir(&self, j: usize) -> Vec2 {
        Vec2::new(self.phi[j].cos(), self.phi[j].sin())
    }

    /// n_j, the contact-side normal of phalanx j.
    pub fn normal(&self, j: usize) -> Vec2 {
        Vec2::new(-self.phi[j].sin(), self.phi[j].cos())
    }

    /// Resultant of this finger's contact forces on the object, Σ F_j n_j (Eq. 11, one finger).
    pub fn force_on_object(&self) -> Vec2 {
        (0..self.n)
            .filter(|&j| self.set.contains(j))
            .map(|j| self.force_direction(j) * self.force[j])
            .fold(Vec2::zeros(), |a, b| a + b)
    }

    /// The direction of phalanx j's contact force on the object: n_j on the flat face, the
    /// corner's normal for a tip contact.
    pub fn force_direction(&self, j: usize) -> Vec2 {
        if self.tip && j + 1 == self.n {
            self.tip_normal
        } else {
            self.normal(j)
        }
    }

    /// The contact point of phalanx j on its contact surface, J_j + p_j e_j + t n_j (m).
    pub fn contact_point(&self, j: usize, thickness: f64) -> Vec2 {
        self.joints[j] + self.dir(j) * self.p[j] + self.normal(j) * thickness
    }

    /// Σ_j R_j θ_j: how far the cable has closed the finger (rad); V = −T_a times this.
    pub fn closure(&self, ratios: &[f64]) -> f64 {
        (0..self.n).map(|j| ratios[j] * self.theta[j]).sum()
    }

    /// s = Σ_j r_j θ_j: the cable the finger's flexion has taken up (m).
    pub fn take_up_m(&self, radii: &[f64]) -> f64 {
        (0..self.n).map(|j| radii[j] * self.theta[j]).sum()
    }

    /// Centre-line fingertip (m).
    pub fn tip(&self) -> Vec2 {
        self.joints[self.n]
    }
}

/// How to choose among several feasible finger configurations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Policy {
    /// Follow a path: keep the hint's contact set while it stays feasible, otherwise take the
    /// feasible configuration closest to the hint's angles.
    Continue,
    /// Take the most closed configuration (lowest cable potential).
    MostClosed,
}

/// Why a finger has no equilibrium on the object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NoFingerEquilibrium {
    /// No contact set gives positive forces, contacts on the phalanges, positive gaps and the
    /// fingertip above the palm (Eqs. 7-10, 15). `best_margin` is the least-violated constraint
    /// (relative) among the candidates, or −∞ when no candidate was geometrically possible.
    NoFeasibleContactSet {
        /// The least-violated constraint's relative margin.
        best_margin: f64,
    },
}

/// Tolerance on the relative feasibility margins (Eqs. 7-10, 15).
pub const FEASIBILITY_TOL: f64 = 1e-10;

/// Newton steps of a finger solve from a given seed (damped Newton, forward-difference Jacobian).
const MAX_NEWTON_ITERATIONS: usize = 60;

/// Newton steps of a start of the cold search's seed grid (two or more free joints). Most starts
/// reach no root, and a start that would reach one does so in a few steps: over the three-phalanx
/// ratio family (1456 cold searches), with 10 steps or more no search chose another root or lost
/// one.
const SEED_GRID_ITERATIONS: usize = 12;

/// A start of the seed grid is given up when its residual norm Σ r² has fallen by less than this
/// factor over its last two Newton steps: a stalled start (at a local minimum of Σ r² that is not
/// a root, or against the edge of the valid range), which in the three-phalanx ratio family used
/// to spend its whole budget or end in an exhausted line search.
const SEED_GRID_STALL: f64 = 0.9;

/// A root of the seed grid is solved once more from its angles rounded to multiples of this (rad),
/// so that its last bits do not depend on which start reached it first: finer than the grid's
/// duplicate test (10⁻⁷ rad), so distinct roots stay distinct.
const SEED_GRID_ROUNDING_RAD: f64 = 1.0 / (1u32 << 24) as f64;

/// How far a damped Newton solve goes.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Budget {
    /// [`MAX_NEWTON_ITERATIONS`] steps, from a seed near the solution.
    Seeded,
    /// A start of the seed grid: [`SEED_GRID_ITERATIONS`] steps, given up when it stalls
    /// ([`SEED_GRID_STALL`]) or a free angle leaves (−π, π] (a root there would be an in-range
    /// configuration's angles plus a turn). Never for passing a stop on the way: a path may
    /// cross a stop and come back to a root between them.
    GridStart,
}

impl Budget {
    /// The most Newton steps.
    fn iterations(self) -> usize {
        match self {
            Budget::Seeded => MAX_NEWTON_ITERATIONS,
            Budget::GridStart => SEED_GRID_ITERATIONS,
        }
    }
}

/// A grid start's test for giving up ([`Budget::GridStart`]): Σ r² after its last two steps.
struct GiveUp {
    budget: Budget,
    f_hist: [f64; 2],
}

impl GiveUp {
    fn new(budget: Budget) -> GiveUp {
        GiveUp {
            budget,
            f_hist: [f64::INFINITY; 2],
        }
    }

    /// Whether to stop after step `it`, which left Σ r² = `f0` and the free angles `x[free]`.
    fn now(&mut self, it: usize, f0: f64, x: &[f64; MAX_PHALANGES], free: &[usize]) -> bool {
        if self.budget != Budget::GridStart {
            return false;
        }
        let stalled = f0 > SEED_GRID_STALL * self.f_hist[it % 2];
        let pi = std::f64::consts::PI;
        let turned = free.iter().any(|&j| x[j] <= -pi || x[j] > pi);
        self.f_hist[it % 2] = f0;
        stalled || turned
    }
}

/// How the cold search seeds a contact set with two or more free joints: `starts` starts on a
/// regular grid over the free angles (nearly the whole turn, whatever the stops: a root between
/// the stops is found from the same starts as on a finger without stops), each solved within
/// `budget`.
#[derive(Clone, Copy, Debug)]
struct SeedGrid {
    starts: usize,
    budget: Budget,
    /// A root whose stops are not its own (a joint past a stop, a stop that would pull) is
    /// settled ([`FingerSolver::settle_stops`]: put on or taken off the stops and solved again);
    /// without, dropped, as the search of the mode it would settle into finds it (unless a
    /// touching phalanx's stop changes: that root is settled either way).
    resettle: bool,
    /// The one-joint scan's samples over the whole turn ([`FULL_TURN_SAMPLES`]; as densely over
    /// a joint's range).
    scan_samples: usize,
}

/// At most this many free joints are put on a stop in the cold search's stopped modes
/// ([`FingerSolver::cold_stops`]).
const COLD_STOPPED_JOINTS: usize = 2;

/// The cold search's seed grid.
const SEED_GRID: SeedGrid = SeedGrid {
    starts: 64,
    budget: Budget::GridStart,
    resettle: false,
    scan_samples: FULL_TURN_SAMPLES,
};

/// How close [`valid_edge`] brings its valid end to the invalid one (rad, relative to
/// max(|θ|, 1)): 4 ulps.
const EDGE_TOL_RAD: f64 = 4.0 * f64::EPSILON;

/// Reach margins ([`Evaluated::reach`]) this small are rounding: |C − J|² − (t + r)² carries an
/// error of about ε |C − J|², a few 1e-16 of (t + r)² for the hands of interest.
const EDGE_MARGIN_NOISE: f64 = 1e-14;

/// The relative slack of [`FingerSolver::out_of_reach`]'s bound: far above the feasibility
/// tolerances (p_j up to l_j (1 + 1e-10), a joint 3e-10 rad past a stop).
const REACH_SLACK: f64 = 1e-6;

/// How far past a stop a one-joint scan's interval may lie and still be scanned (rad): a root
/// there is past the stop, and dropped, unless Newton's polish (to 1e-13) moves it across.
const SCAN_PAST_STOP_RAD: f64 = 1e-6;

/// The finger equilibrium solver for one hand and one object radius.
#[derive(Clone, Debug)]
pub struct FingerSolver {
    n: usize,
    b: f64,
    h: f64,
    /// t (m).
    thickness: f64,
    /// The distal phalanx's square tip corner can hold the object (scenario key
    /// `fingertip_corner`); otherwise a contact ends at the fingertip (Eq. 8).
    corner: bool,
    /// A free phalanx is a finite plate (scenario key `finite_phalanges`): its gap is the
    /// object's distance to the plate; otherwise to its infinite line (Eq. 10).
    finite: bool,
    lengths: [f64; MAX_PHALANGES],
    ratios: [f64; MAX_PHALANGES],
    radii: [f64; MAX_PHALANGES],
    joints: [Joint; MAX_PHALANGES],
    ta: f64,
    fa: f64,
    cable: CableLaw,
    /// No springs and a constant tension: the paper's finger, whose distal phalanx always
    /// touches.
    idealised: bool,
    total_length: f64,
    force_scale: f64,
    /// The distal phalanx's tip corner K from its joint: |K − J| = √(l² + t²) and the angle
    /// atan(t / l) of K off the phalanx's direction.
    tip_corner: (f64, f64),
}

/// A configuration as an evaluation leaves it, with the phalanx directions e_j its pose
/// computed (what completes a residual-only pose, [`Pose`]).
#[derive(Clone, Copy)]
struct Evaluated {
    cfg: FingerConfig,
    dirs: [Vec2; MAX_PHALANGES],
    /// How far the touching phalanges the pose computed are from losing the object: the least
    /// of (|C − J_j|² − (t + r)²) / (t + r)² on a flat face, 1 − |cos β| for the tip corner
    /// ([`FingerSolver::tip_pose`]); when the pose is impossible, that of the phalanx that
    /// cannot reach (≤ 0). Continuous where a pose stops being possible, so the edge of the
    /// valid range is a root of it ([`valid_edge`]).
    reach: f64,
}

impl Evaluated {
    fn empty(n: usize, set: ContactSet) -> Self {
        Evaluated {
            cfg: FingerConfig::empty(n, set),
            dirs: [Vec2::zeros(); MAX_PHALANGES],
            reach: f64::INFINITY,
        }
    }

    /// `base`'s pose of the phalanges before `start` and the joint of `start`, for a pose
    /// computed from `start` on.
    fn keep_pose_before(&mut self, base: &Evaluated, start: usize) {
        let (to, from) = (&mut self.cfg, &base.cfg);
        to.joints[start] = from.joints[start];
        // A loop over the few entries, not a memcpy call per array.
        for k in 0..start {
            to.joints[k] = from.joints[k];
            to.theta[k] = from.theta[k];
            to.phi[k] = from.phi[k];
            to.p[k] = from.p[k];
            to.gap[k] = from.gap[k];
            self.dirs[k] = base.dirs[k];
        }
    }
}

/// How much of a configuration an evaluation computes.
#[derive(Clone, Copy)]
struct Pose {
    /// From this phalanx on, the angles θ, φ of touching phalanges are left out (each an
    /// atan2): no residual reads them ([`FingerSolver::lazy_from`]). Newton needs only the
    /// residuals of its trial points; the configuration it returns is completed
    /// ([`FingerSolver::complete_angles`]).
    lazy_from: usize,
    /// The pose is computed from this phalanx on; the ones before it are already in the
    /// configuration (a Jacobian column moves only the joints from its unknown's on).
    start: usize,
    /// sin φ_1, cos φ_1 when the caller has them (the one-joint scan's samples of the proximal
    /// joint, [`full_turn_trig`]): the very values `φ_1.sin_cos()` gives.
    trig0: Option<(f64, f64)>,
}

impl Pose {
    /// Every angle of every phalanx.
    const FULL: Pose = Pose {
        lazy_from: MAX_PHALANGES,
        start: 0,
        trig0: None,
    };
}

/// A finger mode to solve: the touching phalanges and the joints on stops.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Mode {
    /// The touching phalanges.
    pub set: ContactSet,
    /// The joints on stops.
    pub stops: Stops,
    /// The distal phalanx touches with its tip corner.
    pub tip: bool,
}

impl Mode {
    /// Touching `set` on the flat faces, no joint on a stop.
    pub fn touching(set: ContactSet) -> Mode {
        Mode {
            set,
            stops: Stops::NONE,
            tip: false,
        }
    }

    /// The mode of a solved configuration.
    pub fn of(cfg: &FingerConfig) -> Mode {
        Mode {
            set: cfg.set,
            stops: cfg.stops,
            tip: cfg.tip,
        }
    }

    /// Whether phalanx `j`'s slot in the unknowns is an unknown: its angle (free and off the
    /// stops) or its contact force (touching and on a stop).
    fn unknown(&self, j: usize) -> bool {
        let stopped = self.stops.at_min.contains(j) || self.stops.at_max.contains(j);
        self.set.contains(j) == stopped
    }
}

impl FingerSolver {
    /// A solver for `hand` holding an object of radius `radius_m`, with a constant tension (the
    /// grasp settles under the constant closing force; see [`Self::with_cable`] for the pull).
    pub fn new(hand: &Hand, radius_m: f64) -> Self {
        let n = hand.phalanges();
        let mut lengths = [0.0; MAX_PHALANGES];
        let mut ratios = [0.0; MAX_PHALANGES];
        let mut radii = [0.0; MAX_PHALANGES];
        let mut joints = [Joint::default_for(0); MAX_PHALANGES];
        for j in 0..n {
            lengths[j] = hand.phalanx_lengths_m[j];
            ratios[j] = hand.ratio(j);
            radii[j] = hand.pulley_radii_m[j];
            joints[j] = hand.joints[j];
        }
        FingerSolver {
            n,
            b: hand.half_palm_width_m,
            h: hand.thickness_m + radius_m,
            thickness: hand.thickness_m,
            corner: hand.fingertip_corner,
            finite: hand.finite_phalanges,
            lengths,
            ratios,
            radii,
            joints,
            ta: hand.actuation_torque_nm(),
            fa: hand.cable_tension_n,
            cable: CableLaw::Constant,
            idealised: !hand.has_springs(),
            total_length: hand.finger_length_m(),
            force_scale: hand.force_scale_n(),
            tip_corner: (
                lengths[n - 1].hypot(hand.thickness_m),
                hand.thickness_m.atan2(lengths[n - 1]),
            ),
        }
    }

    /// The same solver with the cable law of a pull from a finger settled in `settled`: the
    /// hand's actuation decides (an elastic or locked cable holds the settled take-up).
    pub fn for_pull(&self, actuation: Actuation, settled: &FingerConfig) -> FingerSolver {
        let s0 = settled.take_up_m(self.radii());
        let cable = match actuation.held_stiffness_n_per_m() {
            None => CableLaw::Constant,
            Some(stiffness_n_per_m) => CableLaw::Elastic {
                stiffness_n_per_m,
                settled_take_up_m: s0,
            },
        };
        self.with_cable(cable)
    }

    /// The same solver with another cable law.
    pub fn with_cable(&self, cable: CableLaw) -> FingerSolver {
        FingerSolver {
            cable,
            idealised: self.idealised && cable == CableLaw::Constant,
            ..self.clone()
        }
    }

    /// The cable law.
    pub fn cable(&self) -> CableLaw {
        self.cable
    }

    /// R_j for j = 0..N.
    pub fn ratios(&self) -> &[f64] {
        &self.ratios[..self.n]
    }

    /// r_j for j = 0..N (m).
    pub fn radii(&self) -> &[f64] {
        &self.radii[..self.n]
    }

    /// The joints' springs and stops.
    pub fn joints(&self) -> &[Joint] {
        &self.joints[..self.n]
    }

    /// t + r_obj (m).
    pub fn reach_offset(&self) -> f64 {
        self.h
    }

    /// T / F_a for a finger whose cable has taken up `take_up_m`: exactly 1 at constant tension.
    fn tension_factor(&self, take_up_m: f64) -> f64 {
        match self.cable {
            CableLaw::Constant => 1.0,
            CableLaw::Elastic {
                stiffness_n_per_m,
                settled_take_up_m,
            } => (1.0 - stiffness_n_per_m * (take_up_m - settled_take_up_m) / self.fa).max(0.0),
        }
    }

    /// The finger's potential U (J): the cable's (−F_a s at constant tension; for the elastic
    /// cable −F_a s + ½ k (s − s_0)² while taut, constant once slack) plus the springs'
    /// ½ k_j (θ_j − θ_0,j)². F_c = −∇W with W the hand's U at equilibrium (Eq. 12).
    pub fn potential_j(&self, cfg: &FingerConfig) -> f64 {
        if self.idealised {
            // V = −T_a Σ R_j θ_j, the paper's form (the same number as −F_a s).
            return -self.ta * cfg.closure(self.ratios());
        }
        let s = cfg.take_up_m(self.radii());
        let cable = match self.cable {
            CableLaw::Constant => -self.fa * s,
            CableLaw::Elastic {
                stiffness_n_per_m: k,
                settled_take_up_m: s0,
            } => {
                let d = (s - s0).min(self.fa / k);
                -self.fa * (s0 + d) + 0.5 * k * d * d
            }
        };
        let springs: f64 = (0..self.n)
            .map(|j| self.joints[j].spring_energy_j(cfg.theta[j]))
            .sum();
        cable + springs
    }

    /// The finger's configuration in `mode`, with the unknowns `x` (the angles of free joints
    /// off the stops, F_j / (T_a/L) for touching phalanges on a stop; other entries ignored).
    /// Residuals are returned in `res`. `None` when a touching phalanx cannot reach the object
    /// tangentially (|C − J_j| ≤ r + t).
    fn eval(
        &self,
        c: Vec2,
        mode: Mode,
        x: &[f64; MAX_PHALANGES],
        res: &mut [f64; MAX_PHALANGES],
    ) -> Option<FingerConfig> {
        let mut out = Evaluated::empty(self.n, mode.set);
        self.eval_into(c, mode, x, res, &mut out, Pose::FULL)
            .then_some(out.cfg)
    }

    /// The pose of Newton's trial points and of residual scans in `mode`: whole, but for the
    /// angles no residual reads ([`Self::lazy_from`]).
    fn residual_pose(&self, mode: Mode) -> Pose {
        Pose {
            lazy_from: self.lazy_from(mode),
            start: 0,
            trig0: None,
        }
    }

    /// Where a residual-only evaluation of `mode` may leave angles out ([`Pose::lazy_from`]):
    /// past the last phalanx whose pose reads the angle φ of the one before it (a free phalanx,
    /// one on a stop), when nothing else reads a touching phalanx's angle: no springs, and a
    /// constant tension (an elastic cable's tension reads every angle). `n` otherwise.
    fn lazy_from(&self, mode: Mode) -> usize {
        if !(self.idealised && self.cable == CableLaw::Constant) {
            return self.n;
        }
        (0..self.n)
            .filter(|&k| {
                let stopped = stop_angle(&mode.stops, k, &self.joints[k]).is_some();
                let tip = mode.tip && k + 1 == self.n;
                stopped || !(tip || mode.set.contains(k))
            })
            .map(|k| k + 1)
            .max()
            .unwrap_or(0)
    }

    /// The angles θ, φ that a residual-only pose ([`Pose::lazy_from`]) left out, from the
    /// phalanx directions it kept: the very operations of [`Self::pose_into`], so the completed
    /// configuration is the full evaluation's bit for bit.
    fn complete_angles(&self, out: &mut Evaluated, from: usize) {
        let cfg = &mut out.cfg;
        for k in from..self.n {
            let (phi_prev, e_prev) = match k {
                0 => (0.0, Vec2::new(1.0, 0.0)),
                _ => (cfg.phi[k - 1], out.dirs[k - 1]),
            };
            let e = out.dirs[k];
            let th = relative_angle(e_prev, e);
            cfg.theta[k] = th;
            if !(cfg.tip && k + 1 == self.n) {
                cfg.phi[k] = phi_prev + th;
            }
        }
    }

    /// The forward pass of [`Self::eval_into`]: angles, joints and contact positions from the
    /// proximal phalanx outwards; the phalanx directions in `out.dirs`. False when impossible.
    fn pose_into(
        &self,
        c: Vec2,
        mode: Mode,
        x: &[f64; MAX_PHALANGES],
        out: &mut Evaluated,
        pose: Pose,
    ) -> bool {
        let h = self.h;
        out.reach = f64::INFINITY;
        let (cfg, dirs, reach) = (&mut out.cfg, &mut out.dirs, &mut out.reach);
        let (mut joint, mut phi_prev, mut e_prev) = match pose.start {
            0 => (Vec2::new(self.b, 0.0), 0.0, Vec2::new(1.0, 0.0)),
            s => (cfg.joints[s], cfg.phi[s - 1], dirs[s - 1]),
        };
        for k in pose.start..self.n {
            let lazy = k >= pose.lazy_from;
            cfg.joints[k] = joint;
            let d = c - joint;
            let stop = stop_angle(&mode.stops, k, &self.joints[k]);
            let tip = mode.tip && k + 1 == self.n;
            let e = if tip {
                let (e, margin) = self.tip_pose(c, (joint, phi_prev, e_prev), stop, (k, lazy), cfg);
                *reach = reach.min(margin);
                let Some(e) = e else {
                    return false;
                };
                e
            } else if let (true, None) = (mode.set.contains(k), stop) {
                // Eq. 3 for a touching phalanx (ε = 0): d = p e + (t + r) n with n = R90 e, so
                // p = sqrt(|d|² − (t + r)²) and e = (p d − (t + r) R90 d) / |d|².
                let d2 = d.norm_squared();
                let p2 = d2 - h * h;
                *reach = reach.min(p2 / (h * h));
                if p2 <= 0.0 {
                    return false;
                }
                let p = p2.sqrt();
                let e = Vec2::new(p * d.x + h * d.y, p * d.y - h * d.x) / d2;
                if !lazy {
                    let th = relative_angle(e_prev, e);
                    cfg.theta[k] = th;
                    cfg.phi[k] = phi_prev + th;
                }
                cfg.p[k] = p;
                cfg.gap[k] = 0.0;
                e
            } else {
                cfg.theta[k] = stop.unwrap_or(x[k]);
                let phi = phi_prev + cfg.theta[k];
                cfg.phi[k] = phi;
                // φ_1 = 0 + θ_1 = θ_1 bit for bit, so a sample's tabulated sin and cos are its own.
                let (s, co) = match pose.trig0 {
                    Some(t) if k == 0 => t,
                    _ => phi.sin_cos(),
                };
                let p = co * d.x + s * d.y;
                cfg.p[k] = p;
                // ε_j by rearranging Eq. 3: distance from the infinite line, minus (r + t).
                cfg.gap[k] = -s * d.x + co * d.y - h;
                if self.finite && p > self.lengths[k] {
                    // Beyond the plate's distal end: the distance to its contact-face corner
                    // K = J + l e + t n, minus r (equal to ε at p = l).
                    let (l, t) = (self.lengths[k], self.thickness);
                    let corner = Vec2::new(co * l - s * t, s * l + co * t);
                    cfg.gap[k] = cfg.gap[k].max((d - corner).norm() - (h - t));
                }
                Vec2::new(co, s)
            };
            dirs[k] = e;
            joint += e * self.lengths[k];
            phi_prev = cfg.phi[k];
            e_prev = e;
        }
        cfg.joints[self.n] = joint;
        true
    }

    /// The distal phalanx `k` touching with its tip corner K = J + l e + t n: its angle from
    /// |C − K| = r (or fixed by its stop, the distance then a residual the contact force must
    /// zero), the object in the corner's normal cone. Writes θ (unless `lazy` and off a stop), φ,
    /// p = l, the gap residual (on a stop) and the corner's normal into `cfg`; returns e, or
    /// `None` when K cannot reach C, and the reach margin 1 − |cos β| ([`Evaluated::reach`];
    /// infinite on a stop).
    fn tip_pose(
        &self,
        c: Vec2,
        (joint, phi_prev, e_prev): (Vec2, f64, Vec2),
        stop: Option<f64>,
        (k, lazy): (usize, bool),
        cfg: &mut FingerConfig,
    ) -> (Option<Vec2>, f64) {
        let (l, t) = (self.lengths[k], self.thickness);
        let r = self.h - t;
        let d = c - joint;
        let (rho, alpha) = self.tip_corner;
        let mut margin = f64::INFINITY;
        let phi = match stop {
            Some(th) => phi_prev + th,
            None => {
                // The circle of K about J meets the circle of radius r about C (cosine rule);
                // the corner on the far side of C from the contact side.
                let dn = d.norm();
                let cos_b = (dn * dn + rho * rho - r * r) / (2.0 * dn * rho);
                margin = 1.0 - cos_b.abs();
                // Not at |cos β| = 1 either: there the force on the corner is along the
                // diagonal J K, without a moment about J, and its contact force infinite; the
                // floats next to the edge where cos β rounds to ±1 would give it either sign.
                if margin.is_nan() || margin <= 0.0 {
                    return (None, margin);
                }
                d.y.atan2(d.x) - cos_b.acos() - alpha
            }
        };
        let e = Vec2::new(phi.cos(), phi.sin());
        match stop {
            Some(th) => cfg.theta[k] = th,
            None if lazy => {}
            None => cfg.theta[k] = relative_angle(e_prev, e),
        }
        cfg.phi[k] = phi;
        cfg.p[k] = l;
        let corner = joint + e * l + Vec2::new(-e.y, e.x) * t;
        let to_c = c - corner;
        cfg.tip = true;
        cfg.tip_normal = to_c / to_c.norm();
        // The distance residual when a stop fixes the angle (zero otherwise, by construction).
        cfg.gap[k] = to_c.norm() - r;
        (Some(e), margin)
    }

    /// The moment arm about joint `k` of phalanx `j`'s unit contact force: e_j·(C − J_k) on
    /// the flat face (Eq. 6), (K − J_k) × m for the tip corner K with force direction m.
    fn arm(&self, cfg: &FingerConfig, j: usize, k: usize, c: Vec2, dir: Vec2) -> f64 {
        if cfg.tip && j + 1 == self.n {
            let corner =
                cfg.joints[j] + dir * self.lengths[j] + Vec2::new(-dir.y, dir.x) * self.thickness;
            let a = corner - cfg.joints[k];
            let m = cfg.tip_normal;
            a.x * m.y - a.y * m.x
        } else {
            dir.dot(&(c - cfg.joints[k]))
        }
    }

    /// Whether touching phalanx `k` on its stop has every joint before it on a stop too. Its
    /// force then enters no equation of the finger but the stops' reactions, which take any
    /// value: the finger cannot tell it, and its tangency is a condition on the object alone (the
    /// proximal phalanx flat on its 0° stop lies on the palm's line, and an object on the palm
    /// touches both). Of the forces it may carry, it carries what its joint's balance gives
    /// without the stop (λ_k = 0), or none when that is negative: the continuation of the
    /// phalanx that reached its stop touching, so that F(u) does not depend on which of the
    /// coinciding events (the palm gained, the stop reached, the contact lost) came first.
    fn chain_fixed(&self, mode: Mode, k: usize) -> bool {
        (0..k).all(|j| stop_angle(&mode.stops, j, &self.joints[j]).is_some())
    }

    /// [`Self::eval`] writing into `out` (all of its first N entries, the angles as `pose`
    /// asks); false when impossible.
    fn eval_into(
        &self,
        c: Vec2,
        mode: Mode,
        x: &[f64; MAX_PHALANGES],
        res: &mut [f64; MAX_PHALANGES],
        out: &mut Evaluated,
        pose: Pose,
    ) -> bool {
        let n = self.n;
        out.cfg.n = n;
        out.cfg.set = mode.set;
        out.cfg.stops = mode.stops;
        if !self.pose_into(c, mode, x, out, pose) {
            return false;
        }
        let (cfg, dirs) = (&mut out.cfg, &out.dirs);
        // T / F_a: exactly 1 at constant tension, without summing the take-up.
        let factor = match self.cable {
            CableLaw::Constant => 1.0,
            CableLaw::Elastic { .. } => self.tension_factor(cfg.take_up_m(self.radii())),
        };
        cfg.tension_n = self.fa * factor;
        // Eq. 6 from the distal phalanx inwards, with springs and stops:
        // T r_k + spring_k + λ_k = Σ_{touching j ≥ k} F_j e_j·(C − J_k).
        let mut worst: f64 = 0.0;
        for k in (0..n).rev() {
            let ck = c - cfg.joints[k];
            let mut moment = 0.0;
            for j in (k + 1)..n {
                if mode.set.contains(j) {
                    moment += if cfg.tip && j + 1 == n {
                        cfg.force[j] * self.arm(cfg, j, k, c, dirs[j])
                    } else {
                        cfg.force[j] * dirs[j].dot(&ck)
                    };
                }
            }
            let own_arm = if cfg.tip && k + 1 == n {
                self.arm(cfg, k, k, c, dirs[k])
            } else {
                cfg.p[k]
            };
            let spring = self.joints[k].spring_torque_nm(cfg.theta[k]);
            cfg.spring_torque[k] = spring;
            let torque = self.ta * self.ratios[k] * factor + spring;
            let stopped = stop_angle(&mode.stops, k, &self.joints[k]).is_some();
            res[k] = 0.0;
            cfg.stop_torque[k] = 0.0;
            match (mode.set.contains(k), stopped) {
                (true, false) => {
                    cfg.force[k] = (torque - moment) / own_arm;
                    cfg.gap[k] = 0.0;
                }
                (true, true) => {
                    cfg.force[k] = match self.chain_fixed(mode, k) {
                        true => ((torque - moment) / own_arm).max(0.0),
                        false => x[k] * self.force_scale,
                    };
                    cfg.stop_torque[k] = moment + cfg.force[k] * own_arm - torque;
                    // The tangency this phalanx's force must keep.
                    res[k] = cfg.gap[k] / self.total_length;
                    cfg.gap[k] = 0.0;
                }
                (false, true) => {
                    cfg.force[k] = 0.0;
                    cfg.stop_torque[k] = moment - torque;
                }
                (false, false) => {
                    cfg.force[k] = 0.0;
                    res[k] = (self.ratios[k] * factor + spring / self.ta) - moment / self.ta;
                }
            }
            worst = worst.max(res[k].abs());
        }
        cfg.residual = worst;
        true
    }

    /// The phalanges whose slots are unknowns of `mode` ([`Mode::unknown`]), in order, and how
    /// many there are.
    fn unknowns(&self, mode: Mode) -> ([usize; MAX_PHALANGES], usize) {
        let mut free = [0usize; MAX_PHALANGES];
        let mut m = 0;
        for j in (0..self.n).filter(|&j| mode.unknown(j)) {
            free[m] = j;
            m += 1;
        }
        (free, m)
    }

    /// Solve `mode` by damped Newton from `seed` (the unknowns of `eval`: angles of free
    /// joints, scaled forces of touching phalanges on stops; other entries are ignored). No
    /// feasibility check.
    pub fn solve_mode(
        &self,
        c: Vec2,
        mode: Mode,
        seed: &[f64; MAX_PHALANGES],
    ) -> Option<FingerConfig> {
        self.solve_mode_within(c, mode, seed, Budget::Seeded)
    }

    /// [`FingerSolver::solve_mode`] within `budget`.
    fn solve_mode_within(
        &self,
        c: Vec2,
        mode: Mode,
        seed: &[f64; MAX_PHALANGES],
        budget: Budget,
    ) -> Option<FingerConfig> {
        let (free, m) = self.unknowns(mode);
        let free = &free[..m];
        let mut res = [0.0; MAX_PHALANGES];
        let mut x = *seed;
        let mut bufs = [
            Evaluated::empty(self.n, mode.set),
            Evaluated::empty(self.n, mode.set),
        ];
        // Trial points need only their residuals; the configuration returned is completed.
        let pose = self.residual_pose(mode);
        let done = |e: &mut Evaluated| {
            self.complete_angles(e, pose.lazy_from);
            e.cfg
        };
        let mut cur = 0;
        if !self.eval_into(c, mode, &x, &mut res, &mut bufs[0], pose) {
            return None;
        }
        if m == 0 {
            return Some(done(&mut bufs[0]));
        }
        let norm = |r: &[f64; MAX_PHALANGES]| free.iter().map(|&j| r[j] * r[j]).sum::<f64>();
        let mut f0 = norm(&res);
        let mut r1 = [0.0; MAX_PHALANGES];
        let mut jac = [[0.0; MAX_PHALANGES]; MAX_PHALANGES];
        let mut dx = [0.0; MAX_PHALANGES];
        let mut give_up = GiveUp::new(budget);
        for it in 0..budget.iterations() {
            if bufs[cur].cfg.residual < 1e-13 {
                return Some(done(&mut bufs[cur]));
            }
            let other = 1 - cur;
            let [b0, b1] = &mut bufs;
            let pair = if cur == 0 { (&*b0, b1) } else { (&*b1, b0) };
            if !self.jacobian(c, (mode, pose), free, (&x, &res), &mut jac, pair) {
                return None;
            }
            for (i, &ji) in free.iter().enumerate() {
                dx[i] = -res[ji];
            }
            if !solve_linear(&mut jac, &mut dx, m) {
                break;
            }
            let step_max = dx[..m].iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let mut alpha = if step_max > 0.5 { 0.5 / step_max } else { 1.0 };
            let mut accepted = false;
            while alpha > 1e-6 {
                let mut xt = x;
                for (i, &ji) in free.iter().enumerate() {
                    xt[ji] = x[ji] + alpha * dx[i];
                }
                if self.eval_into(c, mode, &xt, &mut r1, &mut bufs[other], pose) {
                    let ft = norm(&r1);
                    if ft < f0 {
                        x = xt;
                        cur = other;
                        res = r1;
                        f0 = ft;
                        accepted = true;
                        break;
                    }
                }
                alpha *= 0.5;
            }
            if !accepted {
                break;
            }
            if give_up.now(it, f0, &x, free) {
                break;
            }
        }
        (bufs[cur].cfg.residual < 1e-10).then(|| done(&mut bufs[cur]))
    }

    /// The numerical Jacobian of the free-joint residuals at `x` (with residuals `res`, the
    /// evaluation `base`), by forward differences (backward where a forward step leaves the
    /// valid range); false when neither side evaluates. `scratch` is overwritten. A column moves
    /// the joints from its unknown's on: the phalanges before it keep `base`'s pose (the same
    /// numbers a whole pose gives), unless one of them touches on a stop (its tangency residual
    /// is read from the pose, and an evaluation clears it).
    #[inline]
    fn jacobian(
        &self,
        c: Vec2,
        (mode, pose): (Mode, Pose),
        free: &[usize],
        (x, res): (&[f64; MAX_PHALANGES], &[f64; MAX_PHALANGES]),
        jac: &mut [[f64; MAX_PHALANGES]; MAX_PHALANGES],
        (base, scratch): (&Evaluated, &mut Evaluated),
    ) -> bool {
        let delta = 1e-7;
        let mut r1 = [0.0; MAX_PHALANGES];
        let touch_stopped = (0..self.n).find(|&k| {
            mode.set.contains(k) && stop_angle(&mode.stops, k, &self.joints[k]).is_some()
        });
        for (q, &jq) in free.iter().enumerate() {
            let start = match touch_stopped {
                Some(k) if k < jq => 0,
                _ => jq,
            };
            scratch.keep_pose_before(base, start);
            let pose = Pose { start, ..pose };
            let mut xp = *x;
            xp[jq] += delta;
            let sgn = if self.eval_into(c, mode, &xp, &mut r1, scratch, pose) {
                1.0
            } else {
                xp[jq] = x[jq] - delta;
                if !self.eval_into(c, mode, &xp, &mut r1, scratch, pose) {
                    return false;
                }
                -1.0
            };
            for (i, &ji) in free.iter().enumerate() {
                jac[i][q] = sgn * (r1[ji] - res[ji]) / delta;
            }
        }
        true
    }

    /// All solutions of contact set `set` found without a starting guess: a scan plus Brent for
    /// one free joint, Newton from a grid of seeds for more.
    fn cold_solutions(&self, c: Vec2, mode: Mode, grid: SeedGrid, out: &mut Vec<FingerConfig>) {
        let free: Vec<usize> = (0..self.n).filter(|&j| mode.unknown(j)).collect();
        match free.len() {
            0 => {
                let mut res = [0.0; MAX_PHALANGES];
                let zeros = [0.0; MAX_PHALANGES];
                if let Some(cfg) = self.eval(c, mode, &zeros, &mut res) {
                    out.push(cfg);
                }
            }
            1 => self.scan_one_free(c, mode, free[0], grid, out),
            _ => self.seed_grid(c, mode, &free, grid, out),
        }
    }

    /// One free joint `k`: scan its angle, bracket the sign changes of its torque residual
    /// (including those between a valid sample and the edge of the valid range, where a touching
    /// phalanx stops reaching the object), then refine each by Brent.
    fn scan_one_free(
        &self,
        c: Vec2,
        mode: Mode,
        k: usize,
        grid: SeedGrid,
        out: &mut Vec<FingerConfig>,
    ) {
        // The whole turn's sample grid (144 samples, 2.45° apart, their sin and cos from a table
        // for the proximal joint), of which only the part meeting the joint's range is evaluated
        // ([`Self::scan_span`]), whatever the mode's stops.
        let turn = std::f64::consts::PI * 0.98;
        let (lo, hi) = (-turn, turn);
        let steps = grid.scan_samples;
        let mut r2 = [0.0; MAX_PHALANGES];
        let mut th2 = [0.0; MAX_PHALANGES];
        // One scratch configuration for every sample (the mode is fixed, so each evaluation
        // writes what it reads).
        let mut scratch = Evaluated::empty(self.n, mode.set);
        let pose = self.residual_pose(mode);
        // The residual at θ_k = x (`None` where the pose is impossible) and the reach margin.
        let mut resid = |x: f64, trig0: Option<(f64, f64)>| -> (Option<f64>, f64) {
            th2[k] = x;
            let pose = Pose { trig0, ..pose };
            let valid = self.eval_into(c, mode, &th2, &mut r2, &mut scratch, pose);
            (valid.then_some(r2[k]), scratch.reach)
        };
        // The proximal joint's samples over the whole turn: their sin and cos from a table.
        let table = (k == 0 && steps == FULL_TURN_SAMPLES).then(full_turn_trig);
        let trig = |i: usize| table.map(|t| t[i]);
        let at = |i: usize| lo + (hi - lo) * i as f64 / steps as f64;
        let (first, last) = self.scan_span(k, grid, at, steps);
        let mut brackets: Vec<(f64, f64, f64, f64)> = Vec::new();
        // Each sample: (θ, residual, reach margin).
        let (f0, m0) = resid(at(first), trig(first));
        let mut prev = (at(first), f0, m0);
        for i in first + 1..=last {
            let (f, m) = resid(at(i), trig(i));
            let cur = (at(i), f, m);
            let mut edge = |good, bad| valid_edge(&mut |x| resid(x, None), good, bad);
            match (prev.1, cur.1) {
                (Some(fa), Some(fb)) => brackets.push((prev.0, cur.0, fa, fb)),
                (Some(fa), None) => {
                    let (e, fe) = edge((prev.0, fa, prev.2), (cur.0, cur.2));
                    brackets.push((prev.0, e, fa, fe));
                }
                (None, Some(fb)) => {
                    let (e, fe) = edge((cur.0, fb, cur.2), (prev.0, prev.2));
                    brackets.push((e, cur.0, fe, fb));
                }
                (None, None) => {}
            }
            prev = cur;
        }
        let mut theta = [0.0; MAX_PHALANGES];
        for (a, b, fa, fb) in brackets {
            if fa.signum() == fb.signum() {
                continue;
            }
            let Some(root) = brent(|x| resid(x, None).0, a, b, fa, fb, 1e-15) else {
                continue;
            };
            theta[k] = root;
            if let Some(cfg) = self.solve_mode(c, mode, &theta) {
                out.push(cfg);
            }
        }
    }

    /// The samples `first..=last` of the one-joint scan of joint `k` (sample `i` at `at(i)`, `i`
    /// = 0..=`steps`, increasing) whose intervals meet the joint's range between its stops: the
    /// cold search drops a root past a stop of a free joint ([`Self::cold_candidates`]; that
    /// stopped mode is searched as such), so an interval wholly past a stop, by more than
    /// [`SCAN_PAST_STOP_RAD`], is not scanned. The samples scanned are the very ones of the
    /// whole scan, so are the brackets and roots within the range. The dense reference, which
    /// settles such roots (`grid.resettle`), scans every sample.
    fn scan_span(
        &self,
        k: usize,
        grid: SeedGrid,
        at: impl Fn(usize) -> f64,
        steps: usize,
    ) -> (usize, usize) {
        if grid.resettle {
            return (0, steps);
        }
        let joint = &self.joints[k];
        let (min, max) = (
            joint.min_rad - SCAN_PAST_STOP_RAD,
            joint.max_rad + SCAN_PAST_STOP_RAD,
        );
        // The last sample below the range and the first above it: from the linear estimate of
        // the index, stepped to the exact one (`at` increases).
        let (lo, hi) = (at(0), at(steps));
        let guess =
            |v: f64| (((v - lo) / (hi - lo)) * steps as f64).clamp(0.0, steps as f64) as usize;
        let mut first = guess(min);
        while first < steps && at(first + 1) < min {
            first += 1;
        }
        while first > 0 && at(first) >= min {
            first -= 1;
        }
        let mut last = guess(max).max(first);
        while last > first && at(last - 1) > max {
            last -= 1;
        }
        while last < steps && at(last) <= max {
            last += 1;
        }
        (first, last)
    }

    /// Several free joints: Newton from a grid of seeds over their angles, duplicates dropped.
    fn seed_grid(
        &self,
        c: Vec2,
        mode: Mode,
        free: &[usize],
        grid: SeedGrid,
        out: &mut Vec<FingerConfig>,
    ) {
        let set = mode.set;
        let m = free.len();
        // At least three starts per free joint: two over the whole turn lie ±81° from the
        // middle and miss the roots between (fingers of four and five phalanges).
        let per = ((grid.starts as f64).powf(1.0 / m as f64).floor() as usize).clamp(3, 16);
        let total = per.pow(m as u32);
        let turn = std::f64::consts::PI * 0.9;
        let mut theta = [0.0; MAX_PHALANGES];
        for idx in 0..total {
            let mut rem = idx;
            for &k in free {
                let i = rem % per;
                rem /= per;
                theta[k] = -turn + 2.0 * turn * (i as f64 + 0.5) / per as f64;
            }
            let Some(cfg) = self.solve_mode_within(c, mode, &theta, grid.budget) else {
                continue;
            };
            let dup = out.iter().any(|o| {
                o.set == set
                    && o.stops == mode.stops
                    && (0..self.n).all(|j| (o.theta[j] - cfg.theta[j]).abs() < 1e-7)
            });
            if !dup {
                // The root as every start that reaches it would give it: solved again from its
                // rounded angles ([`SEED_GRID_ROUNDING_RAD`]).
                let mut x = [0.0; MAX_PHALANGES];
                for &k in free {
                    x[k] = (cfg.theta[k] / SEED_GRID_ROUNDING_RAD).round() * SEED_GRID_ROUNDING_RAD;
                }
                out.push(self.solve_mode(c, mode, &x).unwrap_or(cfg));
            }
        }
    }

    /// The least relative margin of the feasibility conditions: F_j > 0 (Eq. 7) and 0 < p_j < l_j
    /// (Eq. 8) for touching phalanges, ε_j > 0 (Eq. 10) for free ones, the centre-line
    /// fingertip above y = 0 (Eq. 15) and so every joint beyond the palm's (the finger's centre
    /// line never passes into the palm: Eq. 15 for the two-phalanx finger, whose only other
    /// joint a grasp keeps above it; a longer finger folded back over a small object would
    /// otherwise hold it with a joint inside the palm), and the stops (the rig's rule too): a joint off its stops
    /// lies between them, a joint on a stop is pushed onto it (λ ≥ 0 at the lower stop, ≤ 0 at
    /// the upper). Positive means feasible.
    pub fn margin(&self, cfg: &FingerConfig) -> f64 {
        let mut m = (1..=self.n)
            .map(|j| cfg.joints[j].y)
            .fold(f64::INFINITY, f64::min)
            / self.total_length;
        for j in 0..self.n {
            if cfg.tip && j + 1 == self.n {
                // The object in the corner's normal cone: beyond the tip and above the face.
                let d = cfg.tip_normal;
                let (e, nrm) = (cfg.dir(j), cfg.normal(j));
                m = m
                    .min(cfg.force[j] / self.force_scale)
                    .min(d.dot(&e))
                    .min(d.dot(&nrm));
            } else if cfg.set.contains(j) {
                m = m
                    .min(cfg.force[j] / self.force_scale)
                    .min(cfg.p[j] / self.lengths[j])
                    .min((self.lengths[j] - cfg.p[j]) / self.lengths[j]);
            } else {
                m = m.min(cfg.gap[j] / self.total_length);
            }
            let joint = &self.joints[j];
            m = m.min(if cfg.stops.at_min.contains(j) {
                cfg.stop_torque[j] / self.ta
            } else if cfg.stops.at_max.contains(j) {
                -cfg.stop_torque[j] / self.ta
            } else {
                let pi = std::f64::consts::PI;
                ((cfg.theta[j] - joint.min_rad) / pi).min((joint.max_rad - cfg.theta[j]) / pi)
            });
        }
        m
    }

    fn feasible(&self, cfg: &FingerConfig) -> bool {
        feasible_with(cfg, self.margin(cfg))
    }

    /// The unknowns of `mode` taken from a solved configuration: the angles, and for touching
    /// phalanges on a stop their scaled force.
    fn seed(&self, cfg: &FingerConfig, mode: Mode) -> [f64; MAX_PHALANGES] {
        let mut x = cfg.theta;
        for (j, xj) in x.iter_mut().enumerate().take(self.n) {
            if mode.set.contains(j) && stop_angle(&mode.stops, j, &self.joints[j]).is_some() {
                *xj = cfg.force[j].max(0.0) / self.force_scale;
            }
        }
        x
    }

    /// The stops as an active set: a joint past a stop is put on it, a joint whose stop would
    /// have to pull is released, and the mode is solved again from the current state, until
    /// nothing changes. `None` when a corrected mode has no solution.
    fn settle_stops(&self, c: Vec2, mut cfg: FingerConfig) -> Option<FingerConfig> {
        for _ in 0..=2 * self.n {
            let stops = self.stops_wanted(&cfg);
            if stops == cfg.stops {
                return Some(cfg);
            }
            let mode = Mode {
                stops,
                ..Mode::of(&cfg)
            };
            cfg = self.solve_mode(c, mode, &self.seed(&cfg, mode))?;
        }
        None
    }

    /// The joints `cfg` should have on stops: its own, less those whose stop would have to pull,
    /// plus those past a stop.
    fn stops_wanted(&self, cfg: &FingerConfig) -> Stops {
        let tol = FEASIBILITY_TOL;
        let mut stops = cfg.stops;
        for j in 0..self.n {
            let joint = &self.joints[j];
            let bit = 1u32 << j;
            if stops.at_min.contains(j) {
                if cfg.stop_torque[j] < -tol * self.ta {
                    stops.at_min.0 &= !bit;
                }
            } else if stops.at_max.contains(j) {
                if cfg.stop_torque[j] > tol * self.ta {
                    stops.at_max.0 &= !bit;
                }
            } else if cfg.theta[j] < joint.min_rad {
                stops.at_min.0 |= bit;
            } else if cfg.theta[j] > joint.max_rad {
                stops.at_max.0 |= bit;
            }
        }
        stops
    }

    /// Every contact set that can be an equilibrium. For the paper's finger (no springs, constant
    /// tension) those in which the distal phalanx touches: R_N T_a is otherwise unbalanced (but
    /// by the upper stop of a fully curled distal joint, which no grasp reaches). With springs or
    /// a cable that can go slack, every set, the empty one included.
    fn contact_sets(&self) -> impl Iterator<Item = ContactSet> {
        let n = self.n;
        let distal = 1u32 << (n - 1);
        let (fixed, count) = if self.idealised {
            (distal, distal)
        } else {
            (0, 1u32 << n)
        };
        (0..count).rev().map(move |rest| ContactSet(fixed | rest))
    }

    /// The modes to try for contact set `set` with the joints `stops` on their stops: the flat
    /// faces, and, where the tip corner can hold and the distal phalanx touches, its tip.
    fn modes(&self, set: ContactSet, stops: Stops) -> impl Iterator<Item = Mode> {
        let tip = self.corner && set.contains(self.n - 1);
        [false, true]
            .into_iter()
            .filter(move |&t| !t || tip)
            .map(move |tip| Mode { set, stops, tip })
    }

    /// How closed a configuration is, for [`Policy::MostClosed`]: Σ R_j θ_j for the paper's
    /// finger, −U / T_a with springs or an elastic cable (the lowest potential).
    fn closedness(&self, cfg: &FingerConfig) -> f64 {
        if self.idealised {
            cfg.closure(self.ratios())
        } else {
            -self.potential_j(cfg) / self.ta
        }
    }

    /// [`Self::solve_mode`] from `seed`, then its stops settled ([`Self::settle_stops`]).
    fn solve_settled(
        &self,
        c: Vec2,
        mode: Mode,
        seed: &[f64; MAX_PHALANGES],
    ) -> Option<FingerConfig> {
        self.solve_mode(c, mode, seed)
            .and_then(|cfg| self.settle_stops(c, cfg))
    }

    /// The finger's equilibrium on an object centred at `c` (right-finger frame).
    pub fn solve(
        &self,
        c: Vec2,
        hint: Option<&FingerConfig>,
        policy: Policy,
    ) -> Result<FingerConfig, NoFingerEquilibrium> {
        // The hint's own mode, solved first along a path; kept, so that the seeded search
        // below does not solve it again.
        let mut first: Option<(Mode, Option<FingerConfig>)> = None;
        if let (Policy::Continue, Some(h)) = (policy, hint) {
            let mode = Mode::of(h);
            let cfg = self.solve_settled(c, mode, &self.seed(h, mode));
            if let Some(cfg) = cfg.filter(|cfg| self.feasible(cfg)) {
                return Ok(cfg);
            }
            first = Some((mode, cfg));
        }
        // Along a path (Continue) a new contact set appears continuously from the previous
        // configuration, so the hint's angles seed every set. Without a path, or when the most
        // closed configuration is wanted and no seeded one is feasible, search cold.
        let mut choice = Choice::new(hint, policy);
        if let Some(h) = hint {
            for set in self.contact_sets() {
                for mode in self.modes(set, h.stops) {
                    let cfg = match first {
                        Some((m, cfg)) if m == mode => cfg,
                        _ => self.solve_settled(c, mode, &self.seed(h, mode)),
                    };
                    if let Some(cfg) = cfg {
                        choice.offer(self, cfg);
                    }
                }
            }
        }
        let cold = match (policy, hint) {
            (_, None) => true,
            (Policy::MostClosed, Some(_)) => choice.best.is_none(),
            (Policy::Continue, Some(_)) => false,
        };
        if cold {
            self.cold_candidates(c, SEED_GRID, &mut |cfg| choice.offer(self, cfg));
        }
        choice.result()
    }

    /// The cold search: every contact set's solutions found without a starting guess
    /// ([`Self::cold_solutions`]), their stops settled, given to `out` in order.
    fn cold_candidates(&self, c: Vec2, grid: SeedGrid, out: &mut impl FnMut(FingerConfig)) {
        let mut found = Vec::new();
        for set in self.contact_sets() {
            // The dense reference searches every set.
            if !grid.resettle && self.out_of_reach(c, set) {
                continue;
            }
            for stops in self.cold_stops(set) {
                for mode in self.modes(set, stops) {
                    self.cold_solutions(c, mode, grid, &mut found);
                }
            }
        }
        // A root whose stops should change on a free joint belongs to a stopped mode searched
        // as such (where its touching phalanges' stops, if any, settle): dropped unless
        // `grid.resettle`. A touching phalanx's stop is not a mode of the search, so a root whose
        // stops should change only there is settled.
        for cfg in found {
            let wanted = self.stops_wanted(&cfg);
            let changed =
                (wanted.at_min.0 ^ cfg.stops.at_min.0) | (wanted.at_max.0 ^ cfg.stops.at_max.0);
            let kept = match (changed, changed & !cfg.set.0) {
                (0, _) => Some(cfg),
                (_, 0) => self.settle_stops(c, cfg),
                _ if grid.resettle => self.settle_stops(c, cfg),
                _ => None,
            };
            if let Some(cfg) = kept {
                out(cfg);
            }
        }
    }

    /// Whether no pose with the joints between their stops lets every phalanx of `set` touch an
    /// object centred at `c`: a necessary condition of any feasible equilibrium of `set`'s
    /// modes. A touching phalanx j has |C − J_j| ≤ √(l_j² + (t + r)²) on its flat face (Eq. 3
    /// with 0 ≤ p_j ≤ l_j, Eq. 8), ≤ √(l_j² + t²) + r with its tip corner; J_1 is the palm's
    /// joint, J_2 lies on an arc of radius l_1 about it (θ_1 between its stops), and J_j at
    /// least that arc's distance from C less l_2 + … + l_{j−1}.
    fn out_of_reach(&self, c: Vec2, set: ContactSet) -> bool {
        let base = Vec2::new(self.b, 0.0);
        let d0 = c - base;
        let (l0, j0) = (self.lengths[0], &self.joints[0]);
        let tau = 2.0 * std::f64::consts::PI;
        let alpha = d0.y.atan2(d0.x);
        let on_arc = [alpha - tau, alpha, alpha + tau]
            .iter()
            .any(|&a| a >= j0.min_rad && a <= j0.max_rad);
        let end = |th: f64| (c - (base + Vec2::new(th.cos(), th.sin()) * l0)).norm();
        let to_arc = match on_arc {
            true => (d0.norm() - l0).abs(),
            false => end(j0.min_rad).min(end(j0.max_rad)),
        };
        let mut beyond = 0.0;
        (0..self.n).any(|j| {
            let nearest = match j {
                0 => d0.norm(),
                _ => to_arc - beyond,
            };
            if j > 0 {
                beyond += self.lengths[j];
            }
            let l = self.lengths[j];
            let reach = match self.corner && j + 1 == self.n {
                true => l.hypot(self.thickness) + (self.h - self.thickness),
                false => l.hypot(self.h),
            };
            set.contains(j) && nearest > reach * (1.0 + REACH_SLACK)
        })
    }

    /// The joints on stops the cold search tries for contact set `set`: none first, then every
    /// way to put up to [`COLD_STOPPED_JOINTS`] of the free joints on their lower or upper stop.
    /// An equilibrium held by a stop need not continue one past it, so the stopped modes are
    /// solved as such (each stop fixes an angle: fewer unknowns, a cheaper search), not only
    /// reached by settling a root found beyond a stop.
    fn cold_stops(&self, set: ContactSet) -> impl Iterator<Item = Stops> {
        let free: Vec<usize> = (0..self.n).filter(|&j| !set.contains(j)).collect();
        let count = 3usize.pow(free.len() as u32);
        (0..count).filter_map(move |mut a| {
            let mut stops = Stops::NONE;
            let mut on = 0;
            for &j in &free {
                let digit = a % 3;
                a /= 3;
                match digit {
                    1 => stops.at_min.0 |= 1 << j,
                    2 => stops.at_max.0 |= 1 << j,
                    _ => {}
                }
                on += (digit != 0) as usize;
            }
            (on <= COLD_STOPPED_JOINTS).then_some(stops)
        })
    }
}

/// A solved configuration with feasibility margin `margin` ([`FingerSolver::margin`]) is an
/// equilibrium the finger can be in: its residual converged, no margin violated.
fn feasible_with(cfg: &FingerConfig, margin: f64) -> bool {
    cfg.residual < 1e-9 && margin >= -FEASIBILITY_TOL
}

/// The best feasible candidate of a solve by its policy ([`FingerSolver::solve`]): the
/// candidates are offered in order, each one's margin computed once; the first of equal scores
/// stays.
struct Choice<'h> {
    hint: Option<&'h FingerConfig>,
    policy: Policy,
    best: Option<(f64, FingerConfig)>,
    best_margin: f64,
}

impl<'h> Choice<'h> {
    fn new(hint: Option<&'h FingerConfig>, policy: Policy) -> Self {
        Choice {
            hint,
            policy,
            best: None,
            best_margin: f64::NEG_INFINITY,
        }
    }

    /// Weigh `cfg`: kept when feasible ([`FingerSolver::feasible`]) and better by the policy:
    /// nearest the hint along a path, the most closed otherwise.
    fn offer(&mut self, solver: &FingerSolver, cfg: FingerConfig) {
        let margin = solver.margin(&cfg);
        self.best_margin = self.best_margin.max(margin);
        if !feasible_with(&cfg, margin) {
            return;
        }
        let score = match (self.policy, self.hint) {
            (Policy::Continue, Some(h)) => -(0..solver.n)
                .map(|j| (cfg.theta[j] - h.theta[j]).abs())
                .sum::<f64>(),
            _ => solver.closedness(&cfg),
        };
        if self.best.as_ref().is_none_or(|(s, _)| score > *s) {
            self.best = Some((score, cfg));
        }
    }

    fn result(self) -> Result<FingerConfig, NoFingerEquilibrium> {
        self.best
            .map(|(_, c)| c)
            .ok_or(NoFingerEquilibrium::NoFeasibleContactSet {
                best_margin: self.best_margin,
            })
    }
}

/// Samples of the one-joint scan over the whole turn (±0.98π), 2.45° apart.
const FULL_TURN_SAMPLES: usize = 144;

/// sin and cos of the whole-turn scan's sample angles θ_i = −0.98π + 1.96π i / 144, i = 0..=144,
/// computed as the scan computes the angles: its proximal joint's samples look them up instead of
/// calling `sin_cos` on every one (bit for bit the same values).
fn full_turn_trig() -> &'static [(f64, f64)] {
    static TABLE: std::sync::OnceLock<Vec<(f64, f64)>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let turn = std::f64::consts::PI * 0.98;
        let (lo, hi, steps) = (-turn, turn, FULL_TURN_SAMPLES);
        (0..=steps)
            .map(|i| (lo + (hi - lo) * i as f64 / steps as f64).sin_cos())
            .collect()
    })
}

/// The edge of the valid range between `good` = (θ, residual, reach margin), valid, and `bad` =
/// (θ, reach margin), invalid: the last valid angle before it, within [`EDGE_TOL_RAD`], and the
/// residual there. The edge is a root of the reach margin ([`Evaluated::reach`], smooth near
/// it), found by secant steps on the last two points, kept within the bracket and bisecting
/// wherever a step leaves it or two steps did not halve it; an end whose margin is rounding
/// ([`EDGE_MARGIN_NOISE`]) is left by nudges that double. `eval` gives the residual (`None`
/// where the pose is impossible) and the margin at an angle; validity, not the margin's sign,
/// decides each side. About six evaluations where 48 bisections took 49.
fn valid_edge(
    eval: &mut impl FnMut(f64) -> (Option<f64>, f64),
    (good, f_good, m_good): (f64, f64, f64),
    (bad, m_bad): (f64, f64),
) -> (f64, f64) {
    let (mut g, mut fg, mut mg) = (good, f_good, m_good);
    let (mut b, mut mb) = (bad, m_bad);
    // Close enough: the bisection this replaces stopped within 1.5e-16 rad.
    let close = |g: f64, b: f64| (b - g).abs() <= EDGE_TOL_RAD * g.abs().max(1.0);
    // The last two points evaluated (for the secant), the widths of the last two steps, and the
    // nudge off an end that lies within the margin's rounding of the edge.
    let mut last = [(g, mg), (b, mb)];
    let mut widths = [f64::INFINITY; 2];
    let mut nudge = EDGE_TOL_RAD * g.abs().max(1.0);
    for step in 0..200 {
        if close(g, b) {
            break;
        }
        let mid = 0.5 * (g + b);
        let width = (b - g).abs();
        let toward_bad = (b - g).signum();
        let inside = |x: f64| (x - g) * (x - b) < 0.0;
        let x = if mg.abs() <= EDGE_MARGIN_NOISE || mb.abs() <= EDGE_MARGIN_NOISE {
            // An end within rounding of the edge: step off it by a nudge that doubles, until
            // the other side is reached; then bisect the few ulps between.
            let from = match mb.abs() <= EDGE_MARGIN_NOISE {
                true => b - toward_bad * nudge,
                false => g + toward_bad * nudge,
            };
            nudge *= 2.0;
            if inside(from) {
                from
            } else {
                mid
            }
        } else {
            let [(x1, m1), (x2, m2)] = last;
            let secant = x2 - m2 * (x2 - x1) / (m2 - m1);
            match inside(secant) && width < 0.5 * widths[step % 2] {
                true => secant,
                false => mid,
            }
        };
        widths[step % 2] = width;
        let (f, m) = eval(x);
        last = [last[1], (x, m)];
        match f {
            Some(f) => (g, fg, mg) = (x, f, m),
            None => (b, mb) = (x, m),
        }
    }
    (g, fg)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_phalanx(radius_m: f64) -> (FingerSolver, Hand) {
        let hand = Hand::new(0.03, 0.0085, 22.0, vec![0.16], vec![0.01]);
        (FingerSolver::new(&hand, radius_m), hand)
    }

    #[test]
    fn a_touching_phalanx_is_tangent_to_the_object_eq_3() {
        let (solver, hand) = one_phalanx(0.04);
        let c = Vec2::new(0.02, 0.09);
        let cfg = solver.solve(c, None, Policy::MostClosed).unwrap();
        assert!(cfg.set.contains(0));
        // C = J + p e + (t + r) n: the centre is r + t from the phalanx's centre line, at p.
        let d = c - cfg.joints[0];
        assert!((d.dot(&cfg.dir(0)) - cfg.p[0]).abs() < 1e-12);
        assert!((d.dot(&cfg.normal(0)) - (hand.thickness_m + 0.04)).abs() < 1e-12);
        // The contact point on the surface is the object radius from its centre.
        let contact = cfg.contact_point(0, hand.thickness_m);
        assert!(((c - contact).norm() - 0.04).abs() < 1e-12);
    }

    #[test]
    fn one_phalanx_balances_the_cable_torque_eq_6() {
        let (solver, hand) = one_phalanx(0.04);
        let cfg = solver
            .solve(Vec2::new(0.0, 0.09), None, Policy::MostClosed)
            .unwrap();
        // T_a R_1 = F_1 p_1: the contact force's moment about the joint is the cable's torque.
        let ta = hand.actuation_torque_nm();
        assert!((cfg.force[0] * cfg.p[0] - ta).abs() < 1e-12 * ta);
        assert_eq!(cfg.residual, 0.0);
    }

    #[test]
    fn a_free_phalanx_gap_is_its_distance_to_the_object_minus_r_plus_t() {
        let hand = Hand::new(0.03, 0.0085, 22.0, vec![0.08, 0.08], vec![0.01, 0.005]);
        let solver = FingerSolver::new(&hand, 0.065);
        let c = Vec2::new(0.0, 0.12);
        let cfg = solver.solve(c, None, Policy::MostClosed).unwrap();
        for j in (0..2).filter(|&j| !cfg.set.contains(j)) {
            let d = c - cfg.joints[j];
            let expected = d.dot(&cfg.normal(j)) - (hand.thickness_m + 0.065);
            assert!((cfg.gap[j] - expected).abs() < 1e-12);
            assert!(cfg.gap[j] > 0.0);
        }
    }

    /// Every mode of `hand`'s finger (contact sets, the tip corner, the first joint on its lower
    /// stop or not) at a grid of object positions and unknowns: what `f` checks of each.
    fn every_evaluation(
        hand: &Hand,
        mut f: impl FnMut(&FingerSolver, Vec2, Mode, [f64; MAX_PHALANGES]),
    ) {
        let solver = FingerSolver::new(hand, 0.03);
        let n = hand.phalanges();
        for set in 0..(1u32 << n) {
            for (tip, at_min) in [(false, 0), (true, 0), (false, 1), (true, 1)] {
                let mode = Mode {
                    set: ContactSet(set),
                    stops: Stops {
                        at_min: ContactSet(at_min),
                        at_max: ContactSet(0),
                    },
                    tip,
                };
                for (cx, cy) in [(0.0, 0.07), (0.01, 0.09), (-0.02, 0.11), (0.03, 0.05)] {
                    for a in [0.1, 0.4, 0.9] {
                        let mut x = [0.0; MAX_PHALANGES];
                        for (j, xj) in x.iter_mut().enumerate().take(n) {
                            *xj = a * (j as f64 + 1.0);
                        }
                        f(&solver, Vec2::new(cx, cy), mode, x);
                    }
                }
            }
        }
    }

    fn hands() -> Vec<Hand> {
        let mut out = Vec::new();
        for (lengths, radii) in [
            (vec![0.08, 0.08], vec![0.01, 0.005]),
            (vec![0.053, 0.053, 0.054], vec![0.01, 0.007, 0.004]),
        ] {
            for corner in [false, true] {
                let mut hand = Hand::new(0.03, 0.0085, 22.0, lengths.clone(), radii.clone());
                hand.fingertip_corner = corner;
                out.push(hand);
            }
        }
        out
    }

    #[test]
    fn a_residual_only_pose_completed_is_the_full_pose_bit_for_bit() {
        let mut checked = 0;
        for hand in hands() {
            every_evaluation(&hand, |solver, c, mode, x| {
                let (mut full, mut lazy) = (
                    Evaluated::empty(solver.n, mode.set),
                    Evaluated::empty(solver.n, mode.set),
                );
                let (mut r_full, mut r_lazy) = ([0.0; MAX_PHALANGES], [0.0; MAX_PHALANGES]);
                let pose = solver.residual_pose(mode);
                let ok_full = solver.eval_into(c, mode, &x, &mut r_full, &mut full, Pose::FULL);
                let ok_lazy = solver.eval_into(c, mode, &x, &mut r_lazy, &mut lazy, pose);
                assert_eq!(ok_full, ok_lazy, "{mode:?} at {c:?}");
                if !ok_full {
                    return;
                }
                assert_eq!(
                    r_full.map(f64::to_bits),
                    r_lazy.map(f64::to_bits),
                    "{mode:?} at {c:?}"
                );
                solver.complete_angles(&mut lazy, pose.lazy_from);
                assert!(lazy.cfg.is_the_same(&full.cfg), "{mode:?} at {c:?}");
                checked += 1;
            });
        }
        assert!(checked > 100, "only {checked} evaluations were possible");
    }

    #[test]
    fn a_jacobian_column_from_its_joint_on_gives_the_full_residuals() {
        let mut checked = 0;
        for hand in hands() {
            every_evaluation(&hand, |solver, c, mode, x| {
                let pose = solver.residual_pose(mode);
                let mut base = Evaluated::empty(solver.n, mode.set);
                let mut res = [0.0; MAX_PHALANGES];
                if !solver.eval_into(c, mode, &x, &mut res, &mut base, pose) {
                    return;
                }
                let (free, m) = solver.unknowns(mode);
                let free = &free[..m];
                let mut jac = [[0.0; MAX_PHALANGES]; MAX_PHALANGES];
                let mut scratch = Evaluated::empty(solver.n, mode.set);
                if !solver.jacobian(
                    c,
                    (mode, pose),
                    free,
                    (&x, &res),
                    &mut jac,
                    (&base, &mut scratch),
                ) {
                    return;
                }
                // The same columns from whole poses.
                for (q, &jq) in free.iter().enumerate() {
                    let mut xp = x;
                    let mut r1 = [0.0; MAX_PHALANGES];
                    let mut whole = Evaluated::empty(solver.n, mode.set);
                    xp[jq] += 1e-7;
                    let sgn = if solver.eval_into(c, mode, &xp, &mut r1, &mut whole, pose) {
                        1.0
                    } else {
                        xp[jq] = x[jq] - 1e-7;
                        assert!(solver.eval_into(c, mode, &xp, &mut r1, &mut whole, pose));
                        -1.0
                    };
                    for (i, &ji) in free.iter().enumerate() {
                        let expected = sgn * (r1[ji] - res[ji]) / 1e-7;
                        assert_eq!(
                            jac[i][q].to_bits(),
                            expected.to_bits(),
                            "{mode:?} at {c:?}, column {q}"
                        );
                    }
                    checked += 1;
                }
            });
        }
        assert!(checked > 100, "only {checked} columns were checked");
    }
}

#[cfg(test)]
mod cold_search_tests {
    use super::*;

    /// The cold search with `grid`: the most closed feasible equilibrium at `c`.
    fn cold(solver: &FingerSolver, c: Vec2, grid: SeedGrid) -> Option<FingerConfig> {
        let mut choice = Choice::new(None, Policy::MostClosed);
        solver.cold_candidates(c, grid, &mut |cfg| choice.offer(solver, cfg));
        choice.result().ok()
    }

    /// The cold search (an 8 × 8 grid over nearly the whole turn whatever the stops, its starts
    /// given up when they stall or leave the turn, the stopped modes searched as such, the scans
    /// evaluated within the stops, the sets out of reach skipped) finds the equilibrium that a dense search finds: 256 starts over nearly the whole
    /// turn, each given the full 60 Newton steps, one-joint scans of 4 × 144 samples over it, no
    /// set skipped. Three-phalanx fingers of the ratio family (R_2 = 0.25 ... 1, R_3 = 0.08 ...
    /// 0.83), with and without return springs, with a 40° lower stop of the distal joint (a
    /// touching phalanx held by its stop), with the fingertip corner (with and without springs),
    /// objects of 20-90 mm, on and off the axis.
    #[test]
    fn the_cold_search_finds_what_a_dense_search_finds() {
        let reference = SeedGrid {
            starts: 256,
            budget: Budget::Seeded,
            resettle: true,
            scan_samples: 4 * FULL_TURN_SAMPLES,
        };
        let (mut cases, mut found, mut differ) = (0, 0, Vec::new());
        let l = 0.16 / 3.0;
        for (r2, r3) in [
            (2.5, 0.83),
            (5.0, 3.33),
            (6.67, 3.33),
            (7.5, 5.0),
            (10.0, 2.5),
            (2.5, 3.33),
        ] {
            for (springs, distal_stop, corner) in [
                (false, false, false),
                (true, false, false),
                (false, true, false),
                (false, false, true),
                (true, false, true),
            ] {
                let radii = vec![0.01, r2 * 1e-3, r3 * 1e-3];
                let mut hand = Hand::new(0.03, 0.0085, 22.0, vec![l; 3], radii);
                hand.fingertip_corner = corner;
                if distal_stop {
                    hand.joints[2].min_rad = 40f64.to_radians();
                }
                if springs {
                    for j in hand.joints.iter_mut() {
                        j.stiffness_nm_per_rad = 0.01;
                    }
                }
                for radius in [0.02, 0.065, 0.09] {
                    let solver = FingerSolver::new(&hand, radius);
                    for k in 0..6 {
                        let c =
                            Vec2::new(0.004 * (k % 2) as f64, radius + 0.0085 + 0.015 * k as f64);
                        let a = cold(&solver, c, SEED_GRID);
                        let b = cold(&solver, c, reference);
                        cases += 1;
                        found += b.is_some() as usize;
                        let same = match (&a, &b) {
                            (Some(a), Some(b)) => {
                                (0..3).all(|j| (a.theta[j] - b.theta[j]).abs() < 1e-9)
                            }
                            (None, None) => true,
                            _ => false,
                        };
                        if !same {
                            differ.push(format!(
                                "R = 1, {r2}, {r3} mm, springs {springs}, distal stop {distal_stop}, corner {corner}, r {radius} m, C {c:?}: {:?} against {:?}",
                                a.map(|a| a.theta),
                                b.map(|b| b.theta)
                            ));
                        }
                    }
                }
            }
        }
        assert!(
            found > cases / 4,
            "{found} of {cases} cases have an equilibrium"
        );
        assert!(
            differ.is_empty(),
            "{} of {cases} differ:\n{}",
            differ.len(),
            differ.join("\n")
        );
    }
}
