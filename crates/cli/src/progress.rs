//! A progress line on a terminal, for `mobman run` and `mobman sweep`: redrawn in place at most
//! ten times a second, cleared at the end, and nothing at all when stderr is not a terminal.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// How often the line may be redrawn.
pub const PERIOD: Duration = Duration::from_millis(100);

/// The progress line of one command.
pub struct Progress {
    enabled: bool,
    last: Instant,
}

impl Progress {
    /// A line shown unless `quiet` or stderr is not a terminal.
    pub fn new(quiet: bool) -> Self {
        Self {
            enabled: !quiet && std::io::stderr().is_terminal(),
            last: Instant::now(),
        }
    }

    /// Whether the line is shown.
    pub fn enabled(&self) -> bool {
        self.enabled
    }

    /// Redraws the line with `text` if [`PERIOD`] has passed since the last time; `text` is
    /// only formatted then.
    pub fn show(&mut self, text: impl FnOnce() -> String) {
        if self.enabled && self.last.elapsed() >= PERIOD {
            self.last = Instant::now();
            eprint!("\r  {}   ", text());
        }
    }

    /// Clears the line.
    pub fn finish(&self) {
        if self.enabled {
            eprint!("\r{:70}\r", "");
        }
    }
}
