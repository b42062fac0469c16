//! One-interval conveniences on top of the steppers: [`bdf`] and [`rk4_fixed`] integrate
//! `[t0, t1]` and hand the solution at sorted sample times to a callback.

use crate::options::validate_problem;
use crate::{Bdf, BdfOptions, OdeError, OdeSystem, Rk4, Stats, Stepper};
use std::ops::ControlFlow;

/// Largest number of grid steps [`rk4_fixed`] accepts for one call.
pub const RK4_MAX_STEPS: u64 = 10_000_000_000;

/// Integrates the stiff system `sys` from `(t0, y0)` to `t1 > t0` with a [`Bdf`] stepper,
/// calling `on_sample(t, y)` at every time of `samples`.
///
/// `samples` must be sorted (repeats allowed) and lie in `[t0, t1]`. Samples equal to `t0`
/// get `y0` exactly, samples at the end of a step (`t1` included) the step's state, and the
/// others the dense output of the step containing them ([`Bdf::interpolate`]). The step
/// sequence does not depend on the samples. Returns the state at exactly `t1` and the work
/// done. If `on_sample` returns [`ControlFlow::Break`] at the sample time `t_s`, the
/// integration stops there and `y(t_s)` is returned instead.
///
/// # Errors
/// * [`OdeError::InvalidInterval`], [`OdeError::InvalidSample`], [`OdeError::InvalidOption`]
///   before anything is evaluated;
/// * the errors of [`Bdf::new`] and [`Bdf::step`].
pub fn bdf<S: OdeSystem>(
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    t1: f64,
    samples: &[f64],
    options: &BdfOptions,
    on_sample: impl FnMut(f64, &[f64]) -> ControlFlow<()>,
) -> Result<(Vec<f64>, Stats), OdeError<S::Error>> {
    options.validate()?;
    validate_problem(t0, y0, t1, samples)?;
    let mut on_sample = on_sample;
    let mut cursor = Samples::new(samples);
    if let Some(y) = cursor.report_at_start(t0, y0, &mut on_sample) {
        return Ok((y, Stats::default()));
    }
    let mut solver = Bdf::new(sys, t0, y0, options)?;
    solver.set_stop_time(t1);
    drive(&mut solver, sys, t1, &mut cursor, false, &mut on_sample)
}

/// Integrates `sys` from `(t0, y0)` to `t1 > t0` with an [`Rk4`] stepper of step `dt`, calling
/// `on_sample(t, y)` at every time of `samples`.
///
/// A sample time between grid points ends a (shorter) step there, so every sample value comes
/// from the integration itself (no interpolation) and the grid, hence the global `O(dt⁴)`
/// error, does not depend on the samples. The last step is shortened to end at `t1` exactly.
/// `samples` and the early stop by [`ControlFlow::Break`] behave as for [`bdf`].
///
/// # Errors
/// [`OdeError::InvalidOption`] for `dt` not finite and `> 0` or more than
/// [`RK4_MAX_STEPS`] steps; the interval and sample errors of [`bdf`]; the errors of
/// [`Rk4::step`].
pub fn rk4_fixed<S: OdeSystem>(
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    t1: f64,
    dt: f64,
    samples: &[f64],
    on_sample: impl FnMut(f64, &[f64]) -> ControlFlow<()>,
) -> Result<(Vec<f64>, Stats), OdeError<S::Error>> {
    // The problem first, so that a bad interval is reported as such whatever `dt` is.
    validate_problem(t0, y0, t1, samples)?;
    let mut stepper = Rk4::new(t0, y0, dt)?;
    if (t1 - t0) / dt > RK4_MAX_STEPS as f64 {
        return Err(OdeError::InvalidOption {
            name: "dt",
            value: dt,
            expected: "a step giving at most 1e10 steps over [t0, t1]",
        });
    }
    let mut on_sample = on_sample;
    let mut cursor = Samples::new(samples);
    if let Some(y) = cursor.report_at_start(t0, y0, &mut on_sample) {
        return Ok((y, Stats::default()));
    }
    drive(&mut stepper, sys, t1, &mut cursor, true, &mut on_sample)
}

/// Steps `stepper` to `t1`, reporting the samples after each step; with `stop_at_samples`,
/// every step also ends at the next sample time.
fn drive<M: Stepper, S: OdeSystem>(
    stepper: &mut M,
    sys: &mut S,
    t1: f64,
    samples: &mut Samples<'_>,
    stop_at_samples: bool,
    on_sample: &mut impl FnMut(f64, &[f64]) -> ControlFlow<()>,
) -> Result<(Vec<f64>, Stats), OdeError<S::Error>> {
    let mut y = stepper.state().to_vec();
    while stepper.t() < t1 {
        if stop_at_samples {
            stepper.set_stop_time(samples.peek().map_or(t1, |t| t.min(t1)));
        }
        let t = stepper.step(sys)?;
        while let Some(t_sample) = samples.peek().filter(|&t_sample| t_sample <= t) {
            samples.next += 1;
            stepper.interpolate(t_sample, &mut y);
            if on_sample(t_sample, &y).is_break() {
                return Ok((y, stepper.stats()));
            }
        }
    }
    y.copy_from_slice(stepper.state());
    Ok((y, stepper.stats()))
}

/// Cursor over the sorted sample times of one call.
struct Samples<'a> {
    times: &'a [f64],
    next: usize,
}

impl<'a> Samples<'a> {
    fn new(times: &'a [f64]) -> Self {
        Self { times, next: 0 }
    }

    /// The next sample time not yet reported.
    fn peek(&self) -> Option<f64> {
        self.times.get(self.next).copied()
    }

    /// Reports the samples at `t0` with `y0`; gives `y0` if `on_sample` stopped there or the
    /// system has no state (then every sample gets the empty state).
    fn report_at_start(
        &mut self,
        t0: f64,
        y0: &[f64],
        on_sample: &mut impl FnMut(f64, &[f64]) -> ControlFlow<()>,
    ) -> Option<Vec<f64>> {
        while let Some(t) = self.peek().filter(|&t| t <= t0 || y0.is_empty()) {
            self.next += 1;
            if on_sample(t, y0).is_break() {
                return Some(y0.to_vec());
            }
        }
        y0.is_empty().then(Vec::new)
    }
}
