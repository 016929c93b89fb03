//! Seeded perturbations of a repeated measurement, like a real rig's from one run to the next:
//! where the object starts, the constant-force generator's tension and the load cell's sensor
//! noise, drawn from ChaCha8 so that the same seed gives the same numbers on every machine.

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Gaussian noise added to every load-cell sample along W.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadCellNoise {
    /// Standard deviation (N).
    pub sd_n: f64,
    /// The seed of its random numbers.
    pub seed: u64,
    /// Which of the seed's streams it draws from.
    pub stream: u64,
}

/// Half-width of the uniform start offset along W about the static grasp equilibrium (m): the
/// paper's measurements start at Y = 73.5 mm (the object on the palm), its model at 74.16 mm.
pub const START_SPREAD_M: f64 = 0.6e-3;

/// The start stays at least this far above the palm (m): the carriage puts the object into the
/// hand, not into the palm.
pub const START_PALM_CLEARANCE_M: f64 = 0.05e-3;

/// Half-width of the uniform relative error of the constant-force generator's tension: a
/// spring-loaded mechanism set to F_a repeats within a few per cent.
pub const TENSION_SPREAD_REL: f64 = 0.03;

/// Standard deviation of the load cell's sensor noise (N): the paper's stated accuracy, 0.2 N,
/// taken as the 95 % (2σ) band of each sample.
pub const LOAD_CELL_NOISE_SD_N: f64 = 0.1;

/// What one repeat of the measurement changes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Perturbation {
    /// The repeat's number, 1-based.
    pub index: usize,
    /// Where the carriage starts along W from the static grasp equilibrium (m).
    pub start_offset_m: f64,
    /// The cable tension is F_a times this.
    pub tension_factor: f64,
    /// The load cell's noise.
    pub noise: LoadCellNoise,
}

impl Perturbation {
    /// Repeat `index` (1-based) of `seed`: a start offset uniform within ±[`START_SPREAD_M`]
    /// (its lower end no closer to the palm than `palm_gap_m` less [`START_PALM_CLEARANCE_M`]; the
    /// palm gap is Y_eq − r − t_p), a tension factor uniform within 1 ± [`TENSION_SPREAD_REL`],
    /// and noise of [`LOAD_CELL_NOISE_SD_N`] on its own stream. Each repeat draws from streams
    /// 2 `index` and 2 `index` + 1 of the seed, so a repeat's numbers do not depend on how many are run.
    pub fn draw(seed: u64, index: usize, palm_gap_m: f64) -> Perturbation {
        let mut d = Draws::new(seed, 2 * index as u64);
        let lowest = -(palm_gap_m - START_PALM_CLEARANCE_M).max(0.0);
        let start_offset_m = d.symmetric(START_SPREAD_M).max(lowest);
        let tension_factor = 1.0 + d.symmetric(TENSION_SPREAD_REL);
        Perturbation {
            index,
            start_offset_m,
            tension_factor,
            noise: LoadCellNoise {
                sd_n: LOAD_CELL_NOISE_SD_N,
                seed,
                stream: 2 * index as u64 + 1,
            },
        }
    }
}

/// A seeded source of uniform and normal numbers (ChaCha8, Box–Muller).
pub struct Draws(ChaCha8Rng);

impl Draws {
    /// The stream `stream` of `seed`: different streams of one seed are independent.
    pub fn new(seed: u64, stream: u64) -> Draws {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        Draws(rng)
    }

    /// Uniform in [0, 1), 53 bits.
    pub fn unit(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [−half_width, half_width).
    pub fn symmetric(&mut self, half_width: f64) -> f64 {
        half_width * (2.0 * self.unit() - 1.0)
    }

    /// Standard normal (Box–Muller; one of the pair).
    pub fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.unit(); // in (0, 1]
        let u2 = self.unit();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_are_seeded_and_normal_has_unit_spread() {
        let a: Vec<f64> = (0..5).map(|_| Draws::new(7, 1).unit()).collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]), "same seed, same number");
        assert_ne!(Draws::new(7, 1).unit(), Draws::new(7, 2).unit());
        assert_ne!(Draws::new(7, 1).unit(), Draws::new(8, 1).unit());
        let mut d = Draws::new(3, 0);
        let x: Vec<f64> = (0..20000).map(|_| d.normal()).collect();
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64;
        assert!(
            mean.abs() < 0.03 && (var.sqrt() - 1.0).abs() < 0.03,
            "{mean} {var}"
        );
    }
}
