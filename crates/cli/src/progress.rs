//! A progress line on a terminal, for `mobman run` and `mobman sweep`: redrawn in place at most
//! ten times a second, cleared at the end, and nothing at all when stderr is not a terminal.

use std::io::IsTerminal;
use std::sync::mpsc;
use std::time::{Duration, Instant};

use mobman_sim::Cancel;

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

/// How long a single run goes on before its progress line appears: a run of a few seconds
/// prints only its summary.
pub const SHOW_AFTER: Duration = Duration::from_secs(2);

/// Runs `run`, which simulates `duration` seconds with `cancel` as its flag, and meanwhile shows
/// on a terminal (unless `quiet`), once it has taken [`SHOW_AFTER`], the solver's time read
/// from `cancel` and the time taken: a thread redraws it, so that it moves between two samples
/// too (a stiff run's slow steps, say).
pub fn while_running<T>(quiet: bool, duration: f64, cancel: &Cancel, run: impl FnOnce() -> T) -> T {
    let mut progress = Progress::new(quiet);
    if !progress.enabled() {
        return run();
    }
    let start = Instant::now();
    let (done, finished) = mpsc::channel::<()>();
    std::thread::scope(|scope| {
        scope.spawn(move || {
            // Wakes at every period, and at once when `run` is over (the sender dropped).
            while let Err(mpsc::RecvTimeoutError::Timeout) = finished.recv_timeout(PERIOD) {
                let elapsed = start.elapsed();
                if elapsed >= SHOW_AFTER {
                    progress.show(|| {
                        format!(
                            "simulating: t = {:.6} s of {duration} s ({:.0} s)",
                            cancel.solver_time(),
                            elapsed.as_secs_f64()
                        )
                    });
                }
            }
            progress.finish();
        });
        let result = run();
        drop(done);
        result
    })
}
