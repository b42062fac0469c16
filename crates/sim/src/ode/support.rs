//! Pieces shared by the integrators: the weighted RMS norm, the automatic first step, and the
//! cursor that hands sample times to the caller.

use super::options::validate_problem;
use super::{OdeError, OdeSystem, Stats, Tolerances};
use nalgebra::SVector;
use std::ops::ControlFlow;

/// Root-mean-square norm of `x ./ scale` (SciPy's `norm(x / scale)`); `N > 0`.
pub(crate) fn rms_scaled<const N: usize>(x: &SVector<f64, N>, scale: &SVector<f64, N>) -> f64 {
    let sum: f64 = x
        .iter()
        .zip(scale.iter())
        .map(|(x, s)| (x / s) * (x / s))
        .sum();
    (sum / N as f64).sqrt()
}

/// Whether every component is finite.
pub(crate) fn all_finite<const N: usize>(x: &SVector<f64, N>) -> bool {
    x.iter().all(|x| x.is_finite())
}

/// Calls `sys.rhs`, counting the call and attaching `t` to an error.
pub(crate) fn eval<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t: f64,
    y: &SVector<f64, N>,
    stats: &mut Stats,
) -> Result<SVector<f64, N>, OdeError<S::Error>> {
    stats.rhs_evals += 1;
    sys.rhs(t, y).map_err(|source| OdeError::Rhs { t, source })
}

/// Automatic first step of a method whose local error is `O(h^(order+1))`: SciPy's
/// `select_initial_step` (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4), one extra
/// right-hand side call.
#[allow(clippy::too_many_arguments)]
pub(crate) fn select_initial_step<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t0: f64,
    y0: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    t1: f64,
    max_step: f64,
    order: u32,
    tol: &Tolerances,
    stats: &mut Stats,
) -> Result<f64, OdeError<S::Error>> {
    let interval = t1 - t0;
    let scale = tol.scale(y0);
    let d0 = rms_scaled(y0, &scale);
    let d1 = rms_scaled(f0, &scale);
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    let h0 = h0.min(interval);
    let y1 = y0 + f0 * h0;
    let f1 = eval(sys, t0 + h0, &y1, stats)?;
    if !all_finite(&f1) {
        // The explicit Euler probe left the region where the model is defined; trust h0.
        return Ok(h0.min(max_step));
    }
    let d2 = rms_scaled(&(f1 - f0), &scale) / h0;
    let h1 = if d1 <= 1e-15 && d2 <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d1.max(d2)).powf(1.0 / f64::from(order + 1))
    };
    Ok((100.0 * h0).min(h1).min(interval).min(max_step))
}

/// What every integrator does first: check the interval, the initial state and the samples,
/// and report the samples at `t0`. Gives the cursor over the remaining samples, or `Err(y)`, the
/// final answer, when nothing is left to integrate (`on_sample` stopped at `t0`, or the system
/// has no state).
pub(crate) fn begin<'a, E, const N: usize>(
    t0: f64,
    y0: &SVector<f64, N>,
    t1: f64,
    samples: &'a [f64],
    on_sample: &mut impl FnMut(f64, &SVector<f64, N>) -> ControlFlow<()>,
) -> Result<Result<Samples<'a>, SVector<f64, N>>, OdeError<E>> {
    validate_problem(t0, y0, t1, samples)?;
    let mut samples = Samples::new(samples);
    if let Some(y) = samples.report(t0, y0, |_| *y0, on_sample) {
        return Ok(Err(y));
    }
    if N == 0 {
        let y = samples.report(t1, y0, |_| *y0, on_sample);
        return Ok(Err(y.unwrap_or(*y0)));
    }
    Ok(Ok(samples))
}

/// Cursor over the sorted sample times of one integrator call.
pub(crate) struct Samples<'a> {
    times: &'a [f64],
    next: usize,
}

impl<'a> Samples<'a> {
    pub(crate) fn new(times: &'a [f64]) -> Self {
        Self { times, next: 0 }
    }

    /// The next sample time not yet reported.
    pub(crate) fn peek(&self) -> Option<f64> {
        self.times.get(self.next).copied()
    }

    /// Reports every pending sample time `≤ t_end` to `on_sample`: `y_end` for times equal to
    /// `t_end` (so samples at the ends of the interval get the exact states), `dense(t)` for
    /// earlier ones. Returns the reported value if `on_sample` asked to stop.
    pub(crate) fn report<const N: usize>(
        &mut self,
        t_end: f64,
        y_end: &SVector<f64, N>,
        mut dense: impl FnMut(f64) -> SVector<f64, N>,
        on_sample: &mut impl FnMut(f64, &SVector<f64, N>) -> ControlFlow<()>,
    ) -> Option<SVector<f64, N>> {
        while let Some(t) = self.peek() {
            if t > t_end {
                break;
            }
            self.next += 1;
            let y = if t == t_end { *y_end } else { dense(t) };
            if on_sample(t, &y).is_break() {
                return Some(y);
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ode::FnSystem;

    #[test]
    fn rms_norm_weights_components() {
        let x = SVector::from([3.0, 4.0]);
        let s = SVector::from([1.0, 2.0]);
        assert!((rms_scaled(&x, &s) - (13.0f64 / 2.0).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn initial_step_scales_with_the_time_constant() {
        let tol = Tolerances::new(1e-6, 1e-9);
        let mut steps = Vec::new();
        for lambda in [1.0, 1e3] {
            let mut sys = FnSystem(move |_t: f64, y: &SVector<f64, 1>| -lambda * y);
            let y0 = SVector::from([1.0]);
            let f0 = -lambda * y0;
            let mut stats = Stats::default();
            let h = select_initial_step(&mut sys, 0.0, &y0, &f0, 10.0, 1.0, 1, &tol, &mut stats);
            let h = h.unwrap();
            assert!(h > 0.0 && h <= 1.0);
            assert_eq!(stats.rhs_evals, 1);
            steps.push(h);
        }
        // d1 and d2 scale with λ and λ², so h ∝ 1/λ.
        let ratio = steps[0] / steps[1];
        assert!((ratio / 1e3 - 1.0).abs() < 1e-6, "{steps:?}");
        // Clipped by max_step and the interval.
        let mut sys = FnSystem(|_t: f64, _y: &SVector<f64, 1>| SVector::from([0.0]));
        let y0 = SVector::from([0.0]);
        let mut stats = Stats::default();
        let h = select_initial_step(&mut sys, 0.0, &y0, &y0, 1e-9, 1.0, 1, &tol, &mut stats);
        assert_eq!(h.unwrap(), 1e-9);
    }

    #[test]
    fn samples_report_end_values_exactly_and_stop_on_break() {
        let times = [0.0, 0.5, 1.0, 1.0, 2.0];
        let mut samples = Samples::new(&times);
        let y_end = SVector::from([7.0]);
        let mut seen = Vec::new();
        let mut record = |t: f64, y: &SVector<f64, 1>| {
            seen.push((t, y[0]));
            if t == 2.0 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        };
        let dense = |t: f64| SVector::from([t]);
        assert_eq!(samples.report(1.0, &y_end, dense, &mut record), None);
        assert_eq!(samples.peek(), Some(2.0));
        assert_eq!(samples.report(2.0, &y_end, dense, &mut record), Some(y_end));
        assert_eq!(samples.peek(), None);
        assert_eq!(
            seen,
            vec![(0.0, 0.0), (0.5, 0.5), (1.0, 7.0), (1.0, 7.0), (2.0, 7.0)]
        );
    }
}
