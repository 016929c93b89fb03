//! The virtual pull-test rig: a rapier2d twin of the paper's Fig. 4 set-up (section 5.2).
//!
//! Phalanges are rigid bodies on revolute joints; the constant cable tension reaches joint j as the
//! torque r_j F_a; the object is either coaxial rolling discs on an axle (as built in the paper's
//! rig) or one frictionless disc; a kinematic carriage pulls it along W at the scenario's speed,
//! leaving it free across W, and the load cell reads the prismatic joint's constraint force.
//!
//! rapier2d computes in f32; handrig converts to f64 at this boundary.

pub mod build;
pub mod pull;

pub use build::RigWorld;
pub use pull::{run_pull, NoSink, PullSetup, RigEnd, RigEvent, RigRun, RigSample, SampleSink};

/// How the object touches the phalanges.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactModel {
    /// Coaxial discs, one per phalanx, free to rotate on a common axle, each colliding only with
    /// its own phalanx, with friction so that they roll: kinematically and kinetically equivalent
    /// to frictionless sliding (section 5.2). The paper's rig.
    RollingDiscs,
    /// One disc, zero friction on both colliders (combine rule Min).
    Frictionless,
}

impl ContactModel {
    /// The time step this contact model needs by default (s): with the frictionless disc the
    /// slowly closing contact gains of the three-phalanx hand land within 0.38 mm of the static
    /// model at 3.5 ms (0.49 mm at 4 ms, 0.73 mm at 5 ms); the rolling discs reach 0.31 mm at
    /// 5 ms (measured, README).
    pub fn default_time_step_s(self) -> f64 {
        match self {
            ContactModel::RollingDiscs => 5e-3,
            ContactModel::Frictionless => 3.5e-3,
        }
    }

    /// Inner solver iterations this contact model needs by default: with one, the contact
    /// forces of several touching phalanges and the joints of the closed chain are not converged
    /// and the rig oscillates (contacts flicker near a loss, free phalanges chatter).
    pub fn default_pgs_iterations(self) -> usize {
        match self {
            ContactModel::RollingDiscs => 8,
            ContactModel::Frictionless => 4,
        }
    }

    pub fn as_str(self) -> &'static str {
        match self {
            ContactModel::RollingDiscs => "rolling_discs",
            ContactModel::Frictionless => "frictionless",
        }
    }
}

/// Settings of the rig (scenario section `[rig]`), SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct RigSpec {
    pub contact_model: ContactModel,
    /// Simulation time step (s); `None` takes the contact model's default (see
    /// [`RigSpec::time_step`]).
    pub time_step_s: Option<f64>,
    /// rapier substeps per step (`IntegrationParameters::num_solver_iterations`).
    pub substeps: usize,
    /// Inner PGS iterations per substep (`num_internal_pgs_iterations`); `None` takes the contact
    /// model's default (8 for rolling discs, 4 frictionless: with fewer, the discs' friction and
    /// the closed chain of fingers, object and carriage are not converged and the rig oscillates).
    pub pgs_iterations: Option<usize>,
    /// Load-cell (DAQ) sample rate (Hz); each sample averages the steps since the last one.
    pub sample_rate_hz: f64,
    /// Contact natural frequency (Hz) and damping ratio: stiff, so the disc does not sink into a
    /// jointed phalanx.
    pub contact_frequency_hz: f64,
    pub contact_damping_ratio: f64,
    /// Material density of phalanges and discs (kg/m³) and the plate depth out of plane (m).
    pub density_kg_per_m3: f64,
    pub depth_m: f64,
    /// Body angular damping of the phalanges during the pull (1/s). Not joint damping: it damps a
    /// slow solver oscillation of the sliding fingers with sub-substeps; its bias is measured in
    /// the README (quasi-static angular speeds are ~0.01 rad/s).
    pub phalanx_damping_per_s: f64,
    /// Joint limits (rad): proximal joint [0, max] (the finger cannot fold through the palm), the
    /// others [distal_min, max] (a slight hyperextension allowance so a straight free phalanx is
    /// not pressed against a stop).
    pub joint_max_rad: f64,
    pub distal_joint_min_rad: f64,
    /// Friction coefficient of rolling discs and phalanges (rolling_discs only).
    pub disc_friction: f64,
    /// Where the object starts above the palm before the grasp phase (m above r + t_p).
    pub start_gap_m: f64,
    /// Longest grasp phase (s) and the speed under which the grasp counts as settled (m/s).
    pub grasp_max_time_s: f64,
    pub settle_speed_m_per_s: f64,
    /// The object counts as snapped out of its quasi-static equilibrium (the rig's counterpart of
    /// the static model's fold) when it moves across the pull direction this many times faster
    /// than along it: |dv/du| above this.
    pub snap_dv_du: f64,
    /// Blow-up detection: runaway speed (m/s) and penetration (m) bounds.
    pub max_speed_m_per_s: f64,
    pub max_penetration_m: f64,
}

impl Default for RigSpec {
    fn default() -> Self {
        RigSpec {
            contact_model: ContactModel::RollingDiscs,
            time_step_s: None,
            substeps: 4,
            pgs_iterations: None,
            sample_rate_hz: 100.0,
            contact_frequency_hz: 1e4,
            contact_damping_ratio: 1.0,
            density_kg_per_m3: 2700.0,
            depth_m: 10e-3,
            phalanx_damping_per_s: 200.0,
            joint_max_rad: 170f64.to_radians(),
            distal_joint_min_rad: -10f64.to_radians(),
            disc_friction: 1.0,
            start_gap_m: 6.5e-3,
            grasp_max_time_s: 4.0,
            settle_speed_m_per_s: 1e-5,
            snap_dv_du: 10.0,
            max_speed_m_per_s: 50.0,
            max_penetration_m: 2e-3,
        }
    }
}

impl RigSpec {
    /// The time step in use (s).
    pub fn time_step(&self) -> f64 {
        self.time_step_s
            .unwrap_or(self.contact_model.default_time_step_s())
    }

    /// The inner PGS iterations in use.
    pub fn pgs(&self) -> usize {
        self.pgs_iterations
            .unwrap_or(self.contact_model.default_pgs_iterations())
    }
}

/// Why a rig run failed.
#[derive(Debug, thiserror::Error)]
pub enum RigError {
    #[error("scenario `{scenario}`: the simulation blew up at t = {time_s:.4} s (u = {u_mm:.3} mm): {quantity} = {value:.4e}, limit {limit:.4e}")]
    BlowUp {
        scenario: String,
        time_s: f64,
        u_mm: f64,
        quantity: String,
        value: f64,
        limit: f64,
    },
    #[error("scenario `{scenario}`: the object did not settle in a grasp within {time_s:.2} s (speed {speed_m_per_s:.3e} m/s, {contacts} contacts)")]
    NotSettled {
        scenario: String,
        time_s: f64,
        speed_m_per_s: f64,
        contacts: usize,
    },
    #[error("scenario `{scenario}`: the rig supports at most {max} phalanges per finger (rapier collision groups), the hand has {n}")]
    TooManyPhalanges {
        scenario: String,
        n: usize,
        max: usize,
    },
    #[error("scenario `{scenario}`: interrupted at t = {time_s:.3} s (u = {u_mm:.3} mm)")]
    Interrupted {
        scenario: String,
        time_s: f64,
        u_mm: f64,
    },
    #[error("recording interrupted: {0}")]
    Sink(#[from] std::io::Error),
}
