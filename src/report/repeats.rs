//! The repeated measurement of the one-finger set-up (`handrig pull --repeats N --seed S`): F_h
//! per repeat and their spread, as a table and JSON.

use super::mm;
use crate::pulltest::{Repeats, Spread};
use serde_json::{json, Value};
use std::fmt::Write as _;

impl Repeats {
    /// The `repeats` object of `handrig pull --repeats N --json`; `static_f_h_n` is the
    /// reference's refined F_h (the static model's per-finger share).
    pub fn to_json(&self, static_f_h_n: f64) -> Value {
        let runs: Vec<Value> = self
            .runs
            .iter()
            .map(|r| {
                let p = &r.perturbation;
                json!({
                    "repeat": p.index,
                    "start_offset_mm": mm(p.start_offset_m),
                    "tension_factor": p.tension_factor,
                    "noise_sd_n": p.noise.sd_n,
                    "f_h_n": r.f_h_n,
                    "f_h_raw_n": r.f_h_raw_n,
                    "f_h_rel_static": r.f_h_n / static_f_h_n - 1.0,
                    "u_peak_mm": mm(r.result.rig.u_peak_m),
                    "u_release_mm": r.result.rig.u_release_m.map(mm),
                    "equilibrium_y_mm": mm(r.result.rig.equilibrium.y),
                    "recording": r.result.recording.as_ref().map(|p| p.display().to_string()),
                    "rerun_recording": r.result.rerun_recording.as_ref().map(|p| p.display().to_string()),
                })
            })
            .collect();
        json!({
            "angle_deg": self.angle_deg,
            "seed": self.seed,
            "static_f_h_n": static_f_h_n,
            "runs": runs,
            "f_h_n": self.f_h,
            "f_h_raw_n": self.f_h_raw,
        })
    }

    /// F_h per repeat and the spread, for humans.
    pub fn to_table(&self, static_f_h_n: f64) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "repeats at W = {:.1}° (seed {}): start offset, cable tension and load-cell noise perturbed; static F_h {:.4} N",
            self.angle_deg, self.seed, static_f_h_n
        );
        let _ = writeln!(
            s,
            "{:>6} | {:>13} | {:>8} | {:>9} {:>9} | {:>8}",
            "repeat", "start dY (mm)", "F_a x", "F_h (N)", "raw F_h", "vs stat"
        );
        for r in &self.runs {
            let p = &r.perturbation;
            let _ = writeln!(
                s,
                "{:>6} | {:>13.3} | {:>8.4} | {:>9.4} {:>9.4} | {:>+7.2}%",
                p.index,
                mm(p.start_offset_m),
                p.tension_factor,
                r.f_h_n,
                r.f_h_raw_n,
                100.0 * (r.f_h_n / static_f_h_n - 1.0)
            );
        }
        let line = |name: &str, x: &Spread| {
            format!(
                "{name}: mean {:.4} N, std {:.4} N, min {:.4} N, max {:.4} N\n",
                x.mean, x.std, x.min, x.max
            )
        };
        s.push_str(&line("F_h (averaged over 1 mm)", &self.f_h));
        s.push_str(&line("F_h (raw samples)", &self.f_h_raw));
        for r in &self.runs {
            if let Some(p) = &r.result.recording {
                let _ = writeln!(s, "recording: {}", p.display());
            }
        }
        s
    }
}
