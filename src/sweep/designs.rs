//! The designs of a sweep, in their deterministic order: the Cartesian product of the listed
//! values and ranges (the first `[[vary]]` entry varying slowest), crossed with one set of
//! sampled points over the sampled keys: a Latin hypercube or a scrambled Sobol sequence. `design_id = p × S + s` for product index `p` and sample
//! index `s` of `S` samples. A design is computed from its id alone, so no list of designs is
//! ever held in memory.

use super::keys::{Input, Kind, ScenarioKey};
use super::Sweep;
use crate::model::{Scenario, ScenarioError};
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use toml_edit::Item;

/// How the sampled keys' points are drawn (`[sampling] method`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Method {
    /// A seeded Latin hypercube: one point per 1/n stratum of each key.
    LatinHypercube,
    /// Burley's Owen-scrambled Sobol sequence, seeded: low discrepancy in every prefix of
    /// 2^k points.
    Sobol,
}

impl Method {
    /// Every method, by its name in sweep files.
    pub(super) const ALL: [(&'static str, Method); 2] = [
        ("latin_hypercube", Method::LatinHypercube),
        ("sobol", Method::Sobol),
    ];

    /// The method of a name in a sweep file.
    pub(super) fn named(name: &str) -> Option<Method> {
        Method::ALL
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, m)| *m)
    }

    /// The names, for messages: `"latin_hypercube", "sobol"`.
    pub(super) fn names() -> String {
        let n: Vec<String> = Method::ALL.iter().map(|(n, _)| format!("{n:?}")).collect();
        n.join(", ")
    }
}

/// The most samples of a Sobol sweep: `sobol_burley`'s sequence length, 2^16.
pub(super) const SOBOL_MAX_SAMPLES: u64 = 1 << 16;

/// The most sampled keys of a Sobol sweep: `sobol_burley`'s dimensions (256).
pub(super) const SOBOL_MAX_DIMS: usize = sobol_burley::NUM_DIMENSIONS as usize;

/// The sampling's method, size and seed (`[sampling]`).
#[derive(Clone, Copy, Debug)]
pub(super) struct Sampling {
    pub(super) method: Method,
    pub(super) samples: u64,
    pub(super) seed: u64,
}

/// The sampled points, in the unit cube: the Latin hypercube's held, `[sample][sampled key]`;
/// the Sobol sequence's computed when asked for (a call per coordinate).
#[derive(Clone, Debug)]
pub(super) enum Points {
    /// A Latin hypercube of `dims` dimensions, row-major.
    Lhs {
        /// The sampled keys.
        dims: usize,
        /// `[sample × dims + dim]`.
        values: Vec<f64>,
    },
    /// `sobol_burley::sample(s, dim, seed)`: f32 coordinates in [0, 1), exact in f64.
    Sobol {
        /// The scramble's seed.
        seed: u32,
    },
}

impl Points {
    /// The points of a sampling over `dims` sampled keys (a validated sampling: a Sobol seed
    /// that fits 32 bits, at most [`SOBOL_MAX_DIMS`] keys).
    pub(super) fn of(sampling: Sampling, dims: usize) -> Points {
        match sampling.method {
            Method::LatinHypercube => Points::Lhs {
                dims,
                values: latin_hypercube(sampling.samples, dims, sampling.seed),
            },
            Method::Sobol => Points::Sobol {
                seed: u32::try_from(sampling.seed).unwrap_or(u32::MAX),
            },
        }
    }

    /// Coordinate `dim` of sample `s`, in [0, 1).
    pub(super) fn coordinate(&self, s: u64, dim: usize) -> f64 {
        match self {
            Points::Lhs { dims, values } => values[s as usize * dims + dim],
            Points::Sobol { seed } => f64::from(sobol(s, dim, *seed)),
        }
    }
}

/// Coordinate `dim` of point `s` of the Sobol sequence scrambled with `seed` (s < 2^16, dim <
/// 256: the validated sweep's bounds).
pub(super) fn sobol(s: u64, dim: usize, seed: u32) -> f32 {
    sobol_burley::sample(s as u32, dim as u32, seed)
}

/// How one input varies.
#[derive(Clone, Debug)]
pub(super) enum Spec {
    /// Listed values (numbers, names or flags, as the key takes), or a range's values.
    Values(Vec<Input>),
    /// A coordinate of the sampled points, scaled to `[from, to)`.
    Sample {
        /// Lower end.
        from: f64,
        /// Upper end.
        to: f64,
    },
}

impl Spec {
    /// The least and greatest number (infinite without numbers).
    pub(super) fn bounds(&self) -> (f64, f64) {
        match self {
            Spec::Values(v) => v
                .iter()
                .filter_map(Input::as_f64)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                    (lo.min(x), hi.max(x))
                }),
            Spec::Sample { from, to } => (*from, *to),
        }
    }
}

/// What a varied input sets.
#[derive(Clone, Debug)]
pub(super) enum Target {
    /// A scenario key.
    Scenario(ScenarioKey),
    /// The fraction of the fixed total with this index.
    Fraction(usize),
}

/// One `[[vary]]` entry.
#[derive(Clone, Debug)]
pub(super) struct Vary {
    /// Its column: the key as written.
    pub(super) column: String,
    pub(super) target: Target,
    pub(super) spec: Spec,
}

/// A uniform integer in `0..n` (n > 0), unbiased by rejection.
fn below(rng: &mut ChaCha8Rng, n: u64) -> u64 {
    let zone = u64::MAX - u64::MAX % n;
    loop {
        let x = rng.next_u64();
        if x < zone {
            return x % n;
        }
    }
}

/// A uniform number in [0, 1) from the top 53 bits of a draw.
fn unit(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A Latin hypercube of `samples` points in the unit cube of `dims` dimensions, row-major
/// (`[sample][dim]`). Dimension `d` draws from ChaCha8 seeded with `seed` on stream `d`: a
/// Fisher-Yates permutation of the strata, then one uniform offset per stratum.
pub(super) fn latin_hypercube(samples: u64, dims: usize, seed: u64) -> Vec<f64> {
    let n = samples as usize;
    let mut out = vec![0.0; n * dims];
    for d in 0..dims {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(d as u64);
        let mut perm: Vec<u64> = (0..samples).collect();
        for i in (1..n).rev() {
            let j = below(&mut rng, i as u64 + 1) as usize;
            perm.swap(i, j);
        }
        for (s, stratum) in perm.iter().enumerate() {
            out[s * dims + d] = (*stratum as f64 + unit(&mut rng)) / samples as f64;
        }
    }
    out
}

impl Sweep {
    /// How many designs the sweep has (the product's size times the samples).
    pub fn design_count(&self) -> u128 {
        self.varies
            .iter()
            .filter_map(|v| match &v.spec {
                Spec::Values(x) => Some(x.len() as u128),
                Spec::Sample { .. } => None,
            })
            .fold(self.samples as u128, |a, b| a.saturating_mul(b))
    }

    /// The count as a product, e.g. `3 × 5 × 100 samples`.
    pub(super) fn count_formula(&self) -> String {
        let mut parts: Vec<String> = self
            .varies
            .iter()
            .filter_map(|v| match &v.spec {
                Spec::Values(x) => Some(x.len().to_string()),
                Spec::Sample { .. } => None,
            })
            .collect();
        if self.sampled_dims() > 0 {
            parts.push(format!("{} samples", self.samples));
        }
        parts.join(" × ")
    }

    fn sampled_dims(&self) -> usize {
        self.varies
            .iter()
            .filter(|v| matches!(v.spec, Spec::Sample { .. }))
            .count()
    }

    /// What values each input column takes, in [`Sweep::input_columns`] order: a fraction's and
    /// a fixed total's are numbers.
    pub fn input_kinds(&self) -> Vec<Kind> {
        let mut kinds: Vec<Kind> = (self.varies.iter())
            .map(|v| match &v.target {
                Target::Scenario(k) => k.kind(),
                Target::Fraction(_) => Kind::Number,
            })
            .collect();
        for t in &self.totals {
            kinds.extend(t.derived().map(|_| Kind::Number));
        }
        kinds
    }

    /// The names of the input columns: the `[[vary]]` keys in file order, then the keys the
    /// fixed totals derive (a fraction's first key, the remainder).
    pub fn input_columns(&self) -> Vec<String> {
        let mut cols: Vec<String> = self.varies.iter().map(|v| v.column.clone()).collect();
        for t in &self.totals {
            cols.extend(t.derived().map(|k| k.to_string()));
        }
        cols
    }

    /// The value of each `[[vary]]` entry in design `id`.
    fn varied(&self, id: u64) -> Vec<Input> {
        let (mut p, s) = (id / self.samples, id % self.samples);
        let mut out = vec![Input::Number(0.0); self.varies.len()];
        for (i, v) in self.varies.iter().enumerate().rev() {
            if let Spec::Values(x) = &v.spec {
                let n = x.len() as u64;
                out[i] = x[(p % n) as usize].clone();
                p /= n;
            }
        }
        let mut m = 0;
        for (i, v) in self.varies.iter().enumerate() {
            if let Spec::Sample { from, to } = v.spec {
                out[i] = Input::Number(from + (to - from) * self.points.coordinate(s, m));
                m += 1;
            }
        }
        out
    }

    /// Design `id`'s inputs (in [`Sweep::input_columns`] order) and the scenario keys it sets.
    pub(super) fn design(&self, id: u64) -> (Vec<Input>, Vec<(ScenarioKey, Input)>) {
        let varied = self.varied(id);
        let mut inputs = varied.clone();
        let mut edits: Vec<(ScenarioKey, Input)> = Vec::new();
        for (v, x) in self.varies.iter().zip(&varied) {
            if let Target::Scenario(k) = &v.target {
                edits.push((k.clone(), x.clone()));
            }
        }
        for (t_index, t) in self.totals.iter().enumerate() {
            let fraction = self.varies.iter().zip(&varied).find_map(|(v, x)| {
                matches!(v.target, Target::Fraction(i) if i == t_index)
                    .then(|| x.as_f64())
                    .flatten()
            });
            let parts = t.parts(fraction, |k| {
                edits
                    .iter()
                    .find(|(e, _)| e == k)
                    .and_then(|(_, x)| x.as_f64())
            });
            for (k, x) in t.keys.iter().zip(parts) {
                if t.derives(k) {
                    inputs.push(Input::Number(x));
                    edits.push((k.clone(), Input::Number(x)));
                }
            }
        }
        (inputs, edits)
    }

    /// The base scenario's own value of each input, in [`Sweep::input_columns`] order: a key's
    /// value in the base, a fraction's `keys[0] / total` (the base need not be one of the
    /// designs; `None` where the base has no such value).
    pub fn base_inputs(&self) -> Vec<Option<Input>> {
        let mut out: Vec<Option<Input>> = self
            .varies
            .iter()
            .map(|v| match &v.target {
                Target::Scenario(k) => k.get_input(&self.base_doc),
                Target::Fraction(i) => {
                    let t = &self.totals[*i];
                    t.base.first().map(|b| Input::Number(b / t.total))
                }
            })
            .collect();
        for t in &self.totals {
            out.extend(t.derived().map(|k| k.get_input(&self.base_doc)));
        }
        out
    }

    /// The base scenario's number of a scenario key written as in a sweep file (e.g.
    /// `hand.phalanx_lengths_mm[1]`); `None` for an unknown key or one that is not a number.
    pub fn base_value(&self, key: &str) -> Option<f64> {
        let k = ScenarioKey::parse(key, self.base.hand.phalanges()).ok()?;
        k.get(&self.base_doc)
    }

    /// The values of design `id`'s inputs, in [`Sweep::input_columns`] order.
    pub fn inputs(&self, id: u64) -> Vec<Input> {
        self.design(id).0
    }

    /// Design `id` as a scenario file: the base scenario's text with the design's keys set (its
    /// comments and layout kept) and `-design-<id>` appended to its name. A design that sets
    /// `hand.actuation` to other than `"elastic_cable"` has no `hand.cable_stiffness_n_per_mm`
    /// (the key is used only with the elastic cable).
    pub fn scenario_text(&self, id: u64) -> String {
        let mut doc = self.base_doc.clone();
        let n = self.base.hand.phalanges();
        let edits = self.design(id).1;
        for (k, x) in &edits {
            k.set(&mut doc, x, n);
        }
        let elastic = Input::Text("elastic_cable".into());
        if edits.iter().any(|(k, x)| k.is_actuation() && *x != elastic) {
            if let Some(hand) = doc.get_mut("hand").and_then(Item::as_table_like_mut) {
                hand.remove("cable_stiffness_n_per_mm");
            }
        }
        let name = format!("{}-design-{id}", self.base.name);
        match doc.get_mut("name").and_then(toml_edit::Item::as_value_mut) {
            Some(v) => {
                let decor = v.decor().clone();
                *v = toml_edit::Value::from(name);
                *v.decor_mut() = decor;
            }
            None => doc["name"] = toml_edit::value(name),
        }
        doc.to_string()
    }

    /// Design `id` validated as a scenario (named `<base file> (design <id> of <sweep file>)`).
    pub fn scenario(&self, id: u64) -> Result<Scenario, ScenarioError> {
        let file = format!("{} (design {id} of {})", self.base.file, self.file);
        Scenario::from_str_named(&self.scenario_text(id), &file)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hypercube_has_one_point_per_stratum_and_is_seeded() {
        let a = latin_hypercube(50, 3, 7);
        assert_eq!(a, latin_hypercube(50, 3, 7));
        assert_ne!(a, latin_hypercube(50, 3, 8));
        for d in 0..3 {
            let mut strata: Vec<usize> = (0..50).map(|s| (a[s * 3 + d] * 50.0) as usize).collect();
            strata.sort();
            assert_eq!(strata, (0..50).collect::<Vec<_>>());
        }
    }
}
