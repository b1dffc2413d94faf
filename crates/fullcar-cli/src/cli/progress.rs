//! A progress bar for long work: on standard error, only when it is a terminal, and only once
//! the work has taken more than a second (a quick run, output piped to a file, or `--quiet`,
//! shows none).

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};

/// `--quiet`: no bar at all.
pub static QUIET: AtomicBool = AtomicBool::new(false);
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A bar counting `total` items (runs, designs).
pub struct Progress {
    bar: ProgressBar,
    start: Instant,
    shown: AtomicBool,
    terminal: bool,
}

impl Progress {
    /// A hidden bar of `total` items named `what` (`runs`, `designs`).
    pub fn new(total: usize, what: &str) -> Self {
        let bar = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::hidden());
        let template = format!("{{bar:40}} {{pos}}/{{len}} {what}, {{eta}} left");
        if let Ok(style) = ProgressStyle::with_template(&template) {
            bar.set_style(style);
        }
        Self {
            bar,
            start: Instant::now(),
            shown: AtomicBool::new(false),
            terminal: std::io::stderr().is_terminal() && !QUIET.load(Ordering::Relaxed),
        }
    }

    /// `items` more done; the bar appears on a terminal once a second has passed.
    pub fn advance(&self, items: usize) {
        self.bar.inc(items as u64);
        if self.terminal
            && self.start.elapsed() > Duration::from_secs(1)
            && !self.shown.swap(true, Ordering::Relaxed)
        {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
    }

    /// The work is done: the bar goes.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
