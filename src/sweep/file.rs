//! The sweep file (TOML) and its validation into a [`Sweep`], every problem located like a
//! scenario's: file, line, column, key, value and rule.

use super::designs::{
    Method, Points, Sampling, Spec, Target, Vary, SOBOL_MAX_DIMS, SOBOL_MAX_SAMPLES,
};
use super::keys::{Input, Kind, ScenarioKey};
use super::totals::{is_fraction, FixedTotal, RawFixedTotal};
use super::{Sweep, SweepError};
use crate::model::{format_angle, problem_at, syntax_problem, Problem, Scenario, ScenarioError};
use serde::Deserialize;
use sha2::{Digest, Sha256};
use std::ops::Range;
use std::path::Path;
use toml::Spanned;

/// The most designs a sweep may have unless the caller allows more (`handrig sweep --yes`).
pub const DESIGN_LIMIT: u64 = 10_000_000;

type Numbers = Spanned<Vec<Spanned<f64>>>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    base: Spanned<String>,
    directions_deg: Option<Numbers>,
    #[serde(default)]
    weakest: bool,
    sampling: Option<Spanned<RawSampling>>,
    #[serde(default)]
    vary: Vec<Spanned<RawVary>>,
    #[serde(default)]
    fixed_total: Vec<Spanned<RawFixedTotal>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSampling {
    method: Spanned<String>,
    samples: Spanned<i64>,
    seed: Spanned<i64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVary {
    key: Spanned<String>,
    values: Option<Spanned<Vec<Spanned<toml::Value>>>>,
    range: Option<Spanned<RawRange>>,
    sample: Option<Spanned<RawBox>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRange {
    from: Spanned<f64>,
    to: Spanned<f64>,
    steps: Spanned<i64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBox {
    from: Spanned<f64>,
    to: Spanned<f64>,
}

/// Collects the problems of one sweep file.
pub(super) struct Checker<'a> {
    src: &'a str,
    problems: Vec<Problem>,
}

impl Checker<'_> {
    /// A problem at `span` of the sweep file.
    pub(super) fn push(&mut self, span: Range<usize>, key: &str, rule: impl Into<String>) {
        self.problems.push(problem_at(self.src, span, key, rule));
    }

    fn finite(&mut self, v: &Spanned<f64>, key: &str) -> f64 {
        let x = *v.get_ref();
        if !x.is_finite() {
            self.push(v.span(), key, "must be a finite number");
        }
        x
    }
}

/// The sha256 of bytes, as 64 hex digits.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

impl Sweep {
    /// Read and validate a sweep file; a sweep of more than `max_designs` designs is an error.
    pub fn from_file(path: &Path, max_designs: u64) -> Result<Sweep, SweepError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|error| SweepError::Io {
            file: file.clone(),
            error,
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Sweep::from_str_named(&text, &file, dir, max_designs)
    }

    /// Parse and validate sweep text; `file` names it in errors, `dir` is the folder `base` is
    /// relative to. The base scenario is read and validated first.
    pub fn from_str_named(
        text: &str,
        file: &str,
        dir: &Path,
        max_designs: u64,
    ) -> Result<Sweep, SweepError> {
        Sweep::from_text(text, file, max_designs, |base| {
            Scenario::from_file(&dir.join(base))
        })
    }

    /// A sweep as stored in a part's metadata: its text, its file's name and the base
    /// scenario's text (`handrig.base_toml`), so that no file needs to be read.
    pub fn from_stored(
        text: &str,
        file: &str,
        base_text: &str,
        max_designs: u64,
    ) -> Result<Sweep, SweepError> {
        Sweep::from_text(text, file, max_designs, |base| {
            Scenario::from_str_named(base_text, &format!("{base} (the base stored with {file})"))
        })
    }

    /// Parse sweep text, get its base scenario from `load_base` (given the `base` key's value),
    /// then validate the sweep over it; a base that fails is an error at the `base` key's line.
    fn from_text(
        text: &str,
        file: &str,
        max_designs: u64,
        load_base: impl FnOnce(&str) -> Result<Scenario, ScenarioError>,
    ) -> Result<Sweep, SweepError> {
        let raw: RawSweep = toml::from_str(text).map_err(|e| SweepError::Invalid {
            file: file.to_string(),
            problems: vec![syntax_problem(text, &e)],
        })?;
        let base = load_base(raw.base.get_ref()).map_err(|error| SweepError::Base {
            file: file.to_string(),
            line: problem_at(text, raw.base.span(), "base", "").line,
            error,
        })?;
        Sweep::with_base(text, file, raw, base, max_designs)
    }

    /// Validate a parsed sweep file over its base scenario.
    fn with_base(
        text: &str,
        file: &str,
        raw: RawSweep,
        base: Scenario,
        max_designs: u64,
    ) -> Result<Sweep, SweepError> {
        let invalid = |problems| SweepError::Invalid {
            file: file.to_string(),
            problems,
        };
        let base_doc: toml_edit::DocumentMut = base
            .text
            .parse()
            .expect("a valid scenario is a TOML document");
        let mut ck = Checker {
            src: text,
            problems: Vec::new(),
        };
        let directions_deg = ck.directions(&raw.directions_deg, &base);
        let n = base.hand.phalanges();
        let totals = ck.fixed_totals(&raw.fixed_total, &base_doc, n);
        let sampling = ck.sampling(&raw);
        let varies = ck.varies(&raw.vary, &totals, &base, n);
        ck.elastic_needs_stiffness(&raw.vary, &base_doc);
        if ck.problems.is_empty() {
            ck.totals_fit(&raw.fixed_total, &totals, &varies);
        }
        if !ck.problems.is_empty() {
            return Err(invalid(ck.problems));
        }
        let samples = sampling.map_or(1, |s| s.samples);
        let dims = varies
            .iter()
            .filter(|v| matches!(v.spec, Spec::Sample { .. }))
            .count();
        let mut sweep = Sweep {
            file: file.to_string(),
            text: text.to_string(),
            sha256: sha256_hex(text.as_bytes()),
            base,
            base_doc,
            directions_deg,
            weakest: raw.weakest,
            varies,
            totals,
            samples,
            points: Points::Lhs {
                dims: 0,
                values: Vec::new(),
            },
        };
        ck.limit(&raw, &sweep, max_designs);
        if !ck.problems.is_empty() {
            return Err(invalid(ck.problems));
        }
        if let Some(s) = sampling {
            sweep.points = Points::of(s, dims);
        }
        Ok(sweep)
    }
}

impl Checker<'_> {
    /// `directions_deg`: non-empty, distinct, strictly inside (0°, 180°); the base's by default.
    fn directions(&mut self, raw: &Option<Numbers>, base: &Scenario) -> Vec<f64> {
        let Some(list) = raw else {
            return base.pull.directions_deg.clone();
        };
        if list.get_ref().is_empty() {
            self.push(
                list.span(),
                "directions_deg",
                "must list at least one direction",
            );
        }
        let mut out: Vec<f64> = Vec::new();
        for (i, d) in list.get_ref().iter().enumerate() {
            let key = format!("directions_deg[{i}]");
            let w = self.finite(d, &key);
            if w.is_finite() && !(w > 0.0 && w < 180.0) {
                self.push(
                    d.span(),
                    &key,
                    "must lie strictly between 0 and 180 degrees (measured from the palm surface)",
                );
            } else if out.iter().any(|o| format_angle(*o) == format_angle(w)) {
                self.push(d.span(), &key, "is listed twice");
            }
            out.push(w);
        }
        out
    }

    /// `[sampling]`: a known method, at least one sample, a seed >= 0; for Sobol at most
    /// [`SOBOL_MAX_SAMPLES`] samples, a 32-bit seed and [`SOBOL_MAX_DIMS`] sampled keys.
    fn sampling(&mut self, raw: &RawSweep) -> Option<Sampling> {
        let sampled: Vec<&Spanned<RawBox>> = (raw.vary.iter())
            .filter_map(|v| v.get_ref().sample.as_ref())
            .collect();
        let Some(s) = &raw.sampling else {
            if let Some(b) = sampled.first() {
                self.push(
                    b.span(),
                    "vary.sample",
                    format!(
                        "needs a [sampling] table (method = {}, samples, seed)",
                        Method::names().replace(", ", " or ")
                    ),
                );
            }
            return None;
        };
        let s = s.get_ref();
        let method = Method::named(s.method.get_ref());
        if method.is_none() {
            self.push(
                s.method.span(),
                "sampling.method",
                format!("must be one of {}", Method::names()),
            );
        }
        let samples = *s.samples.get_ref();
        if samples < 1 {
            self.push(s.samples.span(), "sampling.samples", "must be at least 1");
        }
        let seed = *s.seed.get_ref();
        if seed < 0 {
            self.push(s.seed.span(), "sampling.seed", "must be >= 0");
        }
        if method == Some(Method::Sobol) {
            self.sobol_bounds(s, &sampled);
        }
        if sampled.is_empty() {
            let span = raw.sampling.as_ref().unwrap().span();
            self.push(
                span,
                "sampling",
                "no [[vary]] entry has `sample = {from, to}`: remove [sampling] or sample a key",
            );
        }
        Some(Sampling {
            method: method.unwrap_or(Method::LatinHypercube),
            samples: samples.max(1) as u64,
            seed: seed.max(0) as u64,
        })
    }

    /// The Sobol sequence's bounds: 2^16 samples, a 32-bit seed, 256 sampled keys.
    fn sobol_bounds(&mut self, s: &RawSampling, sampled: &[&Spanned<RawBox>]) {
        if *s.samples.get_ref() > SOBOL_MAX_SAMPLES as i64 {
            self.push(
                s.samples.span(),
                "sampling.samples",
                format!("must be at most {SOBOL_MAX_SAMPLES} (2^16) with method = \"sobol\": the length of its sequence; cross a listed key with it for more designs, or use \"latin_hypercube\""),
            );
        }
        if *s.seed.get_ref() > i64::from(u32::MAX) {
            self.push(
                s.seed.span(),
                "sampling.seed",
                format!(
                    "must be at most {} with method = \"sobol\" (its seed has 32 bits)",
                    u32::MAX
                ),
            );
        }
        if let Some(b) = sampled.get(SOBOL_MAX_DIMS) {
            self.push(
                b.span(),
                "vary.sample",
                format!("is sampled key {} of {}: method = \"sobol\" samples at most {SOBOL_MAX_DIMS} keys (its dimensions)", SOBOL_MAX_DIMS + 1, sampled.len()),
            );
        }
    }

    /// The design count against the limit.
    fn limit(&mut self, raw: &RawSweep, sweep: &Sweep, max_designs: u64) {
        let count = sweep.design_count();
        if count <= max_designs as u128 {
            return;
        }
        let span = raw.vary.first().map_or(0..0, |v| v.span());
        self.push(
            span,
            "vary",
            format!(
                "the sweep has {count} designs ({}), more than the limit of {max_designs}; `handrig sweep --yes` runs it anyway",
                sweep.count_formula()
            ),
        );
    }
}

impl Checker<'_> {
    /// The `[[vary]]` entries: a known key (or a fixed total's fraction), once each, with
    /// exactly one of `values`, `range`, `sample`.
    fn varies(
        &mut self,
        raw: &[Spanned<RawVary>],
        totals: &[FixedTotal],
        base: &Scenario,
        n: usize,
    ) -> Vec<Vary> {
        let mut out: Vec<Vary> = Vec::new();
        for (i, v) in raw.iter().enumerate() {
            let v = v.get_ref();
            let name = v.key.get_ref().clone();
            let at = format!("vary[{i}].key");
            let target = match totals
                .iter()
                .position(|t| t.fraction.as_deref() == Some(&name))
            {
                Some(t) => Some(Target::Fraction(t)),
                None => match ScenarioKey::parse(&name, n) {
                    Ok(k) => self.scenario_target(k, (v, raw), totals, base, &at),
                    Err(rule) => {
                        self.push(v.key.span(), &at, rule);
                        None
                    }
                },
            };
            if out.iter().any(|o| o.column == name) {
                self.push(v.key.span(), &at, "is varied twice");
            }
            let kind = target.as_ref().map(|t| match t {
                Target::Scenario(k) => (k.kind(), k.to_string()),
                Target::Fraction(_) => (Kind::Number, name.clone()),
            });
            let spec = self.spec(v, i, kind);
            if let (Some(target), Some(spec)) = (target, spec) {
                if let Target::Fraction(_) = target {
                    self.fraction_in_unit(&spec, v, i);
                }
                out.push(Vary {
                    column: name,
                    target,
                    spec,
                });
            }
        }
        out
    }

    /// A scenario key as a varied input: not derived by a fixed total, an elastic cable for the
    /// cable stiffness.
    fn scenario_target(
        &mut self,
        k: ScenarioKey,
        (v, raw): (&RawVary, &[Spanned<RawVary>]),
        totals: &[FixedTotal],
        base: &Scenario,
        at: &str,
    ) -> Option<Target> {
        if let Some(t) = totals.iter().find(|t| t.derives(&k)) {
            self.push(
                v.key.span(),
                at,
                format!(
                    "is set by the fixed total of {} and cannot vary too",
                    t.list()
                ),
            );
            return None;
        }
        let elastic = matches!(
            base.hand.actuation,
            crate::model::Actuation::ElasticCable { .. }
        );
        if k.is_cable_stiffness() && !elastic && !elastic_varied(raw) {
            self.push(v.key.span(), at, "is used only with actuation = \"elastic_cable\": the base scenario has another actuation (vary hand.actuation with \"elastic_cable\" among its values, or change the base)");
            return None;
        }
        Some(Target::Scenario(k))
    }

    /// Exactly one of `values`, `range` and `sample`, each valid for the key's `kind` (with its
    /// name; `None` for a key that is not known): a range and a sample only of numbers.
    fn spec(&mut self, v: &RawVary, i: usize, kind: Option<(Kind, String)>) -> Option<Spec> {
        let given = [v.values.is_some(), v.range.is_some(), v.sample.is_some()];
        if given.iter().filter(|g| **g).count() != 1 {
            self.push(
                v.key.span(),
                &format!("vary[{i}]"),
                "must have exactly one of `values = [...]`, `range = {from, to, steps}`, `sample = {from, to}`",
            );
            return None;
        }
        if let Some(list) = &v.values {
            return Some(self.values(list, i, kind.as_ref()));
        }
        if let Some((k @ (Kind::Text(_) | Kind::Bool), name)) = &kind {
            let (what, span) = match (&v.range, &v.sample) {
                (Some(r), _) => ("range", r.span()),
                (_, Some(b)) => ("sample", b.span()),
                _ => return None,
            };
            self.push(
                span,
                &format!("vary[{i}].{what}"),
                format!("`{name}` is not a number: list its values with `values = [...]` ({}); only numeric keys take a range or a sample", k.allowed()),
            );
            return None;
        }
        if let Some(r) = &v.range {
            return self.range(r, i);
        }
        let b = v.sample.as_ref()?;
        let key = format!("vary[{i}].sample");
        let (from, to) = (
            self.finite(&b.get_ref().from, &key),
            self.finite(&b.get_ref().to, &key),
        );
        if from >= to {
            self.push(
                b.span(),
                &key,
                format!("from must be less than to: {from} >= {to}"),
            );
        }
        Some(Spec::Sample { from, to })
    }

    /// `values = [...]`: at least one, each of the key's kind (a finite number, one of its
    /// names, true or false).
    fn values(
        &mut self,
        list: &Spanned<Vec<Spanned<toml::Value>>>,
        i: usize,
        kind: Option<&(Kind, String)>,
    ) -> Spec {
        let key = format!("vary[{i}].values");
        if list.get_ref().is_empty() {
            self.push(list.span(), &key, "must list at least one value");
        }
        let mut out = Vec::new();
        for (j, x) in list.get_ref().iter().enumerate() {
            let at = format!("{key}[{j}]");
            let value = match x.get_ref() {
                toml::Value::Float(f) => Some(Input::Number(*f)),
                toml::Value::Integer(n) => Some(Input::Number(*n as f64)),
                toml::Value::String(t) => Some(Input::Text(t.clone())),
                toml::Value::Boolean(b) => Some(Input::Bool(*b)),
                _ => None,
            };
            let fits = match (&value, kind) {
                (None, _) => false,
                (_, None) => true,
                (Some(Input::Number(f)), Some((Kind::Number, _))) => {
                    if !f.is_finite() {
                        self.push(x.span(), &at, "must be a finite number");
                    }
                    true
                }
                (Some(Input::Text(t)), Some((Kind::Text(names), _))) => names.contains(&t.as_str()),
                (Some(Input::Bool(_)), Some((Kind::Bool, _))) => true,
                _ => false,
            };
            match (fits, kind) {
                (true, _) => out.push(value.expect("a value fits")),
                (false, Some((k, name))) => {
                    self.push(
                        x.span(),
                        &at,
                        format!("must be {} (the values of `{name}`)", k.allowed()),
                    );
                }
                (false, None) => {
                    self.push(x.span(), &at, "must be a number, a string or a boolean");
                }
            }
        }
        Spec::Values(out)
    }

    /// `range = {from, to, steps}`: from < to, at least 2 steps (from and to included).
    fn range(&mut self, r: &Spanned<RawRange>, i: usize) -> Option<Spec> {
        let key = format!("vary[{i}].range");
        let g = r.get_ref();
        let (from, to) = (self.finite(&g.from, &key), self.finite(&g.to, &key));
        let steps = *g.steps.get_ref();
        if from > to {
            self.push(
                r.span(),
                &key,
                format!("from must not exceed to: {from} > {to}"),
            );
        } else if from == to {
            self.push(
                r.span(),
                &key,
                "from equals to: for one value write `values = [x]`",
            );
        }
        if steps < 2 {
            self.push(
                g.steps.span(),
                &format!("{key}.steps"),
                "must be at least 2: the range holds `steps` values, from and to included",
            );
        }
        if steps > i64::from(u32::MAX) {
            self.push(g.steps.span(), &format!("{key}.steps"), "is too large");
        }
        let steps = steps.clamp(2, i64::from(u32::MAX)) as usize;
        Some(Spec::Values(
            (0..steps)
                .map(|k| match k {
                    k if k + 1 == steps => to,
                    k => from + (to - from) * k as f64 / (steps - 1) as f64,
                })
                .map(Input::Number)
                .collect(),
        ))
    }

    /// A fraction's values lie strictly between 0 and 1.
    fn fraction_in_unit(&mut self, spec: &Spec, v: &RawVary, i: usize) {
        let (lo, hi) = spec.bounds();
        if !is_fraction(spec) {
            self.push(
                v.key.span(),
                &format!("vary[{i}]"),
                format!("a fixed total's fraction must lie strictly between 0 and 1; these values span [{lo}, {hi}]"),
            );
        }
    }
}

impl Checker<'_> {
    /// A design with `hand.actuation = "elastic_cable"` needs the cable's stiffness: from the
    /// base scenario or a `[[vary]]` entry.
    fn elastic_needs_stiffness(&mut self, raw: &[Spanned<RawVary>], base: &toml_edit::DocumentMut) {
        let stiffness = "cable_stiffness_n_per_mm";
        let in_base = base
            .get("hand")
            .and_then(|h| h.as_table_like())
            .is_some_and(|h| h.contains_key(stiffness));
        let key = format!("hand.{stiffness}");
        if in_base || raw.iter().any(|v| *v.get_ref().key.get_ref() == key) {
            return;
        }
        for (i, v) in raw.iter().enumerate() {
            let v = v.get_ref();
            let Some(list) = v
                .values
                .as_ref()
                .filter(|_| v.key.get_ref() == "hand.actuation")
            else {
                continue;
            };
            for (j, x) in list.get_ref().iter().enumerate() {
                if x.get_ref().as_str() == Some("elastic_cable") {
                    self.push(
                        x.span(),
                        &format!("vary[{i}].values[{j}]"),
                        format!("needs `{key}`: the base scenario has none; add it to the base or vary it"),
                    );
                }
            }
        }
    }
}

/// Whether a `[[vary]]` entry sets `hand.actuation` to `"elastic_cable"` in some design.
fn elastic_varied(raw: &[Spanned<RawVary>]) -> bool {
    raw.iter().any(|v| {
        let v = v.get_ref();
        v.key.get_ref() == "hand.actuation"
            && v.values.as_ref().is_some_and(|list| {
                (list.get_ref().iter()).any(|x| x.get_ref().as_str() == Some("elastic_cable"))
            })
    })
}
