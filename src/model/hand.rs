//! The hand description (paper Fig. 1, Fig. 3, Table 2): two identical planar fingers of N
//! phalanges on a flat palm, driven by one cable over pulleys. Immutable, SI units throughout
//! (m, N, N·m, rad).
//!
//! Frame: x along the palm, y out of it. The proximal joints sit at (−B, 0) and (+B, 0); the palm
//! surface is the line y = t_p. The right finger is the reference; the left finger is its mirror
//! image in x = 0 (Eq. 4, A = diag((−1)^i, 1)).

/// Largest number of phalanges per finger the model accepts.
pub const MAX_PHALANGES: usize = 16;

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
}

impl Hand {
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

    /// The same hand with every length multiplied by `factor` (forces are unchanged by this).
    pub fn scaled(&self, factor: f64) -> Hand {
        Hand {
            half_palm_width_m: self.half_palm_width_m * factor,
            thickness_m: self.thickness_m * factor,
            cable_tension_n: self.cable_tension_n,
            phalanx_lengths_m: self.phalanx_lengths_m.iter().map(|l| l * factor).collect(),
            pulley_radii_m: self.pulley_radii_m.iter().map(|r| r * factor).collect(),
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
