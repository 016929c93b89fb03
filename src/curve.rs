//! A force-displacement curve from any source (the static model, a rig run, a recording, a CSV
//! file), its shape summary (peak, kinks with their contact changes, zero crossings, end) and the
//! comparison of two curves shape by shape, for regression tests in a hand designer's own CI.

use crate::record::mcap::{read_recording, CONTACTS, LOAD_CELL, STATIC_CURVE};
use crate::rig::RigRun;
use crate::statics::hold::HoldCurve;
use serde::Serialize;
use std::path::Path;

/// One point of a curve: displacement (mm), force (N), and the touching contacts if known.
#[derive(Clone, Debug, PartialEq)]
pub struct CurvePoint {
    pub u_mm: f64,
    pub force_n: f64,
    pub contacts: Option<String>,
}

/// A force-displacement curve, u increasing.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// Where it came from.
    pub source: String,
    pub points: Vec<CurvePoint>,
    /// Why the curve ends, if the source says.
    pub end_reason: Option<String>,
}

/// Why a curve could not be read.
#[derive(Debug, thiserror::Error)]
pub enum CurveError {
    #[error("{path}: {what}")]
    Read { path: String, what: String },
    #[error(transparent)]
    Recording(#[from] crate::record::RecordError),
}

impl Curve {
    /// The static model's curve (its points: samples, events, end).
    pub fn from_static(c: &HoldCurve) -> Curve {
        Curve {
            source: format!("static model, W = {:.1}°", c.angle_rad.to_degrees()),
            points: c
                .points
                .iter()
                .map(|p| CurvePoint {
                    u_mm: p.u_m * 1e3,
                    force_n: p.force_n,
                    contacts: Some(p.contacts_label()),
                })
                .collect(),
            end_reason: Some(c.end.as_str().to_string()),
        }
    }

    /// A rig run's load-cell curve, up to the end of its quasi-static part (the snap or the
    /// release; the recording keeps the rest).
    pub fn from_rig(r: &RigRun) -> Curve {
        let end = r.quasi_static_end_m();
        Curve {
            source: format!("rig, W = {:.1}°", r.angle_rad.to_degrees()),
            points: r
                .samples
                .iter()
                .take_while(|s| s.u_m <= end)
                .map(|s| CurvePoint {
                    u_mm: s.u_m * 1e3,
                    force_n: s.force_u_n,
                    contacts: Some(s.contacts_label()),
                })
                .collect(),
            end_reason: Some(r.end_reason().to_string()),
        }
    }

    /// Read a curve from a file: `X.csv` (columns `u_mm` and `force_n` or `force_u_n`, an
    /// optional `contacts` column), `X.mcap` (a rig recording's load cell) or `X.mcap#static`
    /// (the static curve stored in a recording).
    pub fn from_path(spec: &str) -> Result<Curve, CurveError> {
        let (path, part) = match spec.rsplit_once('#') {
            Some((p, "static")) => (p, "static"),
            _ => (spec, ""),
        };
        let err = |what: String| CurveError::Read {
            path: path.to_string(),
            what,
        };
        if path.ends_with(".mcap") {
            let rec = read_recording(Path::new(path))?;
            let field = |v: &serde_json::Value, k: &str| {
                v.get(k)
                    .and_then(|x| x.as_f64())
                    .ok_or_else(|| err(format!("a message has no number `{k}`")))
            };
            let mut points = Vec::new();
            if part == "static" {
                for (_, v) in rec.topics.get(STATIC_CURVE).into_iter().flatten() {
                    points.push(CurvePoint {
                        u_mm: field(v, "u_mm")?,
                        force_n: field(v, "force_n")?,
                        contacts: v.get("contacts").and_then(|c| c.as_str()).map(String::from),
                    });
                }
            } else {
                let contacts = rec.topics.get(CONTACTS);
                for (i, (_, v)) in rec.topics.get(LOAD_CELL).into_iter().flatten().enumerate() {
                    let label = contacts
                        .and_then(|c| c.get(i))
                        .and_then(|(_, c)| c.get("contacts"))
                        .and_then(|c| c.as_str())
                        .map(String::from);
                    points.push(CurvePoint {
                        u_mm: field(v, "u_mm")?,
                        force_n: field(v, "force_u_n")?,
                        contacts: label,
                    });
                }
            }
            if points.is_empty() {
                return Err(err(format!(
                    "no {} messages",
                    if part == "static" {
                        STATIC_CURVE
                    } else {
                        LOAD_CELL
                    }
                )));
            }
            let end_reason = rec
                .metadata
                .get(if part == "static" {
                    "static_end"
                } else {
                    "rig_end"
                })
                .cloned();
            return Ok(Curve {
                source: spec.to_string(),
                points,
                end_reason,
            });
        }
        let text = std::fs::read_to_string(path).map_err(|e| err(e.to_string()))?;
        Curve::from_csv(&text, spec, "u_mm")
    }

    /// A curve from CSV text whose displacement column is `x_column` (e.g. `u_mm`, or `y_mm` for
    /// a measured curve against the object position); `source` names it in errors.
    pub fn from_csv(text: &str, source: &str, x_column: &str) -> Result<Curve, CurveError> {
        let err = |what: String| CurveError::Read {
            path: source.to_string(),
            what,
        };
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
        let (_, header) = lines.next().ok_or_else(|| err("empty file".into()))?;
        let cols: Vec<&str> = header.split(',').map(str::trim).collect();
        let find = |names: &[&str]| cols.iter().position(|c| names.contains(c));
        let iu = find(&[x_column]).ok_or_else(|| err(format!("no `{x_column}` column")))?;
        let iforce = find(&["force_n", "force_u_n"])
            .ok_or_else(|| err("no `force_n` (or `force_u_n`) column".into()))?;
        let ic = find(&["contacts"]);
        let mut points = Vec::new();
        for (ln, line) in lines {
            let f: Vec<&str> = line.split(',').map(str::trim).collect();
            let num = |i: usize, name: &str| -> Result<f64, CurveError> {
                f.get(i)
                    .and_then(|s| s.parse::<f64>().ok())
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| err(format!("line {}: `{name}` is not a finite number", ln + 1)))
            };
            points.push(CurvePoint {
                u_mm: num(iu, x_column)?,
                force_n: num(iforce, cols[iforce])?,
                contacts: ic.and_then(|i| f.get(i)).map(|s| s.to_string()),
            });
        }
        if points.len() < 2 {
            return Err(err("fewer than two points".into()));
        }
        if points.windows(2).any(|w| w[1].u_mm < w[0].u_mm) {
            return Err(err(format!("{x_column} must not decrease")));
        }
        Ok(Curve {
            source: source.to_string(),
            points,
            end_reason: None,
        })
    }

    /// Linear interpolation of the force at `u_mm`; `None` outside the curve.
    pub fn force_at(&self, u_mm: f64) -> Option<f64> {
        crate::statics::roots::interpolate(&self.points, u_mm, |p| (p.u_mm, p.force_n))
    }

    /// The last displacement (mm).
    pub fn end_u_mm(&self) -> f64 {
        self.points.last().map_or(0.0, |p| p.u_mm)
    }
}

/// A kink of the curve: where the touching contacts change (or, without contact data, where the
/// slope jumps).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Kink {
    pub u_mm: f64,
    pub force_n: f64,
    pub before: String,
    pub after: String,
}

/// The shape of a curve.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Shape {
    pub peak_force_n: f64,
    pub peak_u_mm: f64,
    pub kinks: Vec<Kink>,
    /// Displacements where the force changes sign (mm).
    pub zero_crossings_mm: Vec<f64>,
    pub end_u_mm: f64,
    pub end_reason: Option<String>,
}

/// Contact changes closer than this are one kink (mm): symmetric losses of both fingers.
const KINK_MERGE_MM: f64 = 0.3;
/// Force band around zero that does not count as a sign change (N).
const ZERO_BAND_N: f64 = 2e-3;

impl Shape {
    /// The shape of `c`.
    pub fn of(c: &Curve) -> Shape {
        let p = &c.points;
        let (mut peak_force_n, mut peak_u_mm) = (f64::NEG_INFINITY, 0.0);
        for q in p {
            if q.force_n > peak_force_n {
                peak_force_n = q.force_n;
                peak_u_mm = q.u_mm;
            }
        }
        let mut kinks: Vec<Kink> = Vec::new();
        if p.iter().all(|q| q.contacts.is_some()) {
            for w in p.windows(2) {
                let (a, b) = (
                    w[0].contacts.as_ref().unwrap(),
                    w[1].contacts.as_ref().unwrap(),
                );
                if a != b {
                    match kinks.last_mut() {
                        Some(k) if w[1].u_mm - k.u_mm < KINK_MERGE_MM => k.after = b.clone(),
                        _ => kinks.push(Kink {
                            u_mm: w[0].u_mm,
                            force_n: w[0].force_n,
                            before: a.clone(),
                            after: b.clone(),
                        }),
                    }
                }
            }
        } else {
            kinks = slope_kinks(p);
        }
        let mut zero_crossings_mm = Vec::new();
        let mut last: Option<(f64, f64)> = None; // last point clearly off zero
        for q in p {
            if q.force_n.abs() <= ZERO_BAND_N {
                continue;
            }
            if let Some((u0, f0)) = last {
                if f0.signum() != q.force_n.signum() {
                    zero_crossings_mm.push(u0 + (q.u_mm - u0) * f0 / (f0 - q.force_n));
                }
            }
            last = Some((q.u_mm, q.force_n));
        }
        Shape {
            peak_force_n,
            peak_u_mm,
            kinks,
            zero_crossings_mm,
            end_u_mm: c.end_u_mm(),
            end_reason: c.end_reason.clone(),
        }
    }
}

/// Kinks from slope jumps, for curves without contact data: the slopes over 1 mm on either side
/// of a point differ by more than 20 % of the curve's largest slope.
fn slope_kinks(p: &[CurvePoint]) -> Vec<Kink> {
    let w = 1.0;
    let slope =
        |a: usize, b: usize| (p[b].force_n - p[a].force_n) / (p[b].u_mm - p[a].u_mm).max(1e-12);
    let mut jumps = Vec::new();
    let mut max_slope: f64 = 0.0;
    for i in 0..p.len() {
        let l = (0..i).rev().find(|&k| p[i].u_mm - p[k].u_mm >= w);
        let r = (i + 1..p.len()).find(|&k| p[k].u_mm - p[i].u_mm >= w);
        if let (Some(l), Some(r)) = (l, r) {
            let (sl, sr) = (slope(l, i), slope(i, r));
            max_slope = max_slope.max(sl.abs()).max(sr.abs());
            jumps.push((i, (sr - sl).abs()));
        }
    }
    let mut out: Vec<Kink> = Vec::new();
    for k in 0..jumps.len() {
        let (i, j) = jumps[k];
        let is_max =
            (k == 0 || jumps[k - 1].1 <= j) && (k + 1 == jumps.len() || jumps[k + 1].1 < j);
        if is_max && j > 0.2 * max_slope && max_slope > 0.0 {
            if out.last().is_some_and(|o| p[i].u_mm - o.u_mm < w) {
                continue;
            }
            out.push(Kink {
                u_mm: p[i].u_mm,
                force_n: p[i].force_n,
                before: "?".into(),
                after: "?".into(),
            });
        }
    }
    out
}

/// Tolerances of a curve comparison.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Tolerances {
    /// Peak force, relative to the reference's.
    pub peak_rel: f64,
    /// Peak position and every kink (mm).
    pub kink_mm: f64,
    /// Zero crossings (mm).
    pub zero_mm: f64,
    /// RMS of the difference over the reference's range, relative to its peak.
    pub rms_rel: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            peak_rel: 0.005,
            kink_mm: 0.5,
            zero_mm: 2.0,
            rms_rel: 0.01,
        }
    }
}

/// One checked quantity of a comparison.
#[derive(Clone, Debug, Serialize)]
pub struct Check {
    pub what: String,
    pub reference: Option<f64>,
    pub test: Option<f64>,
    pub difference: Option<f64>,
    pub tolerance: f64,
    pub pass: bool,
}

/// The comparison of a test curve against a reference.
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    pub reference: Shape,
    pub test: Shape,
    pub checks: Vec<Check>,
    /// RMS of (test − reference) over the reference's range, divided by the reference's peak.
    pub rms_rel: f64,
    /// Relative difference of the peaks.
    pub peak_rel: f64,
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

/// Compare `test` against `reference` shape by shape: peak force and position, every kink before
/// the end of the shorter curve (same count, each within `kink_mm`), the reference's zero
/// crossings there, and the RMS of the difference over the range both cover, relative to the
/// reference's peak.
pub fn compare(reference: &Curve, test: &Curve, tol: &Tolerances) -> Comparison {
    let a = Shape::of(reference);
    let b = Shape::of(test);
    let mut checks = Vec::new();
    let mut push =
        |what: String, r: Option<f64>, t: Option<f64>, d: Option<f64>, tolerance: f64| {
            let pass = d.is_some_and(|d| d.abs() <= tolerance);
            checks.push(Check {
                what,
                reference: r,
                test: t,
                difference: d,
                tolerance,
                pass,
            });
        };
    let peak_rel = (b.peak_force_n - a.peak_force_n) / a.peak_force_n.abs().max(1e-12);
    push(
        "peak force (N), relative".into(),
        Some(a.peak_force_n),
        Some(b.peak_force_n),
        Some(peak_rel),
        tol.peak_rel,
    );
    push(
        "peak position (mm)".into(),
        Some(a.peak_u_mm),
        Some(b.peak_u_mm),
        Some(b.peak_u_mm - a.peak_u_mm),
        tol.kink_mm,
    );
    // Kinks and zero crossings inside the reference's range (not at its very end).
    let end = a.end_u_mm.min(b.end_u_mm) - tol.kink_mm;
    let ka: Vec<&Kink> = a.kinks.iter().filter(|k| k.u_mm < end).collect();
    let kb: Vec<&Kink> = b.kinks.iter().filter(|k| k.u_mm < end).collect();
    push(
        "number of kinks".into(),
        Some(ka.len() as f64),
        Some(kb.len() as f64),
        Some(kb.len() as f64 - ka.len() as f64),
        0.0,
    );
    for (i, k) in ka.iter().enumerate() {
        let other = kb.get(i).map(|k| k.u_mm);
        push(
            format!("kink {} {}->{} (mm)", i + 1, k.before, k.after),
            Some(k.u_mm),
            other,
            other.map(|o| o - k.u_mm),
            tol.kink_mm,
        );
    }
    for z in a.zero_crossings_mm.iter().filter(|&&z| z < end) {
        let nearest = b
            .zero_crossings_mm
            .iter()
            .copied()
            .min_by(|x, y| (x - z).abs().total_cmp(&(y - z).abs()));
        push(
            "zero crossing (mm)".into(),
            Some(*z),
            nearest,
            nearest.map(|n| n - z),
            tol.zero_mm,
        );
    }
    // RMS over the range both curves cover (a rig may release before the static end).
    let mut sum = 0.0;
    let mut count = 0usize;
    for q in &test.points {
        if q.u_mm >= a.end_u_mm.min(b.end_u_mm) {
            break;
        }
        if let Some(fr) = reference.force_at(q.u_mm) {
            sum += (q.force_n - fr).powi(2);
            count += 1;
        }
    }
    let rms_rel = if count > 0 {
        (sum / count as f64).sqrt() / a.peak_force_n.abs().max(1e-12)
    } else {
        f64::INFINITY
    };
    push(
        "RMS difference / peak".into(),
        None,
        None,
        Some(rms_rel),
        tol.rms_rel,
    );
    let pass = checks.iter().all(|c| c.pass);
    Comparison {
        reference: a,
        test: b,
        checks,
        rms_rel,
        peak_rel,
        pass,
    }
}
