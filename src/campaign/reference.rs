//! An independent static reference for the campaign of random hands: the paper's grasp model
//! (idealised fingers: no springs, constant tension, no stops), derived here and searched by
//! brute force, sharing no code with the production static model (`crate::statics`).
//!
//! # The equations (right finger; the left finger is its mirror, Eq. 4)
//!
//! Joint J_1 = (B, 0), J_{k+1} = J_k + l_k e_k, e_k = (cos φ_k, sin φ_k), n_k = (−sin φ_k,
//! cos φ_k), φ_k = θ_1 + … + θ_k. The object centre C and ρ = r + t.
//!
//! - Contact (Eq. 3 with ε = 0): C = J_k + p_k e_k + ρ n_k. Gap of a free phalanx (Eq. 10):
//!   ε_k = (C − J_k)·n_k − ρ, the signed distance from the phalanx's infinite line less ρ.
//! - Equilibrium: the finger makes V = −F_a Σ r_j θ_j stationary subject to g_k = ε_k ≥ 0. With
//!   ∂g_k/∂θ_i = −(C − J_i)·e_k (rotating joint i turns the distal chain about J_i), the KKT
//!   condition −F_a r_i = Σ_k F_k ∂g_k/∂θ_i is Eq. 6: F_a r_i = Σ_{touching k ≥ i} F_k (C − J_i)·e_k,
//!   the multipliers F_k ≥ 0 being the contact forces (Eq. 7). The same follows from the joint
//!   torques: phalanx k is pressed along −n_k at its contact, so the object is pushed along +n_k,
//!   and F_c = Σ F_k n_k (Eq. 11) = −∇_C V.
//! - Subtracting Eq. 6 at joint i + 1 from Eq. 6 at joint i, with G_{i+1} = Σ_{k>i} F_k e_k:
//!   a touching phalanx i has F_i p_i = F_a (r_i − r_{i+1}) − l_i e_i·G_{i+1}; a free one needs
//!   l_i e_i·G_{i+1} = F_a (r_i − r_{i+1}).
//!
//! # The search
//!
//! Everything above is invariant under a rotation of the whole finger about C, so a finger's
//! equilibrium shape, in a frame fixed to C with the distal phalanx along +x, is fixed by the
//! distal contact position p_N alone and by a discrete pattern: for each phalanx k < N whether
//! it touches (its line is the tangent to the circle of radius ρ through J_{k+1}, closed form) or
//! is free, and then which of the two solutions of l_k e_k·G = F_a (r_k − r_{k+1}) it takes. Built
//! from the tip inwards, each shape gives the proximal joint's distance D(p_N) from C. The finger
//! is in equilibrium at C exactly when D(p_N) = |C − (B, 0)|; the rotation that puts J_1 on
//! (B, 0) then fixes θ_1. So every (hand, radius) gets, once, a dense sampling of D over
//! p_N ∈ (0, l_N) for all 3^(N−1) patterns (with extra samples packed against the ends of each
//! pattern's domain); the equilibria at any C are the level crossings of those samples,
//! polished by bracketed root finding and then checked against Eqs. 7, 8, 10, 15 and the joint
//! range (−179°, 179°).
//!
//! A finger *continues* from one object position to a nearby one on the root of its own
//! pattern nearest its last distal contact, else on the equilibrium nearest in joint angles
//! (of the same contact set for derivatives; any feasible one otherwise, which is how contacts
//! are made and lost); a change of more than 0.25 rad in a joint is a snap, not a continuation.
//!
//! Grasps (Eqs. 13-17): the object on the axis, F_c,y(Y) scanned from the palm to the finger's
//! reach in steps of L/400 with the most-closed finger, its + to − sign changes bisected, and
//! K = dF_c/d(X, Y) by central differences with both fingers continuing their contact sets.
//! Hold curves (Eqs. 18-19): u in 0.05 mm steps; at each, the stable root of F_c·e_v = 0 reached
//! from the last v by moving the way F_c·e_v pushes with |F_c·e_v| falling (else a fold), or
//! the palm; F_h is the maximum, each top peak resampled twice at a twentieth of the step.
//!
//! Two consequences of the paper's conventions show on random hands. Eq. 15 checks only the
//! fingertip, so a finger wrapped past a full turn round a small object could grasp with a joint
//! inside the palm: every joint is held above the palm too, as in the static model
//! ([`ReferenceFinger::lowest_joint_y_m`]). And the gap of a free phalanx is taken to its
//! *infinite* line (Eq. 10), so a curve ends
//! ([`ReferenceEnd::FingerInfeasible`]) when a free phalanx lines up with the touching one
//! after it.

use crate::math::Vec2;
use crate::model::{Actuation, Hand};
use nalgebra::Matrix2;
use rayon::prelude::*;
use std::f64::consts::PI;

/// The largest number of phalanges the reference takes: its search enumerates 3^(N−1) contact
/// and branch patterns per finger.
pub const MAX_REFERENCE_PHALANGES: usize = 6;

/// Array bound for one finger's phalanges.
const MAX_N: usize = MAX_REFERENCE_PHALANGES;

/// Samples of p_N per pattern (Chebyshev-spaced, denser at both ends of the distal phalanx).
const SAMPLES: usize = 1200;

/// The joint range without stops (rad): ±179°.
const JOINT_LIMIT_RAD: f64 = 179.0 * PI / 180.0;

/// A finger's continuation may change no joint angle by more than this between two nearby
/// object positions (rad); a larger change is a snap, not a continuation.
const SNAP_RAD: f64 = 0.25;

/// The hold curve's displacement step (m): 0.05 mm, so every 20th sample is a 1 mm sample.
const HOLD_STEP_M: f64 = 0.05e-3;

/// Every `ONE_MM_SAMPLES`-th hold sample lies on the 1 mm grid counted from the grasp.
const ONE_MM_SAMPLES: usize = 20;

/// Why a hand cannot be checked by the reference.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReferenceError {
    /// A joint has a return spring; the reference models the paper's finger without springs.
    #[error("the static reference models no return springs")]
    Springs,
    /// The actuation is not the paper's constant cable tension.
    #[error("the static reference models constant cable tension only")]
    Actuation,
    /// The fingertip corner may hold the object; the reference ends a contact at the tip (Eq. 8).
    #[error("the static reference models no fingertip corner contact")]
    FingertipCorner,
    /// The number of phalanges is outside 1..=[`MAX_REFERENCE_PHALANGES`].
    #[error("the static reference takes 1 to {MAX_REFERENCE_PHALANGES} phalanges, not {0}")]
    Phalanges(usize),
    /// A length, pulley radius, tension or the object radius is not positive and finite, or the
    /// pulley radii do not match the phalanges.
    #[error("the static reference needs positive, finite dimensions, tension and radius")]
    Geometry,
}

/// What one non-distal phalanx does in an equilibrium pattern.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Link {
    /// It touches the object.
    Touch,
    /// It is free, on the solution φ_k = γ + acos(…) of l_k e_k·G = F_a (r_k − r_{k+1}).
    FreePlus,
    /// It is free, on the solution φ_k = γ − acos(…).
    FreeMinus,
}

/// One pattern: what each phalanx does (the distal one always touches), and D(p_N) sampled.
#[derive(Debug, Clone)]
struct Pattern {
    /// Per phalanx, proximal first; the last is always [`Link::Touch`].
    links: Vec<Link>,
    /// (p_N, D) sorted by p_N; D is NaN where the pattern has no shape.
    samples: Vec<(f64, f64)>,
}

/// A finger shape in the object's frame: C at the origin, the distal phalanx along +x.
#[derive(Debug, Clone, Copy)]
struct Shape {
    /// φ_k (rad).
    phi: [f64; MAX_N],
    /// J_1 … J_N and the centre-line fingertip (m).
    joint: [Vec2; MAX_N + 1],
    /// p_k: the contact position, or for a free phalanx the foot of C on its line (m).
    p: [f64; MAX_N],
    /// F_k (N), zero for a free phalanx.
    force: [f64; MAX_N],
    /// ε_k (m), zero for a touching phalanx.
    gap: [f64; MAX_N],
    /// G_1 = Σ F_k e_k (N).
    g: Vec2,
}

impl Default for Shape {
    fn default() -> Shape {
        Shape {
            phi: [0.0; MAX_N],
            joint: [Vec2::zeros(); MAX_N + 1],
            p: [0.0; MAX_N],
            force: [0.0; MAX_N],
            gap: [0.0; MAX_N],
            g: Vec2::zeros(),
        }
    }
}

/// One equilibrium of the right finger on the object, in the right finger's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceFinger {
    /// θ_j, relative joint angles, flexion positive, proximal first (rad).
    pub theta_rad: Vec<f64>,
    /// Whether phalanx j touches the object.
    pub touching: Vec<bool>,
    /// F_j, the contact forces (N); zero for a free phalanx (Eq. 9).
    pub contact_forces_n: Vec<f64>,
    /// p_j, the contact positions along the phalanges (m); for a free phalanx the foot of the
    /// object centre on its line.
    pub contact_positions_m: Vec<f64>,
    /// ε_j, the gaps of the free phalanges (m) (Eq. 10); zero for a touching phalanx.
    pub gaps_m: Vec<f64>,
    /// J_1 … J_N, the joints (m).
    pub joints_m: Vec<Vec2>,
    /// The centre-line fingertip (m) (Eq. 15: its y must be positive).
    pub tip_m: Vec2,
    /// The lowest y of the joints J_2 … J_N (m). Eq. 15 asks the tip to be above the proximal
    /// joints; a finger wrapped more than a full turn round a small object could otherwise hold
    /// it with a joint inside the palm, so every joint must be above them too.
    pub lowest_joint_y_m: f64,
    /// The force of this finger on the object, Σ F_j n_j (N) (Eq. 11).
    pub force_on_object_n: Vec2,
    /// Σ r_j θ_j (m): how far the finger is closed; larger is lower potential.
    pub closure_m: f64,
    /// Whether Eqs. 7, 8, 10 and 15 and the joint range hold.
    pub feasible: bool,
    /// The pattern this equilibrium belongs to.
    pattern: usize,
}

/// A stable grasp of the object on the symmetry axis (both fingers mirror images).
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceGrasp {
    /// The object centre (m).
    pub position_m: Vec2,
    /// Whether the object rests on the palm (Eqs. 16-17).
    pub on_palm: bool,
    /// K = dF_c/d(X, Y) (N/m), each finger following its contact set.
    pub stiffness: Matrix2<f64>,
    /// The right finger (the left finger is its mirror image).
    pub finger: ReferenceFinger,
}

/// Why a hold curve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReferenceEnd {
    /// No stable root of F_c·e_v = 0 continues the last one: a fold in v, or the object became
    /// unstable across the pull.
    Fold,
    /// A finger's distal contact reached the fingertip and nothing else holds it (Eq. 8).
    ContactAtTip,
    /// A finger's equilibrium of its contact set no longer exists (it folded) and no other
    /// continues it.
    AllContactLost,
    /// A finger's equilibrium of its contact set continues but violates Eq. 7, 8, 10 or 15, and
    /// no feasible equilibrium with another contact set replaces it nearby. Typically a free
    /// phalanx whose *infinite* line (Eq. 10) cuts the object while the next, touching phalanx
    /// passes through straight (θ_{k+1} = 0).
    FingerInfeasible,
    /// The displacement reached the travel limit, 2 (L + B) + r, with the object still held.
    TravelLimit,
}

impl ReferenceEnd {
    /// A short name: `fold`, `contact_at_tip`, `all_contact_lost`, `finger_infeasible`,
    /// `travel_limit`.
    pub fn name(&self) -> &'static str {
        match self {
            ReferenceEnd::Fold => "fold",
            ReferenceEnd::ContactAtTip => "contact_at_tip",
            ReferenceEnd::AllContactLost => "all_contact_lost",
            ReferenceEnd::FingerInfeasible => "finger_infeasible",
            ReferenceEnd::TravelLimit => "travel_limit",
        }
    }
}

/// One sample of a hold curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceSample {
    /// u, the imposed displacement from the grasp (m).
    pub u_m: f64,
    /// v, the free displacement across the pull (m).
    pub v_m: f64,
    /// F = −F_c·e_u, the disturbing force the fingers resist (N) (Eq. 19); on the palm its
    /// reaction is not counted.
    pub force_n: f64,
    /// Whether the object rests on the palm.
    pub on_palm: bool,
}

/// A hold curve (Eqs. 18-19): its maximum and where and why it ended.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceCurve {
    /// F_h, the refined maximum of F along the curve (N).
    pub f_h_n: f64,
    /// u at F_h (m).
    pub u_at_f_h_m: f64,
    /// The maximum of F over the 1 mm samples counted from the grasp (N), as Table 3 prints.
    pub f_h_sampled_n: f64,
    /// u of the last equilibrium on the curve (m).
    pub end_u_m: f64,
    /// Why the curve ended.
    pub end: ReferenceEnd,
    /// The curve at the 0.05 mm step.
    pub samples: Vec<ReferenceSample>,
}

/// Both fingers' states; the left finger in its own (mirrored) right-finger frame.
#[derive(Debug, Clone)]
struct HandState {
    right: ReferenceFinger,
    left: ReferenceFinger,
}

/// A finger that found no continuation at `at` (its own frame), from state `finger`.
#[derive(Debug, Clone)]
struct Lost {
    finger: Box<ReferenceFinger>,
    at: Vec2,
}

/// One equilibrium of a hold curve.
#[derive(Debug, Clone)]
struct HoldPoint {
    u: f64,
    v: f64,
    hand: HandState,
    on_palm: bool,
    /// dF_v/dv at this point (N/m), negative when stable across the pull.
    slope: f64,
    /// F = −F_c·e_u (N).
    force: f64,
}

/// The hand evaluated at one object position of a hold curve.
#[derive(Debug, Clone)]
struct Eval {
    v: f64,
    /// F_c·e_v (N).
    f_v: f64,
    /// F_c (N).
    force: Vec2,
    hand: HandState,
}

/// The frame of a pull: the object at origin + u e_u + v e_v.
#[derive(Debug, Clone, Copy)]
struct Pull {
    origin: Vec2,
    e_u: Vec2,
    e_v: Vec2,
}

impl Pull {
    fn at(&self, u: f64, v: f64) -> Vec2 {
        self.origin + u * self.e_u + v * self.e_v
    }

    /// The v at which the object touches the palm (Y = floor) at this u, and the side of it
    /// (sign of v − v_palm) on which the object is above the palm. None if v does not move Y.
    fn palm(&self, u: f64, floor_m: f64) -> Option<(f64, f64)> {
        if self.e_v.y.abs() < 1e-12 {
            return None;
        }
        let v = (floor_m - self.origin.y - u * self.e_u.y) / self.e_v.y;
        Some((v, self.e_v.y.signum()))
    }
}

/// An angle wrapped into (−π, π].
fn wrap(a: f64) -> f64 {
    let mut x = a % (2.0 * PI);
    if x > PI {
        x -= 2.0 * PI;
    } else if x <= -PI {
        x += 2.0 * PI;
    }
    x
}

/// A root of `f` on [a, b] with f(a) f(b) ≤ 0: the Illinois variant of regula falsi with a
/// bisection every fourth step, to |b − a| < `tol`. None if `f` fails inside.
fn bracketed_root<F>(
    mut f: F,
    mut a: f64,
    mut fa: f64,
    mut b: f64,
    mut fb: f64,
    tol: f64,
) -> Option<f64>
where
    F: FnMut(f64) -> Option<f64>,
{
    if fa == 0.0 {
        return Some(a);
    }
    if fb == 0.0 {
        return Some(b);
    }
    let mut side = 0;
    for i in 0..300 {
        if (b - a).abs() <= tol {
            break;
        }
        let mut x = (a * fb - b * fa) / (fb - fa);
        if i % 4 == 3 || !(x > a.min(b) && x < a.max(b)) {
            x = 0.5 * (a + b);
        }
        let fx = f(x)?;
        if fx == 0.0 {
            return Some(x);
        }
        if fx.signum() == fb.signum() {
            b = x;
            fb = fx;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = x;
            fa = fx;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    Some(if fa.abs() < fb.abs() { a } else { b })
}

/// The largest change of a joint angle between two finger states (rad).
fn theta_distance(a: &ReferenceFinger, b: &ReferenceFinger) -> f64 {
    a.theta_rad
        .iter()
        .zip(&b.theta_rad)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The independent static reference model of one hand holding one cylindrical object.
#[derive(Debug, Clone)]
pub struct ReferenceModel {
    /// N.
    n: usize,
    /// l_j (m).
    lengths_m: Vec<f64>,
    /// r_j (m).
    pulleys_m: Vec<f64>,
    /// F_a (N).
    tension_n: f64,
    /// B (m).
    half_palm_m: f64,
    /// r (m).
    radius_m: f64,
    /// ρ = r + t (m).
    rho_m: f64,
    /// Every pattern with its samples.
    patterns: Vec<Pattern>,
    /// The largest sampled D (m): no equilibrium exists with |C − J_1| beyond it.
    reach_m: f64,
}

impl ReferenceModel {
    /// The reference for `hand` holding a cylinder of radius `radius_m`. Errors for what the
    /// reference does not model: return springs, non-constant actuation, a fingertip corner.
    /// The hand's stops are ignored: the joints are free within (−179°, 179°).
    pub fn new(hand: &Hand, radius_m: f64) -> Result<ReferenceModel, ReferenceError> {
        if hand.has_springs() {
            return Err(ReferenceError::Springs);
        }
        if hand.actuation != Actuation::ConstantTension {
            return Err(ReferenceError::Actuation);
        }
        if hand.fingertip_corner {
            return Err(ReferenceError::FingertipCorner);
        }
        let n = hand.phalanx_lengths_m.len();
        if n == 0 || n > MAX_REFERENCE_PHALANGES {
            return Err(ReferenceError::Phalanges(n));
        }
        let positive = |x: f64| x.is_finite() && x > 0.0;
        let sizes_ok = hand.pulley_radii_m.len() == n
            && hand.phalanx_lengths_m.iter().all(|&l| positive(l))
            && hand.pulley_radii_m.iter().all(|&r| positive(r))
            && positive(hand.cable_tension_n)
            && positive(hand.thickness_m)
            && positive(radius_m)
            && hand.half_palm_width_m.is_finite()
            && hand.half_palm_width_m >= 0.0;
        if !sizes_ok {
            return Err(ReferenceError::Geometry);
        }
        let mut model = ReferenceModel {
            n,
            lengths_m: hand.phalanx_lengths_m.clone(),
            pulleys_m: hand.pulley_radii_m.clone(),
            tension_n: hand.cable_tension_n,
            half_palm_m: hand.half_palm_width_m,
            radius_m,
            rho_m: radius_m + hand.thickness_m,
            patterns: Vec::new(),
            reach_m: 0.0,
        };
        model.patterns = model
            .all_links()
            .into_iter()
            .map(|l| model.sampled(l))
            .collect();
        model.reach_m = model
            .patterns
            .iter()
            .flat_map(|p| p.samples.iter().map(|s| s.1))
            .filter(|d| d.is_finite())
            .fold(0.0, f64::max);
        Ok(model)
    }

    /// The object radius r (m).
    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }

    /// L = Σ l_j (m).
    fn finger_length_m(&self) -> f64 {
        self.lengths_m.iter().sum()
    }

    /// Every pattern of links: 3^(N−1), the distal phalanx touching in all.
    fn all_links(&self) -> Vec<Vec<Link>> {
        let mut out = vec![vec![Link::Touch]];
        for _ in 1..self.n {
            out = out
                .into_iter()
                .flat_map(|tail| {
                    [Link::Touch, Link::FreePlus, Link::FreeMinus].map(|first| {
                        let mut v = vec![first];
                        v.extend(&tail);
                        v
                    })
                })
                .collect();
        }
        out
    }

    /// The finger shape of pattern `links` with the distal contact at `p_m`, built from the tip
    /// inwards in the object's frame (C at the origin, φ_N = 0). None where it has none.
    fn shape(&self, links: &[Link], p_m: f64) -> Option<Shape> {
        let (n, rho, fa) = (self.n, self.rho_m, self.tension_n);
        let mut s = Shape::default();
        let last = n - 1;
        // The distal phalanx touches (it always does): C = J_N + p_N e_N + ρ n_N (Eq. 3).
        s.p[last] = p_m;
        s.joint[last] = Vec2::new(-p_m, -rho);
        s.joint[n] = s.joint[last] + Vec2::new(self.lengths_m[last], 0.0);
        // Eq. 6 at the distal joint: F_a r_N = F_N p_N (Eq. 26).
        s.force[last] = fa * self.pulleys_m[last] / p_m;
        let mut g = Vec2::new(s.force[last], 0.0);
        for k in (0..last).rev() {
            let next = s.joint[k + 1];
            let l = self.lengths_m[k];
            // F_a (r_k − r_{k+1}): Eq. 6 at joint k less Eq. 6 at joint k + 1.
            let torque = fa * (self.pulleys_m[k] - self.pulleys_m[k + 1]);
            let (phi, p_touch) = match links[k] {
                Link::Touch => {
                    // The tangent from J_{k+1} to the circle of radius ρ about C, with C on the
                    // contact side and the contact behind J_{k+1} (Eq. 3, ε_k = 0):
                    // C − J_{k+1} = R(φ_k) (−q, ρ), q = √(|C − J_{k+1}|² − ρ²), p_k = l_k − q.
                    let d = -next;
                    let q2 = d.norm_squared() - rho * rho;
                    if q2 < 0.0 {
                        return None;
                    }
                    let q = q2.sqrt();
                    if l - q <= 0.0 {
                        return None;
                    }
                    (d.y.atan2(d.x) - rho.atan2(-q), l - q)
                }
                Link::FreePlus | Link::FreeMinus => {
                    // Free: l_k e_k·G_{k+1} = F_a (r_k − r_{k+1}) (Eq. 6 with F_k = 0, Eq. 9).
                    let gn = g.norm();
                    let x = torque / (l * gn);
                    if gn == 0.0 || !(-1.0..=1.0).contains(&x) {
                        return None;
                    }
                    let sign = if links[k] == Link::FreePlus {
                        1.0
                    } else {
                        -1.0
                    };
                    (g.y.atan2(g.x) + sign * x.acos(), 0.0)
                }
            };
            let e = Vec2::new(phi.cos(), phi.sin());
            let normal = Vec2::new(-e.y, e.x);
            s.phi[k] = phi;
            s.joint[k] = next - l * e;
            if links[k] == Link::Touch {
                // F_k p_k = F_a (r_k − r_{k+1}) − l_k e_k·G_{k+1} (Eq. 6, Eqs. 24-25).
                s.p[k] = p_touch;
                s.force[k] = (torque - l * e.dot(&g)) / p_touch;
                g += s.force[k] * e;
            } else {
                // ε_k = (C − J_k)·n_k − ρ (Eq. 10, rearranged Eq. 3); C is the origin.
                s.p[k] = -s.joint[k].dot(&e);
                s.gap[k] = -s.joint[k].dot(&normal) - rho;
            }
        }
        s.g = g;
        Some(s)
    }

    /// D(p_N) = |C − J_1| of pattern `links`, None where it has no shape.
    fn reach_of(&self, links: &[Link], p_m: f64) -> Option<f64> {
        self.shape(links, p_m).map(|s| s.joint[0].norm())
    }

    /// The pattern `links` with D sampled over p_N ∈ (0, l_N), and extra samples packed
    /// geometrically against each end of its domain (folds of the free branches, a contact
    /// reaching a joint), so that crossings next to them are bracketed too.
    fn sampled(&self, links: Vec<Link>) -> Pattern {
        let l = self.lengths_m[self.n - 1];
        let grid: Vec<(f64, f64)> = (0..SAMPLES)
            .map(|i| {
                let p = 0.5 * l * (1.0 - (PI * (i as f64 + 0.5) / SAMPLES as f64).cos());
                (p, self.reach_of(&links, p).unwrap_or(f64::NAN))
            })
            .collect();
        let mut samples = Vec::with_capacity(grid.len());
        for w in grid.windows(2) {
            samples.push(w[0]);
            let (a, b) = (w[0], w[1]);
            if a.1.is_nan() == b.1.is_nan() {
                continue;
            }
            // Bisect the domain's end between a and b, then sample towards it from inside.
            let (mut inside, mut outside) = if a.1.is_nan() { (b.0, a.0) } else { (a.0, b.0) };
            for _ in 0..60 {
                let mid = 0.5 * (inside + outside);
                match self.reach_of(&links, mid) {
                    Some(_) => inside = mid,
                    None => outside = mid,
                }
            }
            let from = if a.1.is_nan() { b.0 } else { a.0 };
            let mut extra: Vec<(f64, f64)> = (1..=44)
                .map(|j| inside + (from - inside) * 0.5f64.powi(j))
                .chain(std::iter::once(inside))
                .filter_map(|p| self.reach_of(&links, p).map(|d| (p, d)))
                .collect();
            extra.sort_by(|x, y| x.0.total_cmp(&y.0));
            samples.extend(extra);
        }
        samples.extend(grid.last().copied());
        samples.sort_by(|x, y| x.0.total_cmp(&y.0));
        samples.dedup_by(|x, y| x.0 == y.0);
        Pattern { links, samples }
    }

    /// The sample intervals of pattern `k` on which D crosses `d_m`.
    fn crossings(&self, k: usize, d_m: f64) -> impl Iterator<Item = (f64, f64, f64, f64)> + '_ {
        self.patterns[k].samples.windows(2).filter_map(move |w| {
            let (fa, fb) = (w[0].1 - d_m, w[1].1 - d_m);
            let crosses = fa.is_finite() && fb.is_finite() && fa * fb <= 0.0;
            crosses.then_some((w[0].0, fa, w[1].0, fb))
        })
    }

    /// The polished p_N of a crossing, if it is a true root (not a jump across a pole).
    fn polish(&self, k: usize, d_m: f64, (pa, fa, pb, fb): (f64, f64, f64, f64)) -> Option<f64> {
        let links = &self.patterns[k].links;
        let tol = 1e-15 * self.lengths_m[self.n - 1];
        let f = |p: f64| self.reach_of(links, p).map(|d| d - d_m);
        let p = bracketed_root(f, pa, fa, pb, fb, tol)?;
        let residual = self.reach_of(links, p)? - d_m;
        (residual.abs() < 1e-10).then_some(p)
    }

    /// The finger of pattern `k` at distal contact `p_m`, rotated about `c` so that its
    /// proximal joint is at (B, 0).
    fn finger(&self, k: usize, p_m: f64, c: Vec2) -> Option<ReferenceFinger> {
        let s = self.shape(&self.patterns[k].links, p_m)?;
        let n = self.n;
        let to_base = Vec2::new(self.half_palm_m, 0.0) - c;
        let beta = to_base.y.atan2(to_base.x) - s.joint[0].y.atan2(s.joint[0].x);
        let (sb, cb) = beta.sin_cos();
        let rot = |v: Vec2| Vec2::new(cb * v.x - sb * v.y, sb * v.x + cb * v.y);
        let theta: Vec<f64> = (0..n)
            .map(|j| match j {
                0 => wrap(s.phi[0] + beta),
                _ => wrap(s.phi[j] - s.phi[j - 1]),
            })
            .collect();
        let touching: Vec<bool> = self.patterns[k]
            .links
            .iter()
            .map(|&l| l == Link::Touch)
            .collect();
        let tip = c + rot(s.joint[n]);
        let lowest_joint_y_m = (1..n)
            .map(|j| (c + rot(s.joint[j])).y)
            .fold(f64::INFINITY, f64::min);
        let feasible = (0..n).all(|j| match touching[j] {
            // Eqs. 7 and 8.
            true => s.force[j] > 0.0 && s.p[j] > 0.0 && s.p[j] < self.lengths_m[j],
            // Eq. 10.
            false => s.gap[j] > 0.0,
        }) && theta.iter().all(|t| t.abs() < JOINT_LIMIT_RAD)
            // Eq. 15: the centre-line fingertip above the proximal joints, and so every joint:
            // the finger never passes into the palm.
            && tip.y > 0.0
            && lowest_joint_y_m > 0.0;
        Some(ReferenceFinger {
            closure_m: (0..n).map(|j| self.pulleys_m[j] * theta[j]).sum(),
            theta_rad: theta,
            touching,
            contact_forces_n: s.force[..n].to_vec(),
            contact_positions_m: s.p[..n].to_vec(),
            gaps_m: s.gap[..n].to_vec(),
            joints_m: (0..n).map(|j| c + rot(s.joint[j])).collect(),
            tip_m: tip,
            lowest_joint_y_m,
            // Eq. 11: Σ F_j n_j = perp(Σ F_j e_j), rotated into the finger's frame.
            force_on_object_n: rot(Vec2::new(-s.g.y, s.g.x)),
            feasible,
            pattern: k,
        })
    }

    /// Every equilibrium (feasible or not) of the right finger on the object centred at `c`.
    fn all_equilibria(&self, c: Vec2) -> Vec<ReferenceFinger> {
        let d = (c - Vec2::new(self.half_palm_m, 0.0)).norm();
        let mut out: Vec<ReferenceFinger> = Vec::new();
        if d > self.reach_m * (1.0 + 1e-9) {
            return out;
        }
        for k in 0..self.patterns.len() {
            let mut last_p = f64::NAN;
            for cross in self.crossings(k, d) {
                let Some(p) = self.polish(k, d, cross) else {
                    continue;
                };
                if (p - last_p).abs() < 1e-13 {
                    continue;
                }
                last_p = p;
                if let Some(f) = self.finger(k, p, c) {
                    out.push(f);
                }
            }
        }
        out
    }

    /// Every feasible equilibrium of the right finger on the object centred at `c` (right-finger
    /// frame), most closed (largest Σ r_j θ_j, lowest potential) first.
    pub fn finger_equilibria(&self, c: Vec2) -> Vec<ReferenceFinger> {
        let mut out: Vec<ReferenceFinger> = Vec::new();
        for f in self.all_equilibria(c).into_iter().filter(|f| f.feasible) {
            if !out.iter().any(|g| theta_distance(g, &f) < 1e-9) {
                out.push(f);
            }
        }
        out.sort_by(|a, b| b.closure_m.total_cmp(&a.closure_m));
        out
    }

    /// The right finger at `c` continuing `prev`: first the root of `prev`'s own pattern
    /// nearest its distal contact; otherwise (or if that one is infeasible and `strict` is
    /// false) the equilibrium nearest in joint angles — of the same contact set when `strict`
    /// (for derivatives), any feasible one otherwise (contact made or lost). None when nothing
    /// within [`SNAP_RAD`] continues it.
    fn follow(&self, prev: &ReferenceFinger, c: Vec2, strict: bool) -> Option<ReferenceFinger> {
        let d = (c - Vec2::new(self.half_palm_m, 0.0)).norm();
        let k = prev.pattern;
        let p_prev = prev.contact_positions_m[self.n - 1];
        let mut near: Vec<_> = self.crossings(k, d).collect();
        near.sort_by(|a, b| {
            let da = (0.5 * (a.0 + a.2) - p_prev).abs();
            let db = (0.5 * (b.0 + b.2) - p_prev).abs();
            da.total_cmp(&db)
        });
        for cross in near.into_iter().take(2) {
            let Some(f) = self.polish(k, d, cross).and_then(|p| self.finger(k, p, c)) else {
                continue;
            };
            if theta_distance(&f, prev) < SNAP_RAD && (strict || f.feasible) {
                return Some(f);
            }
        }
        self.all_equilibria(c)
            .into_iter()
            .filter(|f| match strict {
                true => f.touching == prev.touching,
                false => f.feasible,
            })
            .map(|f| (theta_distance(&f, prev), f))
            .filter(|(dist, _)| *dist < SNAP_RAD)
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, f)| f)
    }

    /// F_c of both fingers with the object at `pos`, each finger continuing its state in
    /// `from` (Eq. 11; the left finger solved for (−X, Y), its x force negated, Eq. 4).
    fn hand_force(
        &self,
        pos: Vec2,
        from: &HandState,
        strict: bool,
    ) -> Result<(Vec2, HandState), Lost> {
        let mirrored = Vec2::new(-pos.x, pos.y);
        let lost = |f: &ReferenceFinger, at: Vec2| Lost {
            finger: Box::new(f.clone()),
            at,
        };
        let right = self
            .follow(&from.right, pos, strict)
            .ok_or_else(|| lost(&from.right, pos))?;
        let left = self
            .follow(&from.left, mirrored, strict)
            .ok_or_else(|| lost(&from.left, mirrored))?;
        let fl = left.force_on_object_n;
        let force = right.force_on_object_n + Vec2::new(-fl.x, fl.y);
        Ok((force, HandState { right, left }))
    }

    /// Why a finger found no continuation: its distal contact ran off the tip, or its contact
    /// set's continuation exists but is infeasible, or there is none at all.
    fn loss(&self, lost: &Lost) -> ReferenceEnd {
        let (f, last) = (&lost.finger, self.n - 1);
        let same_set = self.follow(f, lost.at, true);
        if same_set.is_none() && f.contact_positions_m[last] > 0.9 * self.lengths_m[last] {
            ReferenceEnd::ContactAtTip
        } else if same_set.is_some() {
            ReferenceEnd::FingerInfeasible
        } else {
            ReferenceEnd::AllContactLost
        }
    }

    /// K = dF_c/d(X, Y) at `pos` by central differences, both fingers (starting from `finger`
    /// and its mirror) following their contact set.
    fn stiffness(&self, pos: Vec2, finger: &ReferenceFinger) -> Option<Matrix2<f64>> {
        let h = 1e-5 * self.finger_length_m();
        let state = HandState {
            right: finger.clone(),
            left: finger.clone(),
        };
        let f = |dx: f64, dy: f64| {
            self.hand_force(pos + Vec2::new(dx, dy), &state, true)
                .ok()
                .map(|r| r.0)
        };
        let kx = (f(h, 0.0)? - f(-h, 0.0)?) / (2.0 * h);
        let ky = (f(0.0, h)? - f(0.0, -h)?) / (2.0 * h);
        Some(Matrix2::from_columns(&[kx, ky]))
    }

    /// F_c,y with the object at (0, y), the most-closed right finger and its mirror.
    fn axis_force(&self, y: f64) -> Option<(f64, ReferenceFinger)> {
        let f = self
            .finger_equilibria(Vec2::new(0.0, y))
            .into_iter()
            .next()?;
        Some((2.0 * f.force_on_object_n.y, f))
    }

    /// The palm grasp (Eqs. 16-17): at Y = r + t the fingers press the object into the palm and
    /// hold it sideways, dF_c,x/dX < 0.
    fn palm_grasp(&self) -> Option<ReferenceGrasp> {
        let y = self.rho_m;
        let (fy, finger) = self.axis_force(y)?;
        if fy > 0.0 {
            return None;
        }
        let position = Vec2::new(0.0, y);
        let k = self.stiffness(position, &finger)?;
        (k[(0, 0)] < 0.0).then_some(ReferenceGrasp {
            position_m: position,
            on_palm: true,
            stiffness: k,
            finger,
        })
    }

    /// The free grasps: roots of F_c,y(Y) = 0 on the axis (Eq. 13) going from + to −, above
    /// the palm (Eq. 14), with both eigenvalues of K negative (trace < 0, det > 0).
    /// The last height between `good` (a feasible most-closed finger) and `bad` (none) that has
    /// one, by bisection, and F_c,y there.
    fn axis_edge(&self, good: f64, bad: f64) -> Option<(f64, f64)> {
        let (mut g, mut b) = (good, bad);
        for _ in 0..60 {
            let m = 0.5 * (g + b);
            match self.axis_force(m).is_some() {
                true => g = m,
                false => b = m,
            }
        }
        self.axis_force(g).map(|r| (g, r.0))
    }

    fn free_grasps(&self) -> Vec<ReferenceGrasp> {
        let b = self.half_palm_m;
        let (lo, step) = (self.rho_m, self.finger_length_m() / 400.0);
        let hi = (self.reach_m * self.reach_m - b * b).max(0.0).sqrt();
        let count = ((hi - lo) / step).ceil().max(0.0) as usize + 1;
        let scan: Vec<(f64, Option<f64>)> = (0..=count)
            .map(|i| {
                let y = (lo + i as f64 * step).min(hi);
                (y, self.axis_force(y).map(|r| r.0))
            })
            .collect();
        let mut out = Vec::new();
        for w in scan.windows(2) {
            // Where the finger stops (or starts) being feasible between two samples, the edge
            // is the other end of the window: a root may lie between it and the feasible sample.
            let ((ya, fa), (yb, fb)) = match (w[0], w[1]) {
                ((ya, Some(fa)), (yb, Some(fb))) => ((ya, fa), (yb, fb)),
                ((ya, Some(fa)), (yb, None)) => match self.axis_edge(ya, yb) {
                    Some(e) => ((ya, fa), e),
                    None => continue,
                },
                ((ya, None), (yb, Some(fb))) => match self.axis_edge(yb, ya) {
                    Some(e) => (e, (yb, fb)),
                    None => continue,
                },
                _ => continue,
            };
            if !(fa > 0.0 && fb <= 0.0) {
                continue;
            }
            let f = |y: f64| self.axis_force(y).map(|r| r.0);
            let Some(y) = bracketed_root(f, ya, fa, yb, fb, 1e-13) else {
                continue;
            };
            let Some((fy, finger)) = self.axis_force(y) else {
                continue;
            };
            // A jump of the most-closed finger across zero is no root.
            if fy.abs() > 1e-6 * self.tension_n || y <= self.rho_m {
                continue;
            }
            let position = Vec2::new(0.0, y);
            let Some(k) = self.stiffness(position, &finger) else {
                continue;
            };
            if k.trace() < 0.0 && k.determinant() > 0.0 {
                out.push(ReferenceGrasp {
                    position_m: position,
                    on_palm: false,
                    stiffness: k,
                    finger,
                });
            }
        }
        out
    }

    /// Every stable grasp on the symmetry axis, lowest Y first (the palm grasp first if any).
    pub fn grasps(&self) -> Vec<ReferenceGrasp> {
        let mut out: Vec<ReferenceGrasp> = self.palm_grasp().into_iter().collect();
        out.extend(self.free_grasps());
        out
    }

    /// The hand at (u, v) of `pull`, the fingers continuing `from`.
    fn hold_eval(&self, pull: &Pull, u: f64, v: f64, from: &HandState) -> Result<Eval, Lost> {
        let (force, hand) = self.hand_force(pull.at(u, v), from, false)?;
        Ok(Eval {
            v,
            f_v: force.dot(&pull.e_v),
            force,
            hand,
        })
    }

    /// The accepted equilibrium `e` at `u`.
    fn hold_point(&self, pull: &Pull, u: f64, e: Eval, on_palm: bool, slope: f64) -> HoldPoint {
        // On the palm, its reaction N e_y (N ≥ 0) balances F_c across the pull (Eqs. 16-17):
        // (F_c + N e_y)·e_v = 0, and the disturbing force is −(F_c + N e_y)·e_u (Eq. 19).
        let palm_n = match on_palm && pull.e_v.y.abs() > 1e-12 {
            true => (-e.f_v / pull.e_v.y).max(0.0),
            false => 0.0,
        };
        HoldPoint {
            u,
            v: e.v,
            force: -(e.force + Vec2::new(0.0, palm_n)).dot(&pull.e_u),
            hand: e.hand,
            on_palm,
            slope,
        }
    }

    /// The next point of a hold curve at `u`: the stable root of F_c·e_v = 0 (Eq. 18) reached
    /// from the last v by moving the way F_c·e_v pushes, |F_c·e_v| falling all the way (else a
    /// fold); or the palm (Y = r + t), if the object is pushed onto it.
    fn hold_step(&self, pull: &Pull, prev: &HoldPoint, u: f64) -> Result<HoldPoint, ReferenceEnd> {
        let palm = pull.palm(u, self.rho_m);
        let mut v = prev.v;
        if let Some((vp, side)) = palm {
            if (v - vp) * side < 0.0 {
                v = vp;
            }
        }
        let mut a = self
            .hold_eval(pull, u, v, &prev.hand)
            .map_err(|l| self.loss(&l))?;
        if let Some((vp, side)) = palm {
            if v == vp && a.f_v * side <= 0.0 {
                return Ok(self.hold_point(pull, u, a, true, prev.slope));
            }
        }
        let tol = 1e-9 * self.tension_n;
        if a.f_v.abs() < tol {
            return self.hold_settled(pull, u, a);
        }
        let s = a.f_v.signum();
        let mut h = match prev.slope < 0.0 {
            true => (1.2 * a.f_v.abs() / -prev.slope).clamp(1e-8, 1e-3),
            false => 1e-6,
        };
        let limit = 0.2 * self.finger_length_m();
        for _ in 0..400 {
            let mut v1 = a.v + s * h;
            let mut hits_palm = false;
            if let Some((vp, side)) = palm {
                if (v1 - vp) * side < 0.0 {
                    v1 = vp;
                    hits_palm = true;
                }
            }
            let b = match self.hold_eval(pull, u, v1, &a.hand) {
                Ok(b) => b,
                Err(e) if h < 1e-10 => return Err(self.loss(&e)),
                Err(_) => {
                    h *= 0.5;
                    continue;
                }
            };
            if b.f_v * s <= 0.0 {
                return self.hold_root(pull, u, a, b);
            }
            if hits_palm {
                return Ok(self.hold_point(pull, u, b, true, prev.slope));
            }
            // Pushed towards the palm, the object lands on it whatever |F_c·e_v| does.
            let to_palm = palm.is_some_and(|(_, side)| s * side < 0.0);
            let rising = b.f_v.abs() >= a.f_v.abs() && !to_palm;
            if rising || (b.v - prev.v).abs() > limit {
                return Err(ReferenceEnd::Fold);
            }
            a = b;
            h = (2.0 * h).min(2e-3);
        }
        Err(ReferenceEnd::Fold)
    }

    /// A point where F_c·e_v is already zero: stable across the pull if dF_v/dv < 0.
    fn hold_settled(&self, pull: &Pull, u: f64, a: Eval) -> Result<HoldPoint, ReferenceEnd> {
        let dv = 1e-6 * self.finger_length_m();
        let eval = |v: f64| {
            self.hold_eval(pull, u, v, &a.hand)
                .map_err(|l| self.loss(&l))
        };
        let plus = eval(a.v + dv)?;
        let minus = eval(a.v - dv)?;
        let slope = (plus.f_v - minus.f_v) / (2.0 * dv);
        if slope < 0.0 {
            Ok(self.hold_point(pull, u, a, false, slope))
        } else {
            Err(ReferenceEnd::Fold)
        }
    }

    /// The root of F_c·e_v between `a` and `b` (opposite signs), the fingers continuing `a`.
    fn hold_root(&self, pull: &Pull, u: f64, a: Eval, b: Eval) -> Result<HoldPoint, ReferenceEnd> {
        let slope = (b.f_v - a.f_v) / (b.v - a.v);
        let f = |v: f64| self.hold_eval(pull, u, v, &a.hand).ok().map(|e| e.f_v);
        let v = bracketed_root(f, a.v, a.f_v, b.v, b.f_v, 1e-12).ok_or(ReferenceEnd::Fold)?;
        let e = self
            .hold_eval(pull, u, v, &a.hand)
            .map_err(|l| self.loss(&l))?;
        Ok(self.hold_point(pull, u, e, false, slope))
    }

    /// The hold curve from `start` in steps of `du_m` until `u_stop_m` (None) or its end.
    fn hold_run(
        &self,
        pull: &Pull,
        start: &HoldPoint,
        du_m: f64,
        u_stop_m: f64,
    ) -> (Vec<HoldPoint>, Option<ReferenceEnd>) {
        let mut points = vec![start.clone()];
        for k in 1.. {
            let u = start.u + k as f64 * du_m;
            if u > u_stop_m + 1e-15 {
                break;
            }
            match self.hold_step(pull, points.last().expect("a start"), u) {
                Ok(p) => points.push(p),
                Err(e) => return (points, Some(e)),
            }
        }
        (points, None)
    }

    /// The refined maximum (F, u) near sample `k` of `points` (step `du_m`): the neighbourhood
    /// resampled twice at a twentieth of the step.
    fn refine_peak(&self, pull: &Pull, points: &[HoldPoint], k: usize, du_m: f64) -> (f64, f64) {
        let mut best = (points[k].force, points[k].u);
        let (mut from, mut stop, mut du) = (
            points[k.saturating_sub(1)].clone(),
            points[k].u + du_m,
            du_m,
        );
        for _ in 0..2 {
            du /= 20.0;
            let (sub, _) = self.hold_run(pull, &from, du, stop);
            let Some(j) = (0..sub.len()).max_by(|&a, &b| sub[a].force.total_cmp(&sub[b].force))
            else {
                break;
            };
            if sub[j].force > best.0 {
                best = (sub[j].force, sub[j].u);
            }
            from = sub[j.saturating_sub(1)].clone();
            stop = sub[j].u + du;
        }
        best
    }

    /// The hold curve's F_h from `grasp` pulled in direction `w_rad` (from the palm surface,
    /// Eqs. 18-19), and where and why it ended.
    pub fn hold(&self, grasp: &ReferenceGrasp, w_rad: f64) -> ReferenceCurve {
        let e_u = Vec2::new(w_rad.cos(), w_rad.sin());
        let e_v = Vec2::new(-e_u.y, e_u.x);
        let pull = Pull {
            origin: grasp.position_m,
            e_u,
            e_v,
        };
        // The start through `hold_point`, so that a palm grasp's reaction is counted (F = 0 there).
        let fc = Vec2::new(0.0, 2.0 * grasp.finger.force_on_object_n.y);
        let e0 = Eval {
            v: 0.0,
            f_v: fc.dot(&e_v),
            force: fc,
            hand: HandState {
                right: grasp.finger.clone(),
                left: grasp.finger.clone(),
            },
        };
        let slope = e_v.dot(&(grasp.stiffness * e_v));
        let start = self.hold_point(&pull, 0.0, e0, grasp.on_palm, slope);
        let travel = 2.0 * (self.finger_length_m() + self.half_palm_m) + self.radius_m;
        let (points, end) = self.hold_run(&pull, &start, HOLD_STEP_M, travel);
        let sampled = points
            .iter()
            .step_by(ONE_MM_SAMPLES)
            .map(|p| p.force)
            .fold(f64::NEG_INFINITY, f64::max);
        let top = points
            .iter()
            .map(|p| p.force)
            .fold(f64::NEG_INFINITY, f64::max);
        let mut best = (f64::NEG_INFINITY, 0.0);
        for k in 0..points.len() {
            let f = points[k].force;
            let local = (k == 0 || f >= points[k - 1].force)
                && (k + 1 == points.len() || f >= points[k + 1].force);
            if local && f >= top - 0.02 * top.abs() {
                let r = self.refine_peak(&pull, &points, k, HOLD_STEP_M);
                if r.0 > best.0 {
                    best = r;
                }
            }
        }
        ReferenceCurve {
            f_h_n: best.0.max(sampled),
            u_at_f_h_m: best.1,
            f_h_sampled_n: sampled,
            end_u_m: points.last().map_or(0.0, |p| p.u),
            end: end.unwrap_or(ReferenceEnd::TravelLimit),
            samples: points
                .iter()
                .map(|p| ReferenceSample {
                    u_m: p.u,
                    v_m: p.v,
                    force_n: p.force,
                    on_palm: p.on_palm,
                })
                .collect(),
        }
    }

    /// Whether any stable grasp (free or on the palm) exists.
    pub fn graspable(&self) -> bool {
        !self.grasps().is_empty()
    }
}

/// For each radius, whether `hand` can stably grasp a cylinder of that radius (in parallel).
pub fn graspable_radii(hand: &Hand, radii_m: &[f64]) -> Result<Vec<bool>, ReferenceError> {
    radii_m
        .par_iter()
        .map(|&r| ReferenceModel::new(hand, r).map(|m| m.graspable()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's two-phalanx hand (Table 2).
    fn two_phalanx() -> Hand {
        Hand::new(0.030, 0.0085, 22.0, vec![0.080, 0.080], vec![0.010, 0.005])
    }

    /// The paper's three-phalanx hand with L split equally and the exact Eq. 20 ratios.
    fn three_phalanx() -> Hand {
        let l = 0.160 / 3.0;
        let r = Hand::eq20_pulley_radii(&[l, l, l], 0.010);
        Hand::new(0.030, 0.0085, 22.0, vec![l, l, l], r)
    }

    fn mm(radii: &[f64]) -> Vec<f64> {
        radii.iter().map(|r| r * 1e-3).collect()
    }

    #[test]
    fn table3_two_phalanx_grasp_is_free_at_74_16_mm() {
        let m = ReferenceModel::new(&two_phalanx(), 0.065).unwrap();
        let g = m.grasps();
        assert_eq!(g.len(), 1, "{g:?}");
        let g = &g[0];
        assert!(!g.on_palm);
        assert!(
            (g.position_m.y * 1e3 - 74.16).abs() < 0.01,
            "{}",
            g.position_m.y
        );
        assert!(g.stiffness.trace() < 0.0 && g.stiffness.determinant() > 0.0);
        // Both phalanges touch, and the finger balances: Σ F_c = 0 on the axis (Eq. 13).
        assert_eq!(g.finger.touching, [true, true]);
        assert!(g.finger.force_on_object_n.y.abs() < 1e-6);
    }

    #[test]
    fn table3_graspable_radii_are_12_to_85_and_18_to_93_mm() {
        let two = graspable_radii(&two_phalanx(), &mm(&[11.0, 12.0, 65.0, 85.0, 86.0])).unwrap();
        assert_eq!(two, [false, true, true, true, false]);
        let three =
            graspable_radii(&three_phalanx(), &mm(&[17.0, 18.0, 65.0, 93.0, 94.0])).unwrap();
        assert_eq!(three, [false, true, true, true, false]);
    }

    /// F_h at π/6, π/3, π/2 against Table 3 (the 1 mm samples within 1 %), the refined peaks a
    /// little above them; π/6 the weakest direction.
    fn check_hold(hand: &Hand, table: [f64; 3]) {
        let m = ReferenceModel::new(hand, 0.065).unwrap();
        let g = &m.grasps()[0];
        let mut got = Vec::new();
        for (w, f) in [PI / 6.0, PI / 3.0, PI / 2.0].into_iter().zip(table) {
            let c = m.hold(g, w);
            let ok = (c.f_h_sampled_n - f).abs() < 0.01 * f
                && c.f_h_n >= c.f_h_sampled_n
                && c.f_h_n < c.f_h_sampled_n + 0.045;
            assert!(
                ok,
                "W = {w}: {} (refined {}), Table 3: {f}",
                c.f_h_sampled_n, c.f_h_n
            );
            assert!(c.end_u_m > c.u_at_f_h_m && c.end != ReferenceEnd::TravelLimit);
            got.push(c.f_h_n);
        }
        assert!(got[0] < got[1] && got[0] < got[2], "{got:?}");
    }

    #[test]
    fn table3_two_phalanx_f_h() {
        check_hold(&two_phalanx(), [1.05, 1.25, 1.57]);
    }

    #[test]
    fn table3_three_phalanx_f_h() {
        check_hold(&three_phalanx(), [1.34, 1.58, 1.61]);
    }

    #[test]
    fn the_hand_must_be_the_papers_idealised_finger() {
        let mut h = two_phalanx();
        h.joints[1].stiffness_nm_per_rad = 0.01;
        assert_eq!(
            ReferenceModel::new(&h, 0.05).unwrap_err(),
            ReferenceError::Springs
        );
        let mut h = two_phalanx();
        h.actuation = Actuation::Locked;
        assert_eq!(
            ReferenceModel::new(&h, 0.05).unwrap_err(),
            ReferenceError::Actuation
        );
        let mut h = two_phalanx();
        h.fingertip_corner = true;
        let e = ReferenceModel::new(&h, 0.05).unwrap_err();
        assert_eq!(e, ReferenceError::FingertipCorner);
        assert!(!e.to_string().is_empty());
        assert!(ReferenceModel::new(&two_phalanx(), -0.05).is_err());
    }

    /// A forward solver for the test only: the free joint angles are the unknowns, each
    /// touching phalanx's direction follows from its joint by tangency, and Eq. 6 is solved
    /// from the tip as written. Returns θ, the Eq. 6 residuals of the free joints, and
    /// feasibility.
    fn forward(
        m: &ReferenceModel,
        c: Vec2,
        set: &[bool],
        free: &[f64],
    ) -> Option<(Vec<f64>, Vec<f64>, bool)> {
        let (n, rho) = (m.n, m.rho_m);
        let (mut j, mut phi_prev, mut next_free) = (Vec2::new(m.half_palm_m, 0.0), 0.0, 0);
        let (mut joints, mut es, mut ps, mut theta) = (vec![], vec![], vec![], vec![]);
        for k in 0..n {
            joints.push(j);
            let d = c - j;
            let phi = if set[k] {
                if d.norm() < rho {
                    return None;
                }
                d.y.atan2(d.x) - (rho / d.norm()).asin()
            } else {
                next_free += 1;
                phi_prev + free[next_free - 1]
            };
            let e = Vec2::new(phi.cos(), phi.sin());
            theta.push(wrap(phi - phi_prev));
            ps.push(d.dot(&e));
            es.push(e);
            phi_prev = phi;
            j += m.lengths_m[k] * e;
        }
        let mut f = vec![0.0; n];
        let mut residuals = vec![];
        for i in (0..n).rev() {
            let sum: f64 = (i + 1..n).map(|k| f[k] * (c - joints[i]).dot(&es[k])).sum();
            let rhs = m.tension_n * m.pulleys_m[i] - sum;
            match set[i] {
                true => f[i] = rhs / ps[i],
                false => residuals.insert(0, rhs),
            }
        }
        let feasible = (0..n).all(|k| match set[k] {
            true => f[k] > 0.0 && ps[k] > 0.0 && ps[k] < m.lengths_m[k],
            false => (c - joints[k]).dot(&Vec2::new(-es[k].y, es[k].x)) - rho > 0.0,
        }) && theta.iter().all(|t| t.abs() < JOINT_LIMIT_RAD)
            && j.y > 0.0;
        Some((theta, residuals, feasible))
    }

    /// Every feasible equilibrium by the forward solver: a dense scan of one free angle, or
    /// damped Newton from a 64 × 64 grid of two.
    fn forward_equilibria(m: &ReferenceModel, c: Vec2) -> Vec<Vec<f64>> {
        let lim = JOINT_LIMIT_RAD;
        let mut out: Vec<Vec<f64>> = Vec::new();
        let mut keep = |sol: Option<(Vec<f64>, Vec<f64>, bool)>| {
            if let Some((theta, res, true)) = sol {
                let small = res.iter().all(|r| r.abs() < 1e-9);
                let new = !out
                    .iter()
                    .any(|t| t.iter().zip(&theta).all(|(a, b)| (a - b).abs() < 1e-7));
                if small && new {
                    out.push(theta);
                }
            }
        };
        for mask in 0..1usize << (m.n - 1) {
            let set: Vec<bool> = (0..m.n)
                .map(|k| k == m.n - 1 || mask >> k & 1 == 1)
                .collect();
            let free = set.iter().filter(|t| !**t).count();
            let res = |x: &[f64]| forward(m, c, &set, x).map(|s| s.1);
            match free {
                0 => keep(forward(m, c, &set, &[])),
                1 => {
                    let steps = 40000;
                    let at = |i: usize| -lim + 2.0 * lim * i as f64 / steps as f64;
                    for i in 0..steps {
                        let (a, b) = (at(i), at(i + 1));
                        let (Some(fa), Some(fb)) = (res(&[a]), res(&[b])) else {
                            continue;
                        };
                        if fa[0] * fb[0] > 0.0 {
                            continue;
                        }
                        let f = |x: f64| res(&[x]).map(|r| r[0]);
                        let x = bracketed_root(f, a, fa[0], b, fb[0], 1e-14);
                        keep(x.and_then(|x| forward(m, c, &set, &[x])));
                    }
                }
                _ => {
                    for i in 0..64 {
                        for k in 0..64 {
                            let mut x = [
                                -lim + 2.0 * lim * (i as f64 + 0.5) / 64.0,
                                -lim + 2.0 * lim * (k as f64 + 0.5) / 64.0,
                            ];
                            for _ in 0..60 {
                                let Some(r) = res(&x) else { break };
                                if r[0].abs().max(r[1].abs()) < 1e-12 {
                                    break;
                                }
                                let h = 1e-7;
                                let (Some(rx), Some(ry)) =
                                    (res(&[x[0] + h, x[1]]), res(&[x[0], x[1] + h]))
                                else {
                                    break;
                                };
                                let jac = Matrix2::new(
                                    (rx[0] - r[0]) / h,
                                    (ry[0] - r[0]) / h,
                                    (rx[1] - r[1]) / h,
                                    (ry[1] - r[1]) / h,
                                );
                                let Some(inv) = jac.try_inverse() else { break };
                                let dx = inv * Vec2::new(r[0], r[1]);
                                let scale = (0.2 / dx.amax()).min(1.0);
                                x = [x[0] - scale * dx.x, x[1] - scale * dx.y];
                            }
                            keep(forward(m, c, &set, &x));
                        }
                    }
                }
            }
        }
        out
    }

    #[test]
    fn every_equilibrium_is_found_and_agrees_with_a_forward_scan() {
        let random = crate::campaign::random_hand(20261222, 16);
        let cases = [
            (two_phalanx(), 0.065),
            (three_phalanx(), 0.065),
            (three_phalanx(), 0.030),
            (random.hand_without_stops(), 0.030),
        ];
        let mut compared = 0;
        for (hand, r) in cases {
            let m = ReferenceModel::new(&hand, r).unwrap();
            for c in [(0.0, 1.2), (0.0, 1.6), (-0.3, 1.4), (0.4, 1.8), (0.2, 2.6)] {
                let c = Vec2::new(c.0 * m.rho_m, c.1 * m.rho_m);
                let mine = m.finger_equilibria(c);
                let theirs = forward_equilibria(&m, c);
                let same =
                    |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-6);
                for f in &mine {
                    assert!(
                        theirs.iter().any(|t| same(t, &f.theta_rad)),
                        "{c:?}: {:?} not in {theirs:?}",
                        f.theta_rad
                    );
                    // Eq. 3 for every touching phalanx.
                    for j in (0..m.n).filter(|&j| f.touching[j]) {
                        let phi: f64 = f.theta_rad[..=j].iter().sum();
                        let e = Vec2::new(phi.cos(), phi.sin());
                        let contact = f.joints_m[j]
                            + f.contact_positions_m[j] * e
                            + m.rho_m * Vec2::new(-e.y, e.x);
                        assert!((contact - c).norm() < 1e-9);
                    }
                }
                assert_eq!(mine.len(), theirs.len(), "{c:?}: {theirs:?}");
                compared += mine.len();
            }
        }
        assert!(compared > 10, "{compared}");
    }

    #[test]
    fn random_hands_of_two_to_five_phalanges_are_checked_in_seconds() {
        for n in 2..=5 {
            let h = (0..)
                .map(|i| crate::campaign::random_hand(20261222, i))
                .filter(|h| h.phalanges() == n)
                .find(|h| {
                    let m =
                        ReferenceModel::new(&h.hand_without_stops(), h.reference_radius_mm * 1e-3);
                    !m.unwrap().grasps().is_empty()
                })
                .unwrap();
            let hand = h.hand_without_stops();
            let r = h.reference_radius_mm * 1e-3;
            let t = std::time::Instant::now();
            for f in [0.6, 0.8, 1.2, 1.4] {
                ReferenceModel::new(&hand, r * f).unwrap().grasps();
            }
            let m = ReferenceModel::new(&hand, r).unwrap();
            let g = m.grasps()[0].clone();
            let curves: Vec<ReferenceCurve> =
                [PI / 6.0, PI / 3.0, PI / 2.0].map(|w| m.hold(&g, w)).into();
            let seconds = t.elapsed().as_secs_f64();
            let f_h: Vec<String> = curves
                .iter()
                .map(|c| format!("{:.3} N ({})", c.f_h_n, c.end.name()))
                .collect();
            eprintln!(
                "N = {n}: {} in {seconds:.2} s: F_h {}",
                h.name(),
                f_h.join(", ")
            );
            for c in &curves {
                assert!(
                    c.f_h_n.is_finite() && c.f_h_n >= c.f_h_sampled_n && c.f_h_sampled_n >= 0.0
                );
            }
            assert!(seconds < 30.0);
        }
    }
}
