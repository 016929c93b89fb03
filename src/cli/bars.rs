//! Progress bars: indicatif on stderr, hidden by indicatif when stderr is not a terminal.

use handrig::progress::{Progress, SharedProgress, Task};
use std::sync::Arc;

/// The bars of one process.
pub struct Bars(indicatif::MultiProgress);

struct Bar(indicatif::ProgressBar);

impl Task for Bar {
    fn inc(&self, n: u64) {
        self.0.inc(n);
    }
    fn finish(&self) {
        self.0.finish_and_clear();
    }
}

impl Progress for Bars {
    fn start(&self, task: &str, total: u64) -> Arc<dyn Task> {
        self.bar(task, total, "{msg:>18} [{bar:40}] {percent:>3}% {elapsed}")
    }

    fn start_items(&self, task: &str, total: u64) -> Arc<dyn Task> {
        self.bar(
            task,
            total,
            "{msg:>10} [{bar:30}] {human_pos}/{human_len} {per_sec} ETA {eta} ({elapsed})",
        )
    }
}

impl Bars {
    fn bar(&self, task: &str, total: u64, template: &str) -> Arc<dyn Task> {
        let pb = self.0.add(indicatif::ProgressBar::new(total));
        if let Ok(style) = indicatif::ProgressStyle::with_template(template) {
            pb.set_style(style.progress_chars("=> "));
        }
        pb.set_message(task.to_string());
        Arc::new(Bar(pb))
    }

    /// Bars on stderr, as a shared progress display.
    pub fn shared() -> SharedProgress {
        SharedProgress(Arc::new(Bars(indicatif::MultiProgress::with_draw_target(
            indicatif::ProgressDrawTarget::stderr(),
        ))))
    }
}
