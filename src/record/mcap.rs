//! The MCAP recording of a pull test. Channels (JSON messages, `jsonschema` schemas, log times
//! from simulation time since the pull started, so two runs of a scenario give identical data):
//!
//! | topic | one message per | content |
//! |---|---|---|
//! | `/rig/load_cell` | DAQ sample | t, u, v, force along u and v |
//! | `/rig/contacts` | DAQ sample | per-phalanx contact force, point, touching; palm force |
//! | `/rig/joints` | DAQ sample | joint angles of both fingers |
//! | `/rig/carriage` | DAQ sample | carriage and object positions |
//! | `/rig/events` | contact change | u, force, what changed |
//! | `/static/curve` | static-model point | the static force-displacement curve, logged at t = u / speed |
//!
//! and a metadata record `handrig` with the scenario text, the versions, the settings and
//! whether the recording is complete.

use super::{publish, temp_path, RecordError, HANDRIG_VERSION, RAPIER_VERSION};
use crate::rig::{RigEvent, RigSample, SampleSink};
use crate::statics::hold::HoldCurve;
use mcap::records::{MessageHeader, Metadata};
use serde::Serialize;
use serde_json::json;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// Topics of a handrig recording.
pub const LOAD_CELL: &str = "/rig/load_cell";
pub const CONTACTS: &str = "/rig/contacts";
pub const JOINTS: &str = "/rig/joints";
pub const CARRIAGE: &str = "/rig/carriage";
pub const EVENTS: &str = "/rig/events";
pub const STATIC_CURVE: &str = "/static/curve";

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
struct CarriageMsg {
    t_s: f64,
    carriage_x_mm: f64,
    carriage_y_mm: f64,
    object_x_mm: f64,
    object_y_mm: f64,
}

#[derive(Serialize)]
struct EventMsg<'a> {
    t_s: f64,
    u_mm: f64,
    force_n: f64,
    before: &'a str,
    after: &'a str,
    changes: &'a [String],
}

#[derive(Serialize)]
struct StaticMsg {
    u_mm: f64,
    force_n: f64,
    x_mm: f64,
    y_mm: f64,
    contacts: String,
    kind: &'static str,
}

fn num() -> serde_json::Value {
    json!({"type": "number"})
}

fn schemas() -> Vec<(&'static str, &'static str, serde_json::Value)> {
    let obj = |title: &str, props: serde_json::Value| {
        let required: Vec<String> = props.as_object().unwrap().keys().cloned().collect();
        json!({"$schema": "https://json-schema.org/draft/2020-12/schema", "title": title,
               "type": "object", "properties": props, "required": required})
    };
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
}

impl McapRecorder {
    /// Start a recording that will be published as `target` (see [`publish`]).
    pub fn create(target: &Path, force: bool) -> Result<McapRecorder, RecordError> {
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
            // Uncompressed chunks: zstd took a quarter of a fast pull's time for a 4x smaller
            // file (recordings are a few MB); readers handle both.
            .compression(None)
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
        Ok(McapRecorder {
            writer,
            tmp,
            target: target.to_path_buf(),
            force,
            channels,
            sequence: 0,
            buf: Vec::with_capacity(1024),
        })
    }

    fn write<T: Serialize>(&mut self, topic: &str, t_s: f64, msg: &T) -> std::io::Result<()> {
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, msg).map_err(std::io::Error::other)?;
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

    /// Record the static model's curve for the same direction; each point is logged at the
    /// time the carriage reaches its u.
    pub fn static_curve(&mut self, curve: &HoldCurve, speed_m_per_s: f64) -> std::io::Result<()> {
        for p in &curve.points {
            let kind = match p.kind {
                crate::statics::hold::PointKind::Start => "start",
                crate::statics::hold::PointKind::Sample => "sample",
                crate::statics::hold::PointKind::Event => "event",
                crate::statics::hold::PointKind::End => "end",
            };
            let msg = StaticMsg {
                u_mm: p.u_m * 1e3,
                force_n: p.force_n,
                x_mm: p.state.position.x * 1e3,
                y_mm: p.state.position.y * 1e3,
                contacts: p.contacts_label(),
                kind,
            };
            self.write(STATIC_CURVE, p.u_m / speed_m_per_s, &msg)?;
        }
        Ok(())
    }

    /// Record the rig's contact events.
    pub fn events(&mut self, events: &[RigEvent]) -> std::io::Result<()> {
        for e in events {
            let msg = EventMsg {
                t_s: e.t_s,
                u_mm: e.u_m * 1e3,
                force_n: e.force_n,
                before: &e.before,
                after: &e.after,
                changes: &e.changes,
            };
            self.write(EVENTS, e.t_s, &msg)?;
        }
        Ok(())
    }

    /// Finish the file with its metadata (`complete` = "true" or "false" among them) and publish
    /// it. Returns the final path.
    pub fn finish(
        mut self,
        mut metadata: BTreeMap<String, String>,
        complete: bool,
    ) -> Result<PathBuf, RecordError> {
        metadata.insert("complete".into(), complete.to_string());
        metadata.insert("handrig_version".into(), HANDRIG_VERSION.into());
        metadata.insert("rapier_version".into(), RAPIER_VERSION.into());
        let tmp = self.tmp.clone();
        let mcap_err = |source| RecordError::Mcap {
            path: tmp.clone(),
            source,
        };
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
                contacts: s.contacts_label(),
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
        )
    }
}

/// A recording read back: messages per topic (as JSON values, in file order) and the metadata.
#[derive(Debug, Default)]
pub struct Recording {
    pub topics: BTreeMap<String, Vec<(u64, serde_json::Value)>>,
    pub schemas: BTreeMap<String, (String, String)>,
    pub metadata: BTreeMap<String, String>,
    pub has_summary: bool,
}

/// Read a handrig MCAP recording.
pub fn read_recording(path: &Path) -> Result<Recording, RecordError> {
    let bytes = std::fs::read(path).map_err(|source| RecordError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let mcap_err = |source| RecordError::Mcap {
        path: path.to_path_buf(),
        source,
    };
    let mut rec = Recording::default();
    for m in mcap::MessageStream::new(&bytes).map_err(mcap_err)? {
        let m = m.map_err(mcap_err)?;
        let v: serde_json::Value =
            serde_json::from_slice(&m.data).map_err(|e| RecordError::Format {
                path: path.to_path_buf(),
                what: format!("message on {} is not JSON: {e}", m.channel.topic),
            })?;
        if let Some(s) = &m.channel.schema {
            rec.schemas
                .entry(m.channel.topic.clone())
                .or_insert((s.name.clone(), s.encoding.clone()));
        }
        rec.topics
            .entry(m.channel.topic.clone())
            .or_default()
            .push((m.log_time, v));
    }
    if let Some(summary) = mcap::Summary::read(&bytes).map_err(mcap_err)? {
        rec.has_summary = true;
        for idx in &summary.metadata_indexes {
            let md = mcap::read::metadata(&bytes, idx).map_err(mcap_err)?;
            if md.name == "handrig" {
                rec.metadata = md.metadata;
            }
        }
    }
    Ok(rec)
}
