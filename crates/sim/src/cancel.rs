//! Stopping a run from outside: a flag another thread sets (a language binding that saw Ctrl-C,
//! say), which a running simulation reads before every solver step; and the solver's time,
//! which the run publishes after every step for a progress line.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// A request to stop: set from any thread with [`Cancel::cancel`]; a run that is given it
/// ([`crate::Simulation::run_cancellable`], [`crate::Run::run_rows_cancellable`]) stops before
/// its next solver step with [`crate::SimError::Cancelled`]. One flag may stop many runs (a
/// sweep's); it is never reset. The run also stores its solver's time in it after every step
/// ([`Cancel::solver_time`]), so that another thread can show how far it got, also between two
/// samples.
#[derive(Debug, Default)]
pub struct Cancel {
    stop: AtomicBool,
    /// The bits of the last solver time reported.
    time: AtomicU64,
}

impl Cancel {
    /// A flag not set.
    pub const fn new() -> Self {
        Self {
            stop: AtomicBool::new(false),
            time: AtomicU64::new(0),
        }
    }

    /// Asks every run given this flag to stop.
    pub fn cancel(&self) {
        self.stop.store(true, Ordering::Relaxed);
    }

    /// Whether [`Cancel::cancel`] was called. A relaxed load: a run may take one more step
    /// after the flag is set, and it synchronizes nothing else.
    pub fn is_cancelled(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }

    /// The time the solver of a run given this flag reached with its last step \[s\] (0 before
    /// the first; with many runs, that of the last to step).
    pub fn solver_time(&self) -> f64 {
        f64::from_bits(self.time.load(Ordering::Relaxed))
    }

    /// Stores the solver's time `t` (one relaxed store per step).
    pub(crate) fn report(&self, t: f64) {
        self.time.store(t.to_bits(), Ordering::Relaxed);
    }
}
