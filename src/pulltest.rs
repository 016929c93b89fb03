//! A virtual EURON-style pull test of a scenario, the orchestrator of the rig's side: for each
//! direction the stages are **static curve** (the comparison's reference), **recorders**,
//! **rig pull**, **comparison**, **finish** (the recordings' metadata and publication).

use crate::curve::{compare, Comparison, Curve, Tolerances};
use crate::math::peak;
use crate::model::Hand;
use crate::model::{ContactModel, Scenario};
use crate::progress::{silent, SharedProgress};
use crate::record::mcap::{McapRecorder, McapScene};
use crate::record::{
    read_curve, rerun_file, run_metadata, CurveError, Format, NamedComparison, Outcome,
    PairOutcome, Published, RecordError, Recorders, QUASI_STATIC_END_KEY,
};
use crate::rig::{run_pull, Perturbation, PullSetup, RigError, RigRun};
use crate::statics::{find_grasp, hold_curve, Grasp, HoldCurve, HoldOptions, NoGrasp, StaticModel};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// The static curve is sampled this finely for the comparison (m), so that linear
/// interpolation between its points (which include every contact event exactly) is accurate to
/// ~1e-4 N.
pub const COMPARISON_SAMPLE_STEP_M: f64 = 2.5e-4;

/// What to run.
#[derive(Clone, Debug)]
pub struct PullRequest {
    /// Directions (degrees); the scenario's when `None`.
    pub directions_deg: Option<Vec<f64>>,
    /// Override of the scenario's contact model.
    pub contact_model: Option<ContactModel>,
    /// Where recordings go; `None` records nothing.
    pub out_dir: Option<PathBuf>,
    /// Overwrite existing recordings.
    pub force: bool,
    /// The curve comparison's tolerances, rig against static model.
    pub tolerances: Tolerances,
    /// A folder of earlier recordings: each new rig curve is compared with the recording of the
    /// same scenario and direction there.
    pub baseline: Option<PathBuf>,
    /// Tolerances of the rig against its baseline ([`Tolerances::rig_against_rig`] by default).
    pub baseline_tolerances: Tolerances,
    /// Set (by a signal handler) to stop: the current run ends, its recording is finished and
    /// marked incomplete.
    pub stop: Option<Arc<AtomicBool>>,
    /// Which recordings to write besides MCAP.
    pub rerun: RerunOutput,
    /// Where the pulls report their travel.
    pub progress: SharedProgress,
}

/// The Rerun recording of each pull (needs the `rerun` feature).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum RerunOutput {
    /// No `.rrd`.
    None,
    /// An `.rrd` beside the MCAP file (the default when the feature is on).
    #[default]
    File,
    /// The file, and a live stream to a spawned viewer.
    FileAndViewer,
}

impl RerunOutput {
    /// Whether a Rerun file is asked for, and then whether it is also streamed to a viewer.
    pub fn spawn(self) -> Option<bool> {
        match self {
            RerunOutput::None => None,
            RerunOutput::File => Some(false),
            RerunOutput::FileAndViewer => Some(true),
        }
    }
}

impl PullRequest {
    /// The defaults with nothing recorded: no MCAP, no Rerun file (campaigns, tests).
    pub fn unrecorded() -> PullRequest {
        PullRequest {
            out_dir: None,
            rerun: RerunOutput::None,
            ..PullRequest::default()
        }
    }
}

impl Default for PullRequest {
    /// The scenario's directions and contact model, recordings into `recordings/`, default
    /// tolerances, a Rerun file when the feature is on, no stop flag, silent.
    fn default() -> Self {
        PullRequest {
            directions_deg: None,
            contact_model: None,
            out_dir: Some(PathBuf::from("recordings")),
            force: false,
            tolerances: Tolerances::default(),
            baseline: None,
            baseline_tolerances: Tolerances::rig_against_rig(),
            stop: None,
            rerun: if cfg!(feature = "rerun") {
                RerunOutput::File
            } else {
                RerunOutput::None
            },
            progress: silent(),
        }
    }
}

/// One direction's result.
#[derive(Clone, Debug)]
pub struct PullResult {
    /// W (degrees).
    pub angle_deg: f64,
    /// The rig's run.
    pub rig: RigRun,
    /// The static model's curve for the same direction.
    pub static_curve: HoldCurve,
    /// The rig's curve against the static one.
    pub comparison: Comparison,
    /// Whether the static model is the rig's reference: the object's contacts have no friction
    /// ([`RigSpec::static_model_is_reference`](crate::model::RigSpec::static_model_is_reference)).
    /// With friction the frictionless static curve is shown beside the rig's, not enforced.
    pub static_is_reference: bool,
    /// Distance between the rig's settled grasp and the static equilibrium (m).
    pub equilibrium_deviation_m: f64,
    /// The MCAP recording, when written.
    pub recording: Option<PathBuf>,
    /// The Rerun recording, when written.
    pub rerun_recording: Option<PathBuf>,
    /// The rig curve against its baseline recording, when asked for.
    pub baseline: Option<NamedComparison>,
}

impl PullResult {
    /// The rig agrees with the static model where that is its reference, and with its baseline
    /// when there is one.
    pub fn agrees(&self) -> bool {
        (self.comparison.pass || !self.static_is_reference)
            && self.baseline.as_ref().is_none_or(|b| b.pass())
    }
}

/// A whole pull test.
#[derive(Clone, Debug)]
pub struct PullReport {
    /// The scenario run (with the request's contact model).
    pub scenario: Scenario,
    /// The static model's grasp.
    pub grasp: Grasp,
    /// One result per direction.
    pub runs: Vec<PullResult>,
}

/// Why a pull test failed.
#[derive(Debug, thiserror::Error)]
pub enum PullError {
    /// No static reference to compare with.
    #[error("scenario `{scenario}`: the static model has no stable grasp of the object ({reason}), so there is no curve to compare with")]
    NoStaticGrasp {
        /// The scenario's name.
        scenario: String,
        /// Why there is no grasp.
        reason: NoGrasp,
    },
    /// The rig failed; its recording so far is kept.
    #[error("{error}{}", recording.as_ref().map(|p| format!("; the recording so far is kept, marked incomplete: {}", p.display())).unwrap_or_default())]
    Rig {
        /// What went wrong.
        error: RigError,
        /// The MCAP recording so far, when one was written.
        recording: Option<PathBuf>,
    },
    /// A recording could not be written.
    #[error(transparent)]
    Record(#[from] RecordError),
    /// A baseline recording could not be read.
    #[error("baseline: {0}")]
    Baseline(#[from] CurveError),
    /// Repeats were asked for a scenario that is not the one-finger set-up.
    #[error("scenario `{scenario}`: repeats are the paper's repeated measurement on its one-finger set-up; set rig.setup = \"one_finger\"")]
    RepeatsNeedOneFinger {
        /// The scenario's name.
        scenario: String,
    },
    /// The one-finger set-up was asked for a direction off the symmetry line.
    #[error("scenario `{scenario}`: direction {angle_deg}°: the one-finger set-up (rig.setup = \"one_finger\") pulls only along the symmetry line, W = 90°")]
    OneFingerDirection {
        /// The scenario's name.
        scenario: String,
        /// The direction asked for (degrees).
        angle_deg: f64,
    },
}

/// The pull test of one scenario: the static model and grasp it compares with, and the request.
pub struct PullTest<'a> {
    scenario: Scenario,
    request: &'a PullRequest,
    model: StaticModel,
    grasp: Grasp,
}

impl<'a> PullTest<'a> {
    /// The test of `s` as `request` asks (its contact model applied); fails without a static grasp.
    pub fn new(s: &Scenario, request: &'a PullRequest) -> Result<PullTest<'a>, PullError> {
        let mut scenario = s.clone();
        if let Some(m) = request.contact_model {
            scenario.rig.contact_model = m;
        }
        let model = StaticModel::new(&scenario.hand, scenario.object_radius_m);
        let grasp = find_grasp(&model).map_err(|reason| PullError::NoStaticGrasp {
            scenario: scenario.name.clone(),
            reason,
        })?;
        Ok(PullTest {
            scenario,
            request,
            model,
            grasp,
        })
    }

    /// Every requested direction, in order; stops at the first failure.
    pub fn run(self) -> Result<PullReport, PullError> {
        let dirs = self
            .request
            .directions_deg
            .clone()
            .unwrap_or_else(|| self.scenario.pull.directions_deg.clone());
        let runs = dirs
            .into_iter()
            .map(|d| self.direction(d))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(PullReport {
            scenario: self.scenario,
            grasp: self.grasp,
            runs,
        })
    }

    /// The static curve used for comparison, sampled every [`COMPARISON_SAMPLE_STEP_M`]; in the
    /// one-finger set-up the right finger's share of it ([`HoldCurve::one_finger_share`]: half
    /// the force), which is what that rig's load cell reads.
    pub fn comparison_curve(&self, angle_rad: f64) -> HoldCurve {
        let opts = HoldOptions {
            sample_step_m: COMPARISON_SAMPLE_STEP_M,
            max_travel_m: self.scenario.pull.max_travel_m,
            ..HoldOptions::default()
        };
        let curve = hold_curve(&self.model, &self.grasp, angle_rad, &opts);
        if self.scenario.rig.one_finger() {
            curve.one_finger_share(self.scenario.hand.cable_tension_n)
        } else {
            curve
        }
    }

    /// The one-finger set-up pulls along the symmetry line only.
    fn check_direction(&self, angle_deg: f64) -> Result<(), PullError> {
        if self.scenario.rig.one_finger() && angle_deg != 90.0 {
            return Err(PullError::OneFingerDirection {
                scenario: self.scenario.name.clone(),
                angle_deg,
            });
        }
        Ok(())
    }

    /// One direction: static curve → recorders → rig pull → comparison → finish.
    pub fn direction(&self, angle_deg: f64) -> Result<PullResult, PullError> {
        self.direction_with(angle_deg, None)
    }

    /// One direction, as a repeat of the measurement with `rep`'s perturbations when given (its
    /// recordings named `<stem>-rep<k>`, compared with the unperturbed static curve, no baseline).
    pub fn direction_with(
        &self,
        angle_deg: f64,
        rep: Option<&Perturbation>,
    ) -> Result<PullResult, PullError> {
        self.check_direction(angle_deg)?;
        let s = &self.scenario;
        let angle_rad = angle_deg.to_radians();
        let static_curve = self.comparison_curve(angle_rad);
        let stem = self.stem(angle_deg, rep);
        let mut recorders = self.recorders(angle_deg, &stem)?;
        recorders
            .static_curve(&static_curve, s.pull.speed_m_per_s)
            .map_err(|source| self.io_error(&stem, source))?;
        let hand = perturbed_hand(&s.hand, rep);
        let setup = PullSetup {
            stop: self.request.stop.as_deref(),
            progress: &*self.request.progress,
            start_offset_m: rep.map_or(0.0, |p| p.start_offset_m),
            load_cell_noise: rep.map(|p| p.noise),
            ..PullSetup::new(&s.name, &hand, s.object_radius_m, &s.pull, angle_rad)
        };
        let mut outcome = Outcome {
            metadata: self.metadata(angle_deg),
            ..Outcome::default()
        };
        let m = &mut outcome.metadata;
        m.insert("static_end".into(), static_curve.end.to_string());
        if let Some(p) = rep {
            insert_repeat_metadata(m, p);
        }
        let rig = match run_pull(&setup, &s.rig, &mut recorders) {
            Ok(r) => r,
            Err(error) => return Err(self.failed(recorders, outcome, error)),
        };
        let comparison = compare(
            &Curve::from(&static_curve),
            &Curve::from(&rig),
            &self.request.tolerances,
        );
        recorders
            .events(&rig.events)
            .map_err(|source| self.io_error(&stem, source))?;
        let published =
            recorders.finish(&self.completed(outcome, &rig, &static_curve, &comparison))?;
        let path_of = |f: Format| {
            published
                .iter()
                .find(|p| p.format == f)
                .map(|p| p.path.clone())
        };
        let baseline = match rep {
            None => self.baseline(angle_deg, &rig)?,
            Some(_) => None,
        };
        Ok(PullResult {
            baseline,
            angle_deg,
            equilibrium_deviation_m: (rig.equilibrium - self.grasp.state.position).norm(),
            recording: path_of(Format::Mcap),
            rerun_recording: path_of(Format::Rerun),
            rig,
            static_curve,
            comparison,
            static_is_reference: s.rig.static_model_is_reference(),
        })
    }

    /// The file stem of a direction's recordings: `<name>-w<deg>`, `-rep<k>` for a repeat.
    fn stem(&self, angle_deg: f64, rep: Option<&Perturbation>) -> String {
        let stem = self.scenario.curve_stem(angle_deg);
        match rep {
            Some(p) => format!("{stem}-rep{}", p.index),
            None => stem,
        }
    }

    /// Repeat the measurement in direction `angle_deg` `n` times with seeded perturbations
    /// ([`Perturbation::draw`] of `seed`, repeats 1..=n); one-finger set-up only.
    pub fn repeats(&self, angle_deg: f64, n: usize, seed: u64) -> Result<Repeats, PullError> {
        if !self.scenario.rig.one_finger() {
            return Err(PullError::RepeatsNeedOneFinger {
                scenario: self.scenario.name.clone(),
            });
        }
        let s = &self.scenario;
        let palm_gap_m = self.grasp.state.position.y - s.object_radius_m - s.hand.thickness_m;
        let runs = (1..=n)
            .map(|k| {
                let p = Perturbation::draw(seed, k, palm_gap_m);
                let r = self.direction_with(angle_deg, Some(&p))?;
                Ok(Repeat::new(p, r))
            })
            .collect::<Result<Vec<_>, PullError>>()?;
        Ok(Repeats::new(angle_deg, seed, runs))
    }

    /// The rig's load cell against the baseline recording of the same direction, if asked.
    fn baseline(&self, angle_deg: f64, rig: &RigRun) -> Result<Option<NamedComparison>, PullError> {
        let Some(dir) = &self.request.baseline else {
            return Ok(None);
        };
        let name = format!("{}.mcap", self.scenario.curve_stem(angle_deg));
        let path = dir.join(&name);
        let outcome = if path.is_file() {
            let reference = read_curve(&path.display().to_string())?;
            let c = compare(
                &reference,
                &Curve::from(rig),
                &self.request.baseline_tolerances,
            );
            PairOutcome::Compared(Box::new(c))
        } else {
            PairOutcome::MissingInReference
        };
        Ok(Some(NamedComparison {
            name: path.display().to_string(),
            outcome,
        }))
    }

    /// The recorders the request asks for, started, writing `stem`.mcap (and .rrd).
    fn recorders(&self, angle_deg: f64, stem: &str) -> Result<Recorders, PullError> {
        let mut recorders = Recorders::default();
        let Some(dir) = &self.request.out_dir else {
            return Ok(recorders);
        };
        let scene = McapScene::of(&self.scenario, angle_deg.to_radians());
        let target = dir.join(format!("{stem}.mcap"));
        let mcap = McapRecorder::create(&target, self.request.force, &scene)?;
        recorders.0.push(Box::new(mcap));
        if let Some(spawn) = self.request.rerun.spawn() {
            let s = &self.scenario;
            let rrd = rerun_file(
                dir,
                stem,
                s,
                angle_deg.to_radians(),
                self.request.force,
                spawn,
            )?;
            recorders.0.extend(rrd);
        }
        Ok(recorders)
    }

    fn io_error(&self, stem: &str, source: std::io::Error) -> PullError {
        PullError::Record(RecordError::Io {
            path: PathBuf::from(stem),
            source,
        })
    }

    /// The rig failed: finish the recordings as incomplete, with the error.
    fn failed(&self, recorders: Recorders, mut outcome: Outcome, error: RigError) -> PullError {
        outcome.metadata.insert("error".into(), error.to_string());
        outcome.metadata.insert(
            "interrupted".into(),
            matches!(error, RigError::Interrupted { .. }).to_string(),
        );
        outcome.complete = false;
        outcome.status = error.to_string();
        match recorders.finish(&outcome) {
            Ok(published) => PullError::Rig {
                error,
                recording: published
                    .into_iter()
                    .find(|p| p.format == Format::Mcap)
                    .map(|p: Published| p.path),
            },
            Err(e) => PullError::Record(e),
        }
    }

    /// The rig finished: the results go into the metadata.
    fn completed(
        &self,
        mut outcome: Outcome,
        rig: &RigRun,
        static_curve: &HoldCurve,
        comparison: &Comparison,
    ) -> Outcome {
        let m = &mut outcome.metadata;
        m.insert("rig_end".into(), rig.end_reason());
        if rig.step_halvings > 0 {
            // The settings the pull settled with, not the scenario's.
            m.insert("time_step_s".into(), format!("{}", rig.time_step_s));
            m.insert("step_halvings".into(), rig.step_halvings.to_string());
            m.insert("pgs_iterations".into(), rig.pgs_iterations.to_string());
        }
        m.insert(
            QUASI_STATIC_END_KEY.into(),
            format!("{}", rig.quasi_static_end_m() * 1e3),
        );
        m.insert("rig_f_h_n".into(), format!("{}", rig.f_h_n));
        m.insert(
            "static_f_h_refined_n".into(),
            format!("{}", static_curve.f_h_refined_n),
        );
        m.insert("curves_agree".into(), comparison.pass.to_string());
        m.insert(
            "static_is_reference".into(),
            self.scenario.rig.static_model_is_reference().to_string(),
        );
        outcome.complete = true;
        outcome.status = format!(
            "rig F_h {:.4} N, static {:.4} N, curves agree: {}",
            rig.f_h_n, static_curve.f_h_refined_n, comparison.pass
        );
        outcome
    }

    /// The scenario and settings every recording of direction `angle_deg` carries.
    fn metadata(&self, angle_deg: f64) -> BTreeMap<String, String> {
        let s = &self.scenario;
        let r = &s.rig;
        let mut m = run_metadata(s, angle_deg);
        m.insert(
            "speed_mm_per_s".into(),
            format!("{}", s.pull.speed_m_per_s * 1e3),
        );
        if r.one_finger() {
            m.insert("setup".into(), r.setup.to_string());
            m.insert(
                "load_cell_stiffness_n_per_mm".into(),
                format!("{}", r.load_cell_stiffness_n_per_m * 1e-3),
            );
        }
        m
    }
}

/// Run the pull test of `s` in every requested direction: [`PullTest::new`] then
/// [`PullTest::run`].
pub fn run_pull_test(s: &Scenario, req: &PullRequest) -> Result<PullReport, PullError> {
    PullTest::new(s, req)?.run()
}

impl PullReport {
    /// Whether every run's curve agrees with the static model within the tolerances (and with
    /// its baseline, when asked for).
    pub fn all_agree(&self) -> bool {
        self.runs.iter().all(PullResult::agrees)
    }
}

/// `hand` with a repeat's cable tension (F_a times its factor); `hand` itself otherwise.
fn perturbed_hand(hand: &Hand, rep: Option<&Perturbation>) -> Hand {
    let mut h = hand.clone();
    if let Some(p) = rep {
        h.cable_tension_n *= p.tension_factor;
    }
    h
}

/// A repeat's perturbations in its recordings' metadata.
fn insert_repeat_metadata(m: &mut BTreeMap<String, String>, p: &Perturbation) {
    m.insert("repeat".into(), p.index.to_string());
    m.insert("repeat_seed".into(), p.noise.seed.to_string());
    m.insert(
        "repeat_start_offset_mm".into(),
        format!("{}", p.start_offset_m * 1e3),
    );
    m.insert(
        "repeat_tension_factor".into(),
        format!("{}", p.tension_factor),
    );
    m.insert("repeat_noise_sd_n".into(), format!("{}", p.noise.sd_n));
}

/// Travel over which a noisy repeat's load cell is averaged before its peak is read (m): 1 mm,
/// ~57 samples at 1.76 mm/s and 100 Hz, which brings 0.1 N of noise down to ~0.013 N.
pub const REPEAT_SMOOTHING_M: f64 = 1e-3;

/// One repeat of the measurement.
#[derive(Clone, Debug)]
pub struct Repeat {
    /// What it perturbed.
    pub perturbation: Perturbation,
    /// F_h as the raw samples give it: their largest force up to the quasi-static end, noise
    /// included (biased up by the noise's extremes) (N).
    pub f_h_raw_n: f64,
    /// F_h of the load cell averaged over [`REPEAT_SMOOTHING_M`] of travel, as one reads the peak
    /// of a noisy measured curve (N).
    pub f_h_n: f64,
    /// The run, its recordings and its comparison with the unperturbed static curve.
    pub result: PullResult,
}

impl Repeat {
    fn new(perturbation: Perturbation, result: PullResult) -> Repeat {
        let curve = Curve::from(&result.rig);
        let pts: Vec<(f64, f64)> = curve.points.iter().map(|p| (p.u_m, p.force_n)).collect();
        let averaged = travel_average(&pts, REPEAT_SMOOTHING_M);
        let smoothed = pts.iter().zip(averaged).map(|(p, f)| (p.0, f));
        Repeat {
            f_h_raw_n: result.rig.f_h_n,
            f_h_n: peak(smoothed).map_or(f64::NEG_INFINITY, |p| p.1),
            perturbation,
            result,
        }
    }
}

/// The forces of `points` (travel m, force N; travel not decreasing) averaged over the points
/// within ± `window_m` / 2 of each one's travel, in the same order.
pub fn travel_average(points: &[(f64, f64)], window_m: f64) -> Vec<f64> {
    let h = window_m / 2.0;
    let (mut lo, mut hi, mut sum) = (0, 0, 0.0);
    let mut out = Vec::with_capacity(points.len());
    for &(u, _) in points {
        while hi < points.len() && points[hi].0 <= u + h {
            sum += points[hi].1;
            hi += 1;
        }
        while points[lo].0 < u - h {
            sum -= points[lo].1;
            lo += 1;
        }
        out.push(sum / (hi - lo) as f64);
    }
    out
}

/// Mean, standard deviation (n − 1), least and largest of some numbers.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Spread {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (n − 1; 0 for one number).
    pub std: f64,
    /// Least.
    pub min: f64,
    /// Largest.
    pub max: f64,
}

impl Spread {
    /// The spread of `xs` (NaN throughout when empty).
    pub fn of(xs: &[f64]) -> Spread {
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let ss = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>();
        Spread {
            mean,
            std: if xs.len() > 1 {
                (ss / (n - 1.0)).sqrt()
            } else {
                0.0
            },
            min: xs.iter().copied().fold(f64::INFINITY, f64::min),
            max: xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
    }
}

/// The repeated measurement of one direction.
#[derive(Clone, Debug)]
pub struct Repeats {
    /// W (degrees).
    pub angle_deg: f64,
    /// The seed.
    pub seed: u64,
    /// The repeats, in order.
    pub runs: Vec<Repeat>,
    /// The spread of the repeats' (smoothed) F_h.
    pub f_h: Spread,
    /// The spread of the repeats' raw F_h.
    pub f_h_raw: Spread,
}

impl Repeats {
    fn new(angle_deg: f64, seed: u64, runs: Vec<Repeat>) -> Repeats {
        let f: Vec<f64> = runs.iter().map(|r| r.f_h_n).collect();
        let raw: Vec<f64> = runs.iter().map(|r| r.f_h_raw_n).collect();
        Repeats {
            angle_deg,
            seed,
            f_h: Spread::of(&f),
            f_h_raw: Spread::of(&raw),
            runs,
        }
    }
}
