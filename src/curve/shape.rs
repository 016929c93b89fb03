//! The shape of a curve: what a curve-shape regression test compares.

use super::{Curve, CurvePoint};
use crate::math::peak;
use crate::model::ContactEvent;
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

/// Contact changes closer than this are one kink (m): symmetric losses of both fingers.
pub const KINK_MERGE_M: f64 = 0.3e-3;
/// Force band around zero that does not count as a sign change (N).
pub const ZERO_BAND_N: f64 = 2e-3;
/// Half-width of the slope windows of [`slope_kinks`] (m).
const SLOPE_WINDOW_M: f64 = 1e-3;
/// A slope jump counts as a kink above this fraction of the curve's largest slope.
const SLOPE_JUMP_REL: f64 = 0.2;

/// The shape of a curve, SI units (shown in mm by its serde form).
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    /// The largest force (N).
    pub peak_force_n: f64,
    /// Where it is (m).
    pub peak_u_m: f64,
    /// Where the contacts change, with what changes; from slope jumps when the curve has no
    /// contact data (then `before` and `after` are empty and unknown).
    pub kinks: Vec<ContactEvent>,
    /// Whether the kinks come from contact data (or from slope jumps).
    pub contact_data: bool,
    /// Displacements where the force changes sign (m).
    pub zero_crossings_m: Vec<f64>,
    /// The last displacement (m).
    pub end_u_m: f64,
    /// Why the curve ends, if known.
    pub end_reason: Option<String>,
}

impl Shape {
    /// The shape of `c`.
    pub fn of(c: &Curve) -> Shape {
        let p = &c.points;
        let (peak_u_m, peak_force_n) =
            peak(p.iter().map(|q| (q.u_m, q.force_n))).unwrap_or((0.0, f64::NEG_INFINITY));
        let contact_data = p.iter().all(|q| q.contacts.is_some());
        Shape {
            peak_force_n,
            peak_u_m,
            kinks: if contact_data {
                contact_kinks(p)
            } else {
                slope_kinks(p)
            },
            contact_data,
            zero_crossings_m: zero_crossings(p),
            end_u_m: c.end_u_m(),
            end_reason: c.end_reason.clone(),
        }
    }

    /// The zero crossings in mm, as reports show them.
    pub fn zero_crossings_mm(&self) -> Vec<f64> {
        self.zero_crossings_m.iter().map(|z| z * 1e3).collect()
    }

    /// A kink's before → after as reports label it (`?` without contact data).
    pub fn kink_label(&self, k: &ContactEvent) -> String {
        if self.contact_data {
            format!("{}->{}", k.before, k.after)
        } else {
            "?->?".to_string()
        }
    }
}

/// Kinks where consecutive points' contacts differ; changes within [`KINK_MERGE_M`] of the last
/// kink extend it.
fn contact_kinks(p: &[CurvePoint]) -> Vec<ContactEvent> {
    let mut kinks: Vec<ContactEvent> = Vec::new();
    for w in p.windows(2) {
        let (Some(a), Some(b)) = (w[0].contacts, w[1].contacts) else {
            continue;
        };
        if a == b {
            continue;
        }
        match kinks.last_mut() {
            Some(k) if w[1].u_m - k.u_m < KINK_MERGE_M => k.after = b,
            _ => kinks.push(ContactEvent {
                u_m: w[0].u_m,
                force_n: w[0].force_n,
                before: a,
                after: b,
                object_m: None,
                t_s: None,
            }),
        }
    }
    kinks
}

/// Where the force changes sign, outside a band of [`ZERO_BAND_N`] around zero, interpolated.
fn zero_crossings(p: &[CurvePoint]) -> Vec<f64> {
    let mut out = Vec::new();
    let mut last: Option<(f64, f64)> = None; // last point clearly off zero
    for q in p.iter().filter(|q| q.force_n.abs() > ZERO_BAND_N) {
        if let Some((u0, f0)) = last.filter(|&(_, f0)| f0.signum() != q.force_n.signum()) {
            out.push(u0 + (q.u_m - u0) * f0 / (f0 - q.force_n));
        }
        last = Some((q.u_m, q.force_n));
    }
    out
}

/// Kinks from slope jumps, for curves without contact data: the slopes over
/// [`SLOPE_WINDOW_M`] on either side of a point differ by more than [`SLOPE_JUMP_REL`] of the
/// curve's largest slope.
fn slope_kinks(p: &[CurvePoint]) -> Vec<ContactEvent> {
    let w = SLOPE_WINDOW_M;
    let slope =
        |a: usize, b: usize| (p[b].force_n - p[a].force_n) / (p[b].u_m - p[a].u_m).max(1e-15);
    let mut jumps = Vec::new();
    let mut max_slope: f64 = 0.0;
    for i in 0..p.len() {
        let l = (0..i).rev().find(|&k| p[i].u_m - p[k].u_m >= w);
        let r = (i + 1..p.len()).find(|&k| p[k].u_m - p[i].u_m >= w);
        if let (Some(l), Some(r)) = (l, r) {
            let (sl, sr) = (slope(l, i), slope(i, r));
            max_slope = max_slope.max(sl.abs()).max(sr.abs());
            jumps.push((i, (sr - sl).abs()));
        }
    }
    let mut out: Vec<ContactEvent> = Vec::new();
    for k in 0..jumps.len() {
        let (i, j) = jumps[k];
        let is_max =
            (k == 0 || jumps[k - 1].1 <= j) && (k + 1 == jumps.len() || jumps[k + 1].1 < j);
        if !(is_max && j > SLOPE_JUMP_REL * max_slope && max_slope > 0.0) {
            continue;
        }
        if out.last().is_some_and(|o| p[i].u_m - o.u_m < w) {
            continue;
        }
        out.push(ContactEvent {
            u_m: p[i].u_m,
            force_n: p[i].force_n,
            before: Default::default(),
            after: Default::default(),
            object_m: None,
            t_s: None,
        });
    }
    out
}

/// A kink without contact data: where and how strong, contacts unknown (`?`).
struct SlopeKink<'a>(&'a ContactEvent);

impl Serialize for SlopeKink<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(4))?;
        m.serialize_entry("u_mm", &(self.0.u_m * 1e3))?;
        m.serialize_entry("force_n", &self.0.force_n)?;
        m.serialize_entry("before", "?")?;
        m.serialize_entry("after", "?")?;
        m.end()
    }
}

/// `{peak_force_n, peak_u_mm, kinks, zero_crossings_mm, end_u_mm, end_reason}`: mm at the edge.
impl Serialize for Shape {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(6))?;
        m.serialize_entry("peak_force_n", &self.peak_force_n)?;
        m.serialize_entry("peak_u_mm", &(self.peak_u_m * 1e3))?;
        if self.contact_data {
            m.serialize_entry("kinks", &self.kinks)?;
        } else {
            let k: Vec<SlopeKink> = self.kinks.iter().map(SlopeKink).collect();
            m.serialize_entry("kinks", &k)?;
        }
        m.serialize_entry("zero_crossings_mm", &self.zero_crossings_mm())?;
        m.serialize_entry("end_u_mm", &(self.end_u_m * 1e3))?;
        m.serialize_entry("end_reason", &self.end_reason)?;
        m.end()
    }
}
