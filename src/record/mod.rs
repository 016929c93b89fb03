//! Writers and readers of the project's files: recordings of pull tests behind one
//! [`Recorder`] trait (MCAP: JSON messages with JSON schemas, for Foxglove and the project's own
//! readers, and Foxglove's 3D scene in protobuf; Rerun `.rrd` with the `rerun` feature; [`NullRecorder`] for none), and curves read
//! from recordings and CSV files ([`read_curve`]). A recording is written under a temporary name
//! and appears under its final name only when it is complete (or, after a failure, finished and
//! marked incomplete); an existing recording is never overwritten unless asked to.

pub mod baseline;
mod curves;
pub mod mcap;
#[cfg(feature = "rerun")]
pub mod rerun;

pub use baseline::{compare_dirs, NamedComparison, PairOutcome};
pub use curves::{read_curve, read_curve_csv, CurveError, QUASI_STATIC_END_KEY};

use crate::model::{ContactEvent, Scenario, Side};
use crate::rig::{RigSample, SampleSink};
use crate::statics::HoldCurve;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The handrig version recorded with results.
pub const HANDRIG_VERSION: &str = env!("CARGO_PKG_VERSION");
/// The rapier2d version (from Cargo.lock) recorded with results.
pub const RAPIER_VERSION: &str = env!("HANDRIG_RAPIER_VERSION");

/// Contact-force arrows in the rig views (Rerun and Foxglove): this many mm per N.
pub const ARROW_MM_PER_N: f64 = 10.0;

/// The colour of phalanx `j` (0 = proximal) of finger `side`, the same in every view: each
/// phalanx its own hue, the left finger in blues and greens, the right in reds and oranges, so
/// that neither a legend nor a symmetric pull can confuse L1 with R1 or L1 with L2.
pub fn phalanx_rgb(side: Side, j: usize) -> [u8; 3] {
    const LEFT: [[u8; 3]; 4] = [
        [31, 119, 180],
        [44, 160, 44],
        [23, 190, 207],
        [148, 103, 189],
    ];
    const RIGHT: [[u8; 3]; 4] = [
        [214, 39, 40],
        [255, 127, 14],
        [227, 119, 194],
        [140, 86, 75],
    ];
    let palette = match side {
        Side::Left => &LEFT,
        Side::Right => &RIGHT,
    };
    let [r, g, b] = palette[j % palette.len()];
    // Past the palette, darker shades of it.
    let shade = 1.0 / (1 + j / palette.len()) as f64;
    [r, g, b].map(|c| (c as f64 * shade).round() as u8)
}

/// Why a recording could not be written.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// A file could not be written, read or published.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        #[source]
        source: std::io::Error,
    },
    /// The MCAP library refused.
    #[error("{path}: MCAP: {source}")]
    Mcap {
        /// The file.
        path: PathBuf,
        /// What the MCAP library said.
        #[source]
        source: ::mcap::McapError,
    },
    /// A file that is not what a handrig recording holds.
    #[error("{path}: not a handrig recording: {what}")]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        what: String,
    },
    /// `--spawn` without a viewer.
    #[error("cannot start the Rerun viewer: {what}\n{hint}")]
    Viewer {
        /// Why it did not start.
        what: String,
        /// How to install one.
        hint: String,
    },
}

/// A recording's file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Format {
    /// MCAP with JSON messages (Foxglove).
    Mcap,
    /// Rerun `.rrd`.
    Rerun,
}

/// A finished, published recording.
#[derive(Clone, Debug, PartialEq)]
pub struct Published {
    /// Its format.
    pub format: Format,
    /// Where it is.
    pub path: PathBuf,
}

/// How a run ended, for the recordings' metadata.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outcome {
    /// The run finished (not failed or interrupted).
    pub complete: bool,
    /// One line on the result or the error.
    pub status: String,
    /// Key-value metadata: the scenario, the settings, the results (formats that have a
    /// metadata record store it there).
    pub metadata: BTreeMap<String, String>,
}

/// A recording of one pull: it takes the static curve before the pull, every sample while the
/// rig runs, the contact events after it, and is finished once with the outcome.
pub trait Recorder: SampleSink {
    /// The static model's curve of the same direction; `speed_m_per_s` maps its u to time.
    fn static_curve(&mut self, curve: &HoldCurve, speed_m_per_s: f64) -> std::io::Result<()>;
    /// The rig's contact events.
    fn events(&mut self, events: &[ContactEvent]) -> std::io::Result<()>;
    /// Start finishing, for a recorder whose own threads write: the others finish meanwhile.
    /// Errors wait for [`Recorder::finish`].
    fn begin_finish(&mut self, _outcome: &Outcome) {}
    /// Finish and publish; `None` when nothing was written.
    fn finish(self: Box<Self>, outcome: &Outcome) -> Result<Option<Published>, RecordError>;
}

/// Records nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NullRecorder;

impl SampleSink for NullRecorder {
    fn sample(&mut self, _s: &RigSample) -> std::io::Result<()> {
        Ok(())
    }
}

impl Recorder for NullRecorder {
    fn static_curve(&mut self, _c: &HoldCurve, _speed_m_per_s: f64) -> std::io::Result<()> {
        Ok(())
    }
    fn events(&mut self, _events: &[ContactEvent]) -> std::io::Result<()> {
        Ok(())
    }
    fn finish(self: Box<Self>, _outcome: &Outcome) -> Result<Option<Published>, RecordError> {
        Ok(None)
    }
}

/// The scenario and the rig's settings that every recording of `s` in direction `angle_deg`
/// carries in its metadata (a pull or an acceleration test adds its own keys).
pub fn run_metadata(s: &Scenario, angle_deg: f64) -> BTreeMap<String, String> {
    let r = &s.rig;
    let (mu, mu_palm) = r.object_friction();
    let mut m = BTreeMap::new();
    let mut put = |k: &str, v: String| {
        m.insert(k.to_string(), v);
    };
    put("scenario", s.name.clone());
    put("scenario_file", s.file.clone());
    put("scenario_text", s.text.clone());
    put("direction_deg", format!("{angle_deg}"));
    put("contact_model", r.contact_model.to_string());
    put("time_step_s", format!("{}", r.time_step()));
    put("substeps", format!("{}", r.substeps()));
    put("pgs_iterations", format!("{}", r.pgs()));
    put("friction_coefficient", format!("{mu}"));
    put("palm_friction_coefficient", format!("{mu_palm}"));
    put("sample_rate_hz", format!("{}", r.sample_rate_hz));
    m
}

/// The Rerun recording `<dir>/<stem>.rrd` of `s` in direction `angle_rad`, also streamed to a
/// spawned viewer with `spawn`; `None` when handrig is built without the `rerun` feature.
#[cfg(feature = "rerun")]
pub fn rerun_file(
    dir: &Path,
    stem: &str,
    s: &Scenario,
    angle_rad: f64,
    force: bool,
    spawn: bool,
) -> Result<Option<Box<dyn Recorder>>, RecordError> {
    let scene = rerun::RrdScene {
        id: stem,
        hand: &s.hand,
        radius_m: s.object_radius_m,
        angle_rad,
        spawn,
    };
    let target = dir.join(format!("{stem}.rrd"));
    let r = rerun::RrdRecorder::create(&target, force, &scene)?;
    Ok(Some(Box::new(r)))
}

/// Without the `rerun` feature there is no Rerun recording.
#[cfg(not(feature = "rerun"))]
pub fn rerun_file(
    _dir: &Path,
    _stem: &str,
    _s: &Scenario,
    _angle_rad: f64,
    _force: bool,
    _spawn: bool,
) -> Result<Option<Box<dyn Recorder>>, RecordError> {
    Ok(None)
}

/// Several recorders of one pull, fed the same data.
#[derive(Default)]
pub struct Recorders(pub Vec<Box<dyn Recorder>>);

impl SampleSink for Recorders {
    fn sample(&mut self, s: &RigSample) -> std::io::Result<()> {
        self.0.iter_mut().try_for_each(|r| r.sample(s))
    }
}

impl Recorders {
    /// Give every recorder the static curve.
    pub fn static_curve(&mut self, curve: &HoldCurve, speed_m_per_s: f64) -> std::io::Result<()> {
        self.0
            .iter_mut()
            .try_for_each(|r| r.static_curve(curve, speed_m_per_s))
    }

    /// Give every recorder the events.
    pub fn events(&mut self, events: &[ContactEvent]) -> std::io::Result<()> {
        self.0.iter_mut().try_for_each(|r| r.events(events))
    }

    /// Finish every recorder, in order (after letting those with threads begin); the published
    /// files.
    pub fn finish(mut self, outcome: &Outcome) -> Result<Vec<Published>, RecordError> {
        for r in &mut self.0 {
            r.begin_finish(outcome);
        }
        let mut out = Vec::new();
        for r in self.0 {
            out.extend(r.finish(outcome)?);
        }
        Ok(out)
    }
}

/// The temporary name a recording is written under until it is published as `target`: hidden,
/// in the same folder (so the final link or rename stays on one file system), per process. The
/// folder is created if needed.
pub fn temp_path(target: &Path) -> Result<PathBuf, RecordError> {
    let dir = target.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|source| RecordError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let name = target
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    Ok(dir.join(format!(".{name}.{}.tmp", std::process::id())))
}

/// Move a finished temporary file to `target`: atomically and never over an existing file
/// unless `force`; otherwise the next free name `<stem>.<k>.<ext>` is taken. Returns the path.
pub fn publish(tmp: &Path, target: &Path, force: bool) -> Result<PathBuf, RecordError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| RecordError::Io { path, source }
    };
    if force {
        std::fs::rename(tmp, target).map_err(io(target))?;
        return Ok(target.to_path_buf());
    }
    let stem = target
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = target
        .extension()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    for k in 0..10_000 {
        let candidate = if k == 0 {
            target.to_path_buf()
        } else {
            target.with_file_name(format!("{stem}.{k}.{ext}"))
        };
        // A hard link fails if the name exists: no race can overwrite a recording.
        match std::fs::hard_link(tmp, &candidate) {
            Ok(()) => {
                std::fs::remove_file(tmp).map_err(io(tmp))?;
                return Ok(candidate);
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(io(&candidate)(e)),
        }
    }
    Err(RecordError::Io {
        path: target.to_path_buf(),
        source: std::io::Error::other("no free file name"),
    })
}

/// CSV records as text, in the csv crate's default dialect (fields quoted where they need it).
pub(crate) fn csv_text(
    records: impl IntoIterator<Item = Vec<String>>,
) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in records {
        w.write_record(r)?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}
