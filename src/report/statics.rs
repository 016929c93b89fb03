//! The static analysis of a scenario for people and programs: the Table 3 table, the JSON object of
//! `handrig static --json`, and one CSV file per curve.

use super::mm;
use crate::math::tidy;
use crate::statics::{HoldCurve, HoldPoint, PointKind, StaticAnalysis};
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn curve_json(c: &HoldCurve) -> Value {
    json!({
        "angle_deg": tidy(c.angle_rad.to_degrees()),
        "f_h_n": c.f_h_sampled_n,
        "f_h_refined_n": c.f_h_refined_n,
        "u_peak_mm": mm(c.u_peak_refined_m),
        "u_peak_sampled_mm": mm(c.u_peak_sampled_m),
        "u_end_mm": mm(c.u_end_m),
        "end": c.end,
        "end_position_mm": {
            "x_mm": mm(c.points.last().map_or(0.0, |p| p.state.position.x)),
            "y_mm": mm(c.points.last().map_or(0.0, |p| p.state.position.y)),
        },
        "events": c.events,
        "samples": c.points.iter().filter(|p| p.kind != PointKind::Event).map(point_json).collect::<Vec<_>>(),
    })
}

/// One point of a curve with the fingers' own state: `[left, right]` cable tension (N), spring
/// torques and stop reactions per joint (N·mm, flexion positive).
fn point_json(p: &HoldPoint) -> Value {
    let n = p.state.right.n;
    let per_joint = |f: &dyn Fn(&crate::statics::FingerConfig) -> &[f64]| -> Value {
        json!([&f(&p.state.left)[..n], &f(&p.state.right)[..n]]
            .iter()
            .map(|v| v.iter().map(|t| t * 1e3).collect::<Vec<_>>())
            .collect::<Vec<_>>())
    };
    json!({
        "u_mm": mm(p.u_m),
        "force_n": p.force_n,
        "kind": p.kind,
        "contacts": p.contacts(),
        "tension_n": [p.state.left.tension_n, p.state.right.tension_n],
        "spring_torque_nmm": per_joint(&|f| &f.spring_torque),
        "stop_torque_nmm": per_joint(&|f| &f.stop_torque),
    })
}

impl StaticAnalysis {
    /// `ok` when the reference object is grasped, `reference_not_grasped` when it is not but
    /// other radii are, `no_grasp` when no radius of the grid is.
    pub fn status(&self) -> &'static str {
        match (self.grasp.is_ok(), self.radii.any_graspable()) {
            (true, _) => "ok",
            (false, true) => "reference_not_grasped",
            (false, false) => "no_grasp",
        }
    }

    /// The JSON object printed by `handrig static --json`.
    pub fn to_json(&self) -> Value {
        let hand = &self.scenario.hand;
        let equilibrium = match &self.grasp {
            Ok(g) => json!({
                "x_mm": mm(g.state.position.x),
                "y_mm": mm(g.state.position.y),
                "contacts": g.state.contacts(),
                "on_palm": g.on_palm,
                "palm_reaction_n": g.palm_reaction_n,
                "stiffness_n_per_mm": [
                    [g.stiffness[(0, 0)] * 1e-3, g.stiffness[(0, 1)] * 1e-3],
                    [g.stiffness[(1, 0)] * 1e-3, g.stiffness[(1, 1)] * 1e-3],
                ],
            }),
            Err(_) => Value::Null,
        };
        let mut grasp = json!({
            "radius_mm": mm(self.scenario.object_radius_m),
            "equilibrium": equilibrium,
            "r_min_mm": self.radii.r_min_m.map(|r| tidy(mm(r))),
            "r_max_mm": self.radii.r_max_m.map(|r| tidy(mm(r))),
            "q_grasp": self.radii.q_grasp,
            "intervals_mm": super::intervals_mm(&self.radii),
            "span_mm": mm(hand.span_m()),
            "status": self.status(),
        });
        if let Err(e) = &self.grasp {
            grasp["no_grasp"] = json!(e.to_string());
        }
        if self.grasp.is_ok() {
            // The unstable pinch grasp: the saddle of the work field (Fig. 7).
            grasp["pinch"] = match &self.pinch {
                Some(p) => {
                    json!({"x_mm": mm(p.position.x), "y_mm": mm(p.position.y), "contacts": p.contacts()})
                }
                None => Value::Null,
            };
        }
        let hold = match &self.hold {
            Some(h) => {
                let mut v = json!({
                    "directions": h.curves.iter().map(curve_json).collect::<Vec<_>>(),
                    "q_hold": h.q_hold,
                    "q_hold_refined": h.q_hold_refined,
                    "force_scale_n": hand.force_scale_n(),
                });
                if let Some(w) = &self.weakest {
                    v["weakest"] = json!({
                        "angle_deg": tidy(w.angle_rad.to_degrees()),
                        "f_h_refined_n": w.f_h_refined_n,
                        "q_hold": w.q_hold,
                        "grid": w.grid.iter().map(|(a, f)| json!([tidy(a.to_degrees()), f])).collect::<Vec<_>>(),
                        "grid_bound_n": w.grid_bound_n,
                        "infimum_f_h_n": w.infimum_n,
                        "infimum_angle_deg": tidy(w.infimum_angle_rad.to_degrees()),
                        "q_hold_infimum": w.q_hold_infimum,
                        "at_boundary": w.at_boundary,
                        "limit": w.boundary.as_ref().map(limit_json),
                    });
                }
                v
            }
            None => Value::Null,
        };
        json!({
            "scenario": self.scenario.name,
            "file": self.scenario.file,
            "grasp": grasp,
            "hold": hold,
        })
    }

    /// A table like the paper's Table 3, for humans.
    pub fn to_table(&self) -> String {
        let mut s = String::new();
        let hand = &self.scenario.hand;
        let _ = writeln!(
            s,
            "handrig static model — scenario `{}` ({}), N = {} phalanges, r_obj = {:.1} mm",
            self.scenario.name,
            self.scenario.file,
            hand.phalanges(),
            mm(self.scenario.object_radius_m)
        );
        match &self.grasp {
            Ok(g) => {
                let _ = writeln!(
                    s,
                    "stable grasp        X = {:.2} mm, Y = {:.2} mm, contacts {}{}",
                    mm(g.state.position.x),
                    mm(g.state.position.y),
                    g.state.contacts(),
                    if g.on_palm { " + palm" } else { "" }
                );
            }
            Err(e) => {
                let _ = writeln!(s, "stable grasp        none: {e}");
            }
        }
        let opt = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{:.0}", mm(v)));
        let _ = writeln!(s, "Q_grasp (%)         {:.0}", 100.0 * self.radii.q_grasp);
        let _ = writeln!(s, "min r_obj (mm)      {}", opt(self.radii.r_min_m));
        let _ = writeln!(s, "max r_obj (mm)      {}", opt(self.radii.r_max_m));
        if self.radii.intervals_m.len() > 1 {
            let runs: Vec<String> = self
                .radii
                .intervals_m
                .iter()
                .map(|(a, b)| format!("{:.0}-{:.0}", mm(*a), mm(*b)))
                .collect();
            let _ = writeln!(s, "graspable r (mm)    {} (holes between)", runs.join(", "));
        }
        if self.status() == "reference_not_grasped" {
            let _ = writeln!(
                s,
                "reference radius    not graspable: Q_grasp from the other radii, no hold curves"
            );
        }
        if let Some(h) = &self.hold {
            let _ = writeln!(
                s,
                "Q_hold (-)          {:.2}   (refined peaks: {:.3})",
                h.q_hold, h.q_hold_refined
            );
            for c in &h.curves {
                let _ = writeln!(
                    s,
                    "F_h ({:5.1}°) (N)    {:.2}   (refined {:.3} N at u = {:.2} mm; curve ends at u = {:.2} mm: {})",
                    c.angle_rad.to_degrees(),
                    c.f_h_sampled_n,
                    c.f_h_refined_n,
                    mm(c.u_peak_refined_m),
                    mm(c.u_end_m),
                    c.end
                );
                for e in &c.events {
                    let _ = writeln!(
                        s,
                        "    u = {:7.3} mm  F = {:6.3} N  {} -> {}  ({})",
                        mm(e.u_m),
                        e.force_n,
                        e.before,
                        e.after,
                        e.changes_text()
                    );
                }
            }
            s.push_str(&self.weakest_lines());
        }
        s
    }

    /// The weakest direction on the grid, and the infimum when it is a limit at the boundary.
    fn weakest_lines(&self) -> String {
        let mut s = String::new();
        if let Some(w) = &self.weakest {
            let _ = writeln!(
                s,
                "weakest direction   W = {:.2}°: F_h = {:.3} N, Q_hold = {:.3}",
                w.angle_rad.to_degrees(),
                w.f_h_refined_n,
                w.q_hold
            );
            if let Some(b) = w.boundary.as_ref().filter(|_| w.at_boundary) {
                let _ = writeln!(
                s,
                "infimum             W → {:.0}°: F_h = {:.4} N, Q_hold = {:.3} (pulled along the palm; F_h falls monotonically towards it, peak at {})",
                b.angle_rad.to_degrees(),
                b.f_h_refined_n,
                w.q_hold_infimum,
                b.peak_contacts
            );
            } else if w.infimum_n < w.f_h_refined_n {
                let _ = writeln!(
                    s,
                    "infimum             W = {:.3}°: F_h = {:.4} N, Q_hold = {:.3} (on the approach to the palm: F_h(W) is not unimodal there)",
                    w.infimum_angle_rad.to_degrees(),
                    w.infimum_n,
                    w.q_hold_infimum
                );
            }
        }
        s
    }

    /// Write one CSV per curve into `dir`: u, F, X, Y, contacts, then θ and F of every phalanx,
    /// then each finger's cable tension, spring torques and stop reactions (N·mm).
    pub fn write_csv(&self, dir: &Path) -> std::io::Result<Vec<PathBuf>> {
        std::fs::create_dir_all(dir)?;
        let mut out = Vec::new();
        let Some(h) = &self.hold else {
            return Ok(out);
        };
        let n = self.scenario.hand.phalanges();
        for c in &h.curves {
            let path = dir.join(format!(
                "{}.csv",
                self.scenario.curve_stem(c.angle_rad.to_degrees())
            ));
            let mut s = String::from("u_mm,v_mm,force_n,x_mm,y_mm,palm_n,kind,contacts");
            for side in ["l", "r"] {
                for j in 1..=n {
                    let _ = write!(s, ",theta_{side}{j}_deg");
                }
                for j in 1..=n {
                    let _ = write!(s, ",f_{side}{j}_n");
                }
            }
            for side in ["l", "r"] {
                let _ = write!(s, ",tension_{side}_n");
                for j in 1..=n {
                    let _ = write!(s, ",spring_{side}{j}_nmm");
                }
                for j in 1..=n {
                    let _ = write!(s, ",stop_{side}{j}_nmm");
                }
            }
            s.push('\n');
            for p in &c.points {
                let _ = write!(
                    s,
                    "{:.9},{:.9},{:.9},{:.9},{:.9},{:.9},{},{}",
                    mm(p.u_m),
                    mm(p.v_m),
                    p.force_n,
                    mm(p.state.position.x),
                    mm(p.state.position.y),
                    p.palm_reaction_n,
                    p.kind,
                    csv_field(&p.contacts().to_string())
                );
                for f in [&p.state.left, &p.state.right] {
                    for j in 0..n {
                        let _ = write!(s, ",{:.9}", f.theta[j].to_degrees());
                    }
                    for j in 0..n {
                        let _ = write!(s, ",{:.9}", f.force[j]);
                    }
                }
                for f in [&p.state.left, &p.state.right] {
                    let _ = write!(s, ",{:.9}", f.tension_n);
                    for j in 0..n {
                        let _ = write!(s, ",{:.9}", f.spring_torque[j] * 1e3);
                    }
                    for j in 0..n {
                        let _ = write!(s, ",{:.9}", f.stop_torque[j] * 1e3);
                    }
                }
                s.push('\n');
            }
            std::fs::write(&path, s)?;
            out.push(path);
        }
        Ok(out)
    }
}

/// A CSV field, quoted when it holds a comma or a quote (contact labels of ten or more
/// phalanges).
fn csv_field(text: &str) -> String {
    if text.contains([',', '"']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// The limit of F_h at a boundary of (0°, 180°): its value, the approach to it, and the
/// configuration where the boundary curve peaks.
fn limit_json(b: &crate::statics::BoundaryLimit) -> Value {
    json!({
        "angle_deg": tidy(b.angle_rad.to_degrees()),
        "f_h_refined_n": b.f_h_refined_n,
        "approach": b.approach.iter().map(|(a, f)| json!([a.to_degrees(), f])).collect::<Vec<_>>(),
        "monotone": b.monotone,
        "peak": {"contacts": b.peak_contacts, "x_mm": mm(b.peak_position_m.x), "y_mm": mm(b.peak_position_m.y)},
    })
}
