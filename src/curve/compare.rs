//! The comparison of a test curve against a reference, check by check.

use super::{Curve, Shape};
use serde::Serialize;

/// Tolerances of a curve comparison (SI; the command line takes mm).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Tolerances {
    /// Peak force, relative to the reference's.
    pub peak_rel: f64,
    /// Peak position and every kink (m).
    pub kink_m: f64,
    /// Zero crossings (m).
    pub zero_m: f64,
    /// RMS of the difference over the reference's range, relative to its peak.
    pub rms_rel: f64,
}

impl Default for Tolerances {
    /// 0.5 % on the peak, 0.5 mm on the peak position and kinks, 2 mm on zero crossings, 1 % RMS:
    /// what the rig meets against the static model on both paper hands (README).
    fn default() -> Self {
        Tolerances {
            peak_rel: 0.005,
            kink_m: 0.5e-3,
            zero_m: 2e-3,
            rms_rel: 0.01,
        }
    }
}

/// One checked quantity of a comparison, in the units its name gives (mm, N, relative).
#[derive(Clone, Debug, Serialize)]
pub struct Check {
    /// What is checked, with its unit.
    pub what: String,
    /// The reference's value, if it has one.
    pub reference: Option<f64>,
    /// The test curve's value, if it has one.
    pub test: Option<f64>,
    /// Test minus reference; `None` (a failure) when either is missing.
    pub difference: Option<f64>,
    /// The largest |difference| that passes.
    pub tolerance: f64,
    /// |difference| within the tolerance.
    pub pass: bool,
}

/// The comparison of a test curve against a reference.
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    /// The reference's shape.
    pub reference: Shape,
    /// The test curve's shape.
    pub test: Shape,
    /// Every check, in order: peak, kinks, zero crossings, RMS.
    pub checks: Vec<Check>,
    /// RMS of (test − reference) over the reference's range, divided by the reference's peak.
    pub rms_rel: f64,
    /// Relative difference of the peaks.
    pub peak_rel: f64,
    /// Every check passes.
    pub pass: bool,
}

impl Comparison {
    /// A table of the checks, for humans.
    pub fn to_table(&self) -> String {
        let f = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.4}"));
        let mut s = format!(
            "{:<34} {:>10} {:>10} {:>10} {:>9}  result\n",
            "check", "reference", "test", "diff", "tolerance"
        );
        for c in &self.checks {
            s.push_str(&format!(
                "{:<34} {:>10} {:>10} {:>10} {:>9}  {}\n",
                c.what,
                f(c.reference),
                f(c.test),
                f(c.difference),
                format!("{}", c.tolerance),
                if c.pass { "ok" } else { "FAIL" }
            ));
        }
        s.push_str(if self.pass {
            "curves agree\n"
        } else {
            "curves differ\n"
        });
        s
    }
}

/// The checks being collected.
#[derive(Default)]
struct Checks(Vec<Check>);

impl Checks {
    fn push(&mut self, what: String, r: Option<f64>, t: Option<f64>, d: Option<f64>, tol: f64) {
        self.0.push(Check {
            what,
            reference: r,
            test: t,
            difference: d,
            tolerance: tol,
            pass: d.is_some_and(|d| d.abs() <= tol),
        });
    }

    /// A check of two positions (m), shown in mm.
    fn push_mm(&mut self, what: String, r: Option<f64>, t: Option<f64>, tol_m: f64) {
        let d = r.zip(t).map(|(r, t)| (t - r) * 1e3);
        self.push(what, r.map(|x| x * 1e3), t.map(|x| x * 1e3), d, tol_m * 1e3);
    }
}

/// Compare `test` against `reference` shape by shape: peak force and position, every kink before
/// the end of the shorter curve (same count, each within `kink_m`), the reference's zero
/// crossings there, and the RMS of the difference over the range both cover, relative to the
/// reference's peak.
pub fn compare(reference: &Curve, test: &Curve, tol: &Tolerances) -> Comparison {
    let a = Shape::of(reference);
    let b = Shape::of(test);
    let mut checks = Checks::default();
    let peak_rel = peak_checks(&mut checks, &a, &b, tol);
    // Kinks and zero crossings inside both curves' range (not at the very end).
    let end = a.end_u_m.min(b.end_u_m) - tol.kink_m;
    kink_checks(&mut checks, &a, &b, end, tol);
    zero_checks(&mut checks, &a, &b, end, tol);
    let rms_rel = rms_rel(reference, test, &a, &b);
    checks.push(
        "RMS difference / peak".into(),
        None,
        None,
        Some(rms_rel),
        tol.rms_rel,
    );
    let pass = checks.0.iter().all(|c| c.pass);
    Comparison {
        reference: a,
        test: b,
        checks: checks.0,
        rms_rel,
        peak_rel,
        pass,
    }
}

/// The peak's force (relative) and position; returns the relative force difference.
fn peak_checks(checks: &mut Checks, a: &Shape, b: &Shape, tol: &Tolerances) -> f64 {
    let peak_rel = (b.peak_force_n - a.peak_force_n) / a.peak_force_n.abs().max(1e-12);
    checks.push(
        "peak force (N), relative".into(),
        Some(a.peak_force_n),
        Some(b.peak_force_n),
        Some(peak_rel),
        tol.peak_rel,
    );
    checks.push_mm(
        "peak position (mm)".into(),
        Some(a.peak_u_m),
        Some(b.peak_u_m),
        tol.kink_m,
    );
    peak_rel
}

/// The number of kinks before `end`, and each reference kink against the test's of the same
/// index.
fn kink_checks(checks: &mut Checks, a: &Shape, b: &Shape, end: f64, tol: &Tolerances) {
    let ka: Vec<_> = a.kinks.iter().filter(|k| k.u_m < end).collect();
    let kb: Vec<_> = b.kinks.iter().filter(|k| k.u_m < end).collect();
    checks.push(
        "number of kinks".into(),
        Some(ka.len() as f64),
        Some(kb.len() as f64),
        Some(kb.len() as f64 - ka.len() as f64),
        0.0,
    );
    for (i, k) in ka.iter().enumerate() {
        checks.push_mm(
            format!("kink {} {} (mm)", i + 1, a.kink_label(k)),
            Some(k.u_m),
            kb.get(i).map(|k| k.u_m),
            tol.kink_m,
        );
    }
}

/// Each reference zero crossing before `end` against the nearest of the test's.
fn zero_checks(checks: &mut Checks, a: &Shape, b: &Shape, end: f64, tol: &Tolerances) {
    for &z in a.zero_crossings_m.iter().filter(|&&z| z < end) {
        let nearest = b
            .zero_crossings_m
            .iter()
            .copied()
            .min_by(|x, y| (x - z).abs().total_cmp(&(y - z).abs()));
        checks.push_mm("zero crossing (mm)".into(), Some(z), nearest, tol.zero_m);
    }
}

/// RMS of test − reference at the test's points over the range both curves cover (a rig may
/// release before the static end), relative to the reference's peak; ∞ with no common points.
fn rms_rel(reference: &Curve, test: &Curve, a: &Shape, b: &Shape) -> f64 {
    let end = a.end_u_m.min(b.end_u_m);
    let diffs: Vec<f64> = test
        .points
        .iter()
        .take_while(|q| q.u_m < end)
        .filter_map(|q| reference.force_at(q.u_m).map(|fr| q.force_n - fr))
        .collect();
    if diffs.is_empty() {
        return f64::INFINITY;
    }
    let ms = diffs.iter().map(|d| d * d).sum::<f64>() / diffs.len() as f64;
    ms.sqrt() / a.peak_force_n.abs().max(1e-12)
}
