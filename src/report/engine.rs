//! Reports of the engine-only studies: the rig's ability to grasp (`handrig grasp-range`) and F_h
//! against μ (`handrig friction`), as tables and JSON.

use crate::engine::{FrictionRow, RigGraspRange, Verdict};
use crate::statics::RadiusSearch;
use serde_json::{json, Value};
use std::fmt::Write as _;

/// Metres as millimetres, without the binary noise of a grid value (12.000000000000004 mm).
fn mm_opt(x: Option<f64>) -> Option<f64> {
    x.map(|v| crate::math::tidy(v * 1e3))
}

fn static_json(s: &RadiusSearch) -> Value {
    json!({
        "r_min_mm": mm_opt(s.r_min_m),
        "r_max_mm": mm_opt(s.r_max_m),
        "q_grasp": s.q_grasp,
        "intervals_mm": super::intervals_mm(s),
        "below": s.below.map(|(r, why)| json!({"r_mm": r * 1e3, "reason": why.to_string()})),
        "above": s.above.map(|(r, why)| json!({"r_mm": r * 1e3, "reason": why.to_string()})),
    })
}

fn verdict_label(v: &Verdict) -> String {
    match v {
        Verdict::Held => "held".into(),
        Verdict::PinchOnly => "pinch only".into(),
        Verdict::OffAxis { x_mm } => format!("held off the axis (X = {x_mm:.1} mm)"),
        Verdict::Unstable { moved_mm } => format!("unstable (nudged {moved_mm:.1} mm away)"),
        Verdict::Ejected => "ejected".into(),
        Verdict::NotSettled { speed_mm_per_s } => {
            format!("not settled ({speed_mm_per_s:.3} mm/s)")
        }
        Verdict::Failed { error } => format!("failed: {error}"),
    }
}

impl RigGraspRange {
    /// `{rig: {r_min_mm, r_max_mm, q_grasp, radii}, static: {r_min_mm, r_max_mm, q_grasp, ...}}`.
    pub fn to_json(&self, scenario: &str, contact_model: &str) -> Value {
        json!({
            "scenario": scenario,
            "contact_model": contact_model,
            "rig": {
                "r_min_mm": mm_opt(self.r_min_m),
                "r_max_mm": mm_opt(self.r_max_m),
                "q_grasp": self.q_grasp,
                "any_hold": {
                    "r_min_mm": mm_opt(self.any_hold.0),
                    "r_max_mm": mm_opt(self.any_hold.1),
                    "q_grasp": self.any_hold.2,
                },
                "radii": self.trials,
            },
            "static": static_json(&self.static_search),
        })
    }

    /// One line per radius, then the rig's and the static model's range side by side.
    pub fn to_table(&self, scenario: &str, contact_model: &str) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "handrig grasp-range — scenario `{scenario}`, {contact_model} contact: the rig closes on each radius, then nudges it sideways"
        );
        let _ = writeln!(
            s,
            "{:>8} | {:>16} | {:>18} | verdict",
            "r (mm)", "settled (mm)", "contacts"
        );
        for t in &self.trials {
            let at = t
                .settled_mm
                .map_or("-".into(), |[x, y]| format!("({x:.2}, {y:.2})"));
            let _ = writeln!(
                s,
                "{:>8.1} | {:>16} | {:>18} | {}",
                t.r_mm,
                at,
                t.contacts.as_deref().unwrap_or("-"),
                verdict_label(&t.verdict)
            );
        }
        let v = |x: Option<f64>| x.map_or("-".into(), |r| format!("{:.0}", r * 1e3));
        let st = &self.static_search;
        let _ = writeln!(s, "{:>20} | {:>8} | {:>8}", "", "rig", "static");
        let _ = writeln!(
            s,
            "{:>20} | {:>8} | {:>8}",
            "min r_obj (mm)",
            v(self.r_min_m),
            v(st.r_min_m)
        );
        let _ = writeln!(
            s,
            "{:>20} | {:>8} | {:>8}",
            "max r_obj (mm)",
            v(self.r_max_m),
            v(st.r_max_m)
        );
        let _ = writeln!(
            s,
            "{:>20} | {:>8.0} | {:>8.0}",
            "Q_grasp (%)",
            100.0 * self.q_grasp,
            100.0 * st.q_grasp
        );
        let (a, b, q) = self.any_hold;
        if (a, b) != (self.r_min_m, self.r_max_m) {
            let _ = writeln!(
                s,
                "counting pinches and holds off the axis: r_obj {} to {} mm, Q_grasp {:.0} %",
                v(a),
                v(b),
                100.0 * q
            );
        }
        s
    }
}

/// `handrig friction --json`: `{scenario, mus, runs: [{angle_deg, static_f_h_n, pulls}]}`.
pub fn friction_json(scenario: &str, mus: &[f64], rows: &[FrictionRow]) -> Value {
    json!({"scenario": scenario, "mus": mus, "runs": rows})
}

/// F_h per direction (rows) and μ (columns), the frictionless static F_h beside, and where F_h
/// falls as μ grows.
pub fn friction_table(scenario: &str, mus: &[f64], rows: &[FrictionRow]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "handrig friction — scenario `{scenario}`: the rig's F_h (N) under Coulomb friction μ on phalanges and palm"
    );
    let _ = write!(s, "{:>6} | {:>10} |", "W (°)", "static μ=0");
    for mu in mus {
        let _ = write!(s, " {:>8}", format!("μ={mu}"));
    }
    s.push('\n');
    for r in rows {
        let _ = write!(s, "{:>6.1} | {:>10.4} |", r.angle_deg, r.static_f_h_n);
        for p in &r.pulls {
            let _ = write!(s, " {:>8.4}", p.f_h_n);
        }
        s.push('\n');
    }
    for r in rows {
        if let Some((a, b, fa, fb)) = r.first_fall(0.0) {
            let _ = writeln!(
                s,
                "W = {:.1}°: F_h falls from {fa:.4} N at μ = {a} to {fb:.4} N at μ = {b} ({:+.2}%)",
                r.angle_deg,
                100.0 * (fb - fa) / fa
            );
        }
    }
    s
}
