//! Conveniences for the tests, which state their problems with nalgebra's `SVector`: a closure
//! adapter, and one-interval drivers on top of the steppers that hand the solution at sorted
//! sample times to a callback (the loop a caller of the crate writes itself).
#![allow(dead_code)]

use mobman_ode::{Bdf, BdfOptions, OdeError, OdeSystem, Rk4, Stats, Stepper};
use nalgebra::SVector;
use std::convert::Infallible;
use std::ops::ControlFlow;

/// A closure `|t, &y| -> y'` on `SVector<f64, N>` as an infallible [`OdeSystem`].
pub struct Fixed<const N: usize, F>(pub F);

impl<const N: usize, F> OdeSystem for Fixed<N, F>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    type Error = Infallible;

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Infallible> {
        dy.copy_from_slice((self.0)(t, &SVector::from_column_slice(y)).as_slice());
        Ok(())
    }
}

type Solution<const N: usize, E> = Result<(SVector<f64, N>, Stats), OdeError<E>>;

/// [`Bdf`] over one interval with `SVector` states: `on_sample(t, y)` at every time of the
/// sorted `samples` in `[t0, t1]` (see [`drive`]).
pub fn bdf<const N: usize, S: OdeSystem>(
    sys: &mut S,
    t0: f64,
    y0: SVector<f64, N>,
    t1: f64,
    samples: &[f64],
    opts: &BdfOptions,
    on_sample: impl FnMut(f64, &SVector<f64, N>) -> ControlFlow<()>,
) -> Solution<N, S::Error> {
    interval(t0, t1)?;
    let mut cursor = Samples::new(samples);
    let mut on_sample = on_sample;
    if let Some(y) = cursor.report_at_start(t0, &y0, &mut on_sample) {
        return Ok((y, Stats::default()));
    }
    let mut solver = Bdf::new(sys, t0, y0.as_slice(), opts)?;
    solver.set_stop_time(t1);
    drive(&mut solver, sys, t1, &mut cursor, false, &mut on_sample)
}

/// [`Rk4`] of step `dt` over one interval with `SVector` states. A sample time between grid
/// points ends a (shorter) step there, so every sample value comes from the integration itself
/// and the grid, hence the global `O(dt⁴)` error, does not depend on the samples.
pub fn rk4_fixed<const N: usize, S: OdeSystem>(
    sys: &mut S,
    t0: f64,
    y0: SVector<f64, N>,
    t1: f64,
    dt: f64,
    samples: &[f64],
    on_sample: impl FnMut(f64, &SVector<f64, N>) -> ControlFlow<()>,
) -> Solution<N, S::Error> {
    // The interval first, so that a bad one is reported as such whatever `dt` is.
    interval(t0, t1)?;
    let mut stepper = Rk4::new(t0, y0.as_slice(), dt)?;
    let mut cursor = Samples::new(samples);
    let mut on_sample = on_sample;
    if let Some(y) = cursor.report_at_start(t0, &y0, &mut on_sample) {
        return Ok((y, Stats::default()));
    }
    drive(&mut stepper, sys, t1, &mut cursor, true, &mut on_sample)
}

/// A finite interval with `t1 > t0`.
fn interval<E>(t0: f64, t1: f64) -> Result<(), OdeError<E>> {
    if t0.is_finite() && t1.is_finite() && t1 > t0 {
        Ok(())
    } else {
        Err(OdeError::InvalidInterval { t0, t1 })
    }
}

/// Steps `stepper` to `t1`, reporting the samples after each step from its dense output; with
/// `stop_at_samples`, every step also ends at the next sample time. Returns the state at
/// exactly `t1`, or at the sample where `on_sample` broke, and the work done.
fn drive<const N: usize, M: Stepper, S: OdeSystem>(
    stepper: &mut M,
    sys: &mut S,
    t1: f64,
    samples: &mut Samples<'_>,
    stop_at_samples: bool,
    on_sample: &mut impl FnMut(f64, &SVector<f64, N>) -> ControlFlow<()>,
) -> Solution<N, S::Error> {
    let mut y = SVector::<f64, N>::zeros();
    while stepper.t() < t1 {
        if stop_at_samples {
            stepper.set_stop_time(samples.peek().map_or(t1, |t| t.min(t1)));
        }
        let t = stepper.step(sys)?;
        while let Some(t_sample) = samples.peek().filter(|&t_sample| t_sample <= t) {
            samples.next += 1;
            stepper.interpolate(t_sample, y.as_mut_slice());
            if on_sample(t_sample, &y).is_break() {
                return Ok((y, stepper.stats()));
            }
        }
    }
    Ok((SVector::from_column_slice(stepper.state()), stepper.stats()))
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
    fn report_at_start<const N: usize>(
        &mut self,
        t0: f64,
        y0: &SVector<f64, N>,
        on_sample: &mut impl FnMut(f64, &SVector<f64, N>) -> ControlFlow<()>,
    ) -> Option<SVector<f64, N>> {
        while let Some(t) = self.peek().filter(|&t| t <= t0 || N == 0) {
            self.next += 1;
            if on_sample(t, y0).is_break() {
                return Some(*y0);
            }
        }
        (N == 0).then_some(*y0)
    }
}
