//! Pieces shared by the integrators: the weighted RMS norm, the counted right-hand side call,
//! and the automatic first step.

use crate::{OdeError, OdeSystem, Stats, Tolerances};

/// Root-mean-square norm of `x ./ scale` (SciPy's `norm(x / scale)`); 0 for an empty state.
pub(crate) fn rms_scaled(x: &[f64], scale: &[f64]) -> f64 {
    rms_scaled_by(x, 1.0, scale)
}

/// [`rms_scaled`] of `factor · x`, without forming it.
pub(crate) fn rms_scaled_by(x: &[f64], factor: f64, scale: &[f64]) -> f64 {
    let sum: f64 = x
        .iter()
        .zip(scale)
        .map(|(x, s)| {
            let x = x * factor;
            (x / s) * (x / s)
        })
        .sum();
    (sum / x.len().max(1) as f64).sqrt()
}

/// Whether every component is finite.
pub(crate) fn all_finite(x: &[f64]) -> bool {
    x.iter().all(|x| x.is_finite())
}

/// Checks a (re)start at `(t, y)` of a stepper of state size `n` whose stop time is `t_stop`:
/// a finite time and a finite state.
///
/// # Panics
/// If `y.len()` is not `n`.
pub(crate) fn check_start<E>(t: f64, y: &[f64], n: usize, t_stop: f64) -> Result<(), OdeError<E>> {
    assert_eq!(
        y.len(),
        n,
        "the state size is fixed when the stepper is made"
    );
    if !t.is_finite() {
        return Err(OdeError::InvalidInterval { t0: t, t1: t_stop });
    }
    if !all_finite(y) {
        return Err(OdeError::NonFinite { t });
    }
    Ok(())
}

/// A step may start at `t` only before the stop time.
pub(crate) fn check_before_stop<E>(t: f64, t_stop: f64) -> Result<(), OdeError<E>> {
    if t < t_stop {
        Ok(())
    } else {
        Err(OdeError::InvalidInterval { t0: t, t1: t_stop })
    }
}

/// The step-size floor of an adaptive stepper at `t` on its way to `t_stop`: `10 ε` of the larger
/// of `|t|` and a finite `|t_stop|`, and at least `min_step`. Below it a step no longer changes
/// the last digits of the stop time: more than 10¹⁴ of them would be needed to get there, so the
/// step size has collapsed (near t = 0, `10 ε |t|` alone would let it shrink without bound).
pub(crate) fn step_floor(t: f64, t_stop: f64, min_step: f64) -> f64 {
    let scale = if t_stop.is_finite() {
        t.abs().max(t_stop.abs())
    } else {
        t.abs()
    };
    (10.0 * f64::EPSILON * scale)
        .max(min_step)
        .max(f64::MIN_POSITIVE)
}

/// Checks a trial step size `h` at `t` against the floor `floor`: [`OdeError::NonFinite`] if
/// `h` is not a number (it came from NaN or infinite intermediate values) or if the step had to
/// shrink because of such values (`non_finite`), [`OdeError::StepSizeTooSmall`] if it is below
/// the floor for another reason.
pub(crate) fn check_step<E>(
    t: f64,
    h: f64,
    floor: f64,
    non_finite: bool,
) -> Result<(), OdeError<E>> {
    if h >= floor {
        Ok(())
    } else if h.is_nan() || non_finite {
        Err(OdeError::NonFinite { t })
    } else {
        Err(OdeError::StepSizeTooSmall { t, h })
    }
}

/// Calls `sys.rhs`, counting the call and attaching `t` to an error.
pub(crate) fn eval<S: OdeSystem>(
    sys: &mut S,
    t: f64,
    y: &[f64],
    dy: &mut [f64],
    stats: &mut Stats,
) -> Result<(), OdeError<S::Error>> {
    stats.rhs_evals += 1;
    sys.rhs(t, y, dy)
        .map_err(|source| OdeError::Rhs { t, source })
}

/// Scratch of [`select_initial_step`]: three state-sized vectors.
pub(crate) struct InitialStepScratch {
    pub(crate) scale: Vec<f64>,
    pub(crate) y1: Vec<f64>,
    pub(crate) f1: Vec<f64>,
}

impl InitialStepScratch {
    pub(crate) fn new(n: usize) -> Self {
        Self {
            scale: vec![0.0; n],
            y1: vec![0.0; n],
            f1: vec![0.0; n],
        }
    }
}

/// Automatic first step of a method whose local error is `O(h^(order+1))` over at most
/// `interval`: SciPy's `select_initial_step` (Hairer, Nørsett & Wanner, *Solving ODEs I*,
/// §II.4), one extra right-hand side call.
#[allow(clippy::too_many_arguments)]
pub(crate) fn select_initial_step<S: OdeSystem>(
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    f0: &[f64],
    interval: f64,
    max_step: f64,
    order: u32,
    tol: &Tolerances,
    scratch: &mut InitialStepScratch,
    stats: &mut Stats,
) -> Result<f64, OdeError<S::Error>> {
    let InitialStepScratch { scale, y1, f1 } = scratch;
    tol.scale(y0, scale);
    let d0 = rms_scaled(y0, scale);
    let d1 = rms_scaled(f0, scale);
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    let h0 = h0.min(interval);
    for ((y1, y0), f0) in y1.iter_mut().zip(y0).zip(f0) {
        *y1 = y0 + f0 * h0;
    }
    eval(sys, t0 + h0, y1, f1, stats)?;
    if !all_finite(f1) {
        // The explicit Euler probe left the region where the model is defined; trust h0.
        return Ok(h0.min(max_step));
    }
    for (f1, f0) in f1.iter_mut().zip(f0) {
        *f1 -= f0;
    }
    let d2 = rms_scaled(f1, scale) / h0;
    let h1 = if d1 <= 1e-15 && d2 <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d1.max(d2)).powf(1.0 / f64::from(order + 1))
    };
    Ok((100.0 * h0).min(h1).min(interval).min(max_step))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::FnSystem;

    #[test]
    fn rms_norm_weights_components() {
        let (x, s) = ([3.0, 4.0], [1.0, 2.0]);
        assert!((rms_scaled(&x, &s) - (13.0f64 / 2.0).sqrt()).abs() < 1e-15);
        assert_eq!(rms_scaled_by(&x, 2.0, &s), rms_scaled(&[6.0, 8.0], &s));
        assert_eq!(rms_scaled(&[], &[]), 0.0);
    }

    #[test]
    fn the_floor_follows_the_stop_time_and_a_nan_step_is_no_step() {
        let eps10 = 10.0 * f64::EPSILON;
        assert_eq!(step_floor(0.0, 2.0, 0.0), 2.0 * eps10);
        assert_eq!(step_floor(4.0, 2.0, 0.0), 4.0 * eps10);
        assert_eq!(step_floor(0.0, f64::INFINITY, 0.0), f64::MIN_POSITIVE);
        assert_eq!(step_floor(0.0, 1.0, 1e-3), 1e-3);
        let floor = step_floor(0.0, 1.0, 0.0);
        assert_eq!(check_step::<()>(0.0, 1e-3, floor, false), Ok(()));
        assert_eq!(
            check_step::<()>(0.5, 0.0, floor, false),
            Err(OdeError::StepSizeTooSmall { t: 0.5, h: 0.0 })
        );
        assert_eq!(
            check_step::<()>(0.5, f64::NAN, floor, false),
            Err(OdeError::NonFinite { t: 0.5 })
        );
        assert_eq!(
            check_step::<()>(0.5, 1e-300, floor, true),
            Err(OdeError::NonFinite { t: 0.5 })
        );
    }

    #[test]
    fn initial_step_scales_with_the_time_constant() {
        let tol = Tolerances::new(1e-6, 1e-9);
        let mut scratch = InitialStepScratch::new(1);
        let mut steps = Vec::new();
        for lambda in [1.0, 1e3] {
            let mut sys =
                FnSystem(move |_t: f64, y: &[f64], dy: &mut [f64]| dy[0] = -lambda * y[0]);
            let (y0, f0) = ([1.0], [-lambda]);
            let mut stats = Stats::default();
            let h = select_initial_step(
                &mut sys,
                0.0,
                &y0,
                &f0,
                10.0,
                1.0,
                1,
                &tol,
                &mut scratch,
                &mut stats,
            );
            let h = h.unwrap();
            assert!(h > 0.0 && h <= 1.0);
            assert_eq!(stats.rhs_evals, 1);
            steps.push(h);
        }
        // d1 and d2 scale with λ and λ², so h ∝ 1/λ.
        let ratio = steps[0] / steps[1];
        assert!((ratio / 1e3 - 1.0).abs() < 1e-6, "{steps:?}");
        // Clipped by max_step and the interval.
        let mut sys = FnSystem(|_t: f64, _y: &[f64], dy: &mut [f64]| dy[0] = 0.0);
        let mut stats = Stats::default();
        let h = select_initial_step(
            &mut sys,
            0.0,
            &[0.0],
            &[0.0],
            1e-9,
            1.0,
            1,
            &tol,
            &mut scratch,
            &mut stats,
        );
        assert_eq!(h.unwrap(), 1e-9);
    }
}
