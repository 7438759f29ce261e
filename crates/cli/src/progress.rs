//! Progress bars on standard error, hidden when it is not a terminal.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A bar of `total` steps with `message`, drawn only on a terminal.
pub fn bar(total: u64, message: &str) -> ProgressBar {
    let pb = ProgressBar::with_draw_target(
        Some(total),
        if std::io::stderr().is_terminal() {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        },
    );
    if let Ok(style) = ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} {elapsed}") {
        pb.set_style(style.progress_chars("=> "));
    }
    pb.set_message(message.to_string());
    pb
}

/// An observer of the design search that draws one bar per stage on standard error.
#[derive(Default)]
pub struct BarObserver {
    bar: std::sync::Mutex<Option<ProgressBar>>,
    /// Also print a line per stage when standard error is not a terminal (long runs).
    lines: bool,
}

impl BarObserver {
    /// An observer that, off a terminal, prints one line as each stage starts.
    pub fn with_stage_lines() -> BarObserver {
        BarObserver {
            bar: std::sync::Mutex::new(None),
            lines: !std::io::stderr().is_terminal(),
        }
    }

    /// Remove the last bar.
    pub fn clear(&self) {
        if let Ok(mut b) = self.bar.lock()
            && let Some(pb) = b.take()
        {
            pb.finish_and_clear();
        }
    }
}

impl sidenotch_optimizer::Observer for BarObserver {
    fn stage(&self, name: &str, total: u64) {
        self.clear();
        if self.lines {
            if total > 0 {
                eprintln!("{name}: {total} evaluations");
            } else {
                eprintln!("{name}");
            }
        }
        if let Ok(mut b) = self.bar.lock() {
            *b = Some(bar(total, name));
        }
    }

    fn advance(&self, count: u64) {
        if let Ok(b) = self.bar.lock()
            && let Some(pb) = b.as_ref()
        {
            pb.inc(count);
        }
    }

    fn finish_stage(&self) {
        self.clear();
    }
}
