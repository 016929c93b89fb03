//! The virtual pull-test rig: a rapier2d twin of the paper's Fig. 4 set-up (section 5.2).
//!
//! Phalanges are rigid bodies on revolute joints whose limits are the hand's joint stops
//! ([`Joint`](crate::model::Joint) `min_rad`/`max_rad`, mirrored for the left finger; a start pose
//! outside them is clamped into them); a joint on a stop is locked there while the stop pushes
//! (`stops`: rapier's bare limit rattles, and a rattling stop lets a frictional grasp creep).
//! Before every step each joint j gets the torque
//! τ_j = r_j T + k_j (θ_0,j − θ_j) from the current relative joint angles ([`drive`]): the return
//! spring, and the cable at tension T — F_a for the constant-force actuator; for an elastic or
//! locked actuator F_a until the grasp has settled, then T = max(0, F_a − k (Σ r_j θ_j − s_0)) from
//! the cable taken up since the attach stage began (a locked actuator is an elastic cable of
//! [`LOCKED_CABLE_STIFFNESS_N_PER_M`](crate::model::LOCKED_CABLE_STIFFNESS_N_PER_M), as in the
//! static model). rapier holds user torques over a step's substeps, so the torques are explicit
//! per step: a stiff cable or spring is stable only while k r² stays small against the
//! phalanges' inertia over dt²; above 20 N/mm the time step shrinks in proportion to the cable's
//! stiffness ([`RigSpec::fit_to`](crate::model::RigSpec::fit_to), the guide's virtual-rig chapter). The object is either coaxial rolling discs on an
//! axle (as built in the paper's rig) or one frictionless disc; a kinematic carriage pulls it along
//! W at the scenario's speed, leaving it free across W, and the load cell reads the prismatic
//! joint's constraint force. In the paper's one-finger set-up (`[rig] setup = "one_finger"`)
//! only the right finger is built (the `[left, right]` arrays keep an empty left finger), the
//! carriage holds the object from the start, rigidly across W and through the load cell's
//! spring along it, and the load cell reads k · deflection ([`RigWorld::attach_load_cell`]);
//! [`repeat`] draws the seeded perturbations of repeated measurements.
//!
//! rapier2d computes in f32; handrig converts to f64 at this boundary.
//!
//! | file | what |
//! |---|---|
//! | [`build`] | the rapier world from a hand: bodies, joints and stops, colliders, carriage, load cell |
//! | [`drive`] | the joint torques each step: the cable law and the return springs |
//! | `stops` | the joint stops held as locks, released when the stop would pull |
//! | [`daq`] | the load cell's sample averaging and the contact hysteresis |
//! | [`friction`] | closed-form checks of the Coulomb friction: drag, stick, slip |
//! | [`pull`] | the pull test's stages: grasp → attach → pull, then snap and peak |
//! | [`accelerate`] | the EURON holding test: grasp → hold → the palm accelerated until the loss |
//! | [`repeat`] | a repeated measurement's seeded perturbations: start, tension, sensor noise |

pub mod accelerate;
pub mod build;
pub mod daq;
pub mod drive;
pub mod friction;
pub mod pull;
pub mod repeat;
mod stops;

pub use accelerate::{run_accelerate, AccelerateEnd, AccelerateRun, AccelerateSetup, PalmState};
pub use build::{BodyPose, PhalanxContact, RigWorld, MAX_RIG_PHALANGES};
pub use daq::{Daq, DaqMean, Touch};
pub use drive::{held_cable_tension_n, Drive};
pub use pull::{
    run_pull, settle_grasp, NoSink, PullSetup, RigEnd, RigRun, RigSample, SampleSink, Snap,
    Snapped, SNAP_REASON, SNAP_TURN_RAD,
};
pub use repeat::{Draws, LoadCellNoise, Perturbation};

/// Why a rig run failed.
#[derive(Debug, thiserror::Error)]
pub enum RigError {
    /// A state became non-finite, too fast or too deep in a contact.
    #[error("scenario `{scenario}`: the simulation blew up at t = {time_s:.4} s (u = {u_mm:.3} mm): {quantity} = {value:.4e}, limit {limit:.4e}")]
    BlowUp {
        /// The scenario's name.
        scenario: String,
        /// Simulated time since the run started (s).
        time_s: f64,
        /// Carriage travel then (mm).
        u_mm: f64,
        /// What went out of bounds.
        quantity: String,
        /// Its value.
        value: f64,
        /// Its bound.
        limit: f64,
    },
    /// The grasp phase did not come to rest in time.
    #[error("scenario `{scenario}`: the object did not settle in a grasp within {time_s:.2} s (speed {speed_m_per_s:.3e} m/s, {contacts} contacts)")]
    NotSettled {
        /// The scenario's name.
        scenario: String,
        /// The grasp phase's length (s).
        time_s: f64,
        /// The object's speed at its end (m/s).
        speed_m_per_s: f64,
        /// Touching phalanges then.
        contacts: usize,
    },
    /// The rig cannot build this many phalanges.
    #[error("scenario `{scenario}`: the rig supports at most {max} phalanges per finger (rapier collision groups), the hand has {n}")]
    TooManyPhalanges {
        /// The scenario's name.
        scenario: String,
        /// The hand's phalanges per finger.
        n: usize,
        /// The most the rig builds.
        max: usize,
    },
    /// The one-finger set-up starts at the static grasp equilibrium, and there is none.
    #[error("scenario `{scenario}`: the one-finger set-up starts the object at the static grasp equilibrium, and the static model has none ({reason})")]
    NoStartPosition {
        /// The scenario's name.
        scenario: String,
        /// Why the static model has no grasp.
        reason: String,
    },
    /// The caller's stop flag was raised (a signal).
    #[error("scenario `{scenario}`: interrupted at t = {time_s:.3} s (u = {u_mm:.3} mm)")]
    Interrupted {
        /// The scenario's name.
        scenario: String,
        /// Simulated time (s).
        time_s: f64,
        /// Carriage travel (mm).
        u_mm: f64,
    },
    /// The sample sink (a recording) failed.
    #[error("recording interrupted: {0}")]
    Sink(#[from] std::io::Error),
}

impl RigError {
    /// A body state became non-finite (`what`, from [`RigWorld::non_finite`]) at `time_s` and
    /// travel `u_m`.
    pub fn non_finite(scenario: &str, time_s: f64, u_m: f64, what: &str) -> RigError {
        RigError::BlowUp {
            scenario: scenario.to_string(),
            time_s,
            u_mm: u_m * 1e3,
            quantity: format!("non-finite {what}"),
            value: f64::NAN,
            limit: 0.0,
        }
    }
}
