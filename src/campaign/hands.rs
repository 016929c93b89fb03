//! The seeded random-hand generator: hands of two to five phalanges whose lengths, pulley radii,
//! palm, thickness and tension a designer might choose ([`HAND_RANGES`]). The same seed and
//! index give the same hand on every machine (ChaCha8, values rounded to what a designer would
//! type: 0.1 mm, 0.01 mm for the pulleys, 0.1 N). Each hand comes with its scenario file, so a
//! campaign's worst case is one `handrig` command away.

use crate::model::{Hand, Joint, Scenario, ScenarioError};
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The ranges the generator draws from (mm, N; uniform unless said).
#[derive(Clone, Copy, Debug)]
pub struct HandRanges {
    /// N, the phalanges per finger (inclusive).
    pub phalanges: (usize, usize),
    /// L = Σ l_j (mm).
    pub finger_length_mm: (f64, f64),
    /// Each phalanx's share of L before normalising: l_j ∝ u_j, u_j uniform in this range, so
    /// the shortest phalanx is at least a fifth of the longest.
    pub length_weight: (f64, f64),
    /// r_1 (mm).
    pub proximal_pulley_mm: f64,
    /// r_{j+1} / r_j.
    pub pulley_step: (f64, f64),
    /// B (mm).
    pub half_palm_width_mm: (f64, f64),
    /// t (mm).
    pub thickness_mm: (f64, f64),
    /// F_a (N).
    pub cable_tension_n: (f64, f64),
    /// The reference object's radius (mm).
    pub reference_radius_mm: (f64, f64),
}

/// The campaign's ranges: N = 2-5, L = 100-250 mm in any split, r_1 = 10 mm with each
/// r_{j+1}/r_j in [0.3, 0.95], B = 10-50 mm, t = 4-12 mm, F_a = 5-50 N, reference radii 20-90 mm
/// (and at most the hand's span over π).
pub const HAND_RANGES: HandRanges = HandRanges {
    phalanges: (2, 5),
    finger_length_mm: (100.0, 250.0),
    length_weight: (0.2, 1.0),
    proximal_pulley_mm: 10.0,
    pulley_step: (0.3, 0.95),
    half_palm_width_mm: (10.0, 50.0),
    thickness_mm: (4.0, 12.0),
    cable_tension_n: (5.0, 50.0),
    reference_radius_mm: (20.0, 90.0),
};

/// One random hand of a campaign, in the designer's units, and its scenario.
#[derive(Clone, Debug)]
pub struct RandomHand {
    /// The campaign's seed.
    pub seed: u64,
    /// Its index in the campaign.
    pub index: u64,
    /// l_j (mm), proximal first.
    pub phalanx_lengths_mm: Vec<f64>,
    /// r_j (mm), proximal first.
    pub pulley_radii_mm: Vec<f64>,
    /// B (mm).
    pub half_palm_width_mm: f64,
    /// t (mm).
    pub thickness_mm: f64,
    /// F_a (N).
    pub cable_tension_n: f64,
    /// The reference object's radius (mm): the pull test's object.
    pub reference_radius_mm: f64,
}

/// A uniform draw in [lo, hi) rounded to `quantum`.
fn uniform(rng: &mut ChaCha8Rng, (lo, hi): (f64, f64), quantum: f64) -> f64 {
    // 53 random bits: a uniform double in [0, 1).
    let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let v = lo + (hi - lo) * u;
    ((v / quantum).round() * quantum).clamp(lo, hi)
}

/// Hand `index` of the campaign seeded with `seed`. Each hand has a stream of its own, so a
/// hand does not depend on how many were drawn before it.
pub fn random_hand(seed: u64, index: u64) -> RandomHand {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index);
    let g = HAND_RANGES;
    let span = (g.phalanges.1 - g.phalanges.0 + 1) as u64;
    let n = g.phalanges.0 + (rng.next_u64() % span) as usize;
    let total_mm = uniform(&mut rng, g.finger_length_mm, 0.1);
    let weights: Vec<f64> = (0..n)
        .map(|_| uniform(&mut rng, g.length_weight, 1e-6))
        .collect();
    let sum: f64 = weights.iter().sum();
    let mut lengths: Vec<f64> = weights
        .iter()
        .map(|w| (total_mm * w / sum * 10.0).round() / 10.0)
        .collect();
    // The rounding's remainder on the proximal phalanx, so that Σ l_j is L as drawn.
    let rest: f64 = lengths[1..].iter().sum();
    lengths[0] = ((total_mm - rest) * 10.0).round() / 10.0;
    let mut radii = vec![g.proximal_pulley_mm];
    for j in 1..n {
        let step = uniform(&mut rng, g.pulley_step, 1e-6);
        radii.push(((radii[j - 1] * step) * 100.0).round() / 100.0);
    }
    let half_palm_width_mm = uniform(&mut rng, g.half_palm_width_mm, 0.1);
    let thickness_mm = uniform(&mut rng, g.thickness_mm, 0.1);
    let cable_tension_n = uniform(&mut rng, g.cable_tension_n, 0.1);
    // Within the hand's span too: π r ≤ 2L + 2B (Eq. 1), which a scenario requires.
    let span_limit = ((2.0 * (total_mm + half_palm_width_mm)) / std::f64::consts::PI).floor();
    let (lo, hi) = g.reference_radius_mm;
    RandomHand {
        seed,
        index,
        phalanx_lengths_mm: lengths,
        pulley_radii_mm: radii,
        half_palm_width_mm,
        thickness_mm,
        cable_tension_n,
        reference_radius_mm: uniform(&mut rng, (lo, hi.min(span_limit)), 1.0),
    }
}

/// Hands `0..count` of the campaign seeded with `seed`.
pub fn random_hands(seed: u64, count: u64) -> Vec<RandomHand> {
    (0..count).map(|i| random_hand(seed, i)).collect()
}

/// Stops wide enough that no grasp reaches them: ±179° on every joint.
pub const WIDE_STOPS_DEG: (f64, f64) = (-179.0, 179.0);

impl RandomHand {
    /// N.
    pub fn phalanges(&self) -> usize {
        self.phalanx_lengths_mm.len()
    }

    /// The scenario's name: `random-<seed>-<index>`.
    pub fn name(&self) -> String {
        format!("random-{}-{}", self.seed, self.index)
    }

    /// The hand with the default stops (what a designer who writes no `joint_limits_deg` gets).
    pub fn hand(&self) -> Hand {
        Hand::new(
            self.half_palm_width_mm * 1e-3,
            self.thickness_mm * 1e-3,
            self.cable_tension_n,
            self.phalanx_lengths_mm.iter().map(|l| l * 1e-3).collect(),
            self.pulley_radii_mm.iter().map(|r| r * 1e-3).collect(),
        )
    }

    /// The hand with [`WIDE_STOPS_DEG`] on every joint: the paper's finger without stops.
    pub fn hand_without_stops(&self) -> Hand {
        let mut hand = self.hand();
        for j in hand.joints.iter_mut() {
            *j = Joint {
                min_rad: WIDE_STOPS_DEG.0.to_radians(),
                max_rad: WIDE_STOPS_DEG.1.to_radians(),
                ..*j
            };
        }
        hand
    }

    /// The hand's scenario file: the reference object, pulls at 30°, 60° and 90°, and the wide
    /// stops when `without_stops`.
    pub fn scenario_toml(&self, without_stops: bool) -> String {
        let list = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let stops = match without_stops {
            true => {
                let pair = format!("[{:?}, {:?}]", WIDE_STOPS_DEG.0, WIDE_STOPS_DEG.1);
                let pairs = vec![pair; self.phalanges()].join(", ");
                format!("joint_limits_deg = [{pairs}]\n")
            }
            false => String::new(),
        };
        format!(
            "# Random hand {index} of the campaign seeded {seed} (handrig::campaign).\n\
             name = \"{name}\"\n\n[hand]\nhalf_palm_width_mm = {b:?}\nthickness_mm = {t:?}\n\
             cable_tension_n = {fa:?}\nphalanx_lengths_mm = [{l}]\npulley_radii_mm = [{r}]\n\
             {stops}\n[object]\nradius_mm = {obj:?}\n\n[pull]\n\
             directions_deg = [30.0, 60.0, 90.0]\nspeed_mm_per_s = 1.76\n",
            index = self.index,
            seed = self.seed,
            name = self.name(),
            b = self.half_palm_width_mm,
            t = self.thickness_mm,
            fa = self.cable_tension_n,
            l = list(&self.phalanx_lengths_mm),
            r = list(&self.pulley_radii_mm),
            obj = self.reference_radius_mm,
        )
    }

    /// The hand's scenario, parsed and validated as a file would be.
    pub fn scenario(&self, without_stops: bool) -> Result<Scenario, ScenarioError> {
        Scenario::from_str_named(&self.scenario_toml(without_stops), &self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_seed_and_index_give_the_same_hand() {
        let a = random_hand(7, 3);
        let b = random_hand(7, 3);
        assert_eq!(a.scenario_toml(false), b.scenario_toml(false));
        assert_ne!(
            a.scenario_toml(false),
            random_hand(7, 4).scenario_toml(false)
        );
    }

    #[test]
    fn every_hand_is_within_the_ranges_and_a_valid_scenario() {
        let g = HAND_RANGES;
        for h in random_hands(20261222, 200) {
            let n = h.phalanges();
            assert!((g.phalanges.0..=g.phalanges.1).contains(&n));
            let l: f64 = h.phalanx_lengths_mm.iter().sum();
            assert!(l >= g.finger_length_mm.0 - 1e-9 && l <= g.finger_length_mm.1 + 1e-9);
            assert_eq!(h.pulley_radii_mm[0], g.proximal_pulley_mm);
            for j in 1..n {
                let step = h.pulley_radii_mm[j] / h.pulley_radii_mm[j - 1];
                assert!(step > 0.29 && step < 0.96, "{step}");
            }
            assert!(h.half_palm_width_mm < l);
            for stops in [false, true] {
                let s = h
                    .scenario(stops)
                    .unwrap_or_else(|e| panic!("{}: {e}", h.name()));
                assert_eq!(s.hand.phalanges(), n);
            }
        }
    }
}
