//! A pull test's report for people and programs: the table `handrig pull` prints beside the
//! static model, and the JSON object of `handrig pull --json`.

use super::mm;
use crate::pulltest::PullReport;
use crate::record::{NamedComparison, PairOutcome};
use serde_json::{json, Value};
use std::fmt::Write as _;

impl PullReport {
    /// The JSON object printed by `handrig pull --json`.
    pub fn to_json(&self) -> Value {
        let runs: Vec<Value> = self
            .runs
            .iter()
            .map(|r| {
                let c = &r.comparison;
                json!({
                    "angle_deg": r.angle_deg,
                    "rig": {
                        "equilibrium": {"x_mm": mm(r.rig.equilibrium.x), "y_mm": mm(r.rig.equilibrium.y),
                                        "contacts": r.rig.grasp_contacts},
                        "f_h_n": r.rig.f_h_n,
                        "u_peak_mm": mm(r.rig.u_peak_m),
                        "u_release_mm": r.rig.u_release_m.map(mm),
                        "u_snap_mm": r.rig.snap.map(|s| mm(s.u_m)),
                        "snapped": r.rig.snap.map(|s| s.what.to_string()),
                        "end": r.rig.end_reason(),
                        "pull_end": r.rig.end,
                        "contact_model": self.scenario.rig.contact_model,
                        "friction_coefficient": self.scenario.rig.object_friction().0,
                        "palm_friction_coefficient": self.scenario.rig.object_friction().1,
                        "kinks": c.test.kinks,
                        "zero_crossings_mm": c.test.zero_crossings_mm(),
                    },
                    "static": {
                        "equilibrium": {"x_mm": mm(self.grasp.state.position.x), "y_mm": mm(self.grasp.state.position.y)},
                        "f_h_refined_n": r.static_curve.f_h_refined_n,
                        "f_h_n": r.static_curve.f_h_sampled_n,
                        "u_peak_mm": mm(r.static_curve.u_peak_refined_m),
                        "u_end_mm": mm(r.static_curve.u_end_m),
                        "end": r.static_curve.end,
                        "kinks": c.reference.kinks,
                        "zero_crossings_mm": c.reference.zero_crossings_mm(),
                    },
                    "deviation": {
                        "f_h_rel": c.peak_rel,
                        "rms_rel": c.rms_rel,
                        "equilibrium_mm": mm(r.equilibrium_deviation_m),
                        "curves_agree": c.pass,
                        "static_is_reference": r.static_is_reference,
                        "agree": r.agrees(),
                        "checks": c.checks,
                    },
                    "baseline": r.baseline.as_ref().map(baseline_json),
                    "recording": r.recording.as_ref().map(|p| p.display().to_string()),
                    "rerun_recording": r.rerun_recording.as_ref().map(|p| p.display().to_string()),
                    "timing": {
                        "wall_s": r.rig.wall_s,
                        "sim_s": r.rig.sim_s,
                        "steps": r.rig.steps,
                        "time_step_ms": r.rig.time_step_s * 1e3,
                        "step_halvings": r.rig.step_halvings,
                        "substeps": self.scenario.rig.substeps(),
                        "real_time_factor": r.rig.sim_s / r.rig.wall_s.max(1e-12),
                    },
                })
            })
            .collect();
        json!({"scenario": self.scenario.name, "file": self.scenario.file, "runs": runs})
    }

    /// The table's first lines: the scenario and the rig's settings, friction when there is.
    fn table_header(&self) -> String {
        let mut s = String::new();
        let spec = &self.scenario.rig;
        let _ = writeln!(
            s,
            "handrig pull test — scenario `{}` ({}), {} contact, dt = {} ms x {} substeps, DAQ {} Hz",
            self.scenario.name,
            self.scenario.file,
            spec.contact_model,
            spec.time_step() * 1e3,
            spec.substeps(),
            spec.sample_rate_hz
        );
        if !spec.static_model_is_reference() {
            let (mu, palm) = spec.object_friction();
            let _ = writeln!(
                s,
                "friction μ = {mu} on the phalanges, {palm} on the palm: the frictionless static model is shown beside the rig, not enforced"
            );
        }
        s
    }

    /// Side-by-side table of rig and static model, for humans.
    pub fn to_table(&self) -> String {
        let mut s = self.table_header();
        let _ = writeln!(
            s,
            "static grasp at ({:.3}, {:.3}) mm",
            mm(self.grasp.state.position.x),
            mm(self.grasp.state.position.y)
        );
        let _ = writeln!(
            s,
            "{:>6} | {:>17} | {:>8} {:>8} | {:>9} {:>9} | {:>9} {:>9} | {:>7} {:>7} | {:>6} | wall s",
            "W (°)",
            "rig grasp (mm)",
            "rig F_h",
            "stat F_h",
            "rig peak",
            "stat peak",
            "release",
            "stat end",
            "F_h dev",
            "rms",
            "agree",
        );
        for r in &self.runs {
            let c = &r.comparison;
            let _ = writeln!(
                s,
                "{:>6.1} | ({:>6.3}, {:>7.3}) | {:>8.4} {:>8.4} | {:>9.2} {:>9.2} | {:>9} {:>9.2} | {:>6.2}% {:>6.2}% | {:>6} | {:.3}",
                r.angle_deg,
                mm(r.rig.equilibrium.x),
                mm(r.rig.equilibrium.y),
                r.rig.f_h_n,
                r.static_curve.f_h_refined_n,
                mm(r.rig.u_peak_m),
                mm(r.static_curve.u_peak_refined_m),
                r.rig.u_release_m.map_or("-".into(), |u| format!("{:.2}", mm(u))),
                mm(r.static_curve.u_end_m),
                100.0 * c.peak_rel,
                100.0 * c.rms_rel,
                match (r.agrees(), r.static_is_reference || r.baseline.is_some()) {
                    (_, false) => "n/a",
                    (true, true) => "yes",
                    (false, true) => "NO",
                },
                r.rig.wall_s
            );
        }
        s.push_str(&self.run_notes());
        s.push_str(&self.failures());
        for r in &self.runs {
            if let Some(p) = &r.recording {
                let _ = writeln!(s, "recording: {}", p.display());
            }
            if let Some(p) = &r.rerun_recording {
                let _ = writeln!(
                    s,
                    "recording: {} (open with `rerun {}`)",
                    p.display(),
                    p.display()
                );
            }
        }
        s
    }

    /// One line per direction whose step was halved, and per direction that snapped (what
    /// snapped, and where the rig's curve ends).
    fn run_notes(&self) -> String {
        let mut s = String::new();
        for r in self.runs.iter().filter(|r| r.rig.step_halvings > 0) {
            let _ = writeln!(
                s,
                "W = {:.1}°: step halved {} times, to {} ms: the grasp did not settle at the ones before",
                r.angle_deg,
                r.rig.step_halvings,
                r.rig.time_step_s * 1e3
            );
        }
        for r in &self.runs {
            if let Some(snap) = r.rig.snap {
                let _ = writeln!(
                    s,
                    "W = {:.1}°: snap of {} at u = {:.2} mm: the rig's curve ends there",
                    r.angle_deg,
                    snap.what,
                    mm(snap.u_m)
                );
            }
        }
        s
    }

    /// One line per failed check of every direction (against the static model and the
    /// baseline), and each baseline's verdict.
    pub fn failures(&self) -> String {
        let mut s = String::new();
        for r in self.runs.iter() {
            let enforced = r.comparison.checks.iter().filter(|_| r.static_is_reference);
            for c in enforced.filter(|c| !c.pass) {
                let _ = writeln!(s, "W = {:.1}°: check failed: {}", r.angle_deg, failure(c));
            }
            let Some(b) = &r.baseline else { continue };
            match &b.outcome {
                PairOutcome::Compared(cmp) => {
                    let verdict = if cmp.pass { "agrees" } else { "differs" };
                    let _ = writeln!(s, "W = {:.1}°: baseline {}: {verdict}", r.angle_deg, b.name);
                    for c in cmp.checks.iter().filter(|c| !c.pass) {
                        let _ = writeln!(
                            s,
                            "W = {:.1}°: baseline check failed: {}",
                            r.angle_deg,
                            failure(c)
                        );
                    }
                }
                _ => {
                    let _ = writeln!(s, "W = {:.1}°: baseline {} is missing", r.angle_deg, b.name);
                }
            }
        }
        s
    }
}

/// A failed check in one line: what, the values and the tolerance.
pub fn failure(c: &crate::curve::Check) -> String {
    let v = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.4}"));
    if c.reference.is_none() && c.test.is_none() && c.difference.is_none() {
        return c.what.clone();
    }
    format!(
        "{}: reference {}, test {}, difference {} (tolerance {})",
        c.what,
        v(c.reference),
        v(c.test),
        v(c.difference),
        c.tolerance
    )
}

/// `{file, agree, missing, checks}` of a baseline comparison.
fn baseline_json(b: &NamedComparison) -> Value {
    match &b.outcome {
        PairOutcome::Compared(c) => {
            json!({"file": b.name, "agree": c.pass, "missing": false, "checks": c.checks})
        }
        _ => json!({"file": b.name, "agree": false, "missing": true, "checks": []}),
    }
}
