//! The virtual rig's settings (scenario section `[rig]`), SI units: what the rig builds and how
//! it runs. Every number the rig uses is a field here or a named constant in `rig`, with its
//! reason.

use super::hand::{Actuation, Hand};
use serde::{Deserialize, Serialize};
use std::fmt;

/// How the object touches the phalanges.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
#[value(rename_all = "snake_case")]
pub enum ContactModel {
    /// Coaxial discs, one per phalanx, free to rotate on a common axle, each colliding only with
    /// its own phalanx, with friction so that they roll: kinematically and kinetically equivalent
    /// to frictionless sliding (section 5.2). The paper's rig.
    RollingDiscs,
    /// One disc, zero friction on both colliders (combine rule Min).
    Frictionless,
    /// One disc with Coulomb friction: `friction_coefficient` on the phalanges and
    /// `palm_friction_coefficient` on the palm (combine rule Min, so the pair's coefficient is the
    /// scenario's). The object does not turn (the carriage's rod holds it), so friction acts in
    /// full: what the frictionless static model cannot predict.
    Coulomb,
}

impl fmt::Display for ContactModel {
    /// The scenario file's and the command line's name (`rolling_discs`), from serde.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        super::write_serde_name(self, f)
    }
}

impl ContactModel {
    /// The time step this contact model needs by default (s): with the frictionless disc the
    /// slowly closing contact gains of the three-phalanx hand land within 0.38 mm of the static
    /// model at 3.5 ms (0.49 mm at 4 ms, 0.73 mm at 5 ms); the rolling discs reach 0.31 mm at
    /// 5 ms (measured on the shipped hands: the guide's chapter on the virtual rig).
    pub fn default_time_step_s(self) -> f64 {
        match self {
            ContactModel::RollingDiscs => 5e-3,
            ContactModel::Frictionless | ContactModel::Coulomb => 3.5e-3,
        }
    }

    /// Inner solver iterations this contact model needs by default: with one, the contact
    /// forces of several touching phalanges and the joints of the closed chain are not converged
    /// and the rig oscillates (contacts flicker near a loss, free phalanges chatter).
    pub fn default_pgs_iterations(self) -> usize {
        match self {
            ContactModel::RollingDiscs => 8,
            ContactModel::Frictionless | ContactModel::Coulomb => 4,
        }
    }
}

/// Which rig is built (`[rig] setup`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RigSetup {
    /// Both fingers; the object settles freely in the grasp, then a carriage pulls it along W
    /// and leaves it free across W (the EURON-style virtual test).
    #[default]
    TwoFingers,
    /// The paper's physical set-up (section 5.2, Fig. 4): the right finger only; the object sits
    /// on the linear motor's carriage from the start, held rigidly across W (on the symmetry
    /// line, W = 90° only) and through the load cell's spring along W; the load cell reads that
    /// spring's force, the finger's share of the grasp.
    OneFinger,
}

impl fmt::Display for RigSetup {
    /// The scenario file's name (`two_fingers`, `one_finger`), from serde.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        super::write_serde_name(self, f)
    }
}

/// The default stiffness of the one-finger rig's load cell along the pull (N/m): 20 N/mm, a
/// parallel-plate load cell of two guided spring-steel plates (E = 200 GPa) 30 mm long, 10 mm
/// wide and 0.5 mm thick has 2 · 12 E I / L³ = 18.5 N/mm and reaches ~0.9 mm/m of strain under
/// the gauges at 10 N; stable and within the curve gate at the default time step (the guide's virtual-rig chapter).
pub const DEFAULT_LOAD_CELL_STIFFNESS_N_PER_M: f64 = 2e4;

/// Settings of the rig (scenario section `[rig]`), SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct RigSpec {
    /// Which rig is built: both fingers (default) or the paper's one-finger set-up.
    pub setup: RigSetup,
    /// The one-finger rig's load cell stiffness along the pull (N/m): the object hangs on the
    /// carriage through this spring, and the load cell reads k · deflection.
    pub load_cell_stiffness_n_per_m: f64,
    /// How the object touches the phalanges.
    pub contact_model: ContactModel,
    /// Simulation time step (s); `None` takes the default (see [`RigSpec::time_step`]).
    pub time_step_s: Option<f64>,
    /// rapier substeps per step (`IntegrationParameters::num_solver_iterations`); `None` takes
    /// the default (see [`RigSpec::substeps`]).
    pub substeps: Option<usize>,
    /// Set by [`RigSpec::fit_to`]: the hand has two phalanges per finger and a constant cable
    /// tension, the hands the pull's coarse step [`COARSE_TIME_STEP_S`] was measured on. The
    /// acceleration test and the grasp range clear it: their runs were measured at the finer
    /// step (at the coarse one the accelerated grasp blows up, the grasp range changes).
    pub coarse_step_hand: bool,
    /// Set by [`RigSpec::fit_to`]: the hand's phalanges per finger (2 until then), which scale
    /// the default PGS iterations ([`RigSpec::pgs`]).
    pub fitted_phalanges: usize,
    /// Inner PGS iterations per substep (`num_internal_pgs_iterations`); `None` takes the contact
    /// model's default (8 for rolling discs, 4 frictionless: with fewer, the discs' friction and
    /// the closed chain of fingers, object and carriage are not converged and the rig oscillates).
    pub pgs_iterations: Option<usize>,
    /// Load-cell (DAQ) sample rate (Hz); each sample averages the steps since the last one.
    pub sample_rate_hz: f64,
    /// Contact natural frequency (Hz): stiff, so the disc does not sink into a jointed phalanx.
    pub contact_frequency_hz: f64,
    /// Contact damping ratio (critical: no bounce).
    pub contact_damping_ratio: f64,
    /// Material density of phalanges and discs (kg/m³).
    pub density_kg_per_m3: f64,
    /// The plate depth out of plane (m).
    pub depth_m: f64,
    /// Body angular damping of the phalanges during the pull (1/s). Not joint damping: it damps a
    /// slow solver oscillation of the sliding fingers with sub-substeps; its bias is measured in
    /// the guide's virtual-rig chapter (quasi-static angular speeds are ~0.01 rad/s).
    pub phalanx_damping_per_s: f64,
    /// A joint counts as on its stop within this angle of it (rad): rapier's limit yields a
    /// little past a stop under load, and the joint bounces on it between substeps.
    pub stop_on_rad: f64,
    /// A joint on its stop leaves it beyond this angle from it (rad).
    pub stop_off_rad: f64,
    /// Friction coefficient of rolling discs and phalanges (rolling_discs only): high, so that
    /// the discs roll instead of slipping.
    pub disc_friction: f64,
    /// Coulomb friction coefficient μ of the phalanges on the object (`coulomb` only; rapier has
    /// one coefficient, no static/dynamic split).
    pub friction_coefficient: f64,
    /// Coulomb friction coefficient of the palm on the object (`coulomb` only); μ when `None`.
    pub palm_friction_coefficient: Option<f64>,
    /// Where the object starts above the palm before the grasp phase (m above r + t_p).
    pub start_gap_m: f64,
    /// Longest grasp phase (s).
    pub grasp_max_time_s: f64,
    /// Shortest grasp phase (s): the fingers close from their start pose for this long before a
    /// calm object counts as a settled grasp (a calm object at the start is not yet grasped).
    pub grasp_min_time_s: f64,
    /// The speed under which the object counts as calm (m/s).
    pub settle_speed_m_per_s: f64,
    /// How long the object must stay calm for the grasp to count as settled (s): 20 steps at the
    /// default time step, longer than one period of the object's settling oscillation.
    pub settle_calm_s: f64,
    /// Linear damping of the free object during the grasp phase only (1/s): it settles in the
    /// grasp within ~0.5 s instead of oscillating in the undamped contact springs.
    pub grasp_object_damping_per_s: f64,
    /// Smallest angular damping of the phalanges during the grasp phase (1/s), whatever the
    /// pull's [`RigSpec::phalanx_damping_per_s`]: closing fingers must not bounce off the object.
    pub grasp_min_phalanx_damping_per_s: f64,
    /// Steady time after the carriage is attached and before it moves (s): the prismatic joint's
    /// constraint settles, so the first load-cell sample is the grasp's, not a transient.
    pub carriage_hold_s: f64,
    /// Contact hysteresis: a phalanx starts touching when its contact force exceeds
    /// `touch_on_rel` · T_a / L and stops below `touch_off_rel` · T_a / L, so that solver noise on a
    /// vanishing contact force gives one event, not a flicker.
    pub touch_on_rel: f64,
    /// See [`RigSpec::touch_on_rel`].
    pub touch_off_rel: f64,
    /// The pull ends this far past the loss of the last contact (m): the object is out of the
    /// hand, not momentarily free.
    pub release_travel_m: f64,
    /// The object counts as snapped out of its quasi-static equilibrium (the rig's counterpart of
    /// the static model's fold) when it moves across the pull direction this many times faster
    /// than along it: |dv/du| above this.
    pub snap_dv_du: f64,
    /// Blow-up detection: runaway speed bound (m/s).
    pub max_speed_m_per_s: f64,
    /// Blow-up detection: penetration bound (m).
    pub max_penetration_m: f64,
    /// Whether the two fingers' phalanges collide with each other (`[rig] finger_collisions`),
    /// as in a hand whose fingers share one plane. Off by default: the fingers pass each other,
    /// as interdigitated fingers do and as the static model assumes (it has no finger-finger
    /// contact). Long fingers on a small object wrap past the symmetry line, and their static
    /// grasp then puts the two fingers through each other: with collisions on, the rig starts
    /// that grasp with the fingers inside each other and flings the object (11 of 34 random
    /// hands of the campaign seeded 42 blew up so at start-up).
    pub finger_collisions: bool,
    /// Whether the fingertips stop at y = 0, the palm's mid-plane and the joints' height: the
    /// static model's Eq. 15 (the centre-line fingertip above y = 0). Off by default (the
    /// phalanges touch only the object and pass into the palm); `handrig grasp-range` turns it on,
    /// so that the two compare on small objects, where the fingertips reach down to the palm.
    pub fingertip_floor: bool,
    /// How the grasp stage judges the object calm: by rapier's velocity of the object (`None`,
    /// the pull's rule), or by its net displacement over this window (s), which does not count
    /// the micrometre jitter of an object wedged between palm and fingers (rapier's velocity of
    /// it is the residual of an unconverged closed chain, mm/s while it stands still).
    pub settle_window_s: Option<f64>,
}

impl Default for RigSpec {
    fn default() -> Self {
        RigSpec {
            setup: RigSetup::TwoFingers,
            load_cell_stiffness_n_per_m: DEFAULT_LOAD_CELL_STIFFNESS_N_PER_M,
            contact_model: ContactModel::RollingDiscs,
            time_step_s: None,
            substeps: None,
            coarse_step_hand: false,
            fitted_phalanges: 2,
            pgs_iterations: None,
            sample_rate_hz: 100.0,
            contact_frequency_hz: 1e4,
            contact_damping_ratio: 1.0,
            density_kg_per_m3: 2700.0,
            depth_m: 10e-3,
            phalanx_damping_per_s: 200.0,
            stop_on_rad: 0.05f64.to_radians(),
            stop_off_rad: 0.2f64.to_radians(),
            disc_friction: 1.0,
            friction_coefficient: 0.3,
            palm_friction_coefficient: None,
            start_gap_m: 6.5e-3,
            grasp_max_time_s: 4.0,
            grasp_min_time_s: 0.5,
            settle_speed_m_per_s: 1e-5,
            settle_calm_s: 0.1,
            grasp_object_damping_per_s: 20.0,
            grasp_min_phalanx_damping_per_s: 5.0,
            carriage_hold_s: 0.2,
            touch_on_rel: 6e-3,
            touch_off_rel: 3e-3,
            release_travel_m: 1e-3,
            snap_dv_du: 10.0,
            max_speed_m_per_s: 50.0,
            max_penetration_m: 2e-3,
            finger_collisions: false,
            fingertip_floor: false,
            settle_window_s: None,
        }
    }
}

/// The largest friction coefficient a scenario may ask for: above it rubber on rough metal ends
/// and a typing error begins.
pub const MAX_FRICTION_COEFFICIENT: f64 = 2.0;

/// The stiffest held cable (N/m) that the default time steps keep stable: the rig applies the
/// cable's torque explicitly, once per step, and a stiffer cable oscillates between the fingers
/// or blows up (measured on the shipped hands).
pub const STIFFEST_CABLE_AT_DEFAULT_STEP_N_PER_M: f64 = 2e4;

/// The default time step (s) of a two-finger pull of a two-phalanx hand at constant tension on
/// rolling discs: the coarsest that passes every row of the curve gate for those hands (the
/// paper's, with return springs, with the flexion stop; measured; the guide's virtual-rig chapter), in
/// 0.46 of the 5 ms × 4 step's time. A three-phalanx hand at 10 ms chatters (its contacts
/// flicker, the grasp does not settle, whatever the substeps), an elastic cable at 5 N/mm fails
/// the 30° RMS (its torque is explicit per step), and the frictionless disc settles 0.12 mm deep
/// in the grasp (more than the 0.1 mm the pulls are held to; the settled grasp sinks with the
/// substep), so they keep the finer defaults.
pub const COARSE_TIME_STEP_S: f64 = 10e-3;

/// The substeps of [`COARSE_TIME_STEP_S`]: 2 ring at the 90° release (+80-94 % on the peak).
pub const COARSE_SUBSTEPS: usize = 3;

/// The default substeps per step, but for [`COARSE_SUBSTEPS`].
pub const DEFAULT_SUBSTEPS: usize = 4;

impl RigSpec {
    /// Fit the settings to `hand`: note whether it is a hand of the coarse pull step
    /// ([`COARSE_TIME_STEP_S`]); with a held cable stiffer than
    /// [`STIFFEST_CABLE_AT_DEFAULT_STEP_N_PER_M`] and no time step given, the default step
    /// shrinks in proportion to the stiffness (a locked actuator: 1 ms).
    pub fn fit_to(&mut self, hand: &Hand) {
        self.coarse_step_hand =
            hand.phalanges() == 2 && hand.actuation == Actuation::ConstantTension;
        self.fitted_phalanges = hand.phalanges();
        let Some(k) = hand.actuation.held_stiffness_n_per_m() else {
            return;
        };
        if self.time_step_s.is_none() && k > STIFFEST_CABLE_AT_DEFAULT_STEP_N_PER_M {
            let default = self.contact_model.default_time_step_s();
            self.time_step_s = Some(default * STIFFEST_CABLE_AT_DEFAULT_STEP_N_PER_M / k);
        }
    }

    /// Whether the coarse pull step applies: a hand it was measured on ([`RigSpec::fit_to`]),
    /// neither the step nor the substeps given, rolling discs, both fingers (the one-finger rig
    /// hangs the object on its load cell's spring).
    fn coarse(&self) -> bool {
        self.coarse_step_hand
            && self.time_step_s.is_none()
            && self.substeps.is_none()
            && self.contact_model == ContactModel::RollingDiscs
            && !self.one_finger()
    }

    /// The time step in use (s): the scenario's, or [`COARSE_TIME_STEP_S`] where it applies, or
    /// the contact model's default.
    pub fn time_step(&self) -> f64 {
        match (self.time_step_s, self.coarse()) {
            (Some(dt), _) => dt,
            (None, true) => COARSE_TIME_STEP_S,
            (None, false) => self.contact_model.default_time_step_s(),
        }
    }

    /// The substeps in use: the scenario's, or [`COARSE_SUBSTEPS`] with the coarse step, or
    /// [`DEFAULT_SUBSTEPS`].
    pub fn substeps(&self) -> usize {
        match (self.substeps, self.coarse()) {
            (Some(n), _) => n,
            (None, true) => COARSE_SUBSTEPS,
            (None, false) => DEFAULT_SUBSTEPS,
        }
    }

    /// The friction coefficients (phalanges, palm) on the object under this contact model:
    /// zero unless it is [`ContactModel::Coulomb`] (the rolling discs' own friction only makes
    /// them roll; see [`RigSpec::disc_friction`]).
    pub fn object_friction(&self) -> (f64, f64) {
        match self.contact_model {
            ContactModel::Coulomb => (
                self.friction_coefficient,
                self.palm_friction_coefficient
                    .unwrap_or(self.friction_coefficient),
            ),
            _ => (0.0, 0.0),
        }
    }

    /// Whether the frictionless static model is the rig's reference: no friction on the object.
    pub fn static_model_is_reference(&self) -> bool {
        self.object_friction() == (0.0, 0.0)
    }

    /// Whether this is the paper's one-finger set-up.
    pub fn one_finger(&self) -> bool {
        self.setup == RigSetup::OneFinger
    }

    /// The inner PGS iterations in use: the scenario's, or the contact model's default for a
    /// two-phalanx finger times the joints beyond the proximal one (N − 1). Projected
    /// Gauss-Seidel passes a contact impulse one body along the chain per iteration, so a longer
    /// chain of touching phalanges needs proportionally more: at the two-phalanx count, the
    /// contact forces of three to five touching phalanges swap back and forth between
    /// neighbours and bias the load cell by several per cent (the random hands of the rig
    /// campaign; the guide's virtual-rig chapter).
    pub fn pgs(&self) -> usize {
        self.pgs_iterations.unwrap_or_else(|| {
            (self.contact_model.default_pgs_iterations()
                * self.fitted_phalanges.max(2).saturating_sub(1))
            .min(64)
        })
    }
}
