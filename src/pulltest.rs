//! A virtual EURON-style pull test of a scenario: for each direction, the rig's pull, the static
//! curve for the same direction, their comparison, and the recording.

use crate::curve::{compare, Comparison, Curve, Tolerances};
use crate::record::mcap::McapRecorder;
use crate::record::RecordError;
use crate::report::format_angle;
use crate::rig::pull::PullSetup;
use crate::rig::{run_pull, RigError, RigRun, SampleSink};
use crate::scenario::Scenario;
use crate::statics::grasp::{find_grasp, Grasp, NoGrasp};
use crate::statics::hold::{hold_curve, HoldCurve, HoldOptions};
use crate::statics::StaticModel;
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// What to run.
#[derive(Clone, Debug)]
pub struct PullRequest {
    /// Directions (degrees); the scenario's when `None`.
    pub directions_deg: Option<Vec<f64>>,
    /// Where recordings go; `None` records nothing.
    pub out_dir: Option<PathBuf>,
    /// Overwrite existing recordings.
    pub force: bool,
    pub tolerances: Tolerances,
    /// Set (by a signal handler) to stop: the current run ends, its recording is finished and
    /// marked incomplete.
    pub stop: Option<Arc<AtomicBool>>,
    /// Also write a Rerun recording (`.rrd`) beside the MCAP one (needs the `rerun` feature).
    pub rerun: bool,
    /// Also stream live to a spawned Rerun viewer.
    pub spawn: bool,
}

/// Every recorder of one run.
struct Recorders {
    mcap: Option<McapRecorder>,
    #[cfg(feature = "rerun")]
    rrd: Option<crate::record::rerun::RrdRecorder>,
}

impl SampleSink for Recorders {
    fn sample(&mut self, s: &crate::rig::RigSample) -> std::io::Result<()> {
        if let Some(m) = self.mcap.as_mut() {
            m.sample(s)?;
        }
        #[cfg(feature = "rerun")]
        if let Some(r) = self.rrd.as_mut() {
            r.sample(s)?;
        }
        Ok(())
    }
}

impl Recorders {
    /// Finish every recording; returns (MCAP path, RRD path).
    fn finish(
        self,
        meta: BTreeMap<String, String>,
        complete: bool,
        status: &str,
    ) -> Result<(Option<PathBuf>, Option<PathBuf>), RecordError> {
        let _ = status;
        let m = match self.mcap {
            Some(m) => Some(m.finish(meta, complete)?),
            None => None,
        };
        #[cfg(feature = "rerun")]
        let r = match self.rrd {
            Some(r) => Some(r.finish(complete, status)?),
            None => None,
        };
        #[cfg(not(feature = "rerun"))]
        let r = None;
        Ok((m, r))
    }
}

/// One direction's result.
#[derive(Clone, Debug)]
pub struct PullResult {
    pub angle_deg: f64,
    pub rig: RigRun,
    pub static_curve: HoldCurve,
    pub comparison: Comparison,
    /// Distance between the rig's settled grasp and the static equilibrium (m).
    pub equilibrium_deviation_m: f64,
    pub recording: Option<PathBuf>,
    /// The Rerun recording, when written.
    pub rerun_recording: Option<PathBuf>,
}

/// A whole pull test.
#[derive(Clone, Debug)]
pub struct PullReport {
    pub scenario: Scenario,
    pub grasp: Grasp,
    pub runs: Vec<PullResult>,
}

/// Why a pull test failed.
#[derive(Debug, thiserror::Error)]
pub enum PullError {
    #[error("scenario `{scenario}`: the static model has no stable grasp of the object ({reason}), so there is no curve to compare with")]
    NoStaticGrasp { scenario: String, reason: NoGrasp },
    #[error("{error}{}", recording.as_ref().map(|p| format!("; the recording so far is kept, marked incomplete: {}", p.display())).unwrap_or_default())]
    Rig {
        error: RigError,
        recording: Option<PathBuf>,
    },
    #[error(transparent)]
    Record(#[from] RecordError),
}

/// The static curve used for comparison: sampled every 0.25 mm so that linear interpolation
/// between its points (which include every contact event exactly) is accurate to ~1e-4 N.
pub fn comparison_curve(
    model: &StaticModel,
    grasp: &Grasp,
    s: &Scenario,
    angle_rad: f64,
) -> HoldCurve {
    let opts = HoldOptions {
        sample_step_m: 2.5e-4,
        max_travel_m: s.pull.max_travel_m,
        ..HoldOptions::default()
    };
    hold_curve(model, grasp, angle_rad, &opts)
}

fn metadata(s: &Scenario, angle_deg: f64) -> BTreeMap<String, String> {
    let r = &s.rig;
    let mut m = BTreeMap::new();
    m.insert("scenario".into(), s.name.clone());
    m.insert("scenario_file".into(), s.file.clone());
    m.insert("scenario_text".into(), s.text.clone());
    m.insert("direction_deg".into(), format!("{angle_deg}"));
    m.insert("contact_model".into(), r.contact_model.as_str().into());
    m.insert("time_step_s".into(), format!("{}", r.time_step()));
    m.insert("substeps".into(), format!("{}", r.substeps));
    m.insert("pgs_iterations".into(), format!("{}", r.pgs()));
    m.insert("sample_rate_hz".into(), format!("{}", r.sample_rate_hz));
    m.insert(
        "speed_mm_per_s".into(),
        format!("{}", s.pull.speed_m_per_s * 1e3),
    );
    m
}

/// Run the pull test of `s` in every requested direction.
pub fn run_pull_test(s: &Scenario, req: &PullRequest) -> Result<PullReport, PullError> {
    let model = StaticModel::new(&s.hand, s.object_radius_m);
    let grasp = find_grasp(&model).map_err(|reason| PullError::NoStaticGrasp {
        scenario: s.name.clone(),
        reason,
    })?;
    let dirs = req
        .directions_deg
        .clone()
        .unwrap_or_else(|| s.pull.directions_deg.clone());
    let mut runs = Vec::new();
    for angle_deg in dirs {
        let angle_rad = angle_deg.to_radians();
        let static_curve = comparison_curve(&model, &grasp, s, angle_rad);
        let setup = PullSetup::for_scenario(s, angle_rad, req.stop.as_deref());
        let mut recorders = Recorders {
            mcap: None,
            #[cfg(feature = "rerun")]
            rrd: None,
        };
        if let Some(dir) = &req.out_dir {
            let stem = format!("{}-w{}", s.name, format_angle(angle_deg));
            let target = dir.join(format!("{stem}.mcap"));
            let mut r = McapRecorder::create(&target, req.force)?;
            r.static_curve(&static_curve, s.pull.speed_m_per_s)
                .map_err(|source| RecordError::Io {
                    path: target.clone(),
                    source,
                })?;
            recorders.mcap = Some(r);
            #[cfg(feature = "rerun")]
            if req.rerun || req.spawn {
                let mut r = crate::record::rerun::RrdRecorder::create(
                    &dir.join(format!("{stem}.rrd")),
                    req.force,
                    req.spawn,
                    &stem,
                    &s.hand,
                    s.object_radius_m,
                    angle_rad,
                )?;
                r.static_curve(&static_curve);
                recorders.rrd = Some(r);
            }
        }
        let result = run_pull(&setup, &s.rig, &mut recorders);
        let mut meta = metadata(s, angle_deg);
        meta.insert("static_end".into(), static_curve.end.as_str().into());
        let rig = match result {
            Ok(r) => r,
            Err(error) => {
                meta.insert("error".into(), error.to_string());
                meta.insert(
                    "interrupted".into(),
                    matches!(error, RigError::Interrupted { .. }).to_string(),
                );
                let (recording, _) = recorders.finish(meta, false, &error.to_string())?;
                return Err(PullError::Rig { error, recording });
            }
        };
        meta.insert("rig_end".into(), rig.end_reason().into());
        let comparison = compare(
            &Curve::from_static(&static_curve),
            &Curve::from_rig(&rig),
            &req.tolerances,
        );
        if let Some(m) = recorders.mcap.as_mut() {
            m.events(&rig.events).map_err(|source| RecordError::Io {
                path: PathBuf::from(&s.name),
                source,
            })?;
        }
        meta.insert("rig_f_h_n".into(), format!("{}", rig.f_h_n));
        meta.insert(
            "static_f_h_refined_n".into(),
            format!("{}", static_curve.f_h_refined_n),
        );
        meta.insert("curves_agree".into(), comparison.pass.to_string());
        let status = format!(
            "rig F_h {:.4} N, static {:.4} N, curves agree: {}",
            rig.f_h_n, static_curve.f_h_refined_n, comparison.pass
        );
        let (recording, rerun_recording) = recorders.finish(meta, true, &status)?;
        runs.push(PullResult {
            angle_deg,
            equilibrium_deviation_m: (rig.equilibrium - grasp.state.position).norm(),
            rig,
            static_curve,
            comparison,
            recording,
            rerun_recording,
        });
    }
    Ok(PullReport {
        scenario: s.clone(),
        grasp,
        runs,
    })
}

fn mm(x: f64) -> f64 {
    x * 1e3
}

impl PullReport {
    /// Whether every run's curve agrees with the static model within the tolerances.
    pub fn all_agree(&self) -> bool {
        self.runs.iter().all(|r| r.comparison.pass)
    }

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
                        "u_snap_mm": r.rig.u_snap_m.map(mm),
                        "end": r.rig.end_reason(),
                        "contact_model": self.scenario.rig.contact_model.as_str(),
                        "kinks": c.test.kinks,
                        "zero_crossings_mm": c.test.zero_crossings_mm,
                    },
                    "static": {
                        "equilibrium": {"x_mm": mm(self.grasp.state.position.x), "y_mm": mm(self.grasp.state.position.y)},
                        "f_h_refined_n": r.static_curve.f_h_refined_n,
                        "f_h_n": r.static_curve.f_h_sampled_n,
                        "u_peak_mm": mm(r.static_curve.u_peak_refined_m),
                        "u_end_mm": mm(r.static_curve.u_end_m),
                        "end": r.static_curve.end.as_str(),
                        "kinks": c.reference.kinks,
                        "zero_crossings_mm": c.reference.zero_crossings_mm,
                    },
                    "deviation": {
                        "f_h_rel": c.peak_rel,
                        "rms_rel": c.rms_rel,
                        "equilibrium_mm": mm(r.equilibrium_deviation_m),
                        "curves_agree": c.pass,
                        "checks": c.checks,
                    },
                    "recording": r.recording.as_ref().map(|p| p.display().to_string()),
                    "rerun_recording": r.rerun_recording.as_ref().map(|p| p.display().to_string()),
                    "timing": {
                        "wall_s": r.rig.wall_s,
                        "sim_s": r.rig.sim_s,
                        "steps": r.rig.steps,
                        "time_step_ms": self.scenario.rig.time_step() * 1e3,
                        "substeps": self.scenario.rig.substeps,
                        "real_time_factor": r.rig.sim_s / r.rig.wall_s.max(1e-12),
                    },
                })
            })
            .collect();
        json!({"scenario": self.scenario.name, "file": self.scenario.file, "runs": runs})
    }

    /// Side-by-side table of rig and static model, for humans.
    pub fn to_table(&self) -> String {
        let mut s = String::new();
        let spec = &self.scenario.rig;
        let _ = writeln!(
            s,
            "handrig pull test — scenario `{}` ({}), {} contact, dt = {} ms x {} substeps, DAQ {} Hz",
            self.scenario.name,
            self.scenario.file,
            spec.contact_model.as_str(),
            spec.time_step() * 1e3,
            spec.substeps,
            spec.sample_rate_hz
        );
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
                if c.pass { "yes" } else { "NO" },
                r.rig.wall_s
            );
        }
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
}
