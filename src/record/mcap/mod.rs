//! The MCAP recording of a pull test. Channels (JSON messages, `jsonschema` schemas, log times
//! from simulation time since the pull started, so two runs of a scenario give identical data):
//!
//! | topic | one message per | content |
//! |---|---|---|
//! | `/rig/load_cell` | DAQ sample | t, u, v, force along u and v |
//! | `/rig/contacts` | DAQ sample | per-phalanx contact force, point, touching; palm force |
//! | `/rig/joints` | DAQ sample | joint angles of both fingers |
//! | `/rig/drive` | DAQ sample | cable tension and return-spring torques of both fingers |
//! | `/rig/carriage` | DAQ sample | carriage and object positions |
//! | `/rig/events` | contact change | u, force, what changed |
//! | `/static/curve` | static-model point | the static force-displacement curve, logged at t = u / speed |
//! | `/rig/palm` | DAQ sample (acceleration test only) | the palm's position, speed and acceleration, m a |
//!
//! and, for Foxglove's 3D panel ([`scene`]), three channels of Foxglove's well-known types
//! (protobuf messages, `protobuf` schemas: Foxglove's own descriptors):
//!
//! | topic | type | one message per | content |
//! |---|---|---|---|
//! | `/rig/transforms` | `foxglove.FrameTransforms` | DAQ sample | world → palm → each phalanx, world → object and carriage |
//! | `/rig/scene` | `foxglove.SceneUpdate` | pull (at its first sample) | the fixed geometry, each entity in its frame |
//! | `/rig/scene/contacts` | `foxglove.SceneUpdate` | DAQ sample | contact points and force arrows |
//!
//! The fixed geometry has a topic of its own: a player that seeks shows the last message of each
//! topic before the new time, and that must be the geometry, not a sample's contacts.
//!
//! The file also holds a metadata record `handrig` with the scenario text, the versions, the
//! settings and whether the recording is complete, and the scenario file as an attachment.

mod read;
pub mod scene;

pub use read::{read_recording, Recording};
pub use scene::McapScene;

use super::{publish, temp_path, Format, Outcome, Published, RecordError, Recorder};
use super::{HANDRIG_VERSION, RAPIER_VERSION};
use crate::model::ContactEvent;
use crate::rig::{RigSample, SampleSink};
use crate::statics::HoldCurve;
use mcap::records::{MessageHeader, Metadata};
use serde::Serialize;
use serde_json::json;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// Topic of the load cell's samples.
pub const LOAD_CELL: &str = "/rig/load_cell";
/// Topic of the per-phalanx contacts.
pub const CONTACTS: &str = "/rig/contacts";
/// Topic of the joint angles.
pub const JOINTS: &str = "/rig/joints";
/// Topic of the cable tensions and the return springs' torques.
pub const DRIVE: &str = "/rig/drive";
/// Topic of the carriage and object positions.
pub const CARRIAGE: &str = "/rig/carriage";
/// Topic of the contact changes.
pub const EVENTS: &str = "/rig/events";
/// Topic of the static model's curve.
pub const STATIC_CURVE: &str = "/static/curve";
/// Topic of the 3D scene's frames (`foxglove.FrameTransforms`).
pub const TRANSFORMS: &str = "/rig/transforms";
/// Topic of the 3D scene's fixed geometry (`foxglove.SceneUpdate`, once).
pub const SCENE: &str = "/rig/scene";
/// Topic of the 3D scene's contacts (`foxglove.SceneUpdate`, per sample).
pub const SCENE_CONTACTS: &str = "/rig/scene/contacts";
/// Topic of the palm's motion in the acceleration test (t, position, speed, acceleration, the
/// object's equivalent force m a), added by [`McapRecorder::add_json_channel`].
pub const PALM_MOTION: &str = "/rig/palm";
/// The name of the attachment holding the scenario file, verbatim.
pub const SCENARIO_ATTACHMENT: &str = "scenario.toml";

#[derive(Serialize)]
struct LoadCellMsg {
    t_s: f64,
    u_mm: f64,
    v_mm: f64,
    force_u_n: f64,
    force_v_n: f64,
}

#[derive(Serialize)]
struct PhalanxMsg {
    finger: &'static str,
    phalanx: usize,
    force_n: f64,
    x_mm: f64,
    y_mm: f64,
    touching: bool,
}

#[derive(Serialize)]
struct ContactsMsg {
    t_s: f64,
    u_mm: f64,
    contacts: String,
    palm_force_n: f64,
    phalanges: Vec<PhalanxMsg>,
}

#[derive(Serialize)]
struct JointsMsg {
    t_s: f64,
    u_mm: f64,
    left_deg: Vec<f64>,
    right_deg: Vec<f64>,
}

#[derive(Serialize)]
struct DriveMsg {
    t_s: f64,
    u_mm: f64,
    left_tension_n: f64,
    right_tension_n: f64,
    left_spring_nmm: Vec<f64>,
    right_spring_nmm: Vec<f64>,
}

#[derive(Serialize)]
struct CarriageMsg {
    t_s: f64,
    carriage_x_mm: f64,
    carriage_y_mm: f64,
    object_x_mm: f64,
    object_y_mm: f64,
}

#[derive(Serialize)]
struct EventMsg {
    t_s: f64,
    u_mm: f64,
    force_n: f64,
    before: String,
    after: String,
    changes: Vec<String>,
}

#[derive(Serialize)]
struct StaticMsg {
    u_mm: f64,
    force_n: f64,
    x_mm: f64,
    y_mm: f64,
    contacts: String,
    kind: String,
}

fn num() -> serde_json::Value {
    json!({"type": "number"})
}

/// A JSON schema of an object with `props`, every one required.
fn obj(title: &str, props: serde_json::Value) -> serde_json::Value {
    let required: Vec<String> = props.as_object().unwrap().keys().cloned().collect();
    json!({"$schema": "https://json-schema.org/draft/2020-12/schema", "title": title,
           "type": "object", "properties": props, "required": required})
}

fn schemas() -> Vec<(&'static str, &'static str, serde_json::Value)> {
    vec![
        (
            LOAD_CELL,
            "handrig.LoadCell",
            obj(
                "handrig.LoadCell",
                json!({
            "t_s": num(), "u_mm": num(), "v_mm": num(), "force_u_n": num(), "force_v_n": num()}),
            ),
        ),
        (
            CONTACTS,
            "handrig.Contacts",
            obj(
                "handrig.Contacts",
                json!({
            "t_s": num(), "u_mm": num(), "contacts": {"type": "string"}, "palm_force_n": num(),
            "phalanges": {"type": "array", "items": obj("handrig.PhalanxContact", json!({
                "finger": {"type": "string", "enum": ["L", "R"]}, "phalanx": {"type": "integer"},
                "force_n": num(), "x_mm": num(), "y_mm": num(), "touching": {"type": "boolean"}}))}}),
            ),
        ),
        (
            JOINTS,
            "handrig.Joints",
            obj(
                "handrig.Joints",
                json!({
            "t_s": num(), "u_mm": num(),
            "left_deg": {"type": "array", "items": num()}, "right_deg": {"type": "array", "items": num()}}),
            ),
        ),
        (
            CARRIAGE,
            "handrig.Carriage",
            obj(
                "handrig.Carriage",
                json!({
            "t_s": num(), "carriage_x_mm": num(), "carriage_y_mm": num(),
            "object_x_mm": num(), "object_y_mm": num()}),
            ),
        ),
        (
            EVENTS,
            "handrig.ContactEvent",
            obj(
                "handrig.ContactEvent",
                json!({
            "t_s": num(), "u_mm": num(), "force_n": num(), "before": {"type": "string"},
            "after": {"type": "string"}, "changes": {"type": "array", "items": {"type": "string"}}}),
            ),
        ),
        (
            STATIC_CURVE,
            "handrig.StaticCurvePoint",
            obj(
                "handrig.StaticCurvePoint",
                json!({
            "u_mm": num(), "force_n": num(), "x_mm": num(), "y_mm": num(),
            "contacts": {"type": "string"}, "kind": {"type": "string"}}),
            ),
        ),
        (
            DRIVE,
            "handrig.Drive",
            obj(
                "handrig.Drive",
                json!({
            "t_s": num(), "u_mm": num(), "left_tension_n": num(), "right_tension_n": num(),
            "left_spring_nmm": {"type": "array", "items": num()},
            "right_spring_nmm": {"type": "array", "items": num()}}),
            ),
        ),
    ]
}

fn ns(t_s: f64) -> u64 {
    (t_s.max(0.0) * 1e9).round() as u64
}

/// Writes one pull test to `<dir>/<stem>.mcap` through a temporary file.
pub struct McapRecorder {
    writer: mcap::Writer<BufWriter<File>>,
    tmp: PathBuf,
    target: PathBuf,
    force: bool,
    channels: BTreeMap<&'static str, u16>,
    sequence: u32,
    buf: Vec<u8>,
    scene: McapScene,
    /// The fixed geometry has been written.
    scene_sent: bool,
}

/// Register Foxglove's schema of `T` and a protobuf channel of it on each of `topics`.
fn add_foxglove_channels<T: foxglove::Encode, W: std::io::Write + std::io::Seek>(
    writer: &mut mcap::Writer<W>,
    topics: &[&'static str],
    channels: &mut BTreeMap<&'static str, u16>,
) -> Result<(), mcap::McapError> {
    let schema = T::get_schema().expect("Foxglove's message types have schemas");
    let sid = writer.add_schema(&schema.name, &schema.encoding, &schema.data)?;
    for &topic in topics {
        let cid = writer.add_channel(sid, topic, &T::get_message_encoding(), &BTreeMap::new())?;
        channels.insert(topic, cid);
    }
    Ok(())
}

impl McapRecorder {
    /// Start a recording of `scene` that will be published as `target` (see [`publish`]).
    pub fn create(
        target: &Path,
        force: bool,
        scene: &McapScene,
    ) -> Result<McapRecorder, RecordError> {
        let tmp = temp_path(target)?;
        let file = File::create(&tmp).map_err(|source| RecordError::Io {
            path: tmp.clone(),
            source,
        })?;
        let mcap_err = |source| RecordError::Mcap {
            path: tmp.clone(),
            source,
        };
        let mut writer = mcap::WriteOptions::new()
            .profile("")
            .library(format!("handrig {HANDRIG_VERSION}"))
            // LZ4 chunks: the 3D scene's protobuf doubles nearly doubled an uncompressed file;
            // LZ4 makes the whole file smaller than the JSON topics alone were, at no measurable
            // cost (zstd took a quarter of a fast pull's time). Readers handle it (the guide's recordings chapter).
            .compression(Some(mcap::Compression::Lz4))
            .create(BufWriter::new(file))
            .map_err(mcap_err)?;
        let mut channels = BTreeMap::new();
        for (topic, name, schema) in schemas() {
            let sid = writer
                .add_schema(name, "jsonschema", schema.to_string().as_bytes())
                .map_err(mcap_err)?;
            let cid = writer
                .add_channel(sid, topic, "json", &BTreeMap::new())
                .map_err(mcap_err)?;
            channels.insert(topic, cid);
        }
        // After the JSON channels, so that their ids stay as they were.
        add_foxglove_channels::<foxglove::messages::FrameTransforms, _>(
            &mut writer,
            &[TRANSFORMS],
            &mut channels,
        )
        .map_err(mcap_err)?;
        add_foxglove_channels::<foxglove::messages::SceneUpdate, _>(
            &mut writer,
            &[SCENE, SCENE_CONTACTS],
            &mut channels,
        )
        .map_err(mcap_err)?;
        Ok(McapRecorder {
            writer,
            tmp,
            target: target.to_path_buf(),
            force,
            channels,
            sequence: 0,
            buf: Vec::with_capacity(1024),
            scene: scene.clone(),
            scene_sent: false,
        })
    }

    /// Add a JSON channel on `topic` with the JSON schema `schema` named `name` (after the pull's
    /// channels, whose ids stay as they are).
    pub fn add_json_channel(
        &mut self,
        topic: &'static str,
        name: &str,
        schema: &serde_json::Value,
    ) -> Result<(), RecordError> {
        let mcap_err = |source| RecordError::Mcap {
            path: self.tmp.clone(),
            source,
        };
        let sid = self
            .writer
            .add_schema(name, "jsonschema", schema.to_string().as_bytes())
            .map_err(mcap_err)?;
        let cid = self
            .writer
            .add_channel(sid, topic, "json", &BTreeMap::new())
            .map_err(mcap_err)?;
        self.channels.insert(topic, cid);
        Ok(())
    }

    /// Write `msg` as JSON to `topic`, a channel added by [`McapRecorder::add_json_channel`], at
    /// `t_s`.
    pub fn write_json<T: Serialize>(
        &mut self,
        topic: &str,
        t_s: f64,
        msg: &T,
    ) -> std::io::Result<()> {
        if !self.channels.contains_key(topic) {
            return Err(std::io::Error::other(format!("no channel {topic}")));
        }
        self.write(topic, t_s, msg)
    }

    /// Write `msg` to `topic` (one of the JSON channels) at `t_s`.
    fn write<T: Serialize>(&mut self, topic: &str, t_s: f64, msg: &T) -> std::io::Result<()> {
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, msg).map_err(std::io::Error::other)?;
        self.write_buf(topic, t_s)
    }

    /// Write the Foxglove message `msg` to `topic` (one of the protobuf channels) at `t_s`.
    fn write_foxglove<T: foxglove::Encode>(
        &mut self,
        topic: &str,
        t_s: f64,
        msg: &T,
    ) -> std::io::Result<()> {
        self.buf.clear();
        msg.encode(&mut self.buf)
            .map_err(|e| std::io::Error::other(e.to_string()))?;
        self.write_buf(topic, t_s)
    }

    /// Write the message in the buffer to `topic` at `t_s`.
    fn write_buf(&mut self, topic: &str, t_s: f64) -> std::io::Result<()> {
        self.sequence += 1;
        let header = MessageHeader {
            channel_id: self.channels[topic],
            sequence: self.sequence,
            log_time: ns(t_s),
            publish_time: ns(t_s),
        };
        self.writer
            .write_to_known_channel(&header, &self.buf)
            .map_err(std::io::Error::other)
    }

    /// Finish the file with its metadata (and the scenario file, from its `scenario_text`, as the
    /// attachment [`SCENARIO_ATTACHMENT`]) and publish it. Returns the final path.
    fn close(mut self, mut metadata: BTreeMap<String, String>) -> Result<PathBuf, RecordError> {
        metadata.insert("handrig_version".into(), HANDRIG_VERSION.into());
        metadata.insert("rapier_version".into(), RAPIER_VERSION.into());
        let tmp = self.tmp.clone();
        let mcap_err = |source| RecordError::Mcap {
            path: tmp.clone(),
            source,
        };
        if let Some(text) = metadata.get("scenario_text") {
            self.writer
                .attach(&mcap::Attachment {
                    log_time: 0,
                    create_time: 0,
                    name: SCENARIO_ATTACHMENT.into(),
                    media_type: "application/toml".into(),
                    data: std::borrow::Cow::Borrowed(text.as_bytes()),
                })
                .map_err(mcap_err)?;
        }
        self.writer
            .write_metadata(&Metadata {
                name: "handrig".into(),
                metadata,
            })
            .map_err(mcap_err)?;
        self.writer.finish().map_err(mcap_err)?;
        let inner = self.writer.into_inner();
        let file = inner.into_inner().map_err(|e| RecordError::Io {
            path: tmp.clone(),
            source: e.into_error(),
        })?;
        file.sync_all().map_err(|source| RecordError::Io {
            path: tmp.clone(),
            source,
        })?;
        drop(file);
        publish(&tmp, &self.target, self.force)
    }
}

impl Recorder for McapRecorder {
    /// Each point is logged at the time the carriage reaches its u.
    fn static_curve(&mut self, curve: &HoldCurve, speed_m_per_s: f64) -> std::io::Result<()> {
        for p in &curve.points {
            let msg = StaticMsg {
                u_mm: p.u_m * 1e3,
                force_n: p.force_n,
                x_mm: p.state.position.x * 1e3,
                y_mm: p.state.position.y * 1e3,
                contacts: p.contacts().to_string(),
                kind: p.kind.to_string(),
            };
            self.write(STATIC_CURVE, p.u_m / speed_m_per_s, &msg)?;
        }
        Ok(())
    }

    fn events(&mut self, events: &[ContactEvent]) -> std::io::Result<()> {
        for e in events {
            let t_s = e.t_s.unwrap_or(0.0);
            let msg = EventMsg {
                t_s,
                u_mm: e.u_m * 1e3,
                force_n: e.force_n,
                before: e.before.to_string(),
                after: e.after.to_string(),
                changes: e.changes().iter().map(|c| c.to_string()).collect(),
            };
            self.write(EVENTS, t_s, &msg)?;
        }
        Ok(())
    }

    /// The metadata record holds the outcome's metadata, `complete` and the versions.
    fn finish(self: Box<Self>, outcome: &Outcome) -> Result<Option<Published>, RecordError> {
        let mut metadata = outcome.metadata.clone();
        metadata.insert("complete".into(), outcome.complete.to_string());
        let path = self.close(metadata)?;
        Ok(Some(Published {
            format: Format::Mcap,
            path,
        }))
    }
}

impl SampleSink for McapRecorder {
    fn sample(&mut self, s: &RigSample) -> std::io::Result<()> {
        let u_mm = s.u_m * 1e3;
        self.write(
            LOAD_CELL,
            s.t_s,
            &LoadCellMsg {
                t_s: s.t_s,
                u_mm,
                v_mm: s.v_m * 1e3,
                force_u_n: s.force_u_n,
                force_v_n: s.force_v_n,
            },
        )?;
        let mut phalanges = Vec::new();
        for (fi, name) in [(0usize, "L"), (1, "R")] {
            for (j, c) in s.contacts[fi].iter().enumerate() {
                phalanges.push(PhalanxMsg {
                    finger: name,
                    phalanx: j + 1,
                    force_n: c.force_n,
                    x_mm: c.point.x * 1e3,
                    y_mm: c.point.y * 1e3,
                    touching: s.touching[fi][j],
                });
            }
        }
        self.write(
            CONTACTS,
            s.t_s,
            &ContactsMsg {
                t_s: s.t_s,
                u_mm,
                contacts: s.contacts().to_string(),
                palm_force_n: s.palm_force_n,
                phalanges,
            },
        )?;
        self.write(
            JOINTS,
            s.t_s,
            &JointsMsg {
                t_s: s.t_s,
                u_mm,
                left_deg: s.angles_rad[0].iter().map(|a| a.to_degrees()).collect(),
                right_deg: s.angles_rad[1].iter().map(|a| a.to_degrees()).collect(),
            },
        )?;
        let nmm = |f: usize| s.spring_torques_nm[f].iter().map(|t| t * 1e3).collect();
        self.write(
            DRIVE,
            s.t_s,
            &DriveMsg {
                t_s: s.t_s,
                u_mm,
                left_tension_n: s.cable_tension_n[0],
                right_tension_n: s.cable_tension_n[1],
                left_spring_nmm: nmm(0),
                right_spring_nmm: nmm(1),
            },
        )?;
        self.write(
            CARRIAGE,
            s.t_s,
            &CarriageMsg {
                t_s: s.t_s,
                carriage_x_mm: s.carriage.x * 1e3,
                carriage_y_mm: s.carriage.y * 1e3,
                object_x_mm: s.object.x * 1e3,
                object_y_mm: s.object.y * 1e3,
            },
        )?;
        self.scene_sample(s)
    }
}

impl McapRecorder {
    /// The 3D scene of one sample: the fixed geometry with the first, the frames and the
    /// contacts with every one.
    fn scene_sample(&mut self, s: &RigSample) -> std::io::Result<()> {
        if !self.scene_sent {
            let fixed = self.scene.fixed_scene(s.t_s);
            self.write_foxglove(SCENE, s.t_s, &fixed)?;
            self.scene_sent = true;
        }
        self.write_foxglove(TRANSFORMS, s.t_s, &scene::transforms(s))?;
        let contacts = self.scene.contacts_scene(s);
        self.write_foxglove(SCENE_CONTACTS, s.t_s, &contacts)
    }
}
