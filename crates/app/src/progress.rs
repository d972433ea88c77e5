//! How far a long job is: a bar when standard error is a terminal, else a line now and then
//! (logs, CI and pipes see progress too instead of a silent minute).

use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Seconds between two progress lines when standard error is not a terminal.
const LINE_INTERVAL: Duration = Duration::from_secs(5);

/// Progress of a job of `total` steps.
pub struct Progress {
    label: String,
    bar: Option<indicatif::ProgressBar>,
    /// (when the last line was printed, the last position) for the line mode.
    lines: Mutex<(Instant, u64)>,
    total: Mutex<u64>,
    started: Instant,
}

impl Progress {
    /// A job called `label` (e.g. "render") of `total` steps.
    pub fn new(label: &str, total: u64) -> Progress {
        let bar = std::io::stderr().is_terminal().then(|| indicatif::ProgressBar::new(total));
        let now = Instant::now();
        Progress {
            label: label.to_string(),
            bar,
            lines: Mutex::new((now, 0)),
            total: Mutex::new(total.max(1)),
            started: now,
        }
    }

    /// `done` of `total` steps (the total may change as the job learns it), with `detail` for
    /// the line mode (what was just finished).
    pub fn set(&self, done: u64, total: u64, detail: &str) {
        if let Ok(mut t) = self.total.lock() {
            *t = total.max(1);
        }
        if let Some(b) = &self.bar {
            b.set_length(total.max(1));
            b.set_position(done);
            return;
        }
        let Ok(mut l) = self.lines.lock() else { return };
        let last = done >= total;
        if last || l.0.elapsed() >= LINE_INTERVAL || (l.1 == 0 && done > 0 && total <= 50) {
            let pct = 100.0 * done as f64 / total.max(1) as f64;
            let sep = if detail.is_empty() { "" } else { ": " };
            eprintln!(
                "{}: {done}/{total} ({pct:.0} %, {:.0} s){sep}{detail}",
                self.label,
                self.started.elapsed().as_secs_f64()
            );
            *l = (Instant::now(), done);
        }
    }

    /// Ends the bar (the line mode has said its last line).
    pub fn finish(self) {
        if let Some(b) = self.bar {
            b.finish_and_clear();
        }
    }
}

/// Says on standard error that a stage of a job begins (`render: drawing 1280×720`), so a long
/// single job is never silent.
pub fn stage(label: &str, what: &str) {
    eprintln!("{label}: {what}");
}
