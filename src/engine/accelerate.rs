//! The EURON holding test of a scenario, the orchestrator beside
//! [`crate::pulltest`]: for each direction W the stages are **static reference** (the static
//! model's F_h in that direction, for d'Alembert's m a_loss = F_h), **recorders**, **rig**
//! ([`run_accelerate`]: the palm accelerated along −W until the object is lost), **finish** (the
//! recordings' metadata and publication).
//!
//! The recordings are `<name>-accel-w<deg>.mcap` and `.rrd`. The MCAP file has the pull's topics
//! in world coordinates (the palm's motion in `/rig/transforms`: world → palm, the phalanges in
//! the palm's frame) and `/rig/palm`; the `.rrd` draws the rig in the palm's frame, since the palm
//! travels hundreds of metres at a slow ramp.

use crate::model::{ContactModel, Scenario};
use crate::progress::{silent, SharedProgress};
use crate::pulltest::RerunOutput;
use crate::record::mcap::{McapRecorder, McapScene, PALM_MOTION};
use crate::record::{rerun_file, run_metadata, Format, Outcome, RecordError, Recorder, Recorders};
use crate::rig::{run_accelerate, AccelerateRun, AccelerateSetup, PullSetup, RigError};
use crate::rig::{RigSample, SampleSink};
use crate::statics::{find_grasp, hold_curve, Grasp, HoldCurve, HoldOptions, NoGrasp, StaticModel};
use serde_json::json;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// What to run.
#[derive(Clone, Debug)]
pub struct AccelerateRequest {
    /// Directions (degrees); the scenario's `[pull] directions_deg` when `None`.
    pub directions_deg: Option<Vec<f64>>,
    /// Override of the scenario's contact model.
    pub contact_model: Option<ContactModel>,
    /// Override of the scenario's jerk (m/s³).
    pub jerk_m_per_s3: Option<f64>,
    /// Where recordings go; `None` records nothing.
    pub out_dir: Option<PathBuf>,
    /// Overwrite existing recordings.
    pub force: bool,
    /// Set (by a signal handler) to stop: the current run ends, its recording is finished and
    /// marked incomplete.
    pub stop: Option<Arc<AtomicBool>>,
    /// Which recordings to write besides MCAP.
    pub rerun: RerunOutput,
    /// Where the runs report their progress.
    pub progress: SharedProgress,
}

impl Default for AccelerateRequest {
    /// The scenario's directions, contact model and jerk, recordings into `recordings/`, a Rerun
    /// file when the feature is on, no stop flag, silent.
    fn default() -> Self {
        AccelerateRequest {
            directions_deg: None,
            contact_model: None,
            jerk_m_per_s3: None,
            out_dir: Some(PathBuf::from("recordings")),
            force: false,
            stop: None,
            rerun: RerunOutput::default(),
            progress: silent(),
        }
    }
}

/// One direction's result.
#[derive(Clone, Debug)]
pub struct AccelerateResult {
    /// W (degrees).
    pub angle_deg: f64,
    /// The rig's run.
    pub rig: AccelerateRun,
    /// The static model's F_h in this direction, at its true peak (N).
    pub static_f_h_n: f64,
    /// The static model's F_h as the paper samples it, every 1 mm (N).
    pub static_f_h_sampled_n: f64,
    /// The MCAP recording, when written.
    pub recording: Option<PathBuf>,
    /// The Rerun recording, when written.
    pub rerun_recording: Option<PathBuf>,
}

impl AccelerateResult {
    /// m a_loss, the force equivalent to the acceleration at the loss (N), d'Alembert's F_h.
    pub fn f_equivalent_n(&self) -> Option<f64> {
        self.rig
            .a_loss_m_per_s2
            .map(|a| a * self.rig.object_mass_kg)
    }

    /// m a_loss / F_h(static): 1 for a quasi-static hold with massless fingers.
    pub fn ratio(&self) -> Option<f64> {
        self.f_equivalent_n().map(|f| f / self.static_f_h_n)
    }
}

/// A whole acceleration test.
#[derive(Clone, Debug)]
pub struct AccelerateReport {
    /// The scenario run (with the request's overrides applied).
    pub scenario: Scenario,
    /// The static model's grasp.
    pub grasp: Grasp,
    /// One result per direction.
    pub runs: Vec<AccelerateResult>,
}

/// Why an acceleration test failed.
#[derive(Debug, thiserror::Error)]
pub enum AccelerateError {
    /// No static reference.
    #[error("scenario `{scenario}`: the static model has no stable grasp of the object ({reason}), so there is no F_h to compare with")]
    NoStaticGrasp {
        /// The scenario's name.
        scenario: String,
        /// Why there is no grasp.
        reason: NoGrasp,
    },
    /// A jerk override that is not a positive number.
    #[error("scenario `{scenario}`: the jerk must be a finite number greater than zero, not {jerk_m_per_s3} m/s³")]
    BadJerk {
        /// The scenario's name.
        scenario: String,
        /// The jerk asked for (m/s³).
        jerk_m_per_s3: f64,
    },
    /// The rig failed; its recording so far is kept.
    #[error("{error}{}", recording.as_ref().map(|p| format!("; the recording so far is kept, marked incomplete: {}", p.display())).unwrap_or_default())]
    Rig {
        /// What went wrong.
        error: RigError,
        /// The MCAP recording so far, when one was written.
        recording: Option<PathBuf>,
    },
    /// The scenario is the one-finger set-up, whose carriage holds the object: the acceleration
    /// test needs the two fingers to hold it alone.
    #[error("scenario `{scenario}`: the acceleration test needs rig.setup = \"two_fingers\": in the one-finger set-up the carriage, not the hand, holds the object across W")]
    OneFinger {
        /// The scenario's name.
        scenario: String,
    },
    /// A recording could not be written.
    #[error(transparent)]
    Record(#[from] RecordError),
}

/// Run the acceleration test of `s` in every requested direction.
pub fn run_accelerate_test(
    s: &Scenario,
    req: &AccelerateRequest,
) -> Result<AccelerateReport, AccelerateError> {
    let mut scenario = s.clone();
    if let Some(m) = req.contact_model {
        scenario.rig.contact_model = m;
    }
    // Measured at the finer step: at the pull's coarse one the accelerated grasp blows up.
    scenario.rig.coarse_step_hand = false;
    if scenario.rig.one_finger() {
        return Err(AccelerateError::OneFinger {
            scenario: scenario.name.clone(),
        });
    }
    if let Some(j) = req.jerk_m_per_s3 {
        if !(j.is_finite() && j > 0.0) {
            return Err(AccelerateError::BadJerk {
                scenario: scenario.name.clone(),
                jerk_m_per_s3: j,
            });
        }
        scenario.accelerate.jerk_m_per_s3 = j;
    }
    let model = StaticModel::new(&scenario.hand, scenario.object_radius_m);
    let grasp = find_grasp(&model).map_err(|reason| AccelerateError::NoStaticGrasp {
        scenario: scenario.name.clone(),
        reason,
    })?;
    let dirs = req
        .directions_deg
        .clone()
        .unwrap_or_else(|| scenario.pull.directions_deg.clone());
    let test = Test {
        s: &scenario,
        req,
        model: &model,
        grasp: &grasp,
    };
    let runs = dirs
        .into_iter()
        .map(|d| test.direction(d))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(AccelerateReport {
        scenario,
        grasp,
        runs,
    })
}

/// One scenario's test, shared by its directions.
struct Test<'a> {
    s: &'a Scenario,
    req: &'a AccelerateRequest,
    model: &'a StaticModel,
    grasp: &'a Grasp,
}

impl Test<'_> {
    /// The file stem of direction `angle_deg`: `<name>-accel-w<deg>`.
    fn stem(&self, angle_deg: f64) -> String {
        format!(
            "{}-accel-w{}",
            self.s.name,
            crate::model::format_angle(angle_deg)
        )
    }

    /// The rig's settings for direction `angle_rad`.
    fn setup(&self, angle_rad: f64) -> AccelerateSetup<'_> {
        let s = self.s;
        let a = &s.accelerate;
        let hand = &s.hand;
        AccelerateSetup {
            grasp: PullSetup {
                stop: self.req.stop.as_deref(),
                progress: &*self.req.progress,
                ..PullSetup::new(&s.name, hand, s.object_radius_m, &s.pull, angle_rad)
            },
            jerk_m_per_s3: a.jerk_m_per_s3,
            loss_distance_m: a.loss_distance_m,
            max_acceleration_m_per_s2: a.max_acceleration_m_per_s2,
            object_mass_kg: s.object_mass_kg,
            phalanx_density_kg_per_m3: a.phalanx_density_kg_per_m3,
        }
    }

    /// One direction: static reference → recorders → rig → finish.
    fn direction(&self, angle_deg: f64) -> Result<AccelerateResult, AccelerateError> {
        let angle_rad = angle_deg.to_radians();
        let curve = hold_curve(self.model, self.grasp, angle_rad, &HoldOptions::default());
        let mut sinks = self.recorders(angle_deg)?;
        let io = |source| self.io_error(angle_deg, source);
        sinks
            .static_curve(&curve, self.s.pull.speed_m_per_s)
            .map_err(io)?;
        let metadata = self.metadata(angle_deg, &curve);
        let rig = match run_accelerate(&self.setup(angle_rad), &self.s.rig, &mut sinks) {
            Ok(r) => r,
            Err(error) => return Err(sinks.failed(metadata, error)),
        };
        sinks.after(&rig).map_err(io)?;
        let mut result = AccelerateResult {
            angle_deg,
            rig,
            static_f_h_n: curve.f_h_refined_n,
            static_f_h_sampled_n: curve.f_h_sampled_n,
            recording: None,
            rerun_recording: None,
        };
        let outcome = completed(metadata, &result);
        for p in sinks.finish(&outcome)? {
            match p.format {
                Format::Mcap => result.recording = Some(p.path),
                Format::Rerun => result.rerun_recording = Some(p.path),
            }
        }
        Ok(result)
    }

    fn io_error(&self, angle_deg: f64, source: std::io::Error) -> AccelerateError {
        AccelerateError::Record(RecordError::Io {
            path: PathBuf::from(self.stem(angle_deg)),
            source,
        })
    }

    /// The recorders the request asks for, started.
    fn recorders(&self, angle_deg: f64) -> Result<Sinks, AccelerateError> {
        let mut sinks = Sinks::default();
        let Some(dir) = &self.req.out_dir else {
            return Ok(sinks);
        };
        let stem = self.stem(angle_deg);
        let scene = McapScene::of(self.s, angle_deg.to_radians());
        let target = dir.join(format!("{stem}.mcap"));
        let mut mcap = McapRecorder::create(&target, self.req.force, &scene)?;
        mcap.add_json_channel(PALM_MOTION, "handrig.Palm", &palm_schema())?;
        sinks.mcap = Some(mcap);
        if let Some(spawn) = self.req.rerun.spawn() {
            let angle_rad = angle_deg.to_radians();
            sinks.rrd = rerun_file(dir, &stem, self.s, angle_rad, self.req.force, spawn)?;
        }
        Ok(sinks)
    }

    /// The scenario and settings every recording of direction `angle_deg` carries.
    fn metadata(&self, angle_deg: f64, curve: &HoldCurve) -> BTreeMap<String, String> {
        let s = self.s;
        let a = &s.accelerate;
        let mut m = run_metadata(s, angle_deg);
        let mut put = |k: &str, v: String| {
            m.insert(k.to_string(), v);
        };
        put("test", "accelerate".into());
        put("jerk_m_per_s3", format!("{}", a.jerk_m_per_s3));
        put("loss_distance_mm", format!("{}", a.loss_distance_m * 1e3));
        put("static_f_h_refined_n", format!("{}", curve.f_h_refined_n));
        put("static_end", curve.end.to_string());
        m
    }
}

/// The rig finished: the results go into the metadata.
fn completed(mut metadata: BTreeMap<String, String>, r: &AccelerateResult) -> Outcome {
    let rig = &r.rig;
    let opt = |x: Option<f64>| x.map_or("none".to_string(), |v| format!("{v}"));
    metadata.insert("end".into(), rig.end.to_string());
    metadata.insert("a_loss_m_per_s2".into(), opt(rig.a_loss_m_per_s2));
    metadata.insert("object_mass_kg".into(), format!("{}", rig.object_mass_kg));
    metadata.insert("finger_mass_kg".into(), format!("{}", rig.finger_mass_kg));
    metadata.insert("f_equivalent_n".into(), opt(r.f_equivalent_n()));
    Outcome {
        complete: true,
        status: format!(
            "{}: a_loss {} m/s², m a_loss {} N, static F_h {:.4} N",
            rig.end,
            opt(rig.a_loss_m_per_s2),
            opt(r.f_equivalent_n()),
            r.static_f_h_n
        ),
        metadata,
    }
}

/// The JSON schema of `/rig/palm`.
fn palm_schema() -> serde_json::Value {
    let num = json!({"type": "number"});
    let props = [
        "t_s",
        "x_mm",
        "y_mm",
        "speed_m_per_s",
        "acceleration_m_per_s2",
    ];
    let properties: serde_json::Map<String, serde_json::Value> = props
        .iter()
        .chain(&["f_equivalent_n"])
        .map(|k| (k.to_string(), num.clone()))
        .collect();
    let required: Vec<&str> = props.iter().chain(&["f_equivalent_n"]).copied().collect();
    json!({"$schema": "https://json-schema.org/draft/2020-12/schema", "title": "handrig.Palm",
           "type": "object", "properties": properties, "required": required})
}

#[derive(serde::Serialize)]
struct PalmMsg {
    t_s: f64,
    x_mm: f64,
    y_mm: f64,
    speed_m_per_s: f64,
    acceleration_m_per_s2: f64,
    f_equivalent_n: f64,
}

/// The recordings of one direction: the MCAP file takes the samples as they are (world
/// coordinates), the Rerun file in the palm's frame.
#[derive(Default)]
struct Sinks {
    mcap: Option<McapRecorder>,
    rrd: Option<Box<dyn Recorder>>,
}

impl SampleSink for Sinks {
    fn sample(&mut self, s: &RigSample) -> std::io::Result<()> {
        if let Some(m) = &mut self.mcap {
            m.sample(s)?;
        }
        if let Some(r) = &mut self.rrd {
            r.sample(&in_palm_frame(s))?;
        }
        Ok(())
    }
}

impl Sinks {
    fn static_curve(&mut self, curve: &HoldCurve, speed_m_per_s: f64) -> std::io::Result<()> {
        if let Some(m) = &mut self.mcap {
            m.static_curve(curve, speed_m_per_s)?;
        }
        if let Some(r) = &mut self.rrd {
            r.static_curve(curve, speed_m_per_s)?;
        }
        Ok(())
    }

    /// The palm's motion and the contact events, after the run.
    fn after(&mut self, rig: &AccelerateRun) -> std::io::Result<()> {
        let Some(m) = &mut self.mcap else {
            return Ok(());
        };
        for p in &rig.palm {
            let msg = PalmMsg {
                t_s: p.t_s,
                x_mm: p.position.x * 1e3,
                y_mm: p.position.y * 1e3,
                speed_m_per_s: p.speed_m_per_s,
                acceleration_m_per_s2: p.acceleration_m_per_s2,
                f_equivalent_n: p.acceleration_m_per_s2 * rig.object_mass_kg,
            };
            m.write_json(PALM_MOTION, p.t_s, &msg)?;
        }
        m.events(&rig.events)
    }

    fn into_recorders(self) -> Recorders {
        let mut all: Vec<Box<dyn Recorder>> = Vec::new();
        if let Some(m) = self.mcap {
            all.push(Box::new(m));
        }
        all.extend(self.rrd);
        Recorders(all)
    }

    fn finish(self, outcome: &Outcome) -> Result<Vec<crate::record::Published>, RecordError> {
        self.into_recorders().finish(outcome)
    }

    /// The rig failed: finish the recordings as incomplete, with the error.
    fn failed(self, mut metadata: BTreeMap<String, String>, error: RigError) -> AccelerateError {
        metadata.insert("error".into(), error.to_string());
        metadata.insert(
            "interrupted".into(),
            matches!(error, RigError::Interrupted { .. }).to_string(),
        );
        let outcome = Outcome {
            complete: false,
            status: error.to_string(),
            metadata,
        };
        match self.finish(&outcome) {
            Ok(published) => AccelerateError::Rig {
                error,
                recording: published
                    .into_iter()
                    .find(|p| p.format == Format::Mcap)
                    .map(|p| p.path),
            },
            Err(e) => AccelerateError::Record(e),
        }
    }
}

/// A sample seen from the palm: every position less the palm's.
fn in_palm_frame(s: &RigSample) -> RigSample {
    let mut out = s.clone();
    let o = s.palm;
    out.object -= o;
    out.carriage -= o;
    out.palm -= o;
    for p in out.phalanx_poses.iter_mut().flatten() {
        p.position -= o;
    }
    for c in out
        .contacts
        .iter_mut()
        .flatten()
        .filter(|c| c.force_n > 0.0)
    {
        c.point -= o;
    }
    out
}
