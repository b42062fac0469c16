//! Ctrl-C during a run or a sweep: the work goes on a worker thread without the GIL, and the
//! calling thread wakes every [`PERIOD`] to let Python handle its signals. When a handler
//! raises (KeyboardInterrupt, from Python's default SIGINT handler), the work is cancelled
//! through its [`Cancel`] flag, waited for, and the exception raised, with nothing returned.

use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::Duration;

use mobman_sim::Cancel;
use pyo3::prelude::*;

/// How often the calling thread looks for signals: prompt for a person at the keyboard, and
/// a wake-up that costs nothing next to the run (it is not in the run's loop at all).
const PERIOD: Duration = Duration::from_millis(50);

/// Runs `work` with a cancellation flag on a worker thread, without the GIL, while this thread
/// runs Python's signal handlers every [`PERIOD`]; `work`'s result, or the handler's exception
/// once `work` has stopped. Python runs signal handlers on its main thread only, so elsewhere
/// this is `work` on another thread.
pub fn interruptible<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&Cancel) -> T + Send,
) -> PyResult<T> {
    let cancel = Cancel::new();
    std::thread::scope(|scope| {
        let (send, mut done) = mpsc::channel();
        let cancel = &cancel;
        let worker = scope.spawn(move || {
            // The receiver is gone only if this thread unwound: nothing to tell.
            let _ = send.send(work(cancel));
        });
        // A channel wakes the waiting thread as soon as the work is done: a short run is not
        // held up to the next period.
        let wait = |py: Python<'_>, done: mpsc::Receiver<T>, period: Option<Duration>| {
            py.detach(move || {
                let got = match period {
                    Some(period) => done.recv_timeout(period),
                    None => done.recv().map_err(|_| RecvTimeoutError::Disconnected),
                };
                (done, got)
            })
        };
        loop {
            let got;
            (done, got) = wait(py, done, Some(PERIOD));
            match got {
                Ok(value) => return Ok(value),
                Err(RecvTimeoutError::Timeout) => {
                    if let Err(raised) = py.check_signals() {
                        cancel.cancel();
                        // Stops before the next solver step, or after a sweep's check.
                        let _ = wait(py, done, None);
                        return Err(raised);
                    }
                }
                // The worker panicked: its panic goes on here (PyO3 raises it as
                // PanicException).
                Err(RecvTimeoutError::Disconnected) => match worker.join() {
                    Err(panic) => std::panic::resume_unwind(panic),
                    Ok(()) => unreachable!("the worker sends its result before it ends"),
                },
            }
        }
    })
}
