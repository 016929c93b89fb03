//! Recordings of pull tests: MCAP (JSON messages with JSON schemas, for Foxglove and for the
//! project's own readers). A recording is written under a temporary name and appears under its
//! final name only when it is complete (or, after a failure, finished and marked incomplete);
//! an existing recording is never overwritten unless asked to.

pub mod mcap;
#[cfg(feature = "rerun")]
pub mod rerun;

use std::path::{Path, PathBuf};

/// The handrig version recorded with results.
pub const HANDRIG_VERSION: &str = env!("CARGO_PKG_VERSION");
/// The rapier2d version (from Cargo.lock) recorded with results.
pub const RAPIER_VERSION: &str = env!("HANDRIG_RAPIER_VERSION");

/// Why a recording could not be written.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}: MCAP: {source}")]
    Mcap {
        path: PathBuf,
        #[source]
        source: ::mcap::McapError,
    },
    #[error("{path}: not a handrig recording: {what}")]
    Format { path: PathBuf, what: String },
    #[error("cannot start the Rerun viewer: {what}\n{hint}")]
    Viewer { what: String, hint: String },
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
