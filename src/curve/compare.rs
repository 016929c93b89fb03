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
    /// Where the curves end (m), when they end for the same reason (or a source does not say).
    pub end_m: f64,
    /// Where the curves end (m), when they end for reasons that differ by design
    /// ([`PAIRED_ENDS`]): the rig's object leaves a vanishing equilibrium with a lag, measured
    /// 1.0-2.2 mm after the static fold on the paper hands.
    pub paired_end_m: f64,
}

impl Default for Tolerances {
    /// 0.5 % on the peak, 0.5 mm on the peak position and kinks, 2 mm on zero crossings and the
    /// end (3 mm between paired end reasons), 1 % RMS: what the rig meets against the static
    /// model on both paper hands (the guide's validation chapter).
    fn default() -> Self {
        Tolerances {
            peak_rel: 0.005,
            kink_m: 0.5e-3,
            zero_m: 2e-3,
            rms_rel: 0.01,
            end_m: 2e-3,
            paired_end_m: 3e-3,
        }
    }
}

impl Tolerances {
    /// For a rig curve against a rig curve of the same scenario (a baseline): the rig is
    /// deterministic, so only round-off may differ. 1e-6 on the peak and RMS, 0.05 mm (about
    /// three DAQ samples at 1.76 mm/s and 100 Hz) on positions.
    pub fn rig_against_rig() -> Tolerances {
        Tolerances {
            peak_rel: 1e-6,
            kink_m: 0.05e-3,
            zero_m: 0.05e-3,
            rms_rel: 1e-6,
            end_m: 0.05e-3,
            paired_end_m: 0.05e-3,
        }
    }
}

/// The feature of a curve's shape a check is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Feature {
    /// The largest force.
    PeakForce,
    /// Where it is.
    PeakPosition,
    /// Where the curve ends.
    End,
    /// Why it ends.
    EndReason,
    /// A kink: a contact change.
    Kink,
    /// A sign change of the force.
    ZeroCrossing,
    /// The RMS of the difference over the reference's range.
    Rms,
}

/// One checked quantity of a comparison, in the units its name gives (mm, N, relative).
#[derive(Clone, Debug, Serialize)]
pub struct Check {
    /// The feature checked.
    pub feature: Feature,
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
    /// A check that passes when |d| is within `tol`.
    fn push(
        &mut self,
        feature: Feature,
        what: String,
        v: (Option<f64>, Option<f64>),
        d: Option<f64>,
        tol: f64,
    ) {
        self.0.push(Check {
            feature,
            what,
            reference: v.0,
            test: v.1,
            difference: d,
            tolerance: tol,
            pass: d.is_some_and(|d| d.abs() <= tol),
        });
    }

    /// A check of two positions (m), shown in mm.
    fn push_mm(
        &mut self,
        feature: Feature,
        what: String,
        r: Option<f64>,
        t: Option<f64>,
        tol_m: f64,
    ) {
        let d = r.zip(t).map(|(r, t)| (t - r) * 1e3);
        let mm = |x: Option<f64>| x.map(|x| x * 1e3);
        self.push(feature, what, (mm(r), mm(t)), d, tol_m * 1e3);
    }

    /// A check without a number: passes or not.
    fn push_verdict(&mut self, feature: Feature, what: String, pass: bool) {
        self.0.push(Check {
            feature,
            what,
            reference: None,
            test: None,
            difference: None,
            tolerance: 0.0,
            pass,
        });
    }
}

/// Compare `test` against `reference` shape by shape: the peak's force and position; where and
/// why each curve ends; every kink, matched by its contact change (missing and extra kinks fail);
/// the zero crossings both ways (missing and extra ones fail); the RMS of the difference over the
/// reference's range, relative to its peak, where a range the test curve does not cover fails.
/// Kinks and zero crossings are compared up to the shorter curve's end less `kink_m`.
pub fn compare(reference: &Curve, test: &Curve, tol: &Tolerances) -> Comparison {
    let a = Shape::of(reference);
    let b = Shape::of(test);
    let mut checks = Checks::default();
    let peak_rel = peak_checks(&mut checks, reference, (&a, &b), tol);
    end_checks(&mut checks, &a, &b, tol);
    let window = a.end_u_m.min(b.end_u_m) - tol.kink_m;
    kink_checks(&mut checks, &a, &b, window, tol);
    zero_checks(&mut checks, &a, &b, window, tol);
    let rms_rel = rms_rel(reference, test, &a, &b);
    let missing = a.end_u_m - b.end_u_m;
    if missing > end_tolerance(&a, &b, tol) {
        checks.push_verdict(
            Feature::Rms,
            format!(
                "RMS: test curve missing over {:.2}-{:.2} mm",
                b.end_u_m * 1e3,
                a.end_u_m * 1e3
            ),
            false,
        );
    }
    checks.push(
        Feature::Rms,
        "RMS difference / peak".into(),
        (None, None),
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

/// How far from its peak the reference stays within the peak-force tolerance (m): the half-width
/// of its top. Narrow at a peak that is a contact loss (a kink), wide at a smooth maximum, where
/// the position of the largest force is ill-conditioned (a stiff cable's peak, say).
fn top_half_width_m(reference: &Curve, a: &Shape, peak_rel: f64) -> f64 {
    let floor = a.peak_force_n - peak_rel * a.peak_force_n.abs();
    let p = &reference.points;
    let Some(i) = p.iter().position(|q| q.u_m == a.peak_u_m) else {
        return 0.0;
    };
    let lo = p[..=i]
        .iter()
        .rev()
        .take_while(|q| q.force_n >= floor)
        .last();
    let hi = p[i..].iter().take_while(|q| q.force_n >= floor).last();
    let (lo, hi) = (
        lo.map_or(a.peak_u_m, |q| q.u_m),
        hi.map_or(a.peak_u_m, |q| q.u_m),
    );
    (a.peak_u_m - lo).max(hi - a.peak_u_m)
}

/// The peak's force (relative) and position; returns the relative force difference. The
/// position's tolerance is `kink_m`, or, at a smooth maximum, the half-width of the reference's
/// top within the peak-force tolerance ([`top_half_width_m`]).
fn peak_checks(
    checks: &mut Checks,
    reference: &Curve,
    (a, b): (&Shape, &Shape),
    tol: &Tolerances,
) -> f64 {
    let peak_rel = (b.peak_force_n - a.peak_force_n) / a.peak_force_n.abs().max(1e-12);
    checks.push(
        Feature::PeakForce,
        "peak force (N), relative".into(),
        (Some(a.peak_force_n), Some(b.peak_force_n)),
        Some(peak_rel),
        tol.peak_rel,
    );
    let top = top_half_width_m(reference, a, tol.peak_rel);
    let (label, position_tol) = if top > tol.kink_m {
        (
            "peak position (mm), smooth maximum: within its top".into(),
            top,
        )
    } else {
        ("peak position (mm)".into(), tol.kink_m)
    };
    checks.push_mm(
        Feature::PeakPosition,
        label,
        Some(a.peak_u_m),
        Some(b.peak_u_m),
        position_tol,
    );
    peak_rel
}

/// End reasons that differ by design and are paired: the static model's fold, where the stable
/// equilibrium across the pull vanishes, is where the rig's object snaps sideways (or, without
/// a snap, is released); the static curve's end at a fingertip is the rig's release or snap, and
/// so is its chatter between two finger configurations (a snap-through). The static model's
/// sideways instability of the 90° pull is a stated exception: a symmetric rig has nothing to
/// break the symmetry and goes on along the axis, so its end may lie beyond (never before) it.
pub const PAIRED_ENDS: [(&str, &str); 8] = [
    ("fold", "snap"),
    ("fold", "released"),
    ("sideways", "snap"),
    ("sideways", "released"),
    ("no_finger_equilibrium", "released"),
    ("no_finger_equilibrium", "snap"),
    ("chatter", "snap"),
    ("chatter", "released"),
];

/// Whether two end reasons differ by design ([`PAIRED_ENDS`]).
fn paired(x: &str, y: &str) -> bool {
    PAIRED_ENDS
        .iter()
        .any(|&(p, q)| (p, q) == (x, y) || (q, p) == (x, y))
}

/// The end tolerance of two shapes: `paired_end_m` when their reasons are a pair, else `end_m`.
fn end_tolerance(a: &Shape, b: &Shape, tol: &Tolerances) -> f64 {
    match (a.end_reason.as_deref(), b.end_reason.as_deref()) {
        (Some(x), Some(y)) if x != y && paired(x, y) => tol.paired_end_m,
        _ => tol.end_m,
    }
}

/// Where each curve ends (within `end_m`, or `paired_end_m` between paired reasons) and why (the
/// same reason, or a pair of [`PAIRED_ENDS`]; not checked when either source does not say).
fn end_checks(checks: &mut Checks, a: &Shape, b: &Shape, tol: &Tolerances) {
    let (ra, rb) = (a.end_reason.as_deref(), b.end_reason.as_deref());
    let label = match (ra, rb) {
        (Some(x), Some(y)) if x == y => format!("end (mm), both {x}"),
        (Some(x), Some(y)) => format!("end (mm), {x} paired with {y}"),
        _ => "end (mm)".to_string(),
    };
    let end_tol = end_tolerance(a, b, tol);
    match (ra, rb) {
        (Some("sideways"), Some(y)) if paired("sideways", y) => {
            // The stated exception: the test curve goes on past the sideways instability, or
            // ends within the paired tolerance of it.
            let what = format!(
                "end (mm), sideways paired with {y}: the symmetric rig may go on past the static model's sideways instability (stated exception)"
            );
            let d = (b.end_u_m - a.end_u_m).min(0.0) * 1e3;
            let mm = |x: f64| Some(x * 1e3);
            checks.push(
                Feature::End,
                what,
                (mm(a.end_u_m), mm(b.end_u_m)),
                Some(d),
                end_tol * 1e3,
            );
        }
        _ => checks.push_mm(
            Feature::End,
            label,
            Some(a.end_u_m),
            Some(b.end_u_m),
            end_tol,
        ),
    }
    if let (Some(x), Some(y)) = (ra, rb) {
        let paired = paired(x, y);
        let what = if x == y {
            format!("end reason: {x}")
        } else if paired {
            format!("end reason: {x} / {y} (paired by design)")
        } else {
            format!("end reason: {x} / {y} (not a pair)")
        };
        checks.push_verdict(Feature::EndReason, what, x == y || paired);
    }
}

/// Every reference kink before `window` against the test kink with the same contact change
/// nearest to it (by position alone when either curve has no contact data); reference kinks
/// without one are missing, test kinks left over are extra.
fn kink_checks(checks: &mut Checks, a: &Shape, b: &Shape, window: f64, tol: &Tolerances) {
    let by_change = a.contact_data && b.contact_data;
    let ka: Vec<_> = a.kinks.iter().filter(|k| k.u_m < window).collect();
    let kb: Vec<_> = b.kinks.iter().filter(|k| k.u_m < window).collect();
    let mut used = vec![false; kb.len()];
    for (i, k) in ka.iter().enumerate() {
        let change = k.changes();
        let nearest = (0..kb.len())
            .filter(|&j| !used[j] && (!by_change || kb[j].changes() == change))
            .min_by(|&x, &y| {
                (kb[x].u_m - k.u_m)
                    .abs()
                    .total_cmp(&(kb[y].u_m - k.u_m).abs())
            });
        let label = a.kink_label(k);
        match nearest {
            Some(j) => {
                used[j] = true;
                checks.push_mm(
                    Feature::Kink,
                    format!("kink {} {label} (mm)", i + 1),
                    Some(k.u_m),
                    Some(kb[j].u_m),
                    tol.kink_m,
                );
            }
            None => checks.push_mm(
                Feature::Kink,
                format!("missing kink {label} (mm)"),
                Some(k.u_m),
                None,
                tol.kink_m,
            ),
        }
    }
    for (k, _) in kb.iter().zip(&used).filter(|(_, &u)| !u) {
        checks.push_mm(
            Feature::Kink,
            format!("extra kink {} (mm)", b.kink_label(k)),
            None,
            Some(k.u_m),
            tol.kink_m,
        );
    }
}

/// Each reference zero crossing before `window` against the nearest of the test's, and each
/// test crossing with no reference crossing within `zero_m` as an extra one. Crossings within
/// `zero_m` of the start are not compared: a pull starts from zero force at the grasp
/// equilibrium (Eq. 13), where a measured curve's noise crosses zero.
fn zero_checks(checks: &mut Checks, a: &Shape, b: &Shape, window: f64, tol: &Tolerances) {
    let inside = |z: &f64| *z >= tol.zero_m && *z < window;
    let za: Vec<f64> = a.zero_crossings_m.iter().copied().filter(inside).collect();
    let zb: Vec<f64> = b.zero_crossings_m.iter().copied().filter(inside).collect();
    let nearest = |zs: &[f64], z: f64| {
        zs.iter()
            .copied()
            .min_by(|x, y| (x - z).abs().total_cmp(&(y - z).abs()))
    };
    for &z in &za {
        checks.push_mm(
            Feature::ZeroCrossing,
            "zero crossing (mm)".into(),
            Some(z),
            nearest(&zb, z),
            tol.zero_m,
        );
    }
    for &z in &zb {
        if nearest(&za, z).is_none_or(|r| (r - z).abs() > tol.zero_m) {
            checks.push_mm(
                Feature::ZeroCrossing,
                "extra zero crossing (mm)".into(),
                None,
                Some(z),
                tol.zero_m,
            );
        }
    }
}

/// RMS of test − reference at the test's points over the range both curves cover, relative to
/// the reference's peak; ∞ with no common points. (A reference range the test curve does not
/// cover fails separately, in [`compare`].)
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
