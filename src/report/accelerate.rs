//! The EURON holding test's report: the table `handrig accelerate` prints and the JSON object of
//! `handrig accelerate --json`.

use super::mm;
use crate::engine::accelerate::{AccelerateReport, AccelerateResult};
use serde_json::{json, Value};
use std::fmt::Write as _;

impl AccelerateResult {
    /// One run as `handrig accelerate --json` prints it.
    pub fn to_json(&self) -> Value {
        let r = &self.rig;
        let loss_sample = r.samples.last();
        json!({
            "angle_deg": self.angle_deg,
            "a_loss_m_per_s2": r.a_loss_m_per_s2,
            "object_mass_kg": r.object_mass_kg,
            "f_equivalent_n": self.f_equivalent_n(),
            "static_f_h_n": self.static_f_h_n,
            "static_f_h_sampled_n": self.static_f_h_sampled_n,
            "ratio": self.ratio(),
            "end": r.end,
            "t_loss_s": r.t_loss_s,
            "jerk_m_per_s3": r.jerk_m_per_s3,
            "max_acceleration_m_per_s2": r.max_acceleration_m_per_s2,
            "finger_mass_kg": r.finger_mass_kg,
            "u_loss_mm": loss_sample.map(|s| mm(s.u_m)),
            "v_loss_mm": loss_sample.map(|s| mm(s.v_m)),
            "equilibrium": {"x_mm": mm(r.equilibrium.x), "y_mm": mm(r.equilibrium.y),
                            "contacts": r.grasp_contacts},
            "samples": r.samples.len(),
            "sim_s": r.sim_s,
            "wall_s": r.wall_s,
            "recording": self.recording.as_ref().map(|p| p.display().to_string()),
            "rerun_recording": self.rerun_recording.as_ref().map(|p| p.display().to_string()),
        })
    }
}

impl AccelerateReport {
    /// The JSON object printed by `handrig accelerate --json`.
    pub fn to_json(&self) -> Value {
        let s = &self.scenario;
        json!({
            "scenario": s.name,
            "file": s.file,
            "contact_model": s.rig.contact_model,
            "loss_distance_mm": mm(s.accelerate.loss_distance_m),
            "phalanx_density_kg_per_m3": s.accelerate.phalanx_density_kg_per_m3
                .unwrap_or(s.rig.density_kg_per_m3),
            "runs": self.runs.iter().map(AccelerateResult::to_json).collect::<Vec<_>>(),
        })
    }

    /// The table printed by `handrig accelerate`.
    pub fn to_table(&self) -> String {
        let s = &self.scenario;
        let mut out = String::new();
        let _ = writeln!(
            out,
            "handrig accelerate (EURON holding test) — scenario `{}` ({}), {} contact, jerk {} m/s³, loss at {} mm or no contact",
            s.name,
            s.file,
            s.rig.contact_model,
            s.accelerate.jerk_m_per_s3,
            mm(s.accelerate.loss_distance_m)
        );
        let _ = writeln!(
            out,
            "{:>6} | {:>8} | {:>10} | {:>10} | {:>10} | {:>7} | {:>15} | wall s",
            "W (°)", "m (kg)", "a_loss", "m a_loss", "static F_h", "ratio", "end"
        );
        let opt =
            |x: Option<f64>, w: usize| x.map_or(format!("{:>w$}", "-"), |v| format!("{v:>w$.4}"));
        for r in &self.runs {
            let _ = writeln!(
                out,
                "{:>6} | {:>8.4} | {} | {} | {:>10.4} | {} | {:>15} | {:.2}",
                r.angle_deg,
                r.rig.object_mass_kg,
                opt(r.rig.a_loss_m_per_s2, 10),
                opt(r.f_equivalent_n(), 10),
                r.static_f_h_n,
                opt(r.ratio(), 7),
                r.rig.end.to_string(),
                r.rig.wall_s
            );
        }
        let _ = writeln!(
            out,
            "a_loss in m/s², forces in N; ratio = m a_loss / static F_h (d'Alembert: 1 for a slow ramp and light fingers)"
        );
        out
    }
}
