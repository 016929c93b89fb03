//! Progress of long work (pulls, work fields, direction sweeps), reported to whatever the caller
//! passes in: the CLI passes indicatif bars, a library user passes [`Silent`] (the default of
//! every request) or their own display. The numerics never reach for a global.

use std::sync::Arc;

/// Something that shows progress. Implementations must be cheap and thread-safe.
pub trait Progress: Send + Sync {
    /// A task of `total` units starts.
    fn start(&self, task: &str, total: u64) -> Arc<dyn Task>;

    /// A task of `total` items whose rate and remaining time matter (a sweep's designs); shown
    /// like any task unless the display overrides it.
    fn start_items(&self, task: &str, total: u64) -> Arc<dyn Task> {
        self.start(task, total)
    }
}

/// One running task.
pub trait Task: Send + Sync {
    /// `n` more units are done.
    fn inc(&self, n: u64);
    /// The task is over.
    fn finish(&self);
}

/// Shows nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct Silent;

impl Task for Silent {
    fn inc(&self, _n: u64) {}
    fn finish(&self) {}
}

impl Progress for Silent {
    fn start(&self, _task: &str, _total: u64) -> Arc<dyn Task> {
        Arc::new(Silent)
    }
}

/// A shared handle to a progress display, for requests that are cloned and sent across threads.
#[derive(Clone)]
pub struct SharedProgress(pub Arc<dyn Progress>);

impl std::ops::Deref for SharedProgress {
    type Target = dyn Progress;
    fn deref(&self) -> &(dyn Progress + 'static) {
        &*self.0
    }
}

impl std::fmt::Debug for SharedProgress {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("SharedProgress")
    }
}

/// The silent display as a shared handle: the default of every request.
pub fn silent() -> SharedProgress {
    SharedProgress(Arc::new(Silent))
}
