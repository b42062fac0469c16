//! Where the integration of a run stops and restarts: the references' jumps and the
//! controller's ticks.

use super::Simulation;

impl<const N: usize, const W: usize> Simulation<N, W> {
    /// Where integration restarts: 0, the references' discontinuities, the controller's ticks
    /// (with sensing) and the end, sorted, a tick within round-off of a jump merged with it.
    pub(super) fn boundaries(&self) -> Vec<Boundary> {
        let mut bounds = vec![Boundary {
            t: 0.0,
            jump: false,
            tick: self.sensing.map(|_| 0),
        }];
        // A sampled-data controller's jumps change only its commands at its ticks: the plant's
        // rate between two ticks is smooth.
        let jumps = match self.sensing {
            Some(_) => Vec::new(),
            None => self
                .controller
                .references
                .platform
                .discontinuities(self.duration),
        };
        let mut jumps = jumps.into_iter().peekable();
        let period = self.sensing.map_or(f64::INFINITY, |s| 1.0 / s.rate);
        let mut k = 1u64;
        loop {
            let tick = k as f64 * period;
            let tick = (tick < self.duration).then_some(tick);
            let jump = jumps.peek().copied();
            let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
            // (time, whether the references jump there, the tick there).
            let (t, jump, tick) = match (tick, jump) {
                (Some(t), Some(j)) if same(t, j) => {
                    jumps.next();
                    (j, true, Some(k))
                }
                (Some(t), Some(j)) if t < j => (t, false, Some(k)),
                (_, Some(j)) => {
                    jumps.next();
                    (j, true, None)
                }
                (Some(t), None) => (t, false, Some(k)),
                (None, None) => break,
            };
            k += u64::from(tick.is_some());
            bounds.push(Boundary { t, jump, tick });
        }
        if bounds.last().is_none_or(|b| b.t < self.duration) {
            bounds.push(Boundary {
                t: self.duration,
                jump: false,
                tick: None,
            });
        }
        bounds
    }
}

/// A time where integration restarts.
#[derive(Clone, Copy, Debug)]
pub(super) struct Boundary {
    pub(super) t: f64,
    /// The references jump here (a new smooth piece starts).
    pub(super) jump: bool,
    /// The controller samples here (tick index).
    pub(super) tick: Option<u64>,
}
