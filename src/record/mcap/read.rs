//! Reading a handrig MCAP recording back, with the official `mcap` reader.

use crate::record::RecordError;
use std::collections::BTreeMap;
use std::path::Path;

/// A recording read back: messages per topic (JSON values, or the bytes of other encodings, in
/// file order) and the metadata.
#[derive(Debug, Default)]
pub struct Recording {
    /// Per JSON topic, (log time in ns, message) in file order.
    pub topics: BTreeMap<String, Vec<(u64, serde_json::Value)>>,
    /// Per topic of another message encoding (the 3D scene's protobuf), (log time in ns, the
    /// message's bytes) in file order.
    pub binary: BTreeMap<String, Vec<(u64, Vec<u8>)>>,
    /// Per topic, its message encoding (`json`, `protobuf`).
    pub message_encodings: BTreeMap<String, String>,
    /// Per topic, (schema name, schema encoding).
    pub schemas: BTreeMap<String, (String, String)>,
    /// The `handrig` metadata record.
    pub metadata: BTreeMap<String, String>,
    /// Whether the file has a summary section (it is finished).
    pub has_summary: bool,
    /// The attachments, by name.
    pub attachments: BTreeMap<String, Vec<u8>>,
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
        if let Some(s) = &m.channel.schema {
            rec.schemas
                .entry(m.channel.topic.clone())
                .or_insert((s.name.clone(), s.encoding.clone()));
        }
        rec.message_encodings
            .entry(m.channel.topic.clone())
            .or_insert(m.channel.message_encoding.clone());
        if m.channel.message_encoding != "json" {
            rec.binary
                .entry(m.channel.topic.clone())
                .or_default()
                .push((m.log_time, m.data.into_owned()));
            continue;
        }
        let v: serde_json::Value =
            serde_json::from_slice(&m.data).map_err(|e| RecordError::Format {
                path: path.to_path_buf(),
                what: format!("message on {} is not JSON: {e}", m.channel.topic),
            })?;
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
        for idx in &summary.attachment_indexes {
            let a = mcap::read::attachment(&bytes, idx).map_err(mcap_err)?;
            rec.attachments.insert(a.name, a.data.into_owned());
        }
    }
    Ok(rec)
}
