//! Progress of long work (pulls, work fields, direction sweeps), reported to whatever the
//! program installs (the CLI shows indicatif bars on a terminal); nothing by default.

use std::sync::{Arc, OnceLock};

/// Something that shows progress. Implementations must be cheap and thread-safe.
pub trait Progress: Send + Sync {
    /// A task of `total` units starts.
    fn start(&self, task: &str, total: u64) -> Arc<dyn Task>;
}

/// One running task.
pub trait Task: Send + Sync {
    /// `n` more units are done.
    fn inc(&self, n: u64);
    /// The task is over.
    fn finish(&self);
}

struct Silent;

impl Task for Silent {
    fn inc(&self, _n: u64) {}
    fn finish(&self) {}
}

static SINK: OnceLock<Box<dyn Progress>> = OnceLock::new();

/// Install the progress display (once per process).
pub fn install(p: Box<dyn Progress>) {
    let _ = SINK.set(p);
}

/// Start a task; a silent one when nothing is installed.
pub fn start(task: &str, total: u64) -> Arc<dyn Task> {
    match SINK.get() {
        Some(p) => p.start(task, total),
        None => Arc::new(Silent),
    }
}
