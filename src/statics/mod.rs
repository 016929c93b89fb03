//! The paper's static grasp model (sections 4-5, Eqs. 1-26): finger equilibrium on a fixed object,
//! the resultant force and work field, grasp equilibrium and stability, the ability to grasp, the
//! force-displacement curves and the ability to hold. One file per section of the paper:
//!
//! | file | paper | what |
//! |---|---|---|
//! | [`finger`] | Eqs. 3-10 | one finger's equilibrium on a fixed object, its contact forces |
//! | this module | Eqs. 4, 11-12 | both fingers, the resultant F_c, the cable potential and work |
//! | [`grasp`] | Eqs. 1, 13-17 | grasp equilibrium, stability, the radius search, Q_grasp |
//! | [`hold`] | Eqs. 2, 18-19 | force-displacement curves, F_h, Q_hold, the weakest direction |
//! | [`field`] | Eq. 12, Figs. 7, 9 | the work field, contact-type map and pinch saddle |
//! | [`analysis`] | Table 3 | everything of one scenario at once |
//!
#![doc = include_str!("README.md")]

pub mod analysis;
pub mod field;
pub mod finger;
pub mod grasp;
pub mod hold;

pub use analysis::{analyse, StaticAnalysis, StaticRequest};
pub use finger::{CableLaw, FingerConfig, FingerSolver, Mode, NoFingerEquilibrium, Policy};
pub use grasp::{
    find_grasp, radius_search, radius_search_from, Grasp, GraspOutcome, NoGrasp, RadiusSearch,
};
pub use hold::{
    hold_curve, hold_summary, weakest_direction, weakest_grid_rad, BoundaryLimit, CurveEnd,
    HoldCurve, HoldOptions, HoldPoint, HoldSummary, PointKind, WeakestDirection,
};

use crate::math::Vec2;
use crate::model::{Contacts, Hand, Side};

/// Why the hand has no equilibrium with the object at a position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NoEquilibrium {
    /// The object would overlap the palm: Y < r + t_p (Eq. 14).
    BelowPalm {
        /// The object centre's Y (m).
        y_m: f64,
        /// r + t_p (m).
        palm_m: f64,
    },
    /// One finger has no feasible configuration (Eqs. 7-10, 15).
    Finger {
        /// The finger.
        side: Side,
        /// Why.
        reason: NoFingerEquilibrium,
    },
}

impl std::fmt::Display for NoEquilibrium {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NoEquilibrium::BelowPalm { y_m, palm_m } => write!(
                f,
                "object centre Y = {:.3} mm is below the palm limit r + t_p = {:.3} mm",
                y_m * 1e3,
                palm_m * 1e3
            ),
            NoEquilibrium::Finger { side, reason } => match reason {
                NoFingerEquilibrium::NoFeasibleContactSet { best_margin } => write!(
                    f,
                    "the {side:?} finger has no feasible contact set (least violated constraint margin {best_margin:.3e})"
                ),
            },
        }
    }
}

/// Both fingers in equilibrium on the object at `position` (SI units, global frame).
#[derive(Clone, Copy, Debug)]
pub struct HandState {
    /// Object centre (X_obj, Y_obj) (m).
    pub position: Vec2,
    /// The right finger, in the global frame.
    pub right: FingerConfig,
    /// The left finger, computed in the mirrored (right-finger) frame: its x coordinates are
    /// negated with respect to the global frame (Eq. 4).
    pub left: FingerConfig,
    /// F_c, the resultant of all contact forces on the object (Eq. 11) (N).
    pub force: Vec2,
}

impl HandState {
    /// The touching phalanges of both fingers (the palm is not part of a hand state), their
    /// joints on stops and slack cables, shown as e.g. "L12/R12" or "L2/R12 stops L2min".
    pub fn contacts(&self) -> Contacts {
        Contacts::new(self.right.n, self.left.set, self.right.set, false).with_joints(
            [self.left.stops, self.right.stops],
            [self.left.slack(), self.right.slack()],
        )
    }

    /// The finger on `side` (in its own right-finger frame).
    pub fn finger(&self, side: Side) -> &FingerConfig {
        match side {
            Side::Left => &self.left,
            Side::Right => &self.right,
        }
    }

    /// Whether both fingers are in the same mode as in `other`: the same contact sets, joints on
    /// stops and slack cables.
    pub fn same_contacts(&self, other: &HandState) -> bool {
        self.left.mode() == other.left.mode() && self.right.mode() == other.right.mode()
    }

    /// Whether the state is its own mirror image in the symmetry line X = 0: the object on the
    /// line and the left finger (in its mirrored frame) the right one, bit for bit. The two
    /// fingers being the same finger, every path from such a state has a mirror path.
    pub fn is_mirror_symmetric(&self) -> bool {
        self.position.x == 0.0 && self.left.is_the_same(&self.right)
    }
}

/// Mirror a point or force in x = 0 (Eq. 4 with i = 1).
pub fn mirror(v: Vec2) -> Vec2 {
    Vec2::new(-v.x, v.y)
}

/// The static model of one hand holding one cylindrical object.
#[derive(Clone, Debug)]
pub struct StaticModel {
    hand: Hand,
    radius_m: f64,
    /// `[left, right]`: the same finger, each with its own cable law during a pull (an elastic
    /// or locked cable holds that finger's settled take-up).
    fingers: [FingerSolver; 2],
    /// The two solvers are the same (always before a pull; during one, when the settled grasp
    /// was its own mirror image): on the symmetry line the left finger is then the right one.
    alike: bool,
}

impl StaticModel {
    /// The model of `hand` with an object of radius `radius_m`, its cables at constant tension
    /// (as while a grasp settles).
    pub fn new(hand: &Hand, radius_m: f64) -> Self {
        let finger = FingerSolver::new(hand, radius_m);
        StaticModel {
            hand: hand.clone(),
            radius_m,
            fingers: [finger.clone(), finger],
            alike: true,
        }
    }

    /// The model during a pull from the settled grasp `settled`: the hand's actuation sets each
    /// cable's law (at constant tension, the same model).
    pub fn for_pull(&self, settled: &HandState) -> StaticModel {
        let act = self.hand.actuation;
        StaticModel {
            fingers: [
                self.fingers[0].for_pull(act, &settled.left),
                self.fingers[1].for_pull(act, &settled.right),
            ],
            alike: self.mirrors(settled),
            ..self.clone()
        }
    }

    /// Whether every path from `state` has a mirror path: the fingers alike and the state its
    /// own mirror image. Then the left finger on the symmetry line is the right one, and a pull
    /// along π − W is the mirror image of the pull along W.
    pub fn mirrors(&self, state: &HandState) -> bool {
        self.alike && state.is_mirror_symmetric()
    }

    /// The hand.
    pub fn hand(&self) -> &Hand {
        &self.hand
    }

    /// The object radius r_obj (m).
    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }

    /// The right finger's solver (right-finger frame).
    pub fn finger(&self) -> &FingerSolver {
        &self.fingers[1]
    }

    /// The solver of the finger on `side` (in its own right-finger frame).
    pub fn finger_on(&self, side: Side) -> &FingerSolver {
        &self.fingers[side.index()]
    }

    /// Y of the object centre when it rests on the palm, r_obj + t_p (Eq. 16) (m).
    pub fn palm_height_m(&self) -> f64 {
        self.radius_m + self.hand.thickness_m
    }

    /// Highest Y on the symmetry axis at which a finger can still touch the object: straight
    /// fingers with the contact at the tip, sqrt(L² + (r + t)² − B²) (m).
    pub fn reach_height_m(&self) -> f64 {
        let l = self.hand.finger_length_m();
        let h = self.finger().reach_offset();
        let b = self.hand.half_palm_width_m;
        (l * l + h * h - b * b).max(0.0).sqrt()
    }

    /// [`NoEquilibrium::BelowPalm`] when an object centred at `position` would enter the palm.
    fn below_palm(&self, position: Vec2) -> Option<NoEquilibrium> {
        let palm = self.palm_height_m();
        (position.y < palm - 1e-9 * self.hand.finger_length_m()).then_some(
            NoEquilibrium::BelowPalm {
                y_m: position.y,
                palm_m: palm,
            },
        )
    }

    /// Both fingers on the object at `position`: Eqs. 3-11.
    pub fn solve(
        &self,
        position: Vec2,
        hint: Option<&HandState>,
        policy: Policy,
    ) -> Result<HandState, NoEquilibrium> {
        if let Some(below) = self.below_palm(position) {
            return Err(below);
        }
        let right = self.fingers[1]
            .solve(position, hint.map(|h| &h.right), policy)
            .map_err(|reason| NoEquilibrium::Finger {
                side: Side::Right,
                reason,
            })?;
        // On the symmetry line, with alike fingers and a hint that is its own mirror image, the
        // left finger solves the very same problem as the right (its frame's x = −0.0 instead of
        // 0.0 enters only as C − J, J off the line): the right's solution, bit for bit
        // (`tests/static_model_properties.rs` checks it against the left finger's own solve).
        let left = if position.x == 0.0 && hint.map_or(self.alike, |h| self.mirrors(h)) {
            right
        } else {
            self.fingers[0]
                .solve(mirror(position), hint.map(|h| &h.left), policy)
                .map_err(|reason| NoEquilibrium::Finger {
                    side: Side::Left,
                    reason,
                })?
        };
        // Eq. 11: F_c = Σ_i A Σ_j F_ij n_ij.
        let force = right.force_on_object() + mirror(left.force_on_object());
        Ok(HandState {
            position,
            right,
            left,
            force,
        })
    }

    /// [`Self::solve`] at `position` and at its mirror image, from the same `hint`. When the
    /// hint is its own mirror image ([`Self::mirrors`]), the left finger at either position
    /// solves the very problem of the right finger at the other, so each is solved once: two
    /// finger solves instead of four, the same states bit for bit (`static_model_properties`).
    pub fn solve_mirror_pair(
        &self,
        position: Vec2,
        hint: &HandState,
        policy: Policy,
    ) -> [Result<HandState, NoEquilibrium>; 2] {
        let other = mirror(position);
        if position.x == 0.0 || !self.mirrors(hint) || self.below_palm(position).is_some() {
            return [
                self.solve(position, Some(hint), policy),
                self.solve(other, Some(hint), policy),
            ];
        }
        let right = |p: Vec2| self.fingers[1].solve(p, Some(&hint.right), policy);
        let (at, mirrored) = (right(position), right(other));
        let state = |p: Vec2, right: &Result<_, _>, left: &Result<_, _>| {
            let side = |side| move |reason| NoEquilibrium::Finger { side, reason };
            let right: FingerConfig = (*right).map_err(side(Side::Right))?;
            let left: FingerConfig = (*left).map_err(side(Side::Left))?;
            Ok(HandState {
                position: p,
                right,
                left,
                force: right.force_on_object() + mirror(left.force_on_object()),
            })
        };
        [
            state(position, &at, &mirrored),
            state(other, &mirrored, &at),
        ]
    }

    /// The hand's potential of a state (J): for the paper's finger the cable potential
    /// V = −T_a Σ_i Σ_j R_j θ_ij (Eq. 12: the work needed to move the object from A to B is
    /// V_B − V_A = T_a Σ R_j (θ_jA − θ_jB)); with springs or an elastic cable, their energy too
    /// ([`FingerSolver::potential_j`]).
    pub fn potential_j(&self, state: &HandState) -> f64 {
        self.fingers[0].potential_j(&state.left) + self.fingers[1].potential_j(&state.right)
    }

    /// The work (Eq. 12) needed to move the object from `from` to `to` (J).
    pub fn work_j(&self, from: &HandState, to: &HandState) -> f64 {
        self.potential_j(to) - self.potential_j(from)
    }
}
