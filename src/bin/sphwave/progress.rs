//! The progress bar: simulated time against the end time, ETA, particle-steps per second.
//! Shown only on a terminal (stderr) and never with --quiet or --json.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;

/// A progress bar in milliseconds of simulated time (hidden when disabled).
pub struct Progress {
    bar: Option<ProgressBar>,
}

impl Progress {
    /// A bar to `end_time` (s), shown if `enabled` and stderr is a terminal.
    pub fn new(enabled: bool, end_time: f64, label: &str) -> Self {
        if !enabled || !std::io::stderr().is_terminal() {
            return Self { bar: None };
        }
        let bar = ProgressBar::with_draw_target(
            Some((end_time * 1000.0).round().max(1.0) as u64),
            ProgressDrawTarget::stderr(),
        );
        let style = ProgressStyle::with_template("{prefix} [{bar:30}] t = {msg} ETA {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
        bar.set_style(style);
        bar.set_prefix(label.to_string());
        Self { bar: Some(bar) }
    }

    /// Simulated time `t` (s) of `end` (s), throughput `pss` (particle-steps/s).
    pub fn update(&self, t: f64, end: f64, pss: f64) {
        if let Some(b) = &self.bar {
            b.set_position((t * 1000.0).round() as u64);
            b.set_message(format!("{t:.2}/{end:.2} s, {pss:.2e} particle-steps/s"));
        }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}
