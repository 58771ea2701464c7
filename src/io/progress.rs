//! A progress bar on standard error for work that can run long (a
//! simulation with many substeps): it appears once the work has run for
//! [`SHOW_AFTER`], so that a short run prints nothing, and indicatif draws
//! it only when standard error is a terminal, so that logs and pipes stay
//! clean.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::cell::Cell;
use std::time::{Duration, Instant};

/// How long work runs before its bar appears.
pub const SHOW_AFTER: Duration = Duration::from_secs(2);

/// The bar's resolution: positions in thousandths of the work.
const STEPS: u64 = 1000;

/// Progress through an interval of simulated time, `t0..t1` (s).
pub struct Progress {
    bar: ProgressBar,
    span: (f64, f64),
    started: Instant,
    shown: Cell<bool>,
}

impl Progress {
    /// A bar for `what` ("simulating") over `t0..t1`, hidden until
    /// [`SHOW_AFTER`] has passed.
    pub fn over(what: &str, t0: f64, t1: f64) -> Self {
        let bar = ProgressBar::with_draw_target(Some(STEPS), ProgressDrawTarget::hidden());
        let template = format!("{what} {{bar:40}} {{percent:>3}}% (t = {{msg}} s), {{elapsed}} of about {{duration}}");
        if let Ok(style) = ProgressStyle::with_template(&template) {
            bar.set_style(style);
        }
        Progress { bar, span: (t0, t1), started: Instant::now(), shown: Cell::new(false) }
    }

    /// The work has reached time `t`.
    pub fn at(&self, t: f64) {
        let (t0, t1) = self.span;
        let fraction = if t1 > t0 { ((t - t0) / (t1 - t0)).clamp(0.0, 1.0) } else { 1.0 };
        let position = (fraction * STEPS as f64) as u64;
        if position == self.bar.position() {
            return;
        }
        if !self.shown.get() && self.started.elapsed() >= SHOW_AFTER {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
            self.shown.set(true);
        }
        self.bar.set_message(format!("{t:.3}"));
        self.bar.set_position(position);
    }
}

impl Drop for Progress {
    /// The bar leaves the terminal when the work ends, however it ends.
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}
