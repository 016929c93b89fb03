//! The hand description (paper Fig. 1, Fig. 3, Table 2): two identical planar fingers of N
//! phalanges on a flat palm, each driven by a cable over pulleys. Immutable, SI units throughout
//! (m, N, N·m, rad).
//!
//! Beyond the paper's idealised finger (section 4: "ignores the return springs or mechanical
//! stops"), each joint may have a torsion return spring and mechanical stops ([`Joint`]), and the
//! actuator may hold its position once the grasp has settled ([`Actuation`]). The defaults are
//! the paper's finger with the rig's stops, which the paper's grasps never reach.
//!
//! Frame: x along the palm, y out of it. The proximal joints sit at (−B, 0) and (+B, 0); the palm
//! surface is the line y = t_p. The right finger is the reference; the left finger is its mirror
//! image in x = 0 (Eq. 4, A = diag((−1)^i, 1)).

/// Largest number of phalanges per finger the model accepts. The finger solver's configurations
/// hold this many entries per array and are copied in its inner loops, so the bound is kept
/// small: 8.
pub const MAX_PHALANGES: usize = 8;

/// Geometry and transmission of a two-finger underactuated hand, in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Hand {
    /// B: half the distance between the proximal joints (m).
    pub half_palm_width_m: f64,
    /// t = t_p: thickness of palm and phalanges, centre line to contact surface (m).
    pub thickness_m: f64,
    /// F_a: the constant cable tension (N).
    pub cable_tension_n: f64,
    /// l_j: phalanx lengths, proximal first (m).
    pub phalanx_lengths_m: Vec<f64>,
    /// r_j: pulley radii, proximal first (m). R_j = r_j / r_1.
    pub pulley_radii_m: Vec<f64>,
    /// Each joint's return spring and stops, proximal first (one per phalanx).
    pub joints: Vec<Joint>,
    /// How the actuator drives the cable.
    pub actuation: Actuation,
    /// Whether the square tip corner of the distal phalanx can hold the object, as on the rig's
    /// and most real fingers. False: the paper's model, in which a contact ends at the fingertip
    /// (Eq. 8, 0 < p < l) and a curve ends there.
    pub fingertip_corner: bool,
    /// Whether a free phalanx is the finite plate it is on the rig and on real fingers: its gap
    /// is the object's distance to the plate, so the object may lie beyond the line of a free
    /// phalanx past its distal joint (a joint in hyperextension). False: the paper's model, the
    /// gap to the phalanx's infinite line (Eq. 10), in which a curve ends where a free phalanx
    /// lines up with the touching one after it.
    pub finite_phalanges: bool,
}

/// One joint's torsion return spring and mechanical stops. Angles are the relative joint angle
/// θ_j, flexion positive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint {
    /// k_j: torsion spring stiffness (N·m/rad); its torque is −k_j (θ_j − θ_0,j).
    pub stiffness_nm_per_rad: f64,
    /// θ_0,j: the angle at which the spring exerts no torque (rad).
    pub rest_angle_rad: f64,
    /// The lower stop (rad): the joint cannot extend beyond it.
    pub min_rad: f64,
    /// The upper stop (rad): the joint cannot flex beyond it.
    pub max_rad: f64,
}

impl Joint {
    /// Today's rig stops without a spring: the proximal joint [0°, 170°] (the finger cannot fold
    /// through the palm), the others [−10°, 170°] (a slight hyperextension allowance).
    pub fn default_for(j: usize) -> Joint {
        Joint {
            stiffness_nm_per_rad: 0.0,
            rest_angle_rad: 0.0,
            min_rad: if j == 0 { 0.0 } else { -10f64.to_radians() },
            max_rad: 170f64.to_radians(),
        }
    }

    /// The spring's torque on the joint at angle `theta_rad`, −k (θ − θ_0) (N·m, flexion
    /// positive).
    pub fn spring_torque_nm(&self, theta_rad: f64) -> f64 {
        if self.stiffness_nm_per_rad == 0.0 {
            return 0.0;
        }
        -self.stiffness_nm_per_rad * (theta_rad - self.rest_angle_rad)
    }

    /// The spring's energy at `theta_rad`, ½ k (θ − θ_0)² (J).
    pub fn spring_energy_j(&self, theta_rad: f64) -> f64 {
        let d = theta_rad - self.rest_angle_rad;
        0.5 * self.stiffness_nm_per_rad * d * d
    }
}

/// The stiffness with which both halves represent a locked actuator (N/m): 100 N/mm, a short
/// synthetic tendon. A stable grasp is form-closed when the actuator locks (paper section 7.2),
/// so a rigid lock has no finite F_h: F_h grows in proportion to the stiffness (the guide's real-fingers chapter), and
/// both halves use this one stiff cable for the lock. The rig takes a 1 ms time step for it
/// ([`RigSpec::fit_to`](crate::model::RigSpec::fit_to)).
pub const LOCKED_CABLE_STIFFNESS_N_PER_M: f64 = 1e5;

/// How the actuator drives each finger's cable (scenario key `[hand] actuation`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Actuation {
    /// The paper's spring-loaded constant-force generator: the tension is F_a at all times.
    #[default]
    ConstantTension,
    /// The actuator holds its position once the grasp has settled, and the cable between them is
    /// a spring: T = max(0, F_a − k Δs), Δs = Σ r_j Δθ_j the cable taken up since the grasp
    /// settled (flexion positive).
    ElasticCable {
        /// k (N/m).
        stiffness_n_per_m: f64,
    },
    /// The actuator holds its position once the grasp has settled and the cable does not
    /// stretch: Σ r_j θ_j cannot fall below its settled value, and the tension (≥ 0) is its
    /// multiplier. The limit k → ∞ of the elastic cable.
    Locked,
}

impl Actuation {
    /// The name in scenario files: `constant_tension`, `elastic_cable`, `locked`.
    pub fn name(&self) -> &'static str {
        match self {
            Actuation::ConstantTension => "constant_tension",
            Actuation::ElasticCable { .. } => "elastic_cable",
            Actuation::Locked => "locked",
        }
    }

    /// Whether the actuator holds its position after the grasp (elastic or locked cable).
    pub fn holds_position(&self) -> bool {
        !matches!(self, Actuation::ConstantTension)
    }

    /// The stiffness of the cable between a held actuator and the finger (N/m): the elastic
    /// cable's, or [`LOCKED_CABLE_STIFFNESS_N_PER_M`] for the lock; `None` at constant tension.
    pub fn held_stiffness_n_per_m(&self) -> Option<f64> {
        match self {
            Actuation::ConstantTension => None,
            Actuation::ElasticCable { stiffness_n_per_m } => Some(*stiffness_n_per_m),
            Actuation::Locked => Some(LOCKED_CABLE_STIFFNESS_N_PER_M),
        }
    }
}

impl Hand {
    /// The paper's idealised hand: no springs, today's stops, constant tension.
    pub fn new(
        half_palm_width_m: f64,
        thickness_m: f64,
        cable_tension_n: f64,
        phalanx_lengths_m: Vec<f64>,
        pulley_radii_m: Vec<f64>,
    ) -> Hand {
        let joints = (0..phalanx_lengths_m.len())
            .map(Joint::default_for)
            .collect();
        Hand {
            half_palm_width_m,
            thickness_m,
            cable_tension_n,
            phalanx_lengths_m,
            pulley_radii_m,
            joints,
            actuation: Actuation::ConstantTension,
            fingertip_corner: false,
            finite_phalanges: false,
        }
    }

    /// Whether any joint has a return spring.
    pub fn has_springs(&self) -> bool {
        self.joints.iter().any(|j| j.stiffness_nm_per_rad != 0.0)
    }

    /// Number of phalanges per finger, N.
    pub fn phalanges(&self) -> usize {
        self.phalanx_lengths_m.len()
    }

    /// L = Σ l_j, the length of one finger (m).
    pub fn finger_length_m(&self) -> f64 {
        self.phalanx_lengths_m.iter().sum()
    }

    /// T_a = r_1 F_a, the actuation torque at the proximal joint (N·m) (Eqs. 24-26).
    pub fn actuation_torque_nm(&self) -> f64 {
        self.pulley_radii_m[0] * self.cable_tension_n
    }

    /// R_j = r_j / r_1, the transmission ratio of joint j (0-based) (Eq. 20; R_1 = 1).
    pub fn ratio(&self, j: usize) -> f64 {
        self.pulley_radii_m[j] / self.pulley_radii_m[0]
    }

    /// S_hand = 2L + 2B, the span of the hand (Eq. 1).
    pub fn span_m(&self) -> f64 {
        2.0 * self.finger_length_m() + 2.0 * self.half_palm_width_m
    }

    /// T_a / L, the force that normalises F_h in Q_hold (Eq. 2) (N).
    pub fn force_scale_n(&self) -> f64 {
        self.actuation_torque_nm() / self.finger_length_m()
    }

    /// The same hand with every length multiplied by `factor`. Forces are unchanged by this:
    /// torques scale with the lengths, so spring stiffnesses (N·m/rad) scale by `factor` and a
    /// cable stiffness (N/m) by 1/`factor`.
    pub fn scaled(&self, factor: f64) -> Hand {
        let actuation = match self.actuation {
            Actuation::ElasticCable { stiffness_n_per_m } => Actuation::ElasticCable {
                stiffness_n_per_m: stiffness_n_per_m / factor,
            },
            other => other,
        };
        Hand {
            half_palm_width_m: self.half_palm_width_m * factor,
            thickness_m: self.thickness_m * factor,
            cable_tension_n: self.cable_tension_n,
            phalanx_lengths_m: self.phalanx_lengths_m.iter().map(|l| l * factor).collect(),
            pulley_radii_m: self.pulley_radii_m.iter().map(|r| r * factor).collect(),
            joints: self
                .joints
                .iter()
                .map(|j| Joint {
                    stiffness_nm_per_rad: j.stiffness_nm_per_rad * factor,
                    ..*j
                })
                .collect(),
            actuation,
            fingertip_corner: self.fingertip_corner,
            finite_phalanges: self.finite_phalanges,
        }
    }

    /// The same hand with another cable tension.
    pub fn with_tension(&self, cable_tension_n: f64) -> Hand {
        Hand {
            cable_tension_n,
            ..self.clone()
        }
    }

    /// Transmission ratios by Eq. 20 of the paper: R_j = Σ_{n≥j} l_n / L, as pulley radii with
    /// the given proximal radius r_1.
    pub fn eq20_pulley_radii(phalanx_lengths: &[f64], r1: f64) -> Vec<f64> {
        let total: f64 = phalanx_lengths.iter().sum();
        (0..phalanx_lengths.len())
            .map(|j| r1 * phalanx_lengths[j..].iter().sum::<f64>() / total)
            .collect()
    }
}
