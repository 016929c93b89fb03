//! `[[fixed_total]]`: keys whose sum stays fixed while the split varies.
//!
//! ```toml
//! [[fixed_total]]
//! keys = ["hand.phalanx_lengths_mm[0]", "hand.phalanx_lengths_mm[1]"]
//! total = 160.0            # in the keys' unit
//! fraction = "l1_over_L"   # optional: vary it like a key; keys[0] = fraction × total
//! ```
//!
//! The last key listed is the remainder, `total − Σ others`. The other keys keep their base
//! value, are varied by their own `[[vary]]` entry, or (the first, with `fraction`) are
//! `fraction × total`. The remainder (and the first key with a fraction) are input columns.

use super::designs::{Spec, Target, Vary};
use super::file::Checker;
use super::keys::{Kind, ScenarioKey};
use toml::Spanned;

/// One fixed total.
#[derive(Clone, Debug)]
pub(super) struct FixedTotal {
    /// The parts; the last is the remainder.
    pub(super) keys: Vec<ScenarioKey>,
    /// Their values in the base scenario.
    pub(super) base: Vec<f64>,
    /// The total, in the keys' unit.
    pub(super) total: f64,
    /// The name of the varied fraction of the first key, if any.
    pub(super) fraction: Option<String>,
}

impl FixedTotal {
    /// Whether the total sets `k`: the remainder, or the first key of a fraction.
    pub(super) fn derives(&self, k: &ScenarioKey) -> bool {
        self.keys.last() == Some(k) || (self.fraction.is_some() && self.keys.first() == Some(k))
    }

    /// The keys it sets, in order.
    pub(super) fn derived(&self) -> impl Iterator<Item = &ScenarioKey> {
        self.keys.iter().filter(|k| self.derives(k))
    }

    /// The keys, for messages.
    pub(super) fn list(&self) -> String {
        let k: Vec<String> = self.keys.iter().map(|k| k.to_string()).collect();
        k.join(" + ")
    }

    /// The value of each part, given the fraction and the other varied keys' values.
    pub(super) fn parts(
        &self,
        fraction: Option<f64>,
        varied: impl Fn(&ScenarioKey) -> Option<f64>,
    ) -> Vec<f64> {
        let last = self.keys.len() - 1;
        let mut parts: Vec<f64> = self
            .keys
            .iter()
            .zip(&self.base)
            .enumerate()
            .map(|(i, (k, b))| match (i, fraction) {
                (0, Some(f)) => f * self.total,
                _ => varied(k).unwrap_or(*b),
            })
            .collect();
        parts[last] = self.total - parts[..last].iter().sum::<f64>();
        parts
    }
}

/// A fraction's name: a word, so that it cannot be mistaken for a scenario key.
fn is_word(s: &str) -> bool {
    let mut c = s.chars();
    c.next()
        .is_some_and(|f| f.is_ascii_alphabetic() || f == '_')
        && c.all(|x| x.is_ascii_alphanumeric() || x == '_')
}

/// The raw `[[fixed_total]]` table.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawFixedTotal {
    keys: Spanned<Vec<Spanned<String>>>,
    total: Spanned<f64>,
    fraction: Option<Spanned<String>>,
}

impl Checker<'_> {
    /// The fixed totals: at least two distinct keys of one unit, in no other total, with a base
    /// value; a total > 0; a fraction named by a word.
    pub(super) fn fixed_totals(
        &mut self,
        raw: &[Spanned<RawFixedTotal>],
        doc: &toml_edit::DocumentMut,
        n: usize,
    ) -> Vec<FixedTotal> {
        let mut out: Vec<FixedTotal> = Vec::new();
        for (i, t) in raw.iter().enumerate() {
            let t = t.get_ref();
            let at = format!("fixed_total[{i}].keys");
            if t.keys.get_ref().len() < 2 {
                self.push(
                    t.keys.span(),
                    &at,
                    "must list at least two keys: the parts of the total",
                );
            }
            let mut keys: Vec<ScenarioKey> = Vec::new();
            let mut base = Vec::new();
            for (j, k) in t.keys.get_ref().iter().enumerate() {
                let key_at = format!("{at}[{j}]");
                let parsed = match ScenarioKey::parse(k.get_ref(), n) {
                    Ok(p) => p,
                    Err(rule) => {
                        self.push(k.span(), &key_at, rule);
                        continue;
                    }
                };
                let taken = keys.contains(&parsed) || out.iter().any(|o| o.keys.contains(&parsed));
                if parsed.kind() != Kind::Number {
                    self.push(
                        k.span(),
                        &key_at,
                        "is not a number: the parts of a fixed total are numeric keys",
                    );
                    continue;
                } else if taken {
                    self.push(k.span(), &key_at, "is a part of a fixed total already");
                } else if keys.first().is_some_and(|f| f.unit() != parsed.unit()) {
                    self.push(
                        k.span(),
                        &key_at,
                        format!("must have the unit of the first key ({})", keys[0].unit()),
                    );
                }
                match parsed.get(doc) {
                    Some(b) => base.push(b),
                    None => self.push(k.span(), &key_at, "has no value in the base scenario"),
                }
                keys.push(parsed);
            }
            let total = *t.total.get_ref();
            if !(total.is_finite() && total > 0.0) {
                self.push(
                    t.total.span(),
                    &format!("fixed_total[{i}].total"),
                    "must be a finite number greater than zero",
                );
            }
            let fraction = t.fraction.as_ref().map(|f| {
                if !is_word(f.get_ref()) {
                    self.push(
                        f.span(),
                        &format!("fixed_total[{i}].fraction"),
                        "must be a word (letters, digits, _), not a scenario key",
                    );
                }
                f.get_ref().clone()
            });
            if keys.len() == base.len() && keys.len() >= 2 {
                out.push(FixedTotal {
                    keys,
                    base,
                    total,
                    fraction,
                });
            }
        }
        out
    }

    /// Each total exceeds the largest sum its other parts reach over the sweep, so that the
    /// remainder stays positive.
    pub(super) fn totals_fit(
        &mut self,
        raw: &[Spanned<RawFixedTotal>],
        totals: &[FixedTotal],
        varies: &[Vary],
    ) {
        for (i, t) in totals.iter().enumerate() {
            let hi = |k: &ScenarioKey| {
                varies.iter().find_map(|v| match &v.target {
                    Target::Scenario(vk) if vk == k => Some(v.spec.bounds().1),
                    _ => None,
                })
            };
            let fraction_hi = varies.iter().find_map(|v| match v.target {
                Target::Fraction(f) if f == i => Some(v.spec.bounds().1),
                _ => None,
            });
            if t.fraction.is_some() && fraction_hi.is_none() {
                let span = raw[i].get_ref().fraction.as_ref().unwrap().span();
                self.push(
                    span,
                    &format!("fixed_total[{i}].fraction"),
                    "is not varied: add a [[vary]] entry with this key",
                );
            }
            let parts = t.parts(fraction_hi, hi);
            let others: f64 = parts[..parts.len() - 1].iter().sum();
            if others >= t.total {
                let last = t.keys.last().unwrap();
                self.push(
                    raw[i].get_ref().total.span(),
                    &format!("fixed_total[{i}].total"),
                    format!("is smaller than its parts: the parts other than {last} reach {others} {} in the sweep, leaving nothing for {last}", last.unit()),
                );
            }
        }
    }
}

/// Whether a spec's values are all a fraction strictly between 0 and 1.
pub(super) fn is_fraction(spec: &Spec) -> bool {
    let (lo, hi) = spec.bounds();
    lo > 0.0 && hi < 1.0
}
