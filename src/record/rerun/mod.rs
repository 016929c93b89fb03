//! The Rerun recording of a pull test (`<scenario>-w<deg>.rrd`), for watching the rig move and
//! the curves form: on a simulation-time timeline (`sim_time`) and a displacement timeline
//! (`u_um`, displacement in micrometres: Rerun timelines are integers),
//!
//! - `rig/palm` (static), `rig/phalanges/L1..`, `rig/disc`, `rig/carriage`, `rig/contacts`,
//!   `rig/contact_forces` (arrows, [`ARROW_MM_PER_N`]), `rig/pull` (the pull direction), in mm with y up
//!   (logged as −y: Rerun's 2D views point y down), a frame whenever something in the view
//!   moved by more than 0.1 mm (or its contacts changed);
//! - `plots/force/rig` and `plots/force/static` (the load cell and the static model's force at
//!   the same displacement, one plot), `plots/contacts/L1..` (per-phalanx contact forces, like the
//!   paper's Fig. 8), `plots/cable/L` and `plots/cable/R` (each finger's cable tension, N),
//!   `plots/springs/L1..` (each joint's return-spring torque, N·mm, flexion positive);
//! - `meta/status` (static text: complete or not, and why);
//!
//! with a blueprint that opens on the 2D rig view beside the two plots, on the `u_um` timeline,
//! each phalanx in its colour ([`phalanx_rgb`]), the recording named after
//! its id.

use super::QUASI_STATIC_END_KEY;
use super::{phalanx_rgb, HANDRIG_VERSION, RAPIER_VERSION};
use super::{publish, temp_path, Format, Outcome, Published, RecordError, Recorder};
use crate::math::Vec2;
use crate::model::{ContactEvent, Hand, Side, MAX_PHALANGES};
use crate::rig::{RigSample, SampleSink};
use crate::statics::HoldCurve;
mod columns;

use columns::{Columns, ROWS_PER_BATCH};
use re_sdk_types::archetypes::{
    Arrows2D, Boxes2D, Ellipses2D, LineStrips2D, Points2D, Scalars, SeriesLines, TextDocument,
};
use re_sdk_types::blueprint::components::{LoopMode, PlayState};
use re_sdk_types::components::Color;
use rerun::blueprint::{
    Blueprint, BlueprintActivation, Horizontal, Spatial2DView, TimePanel, TimeSeriesView, Vertical,
};
use rerun::time::TimeInt;
use rerun::{RecordingStream, RecordingStreamBuilder};
use std::path::{Path, PathBuf};

/// The Rerun SDK version the recordings are written with (the viewer must match), read from
/// Cargo.lock by the build script: Cargo.toml's pin is the one place it is written.
pub const RERUN_VERSION: &str = env!("HANDRIG_RERUN_VERSION");

/// The install hint printed when no viewer can be started.
pub fn viewer_install_hint() -> String {
    format!(
        "install the matching Rerun viewer with `pip install rerun-sdk=={RERUN_VERSION}` or `cargo install rerun-cli --version {RERUN_VERSION} --locked`, so that `rerun` is on PATH"
    )
}

pub use super::ARROW_MM_PER_N;

fn rr_err(path: &Path, e: impl std::fmt::Display) -> RecordError {
    RecordError::Format {
        path: path.to_path_buf(),
        what: format!("Rerun: {e}"),
    }
}

/// The viewer's layout; with `replay_um`, the time panel plays that range of the displacement
/// timeline in a loop, so that the recording opens on the pull rather than its last frame.
fn blueprint(replay_um: Option<[i64; 2]>) -> Blueprint {
    let mut time = TimePanel::new().with_timeline("u_um");
    if let Some([a, b]) = replay_um {
        time = time
            .with_time_selection(TimeInt::new_temporal(a)..=TimeInt::new_temporal(b))
            .with_loop_mode(LoopMode::Selection)
            .with_play_state(PlayState::Playing)
            .with_fps(REPLAY_UM_PER_S);
    }
    Blueprint::new(
        Horizontal::new([
            Spatial2DView::new("Rig").with_origin("rig").into(),
            Vertical::new([
                TimeSeriesView::new("Pull force: rig and static model")
                    .with_origin("plots/force")
                    .into(),
                TimeSeriesView::new("Contact forces per phalanx")
                    .with_origin("plots/contacts")
                    .into(),
                TimeSeriesView::new("Cable tension (N)")
                    .with_origin("plots/cable")
                    .into(),
                TimeSeriesView::new("Return-spring torques (N·mm)")
                    .with_origin("plots/springs")
                    .into(),
            ])
            .into(),
        ])
        .with_column_shares([0.55, 0.45]),
    )
    .with_auto_views(false)
    // The paper plots force against displacement: open on the displacement timeline (µm).
    .with_time_panel(time)
}

/// Make `b` the recording's active and default blueprint.
fn send_blueprint(rec: &RecordingStream, b: Blueprint) -> rerun::RecordingStreamResult<()> {
    b.send(
        rec,
        BlueprintActivation {
            make_active: true,
            make_default: true,
        },
    )
}

/// What the viewer replays of a finished pull: from the start to 5 mm past the end of its
/// quasi-static part (the snap or the release), within the recorded travel (µm).
fn replay_range_um(outcome: &Outcome, last_u_um: Option<i64>) -> Option<[i64; 2]> {
    let end_mm: f64 = outcome.metadata.get(QUASI_STATIC_END_KEY)?.parse().ok()?;
    let last = last_u_um?;
    Some([0, ((end_mm * 1e3) as i64 + 5_000).min(last)])
}

/// The replay's speed on the displacement timeline (µm per second of viewing): 10 mm/s.
const REPLAY_UM_PER_S: f64 = 10_000.0;

/// A phalanx's closed outline in view points.
type Outline = [[f32; 2]; 5];

/// The phalanx entities by finger (left, right) and phalanx.
const PHALANX_ENTITIES: [[&str; MAX_PHALANGES]; 2] = [
    [
        "rig/phalanges/L1",
        "rig/phalanges/L2",
        "rig/phalanges/L3",
        "rig/phalanges/L4",
        "rig/phalanges/L5",
        "rig/phalanges/L6",
        "rig/phalanges/L7",
        "rig/phalanges/L8",
    ],
    [
        "rig/phalanges/R1",
        "rig/phalanges/R2",
        "rig/phalanges/R3",
        "rig/phalanges/R4",
        "rig/phalanges/R5",
        "rig/phalanges/R6",
        "rig/phalanges/R7",
        "rig/phalanges/R8",
    ],
];

/// A point in the view: mm, y logged as −y (Rerun's 2D views point y down).
fn p(v: Vec2) -> [f32; 2] {
    [(v.x * 1e3) as f32, -(v.y * 1e3) as f32]
}

/// The colour of a phalanx outline entity `rig/phalanges/<L|R><j>` (as in the plots).
fn outline_color(entity: &str) -> Color {
    let name = entity.rsplit('/').next().unwrap_or("");
    let side = if name.starts_with('L') {
        Side::Left
    } else {
        Side::Right
    };
    let j = name[1..].parse::<usize>().unwrap_or(1).saturating_sub(1);
    let [r, g, b] = phalanx_rgb(side, j);
    Color::from_rgb(r, g, b)
}

/// What a Rerun recording shows and where it is streamed besides its file.
#[derive(Clone, Copy, Debug)]
pub struct RrdScene<'a> {
    /// The recording id (fixed per scenario and direction, so two runs match).
    pub id: &'a str,
    /// The hand drawn.
    pub hand: &'a Hand,
    /// r_obj (m).
    pub radius_m: f64,
    /// W (rad).
    pub angle_rad: f64,
    /// Also stream live to a spawned viewer.
    pub spawn: bool,
}

/// Writes one pull test to `<dir>/<stem>.rrd` through a temporary file, and optionally streams
/// it live to a spawned viewer.
pub struct RrdRecorder {
    /// The file first, then a live viewer if spawned.
    streams: Vec<RecordingStream>,
    tmp: PathBuf,
    target: PathBuf,
    force: bool,
    hand: Hand,
    radius_m: f64,
    angle_rad: f64,
    static_curve: Option<HoldCurve>,
    /// The file's samples, sent as columns when it is finished.
    columns: Columns,
    /// Whether the last data went out ([`Recorder::begin_finish`]), and how.
    last_data_sent: Option<Result<(), RecordError>>,
}

impl RrdRecorder {
    /// Start a recording published later as `target`; with `spawn`, also stream to a viewer.
    pub fn create(
        target: &Path,
        force: bool,
        scene: &RrdScene,
    ) -> Result<RrdRecorder, RecordError> {
        let RrdScene {
            id,
            hand,
            radius_m,
            angle_rad,
            spawn,
        } = *scene;
        let tmp = temp_path(target)?;
        let builder = || {
            RecordingStreamBuilder::new("handrig")
                .recording_id(id)
                .send_properties(false)
                .batcher_config(rerun::log::ChunkBatcherConfig {
                    flush_tick: std::time::Duration::MAX,
                    flush_num_bytes: u64::MAX,
                    flush_num_rows: 2048,
                    ..rerun::log::ChunkBatcherConfig::DEFAULT
                })
        };
        let mut streams = vec![builder().save(&tmp).map_err(|e| rr_err(&tmp, e))?];
        if spawn {
            let live = builder().spawn().map_err(|e| match e {
                rerun::RecordingStreamError::SpawnViewer(err) => RecordError::Viewer {
                    what: err.to_string(),
                    hint: viewer_install_hint(),
                },
                other => rr_err(&tmp, other),
            })?;
            streams.push(live);
        }
        let r = RrdRecorder {
            streams,
            tmp,
            target: target.to_path_buf(),
            force,
            hand: hand.clone(),
            radius_m,
            angle_rad,
            static_curve: None,
            columns: Columns::default(),
            last_data_sent: None,
        };
        for rec in &r.streams {
            rec.set_log_time_enabled(false);
            rec.set_log_tick_enabled(false);
            // The name the viewer lists (no start time: no wall clock in the recording).
            rec.send_recording_name(id).map_err(|e| rr_err(&r.tmp, e))?;
            send_blueprint(rec, blueprint(None)).map_err(|e| rr_err(&r.tmp, e))?;
        }
        r.log_static().map_err(|e| rr_err(&r.tmp, e))?;
        Ok(r)
    }

    fn log_static(&self) -> rerun::RecordingStreamResult<()> {
        let b = (self.hand.half_palm_width_m * 1e3) as f32;
        let t = (self.hand.thickness_m * 1e3) as f32;
        for rec in &self.streams {
            rec.log_static(
                "rig/palm",
                &Boxes2D::from_centers_and_half_sizes([(0.0, 0.0)], [(b, t)])
                    .with_colors([Color::from_rgb(150, 150, 150)]),
            )?;
            rec.log_static(
                "plots/force/rig",
                &SeriesLines::new()
                    .with_names(["rig load cell (N)"])
                    .with_colors([Color::from_rgb(214, 39, 40)])
                    .with_widths([4.0]),
            )?;
            rec.log_static(
                "plots/force/static",
                // Thinner than the rig's line, so that neither hides the other where they agree.
                &SeriesLines::new()
                    .with_names(["static model (N)"])
                    .with_colors([Color::from_rgb(31, 119, 180)])
                    .with_widths([1.5]),
            )?;
            for side in Side::BOTH {
                let letter = side.letter();
                // Each phalanx its colour (as in the rig view and Foxglove); the right finger's
                // lines thinner, so that a symmetric pull shows both.
                let width = if side == Side::Left { 3.0 } else { 1.5 };
                for j in 0..self.hand.phalanges() {
                    let [r, g, b] = phalanx_rgb(side, j);
                    let style = |name: String| {
                        SeriesLines::new()
                            .with_names([name])
                            .with_colors([Color::from_rgb(r, g, b)])
                            .with_widths([width])
                    };
                    rec.log_static(
                        format!("plots/contacts/{letter}{}", j + 1),
                        &style(format!("{letter}{} (N)", j + 1)),
                    )?;
                    rec.log_static(
                        format!("plots/springs/{letter}{}", j + 1),
                        &style(format!("{letter}{} spring (N·mm)", j + 1)),
                    )?;
                }
                rec.log_static(
                    format!("plots/cable/{letter}"),
                    &SeriesLines::new()
                        .with_names([format!("{letter} cable (N)")])
                        .with_widths([width]),
                )?;
            }
            rec.log_static(
                "meta/versions",
                &TextDocument::new(format!(
                    "handrig {HANDRIG_VERSION}, rapier2d {RAPIER_VERSION}, rerun {RERUN_VERSION}"
                )),
            )?;
        }
        Ok(())
    }

    /// The phalanx outlines by forward kinematics from the sample's joint angles: (entity path,
    /// closed outline in view points).
    fn outlines(&self, s: &RigSample) -> Vec<(&'static str, Outline)> {
        let t = self.hand.thickness_m;
        let mut outlines = Vec::new();
        for side in Side::BOTH {
            let (fi, sgn) = (side.index(), side.sign());
            let mut joint = s.palm + Vec2::new(sgn * self.hand.half_palm_width_m, 0.0);
            let mut phi = 0.0;
            // Only the fingers built: the one-finger set-up has no left finger (no angles).
            let lengths = self.hand.phalanx_lengths_m.iter().zip(&s.angles_rad[fi]);
            for (j, (&l, &theta)) in lengths.enumerate() {
                phi += theta;
                let e = Vec2::new(sgn * phi.cos(), phi.sin());
                let nrm = Vec2::new(-e.y * sgn, e.x * sgn);
                let c = [
                    joint - nrm * t,
                    joint + e * l - nrm * t,
                    joint + e * l + nrm * t,
                    joint + nrm * t,
                    joint - nrm * t,
                ];
                outlines.push((PHALANX_ENTITIES[fi][j], c.map(p)));
                joint += e * l;
            }
        }
        outlines
    }

    /// The rig view of one sample on one stream: phalanges, disc, carriage, contacts, pull.
    fn log_rig(
        &self,
        rec: &RecordingStream,
        s: &RigSample,
        outlines: &[(&'static str, Outline)],
    ) -> rerun::RecordingStreamResult<()> {
        let mut points = Vec::new();
        let mut arrows = Vec::new();
        for c in s.contacts.iter().flatten().filter(|c| c.force_n > 0.0) {
            points.push(p(c.point));
            arrows.push([
                (c.force.x * ARROW_MM_PER_N) as f32,
                -(c.force.y * ARROW_MM_PER_N) as f32,
            ]);
        }
        let r = (self.radius_m * 1e3) as f32;
        let eu = [
            (self.angle_rad.cos() * 25.0) as f32,
            -(self.angle_rad.sin() * 25.0) as f32,
        ];
        for (path, outline) in outlines {
            rec.log(
                *path,
                &LineStrips2D::new([outline.to_vec()])
                    .with_radii([0.4])
                    .with_colors([outline_color(path)]),
            )?;
        }
        rec.log(
            "rig/disc",
            &Ellipses2D::from_centers_and_half_sizes([p(s.object)], [(r, r)])
                .with_colors([Color::from_rgb(240, 200, 40)]),
        )?;
        rec.log(
            "rig/carriage",
            &Points2D::new([p(s.carriage)])
                .with_radii([2.0])
                .with_colors([Color::from_rgb(0, 0, 0)]),
        )?;
        rec.log(
            "rig/contacts",
            &Points2D::new(points.clone())
                .with_radii([1.5])
                .with_colors([Color::from_rgb(255, 0, 0)]),
        )?;
        rec.log(
            "rig/contact_forces",
            &Arrows2D::from_vectors(arrows)
                .with_origins(points)
                .with_colors([Color::from_rgb(255, 120, 0)]),
        )?;
        rec.log(
            "rig/pull",
            &Arrows2D::from_vectors([eu])
                .with_origins([p(s.carriage)])
                .with_colors([Color::from_rgb(0, 160, 0)])
                .with_labels(["pull"]),
        )
    }

    /// The plots of one sample on one stream: load cell, static force, per-phalanx forces, cable
    /// tensions and spring torques.
    fn log_plots(&self, rec: &RecordingStream, s: &RigSample) -> rerun::RecordingStreamResult<()> {
        rec.log("plots/force/rig", &Scalars::single(s.force_u_n))?;
        if let Some(f) = self.static_curve.as_ref().and_then(|c| c.force_at(s.u_m)) {
            rec.log("plots/force/static", &Scalars::single(f))?;
        }
        for side in Side::BOTH {
            let (f, letter) = (side.index(), side.letter());
            for (j, c) in s.contacts[f].iter().enumerate() {
                rec.log(
                    format!("plots/contacts/{letter}{}", j + 1),
                    &Scalars::single(c.force_n),
                )?;
            }
            for (j, t) in s.spring_torques_nm[f].iter().enumerate() {
                rec.log(
                    format!("plots/springs/{letter}{}", j + 1),
                    &Scalars::single(t * 1e3),
                )?;
            }
            rec.log(
                format!("plots/cable/{letter}"),
                &Scalars::single(s.cable_tension_n[f]),
            )?;
        }
        Ok(())
    }

    /// The file keeps the sample as columns (sent at the end); a live viewer gets it now.
    fn log_sample(&mut self, s: &RigSample) -> rerun::RecordingStreamResult<()> {
        let outlines = self.outlines(s);
        let static_f = self.static_curve.as_ref().and_then(|c| c.force_at(s.u_m));
        for rec in &self.streams[1..] {
            rec.set_duration_secs("sim_time", s.t_s);
            rec.set_time_sequence("u_um", (s.u_m * 1e6).round() as i64);
            self.log_rig(rec, s, &outlines)?;
            self.log_plots(rec, s)?;
        }
        self.columns.push(s, outlines, static_f);
        if self.columns.len() >= ROWS_PER_BATCH {
            let (radius_mm, pull) = self.radius_and_pull();
            self.columns.send(&self.streams[0], radius_mm, pull)?;
        }
        Ok(())
    }

    /// The last samples, the replay range and `meta/status`, flushed without waiting.
    fn send_last(&mut self, outcome: &Outcome) -> Result<(), RecordError> {
        let (radius_mm, pull) = self.radius_and_pull();
        self.columns.keep_last_frame();
        self.columns
            .send(&self.streams[0], radius_mm, pull)
            .map_err(|e| rr_err(&self.tmp, e))?;
        let replay = replay_range_um(outcome, self.columns.last_u_um());
        for rec in &self.streams {
            if let Some(range) = replay {
                send_blueprint(rec, blueprint(Some(range))).map_err(|e| rr_err(&self.tmp, e))?;
            }
            rec.log_static(
                "meta/status",
                &TextDocument::new(format!(
                    "complete = {}\n{}",
                    outcome.complete, outcome.status
                )),
            )
            .map_err(|e| rr_err(&self.tmp, e))?;
            rec.flush_async().map_err(|e| rr_err(&self.tmp, e))?;
        }
        Ok(())
    }

    /// The disc's radius (view mm) and the pull arrow (view mm) of the rig view.
    fn radius_and_pull(&self) -> (f32, [f32; 2]) {
        let pull = [
            (self.angle_rad.cos() * 25.0) as f32,
            -(self.angle_rad.sin() * 25.0) as f32,
        ];
        ((self.radius_m * 1e3) as f32, pull)
    }
}

impl Recorder for RrdRecorder {
    /// The static curve's force is logged beside the load cell at every sample.
    fn static_curve(&mut self, curve: &HoldCurve, _speed_m_per_s: f64) -> std::io::Result<()> {
        self.static_curve = Some(curve.clone());
        Ok(())
    }

    /// The events are in the contact plots already.
    fn events(&mut self, _events: &[ContactEvent]) -> std::io::Result<()> {
        Ok(())
    }

    /// Send the last samples and `meta/status`, and let the recording's threads write them while
    /// the other recorders finish.
    fn begin_finish(&mut self, outcome: &Outcome) {
        if self.last_data_sent.is_none() {
            self.last_data_sent = Some(self.send_last(outcome));
        }
    }

    /// `meta/status` says whether the recording is complete, and why.
    fn finish(mut self: Box<Self>, outcome: &Outcome) -> Result<Option<Published>, RecordError> {
        self.begin_finish(outcome);
        if let Some(Err(e)) = self.last_data_sent.take() {
            return Err(e);
        }
        for rec in &self.streams {
            rec.flush_blocking().map_err(|e| rr_err(&self.tmp, e))?;
        }
        let RrdRecorder {
            streams,
            tmp,
            target,
            force,
            ..
        } = *self;
        drop(streams); // dropping the last handle writes the file's footer
        let path = publish(&tmp, &target, force)?;
        Ok(Some(Published {
            format: Format::Rerun,
            path,
        }))
    }
}

impl SampleSink for RrdRecorder {
    fn sample(&mut self, s: &RigSample) -> std::io::Result<()> {
        self.log_sample(s).map_err(std::io::Error::other)
    }
}
