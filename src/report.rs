//! The static analysis of a scenario as one result (Table 3 and beyond), with its JSON form, the
//! human table and the per-curve CSV files.

use crate::scenario::Scenario;
use crate::statics::field::pinch_equilibrium;
use crate::statics::grasp::{find_grasp, radius_search, GraspOutcome, RadiusSearch};
use crate::statics::hold::{
    hold_summary, weakest_direction, HoldCurve, HoldOptions, HoldSummary, WeakestDirection,
};
use crate::statics::StaticModel;
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// What to compute besides the grasp.
#[derive(Clone, Debug)]
pub struct StaticRequest {
    /// Pull directions (degrees); the scenario's when `None`.
    pub directions_deg: Option<Vec<f64>>,
    /// Search the weakest direction over (0°, 180°).
    pub weakest: bool,
}

impl Default for StaticRequest {
    fn default() -> Self {
        StaticRequest {
            directions_deg: None,
            weakest: true,
        }
    }
}

/// Everything the static model says about a scenario.
#[derive(Clone, Debug)]
pub struct StaticAnalysis {
    pub scenario: Scenario,
    pub model: StaticModel,
    pub grasp: GraspOutcome,
    pub radii: RadiusSearch,
    /// `None` when the object has no stable grasp.
    pub hold: Option<HoldSummary>,
    pub directions_deg: Vec<f64>,
    pub weakest: Option<WeakestDirection>,
}

/// The hold options a scenario asks for.
pub fn hold_options(s: &Scenario) -> HoldOptions {
    HoldOptions {
        sample_step_m: s.analysis.sample_step_m,
        max_travel_m: s.pull.max_travel_m,
        ..HoldOptions::default()
    }
}

/// The weakest-direction grid of a scenario: (0°, 180°) exclusive in its step (1° by default).
pub fn weakest_grid_rad(s: &Scenario) -> Vec<f64> {
    let step = s.analysis.weakest_step_rad;
    let n = (std::f64::consts::PI / step).ceil() as usize;
    (1..n)
        .map(|k| k as f64 * step)
        .filter(|&w| w < std::f64::consts::PI)
        .collect()
}

/// Run the static model on a scenario: grasp, radius search, hold curves, weakest direction.
pub fn analyse(scenario: &Scenario, req: &StaticRequest) -> StaticAnalysis {
    let model = StaticModel::new(&scenario.hand, scenario.object_radius_m);
    let grasp = find_grasp(&model);
    let radii = radius_search(
        &scenario.hand,
        scenario.object_radius_m,
        scenario.analysis.radius_step_m,
    );
    let directions_deg = req
        .directions_deg
        .clone()
        .unwrap_or_else(|| scenario.pull.directions_deg.clone());
    let opts = hold_options(scenario);
    let (hold, weakest) = match &grasp {
        Ok(g) => {
            let rad: Vec<f64> = directions_deg.iter().map(|d| d.to_radians()).collect();
            let hold = hold_summary(&model, g, &rad, &opts);
            let weakest = if req.weakest {
                weakest_direction(
                    &model,
                    g,
                    &weakest_grid_rad(scenario),
                    1e-4_f64.to_radians(),
                    &opts,
                )
            } else {
                None
            };
            (Some(hold), weakest)
        }
        Err(_) => (None, None),
    };
    StaticAnalysis {
        scenario: scenario.clone(),
        model,
        grasp,
        radii,
        hold,
        directions_deg,
        weakest,
    }
}

fn mm(x: f64) -> f64 {
    x * 1e3
}

/// Round away the last bits of binary noise (e.g. 12.000000000000004 mm) in reported grid values.
fn tidy(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}

fn curve_json(c: &HoldCurve) -> Value {
    json!({
        "angle_deg": tidy(c.angle_rad.to_degrees()),
        "f_h_n": c.f_h_sampled_n,
        "f_h_refined_n": c.f_h_refined_n,
        "u_peak_mm": mm(c.u_peak_refined_m),
        "u_peak_sampled_mm": mm(c.u_peak_sampled_m),
        "u_end_mm": mm(c.u_end_m),
        "end": c.end.as_str(),
        "end_position_mm": {
            "x_mm": mm(c.points.last().map_or(0.0, |p| p.state.position.x)),
            "y_mm": mm(c.points.last().map_or(0.0, |p| p.state.position.y)),
        },
        "events": c.events.iter().map(|e| json!({
            "u_mm": mm(e.u_m),
            "force_n": e.force_n,
            "x_mm": mm(e.position.x),
            "y_mm": mm(e.position.y),
            "before": e.before,
            "after": e.after,
            "changes": e.changes,
        })).collect::<Vec<_>>(),
    })
}

impl StaticAnalysis {
    /// The JSON object printed by `handrig static --json`.
    pub fn to_json(&self) -> Value {
        let hand = &self.scenario.hand;
        let equilibrium = match &self.grasp {
            Ok(g) => json!({
                "x_mm": mm(g.state.position.x),
                "y_mm": mm(g.state.position.y),
                "contacts": g.state.contacts_label(),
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
            "span_mm": mm(hand.span_m()),
        });
        if let Err(e) = &self.grasp {
            grasp["no_grasp"] = json!(e.to_string());
        }
        if let Ok(g) = &self.grasp {
            // The unstable pinch grasp: the saddle of the work field (Fig. 7).
            grasp["pinch"] = match pinch_equilibrium(&self.model, g) {
                Some(p) => {
                    json!({"x_mm": mm(p.position.x), "y_mm": mm(p.position.y), "contacts": p.contacts_label()})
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
                    g.state.contacts_label(),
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
                    c.end.as_str()
                );
                for e in &c.events {
                    let _ = writeln!(
                        s,
                        "    u = {:7.3} mm  F = {:6.3} N  {} -> {}  ({})",
                        mm(e.u_m),
                        e.force_n,
                        e.before,
                        e.after,
                        e.changes.join(", ")
                    );
                }
            }
            if let Some(w) = &self.weakest {
                let _ = writeln!(
                    s,
                    "weakest direction   W = {:.2}°: F_h = {:.3} N, Q_hold = {:.3}",
                    w.angle_rad.to_degrees(),
                    w.f_h_refined_n,
                    w.q_hold
                );
            }
        }
        s
    }

    /// Write one CSV per curve into `dir`: u, F, X, Y, contacts, then θ and F of every phalanx.
    pub fn write_csv(&self, dir: &Path) -> std::io::Result<Vec<PathBuf>> {
        std::fs::create_dir_all(dir)?;
        let mut out = Vec::new();
        let Some(h) = &self.hold else {
            return Ok(out);
        };
        let n = self.scenario.hand.phalanges();
        for c in &h.curves {
            let path = dir.join(format!(
                "{}-w{}.csv",
                self.scenario.name,
                format_angle(c.angle_rad.to_degrees())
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
            s.push('\n');
            for p in &c.points {
                let kind = serde_json::to_value(p.kind)
                    .ok()
                    .and_then(|v| v.as_str().map(str::to_string))
                    .unwrap_or_default();
                let _ = write!(
                    s,
                    "{:.9},{:.9},{:.9},{:.9},{:.9},{:.9},{},{}",
                    mm(p.u_m),
                    mm(p.v_m),
                    p.force_n,
                    mm(p.state.position.x),
                    mm(p.state.position.y),
                    p.palm_reaction_n,
                    kind,
                    p.contacts_label()
                );
                for f in [&p.state.left, &p.state.right] {
                    for j in 0..n {
                        let _ = write!(s, ",{:.9}", f.theta[j].to_degrees());
                    }
                    for j in 0..n {
                        let _ = write!(s, ",{:.9}", f.force[j]);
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

/// An angle for file names: "90", "30", "22.5".
pub fn format_angle(deg: f64) -> String {
    if (deg - deg.round()).abs() < 1e-9 {
        format!("{:.0}", deg)
    } else {
        format!("{}", (deg * 1e6).round() / 1e6)
    }
}
