//! Stopping a run from outside: a flag another thread sets (a language binding that saw Ctrl-C,
//! say), which a running simulation reads before every solver step.

use std::sync::atomic::{AtomicBool, Ordering};

/// A request to stop: set from any thread with [`Cancel::cancel`]; a run that is given it
/// ([`crate::Simulation::run_cancellable`], [`crate::Run::run_rows_cancellable`]) stops before
/// its next solver step with [`crate::SimError::Cancelled`]. One flag may stop many runs (a
/// sweep's); it is never reset.
#[derive(Debug, Default)]
pub struct Cancel(AtomicBool);

impl Cancel {
    /// A flag not set.
    pub const fn new() -> Self {
        Self(AtomicBool::new(false))
    }

    /// Asks every run given this flag to stop.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether [`Cancel::cancel`] was called. A relaxed load: a run may take one more step
    /// after the flag is set, and it synchronizes nothing else.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}
