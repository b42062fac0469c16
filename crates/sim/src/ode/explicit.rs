//! Explicit reference integrators: fixed-step classic Runge–Kutta ([`rk4_fixed`]) and the
//! adaptive Dormand–Prince 5(4) pair ([`dopri5`]). Both are for non-stiff problems and
//! cross-checks only; on a stiff system their steps are bounded by stability, not accuracy.

use super::options::{invalid, validate_problem};
use super::support::{all_finite, begin, eval, rms_scaled, select_initial_step};
use super::{AdaptiveOptions, OdeError, OdeSystem, Stats};
use nalgebra::SVector;
use std::ops::ControlFlow;

/// Largest number of grid steps [`rk4_fixed`] accepts for one call.
pub const RK4_MAX_STEPS: u64 = 10_000_000_000;

/// One classic RK4 step of size `h` from `(t, y)` (Hairer, Nørsett & Wanner, *Solving ODEs
/// I*, Table II.1.2, "the" Runge–Kutta method).
fn rk4_step<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t: f64,
    y: &SVector<f64, N>,
    h: f64,
    stats: &mut Stats,
) -> Result<SVector<f64, N>, OdeError<S::Error>> {
    let k1 = eval(sys, t, y, stats)?;
    let k2 = eval(sys, t + 0.5 * h, &(y + k1 * (0.5 * h)), stats)?;
    let k3 = eval(sys, t + 0.5 * h, &(y + k2 * (0.5 * h)), stats)?;
    let k4 = eval(sys, t + h, &(y + k3 * h), stats)?;
    Ok(y + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0))
}

/// Integrates `sys` from `(t0, y0)` to `t1 > t0` with the classic fourth-order Runge–Kutta
/// method on the grid `t0 + i·dt`, calling `on_sample(t, &y)` at every time of `samples`.
///
/// A sample time between grid points splits that grid step in two, so every sample value
/// comes from the integration itself (no interpolation) and the grid, hence the global
/// `O(dt⁴)` error, does not depend on the samples. The last step is shortened to end at `t1`
/// exactly. `samples` and the early stop by [`ControlFlow::Break`] behave as for
/// [`bdf`](super::bdf). Stable only for `dt·|λ| ≲ 2.8` for every eigenvalue `λ` of the
/// Jacobian.
///
/// # Errors
/// [`OdeError::InvalidOption`] for `dt` not finite and `> 0` or more than
/// [`RK4_MAX_STEPS`] steps; the interval and sample errors of [`bdf`](super::bdf);
/// [`OdeError::Rhs`]; [`OdeError::NonFinite`] with the start time of the first step whose
/// result is NaN or infinite.
pub fn rk4_fixed<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t0: f64,
    y0: SVector<f64, N>,
    t1: f64,
    dt: f64,
    samples: &[f64],
    mut on_sample: impl FnMut(f64, &SVector<f64, N>) -> ControlFlow<()>,
) -> Result<(SVector<f64, N>, Stats), OdeError<S::Error>> {
    // The problem first, so that a bad interval is reported as such whatever `dt` is.
    validate_problem(t0, &y0, t1, samples)?;
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(invalid("dt", dt, "a finite step > 0"));
    }
    if (t1 - t0) / dt > RK4_MAX_STEPS as f64 {
        return Err(invalid(
            "dt",
            dt,
            "a step giving at most 1e10 steps over [t0, t1]",
        ));
    }
    let mut samples = match begin(t0, &y0, t1, samples, &mut on_sample)? {
        Ok(samples) => samples,
        Err(y) => return Ok((y, Stats::default())),
    };
    let mut stats = Stats::default();
    let (mut t, mut y) = (t0, y0);
    let mut grid_index = 0_u64;
    while t < t1 {
        // Grid points are computed, not accumulated, so rounding does not drift.
        let grid_next = t0 + (grid_index + 1) as f64 * dt;
        let mut t_next = grid_next.min(t1);
        if let Some(t_sample) = samples.peek() {
            t_next = t_next.min(t_sample);
        }
        if t_next >= grid_next {
            grid_index += 1;
        }
        let y_next = rk4_step(sys, t, &y, t_next - t, &mut stats)?;
        if !all_finite(&y_next) {
            return Err(OdeError::NonFinite { t });
        }
        stats.steps += 1;
        (t, y) = (t_next, y_next);
        if let Some(y) = samples.report(t, &y, |_| y_next, &mut on_sample) {
            return Ok((y, stats));
        }
    }
    Ok((y, stats))
}

// Dormand–Prince 5(4) tableau (Dormand & Prince 1980; SciPy's `RK45`).
const DP_C: [f64; 6] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0];
const DP_A: [[f64; 5]; 6] = [
    [0.0; 5],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
    ],
];
const DP_B: [f64; 6] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
];
/// `b − b̂`, including the FSAL stage.
const DP_E: [f64; 7] = [
    -71.0 / 57600.0,
    0.0,
    71.0 / 16695.0,
    -71.0 / 1920.0,
    17253.0 / 339200.0,
    -22.0 / 525.0,
    1.0 / 40.0,
];
/// Shampine's quartic continuous extension (SciPy's `RK45.P`):
/// `y(t + θh) = y + h Σ_i k_i Σ_j P[i][j] θ^{j+1}`.
const DP_P: [[f64; 4]; 7] = [
    [
        1.0,
        -8048581381.0 / 2820520608.0,
        8663915743.0 / 2820520608.0,
        -12715105075.0 / 11282082432.0,
    ],
    [0.0; 4],
    [
        0.0,
        131558114200.0 / 32700410799.0,
        -68118460800.0 / 10900136933.0,
        87487479700.0 / 32700410799.0,
    ],
    [
        0.0,
        -1754552775.0 / 470086768.0,
        14199869525.0 / 1410260304.0,
        -10690763975.0 / 1880347072.0,
    ],
    [
        0.0,
        127303824393.0 / 49829197408.0,
        -318862633887.0 / 49829197408.0,
        701980252875.0 / 199316789632.0,
    ],
    [
        0.0,
        -282668133.0 / 205662961.0,
        2019193451.0 / 616988883.0,
        -1453857185.0 / 822651844.0,
    ],
    [
        0.0,
        40617522.0 / 29380423.0,
        -110615467.0 / 29380423.0,
        69997945.0 / 29380423.0,
    ],
];
const DP_SAFETY: f64 = 0.9;
const DP_MIN_FACTOR: f64 = 0.2;
const DP_MAX_FACTOR: f64 = 10.0;

/// Stages of one Dormand–Prince step, `k[6] = f(t + h, y_new)` (first same as last).
type Stages<const N: usize> = [SVector<f64, N>; 7];

fn dopri_step<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t: f64,
    y: &SVector<f64, N>,
    f: &SVector<f64, N>,
    h: f64,
    stats: &mut Stats,
) -> Result<(SVector<f64, N>, Stages<N>), OdeError<S::Error>> {
    let mut k = [SVector::<f64, N>::zeros(); 7];
    k[0] = *f;
    for s in 1..6 {
        let mut y_s = *y;
        for (a, k_j) in DP_A[s].iter().zip(&k[..s]) {
            y_s.axpy(h * a, k_j, 1.0);
        }
        k[s] = eval(sys, t + DP_C[s] * h, &y_s, stats)?;
    }
    let mut y_new = *y;
    for (b, k_j) in DP_B.iter().zip(&k[..6]) {
        y_new.axpy(h * b, k_j, 1.0);
    }
    k[6] = eval(sys, t + h, &y_new, stats)?;
    Ok((y_new, k))
}

/// Dense output in the step `(t, y) → (t + h, ·)` with stages `k`.
fn dopri_dense<const N: usize>(
    y: &SVector<f64, N>,
    k: &Stages<N>,
    h: f64,
    theta: f64,
) -> SVector<f64, N> {
    let mut out = *y;
    for (p, k_i) in DP_P.iter().zip(k) {
        let weight = theta * (p[0] + theta * (p[1] + theta * (p[2] + theta * p[3])));
        out.axpy(h * weight, k_i, 1.0);
    }
    out
}

/// Integrates the non-stiff system `sys` from `(t0, y0)` to `t1 > t0` with the adaptive
/// Dormand–Prince 5(4) method (local extrapolation, step control of SciPy's `RK45`), calling
/// `on_sample(t, &y)` at every time of `samples` with Shampine's fourth-order dense output.
///
/// Samples, early stop, options and errors behave as for [`bdf`](super::bdf) (no Jacobians,
/// no LU decompositions). Meant as an independent cross-check of [`bdf`](super::bdf) on
/// non-stiff problems; on stiff ones it takes about `|λ_max|·(t1 − t0)/3.3` steps.
///
/// # Errors
/// As for [`bdf`](super::bdf).
pub fn dopri5<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t0: f64,
    y0: SVector<f64, N>,
    t1: f64,
    samples: &[f64],
    opts: &AdaptiveOptions,
    mut on_sample: impl FnMut(f64, &SVector<f64, N>) -> ControlFlow<()>,
) -> Result<(SVector<f64, N>, Stats), OdeError<S::Error>> {
    opts.validate()?;
    let mut samples = match begin(t0, &y0, t1, samples, &mut on_sample)? {
        Ok(samples) => samples,
        Err(y) => return Ok((y, Stats::default())),
    };
    let mut stats = Stats::default();
    let mut f = eval(sys, t0, &y0, &mut stats)?;
    if !all_finite(&f) {
        return Err(OdeError::NonFinite { t: t0 });
    }
    let mut h_abs = match opts.first_step {
        Some(h) => h.min(t1 - t0).min(opts.max_step),
        None => select_initial_step(
            sys,
            t0,
            &y0,
            &f,
            t1,
            opts.max_step,
            4,
            &opts.tol,
            &mut stats,
        )?,
    };
    let (mut t, mut y) = (t0, y0);
    while t < t1 {
        let min_step = opts.min_step_at(t);
        // Not `clamp`: the floor 10 ε |t| may exceed a tiny `max_step`.
        h_abs = h_abs.min(opts.max_step).max(min_step);
        let mut rejected = false;
        let mut last_failure_non_finite = false;
        let (t_new, y_new, k, h) = loop {
            if h_abs < min_step {
                return Err(if last_failure_non_finite {
                    OdeError::NonFinite { t }
                } else {
                    OdeError::StepSizeTooSmall { t, h: h_abs }
                });
            }
            let attempts = stats.steps + stats.rejected;
            if attempts >= opts.max_steps {
                return Err(OdeError::TooManySteps { t, steps: attempts });
            }
            let t_new = (t + h_abs).min(t1);
            let h = t_new - t;
            let (y_new, k) = dopri_step(sys, t, &y, &f, h, &mut stats)?;
            let scale = y.zip_map(&y_new, |a, b| {
                opts.tol.atol + opts.tol.rtol * a.abs().max(b.abs())
            });
            let mut error = SVector::<f64, N>::zeros();
            for (e, k_i) in DP_E.iter().zip(&k) {
                error.axpy(h * e, k_i, 1.0);
            }
            let error_norm = rms_scaled(&error, &scale);
            if error_norm < 1.0 {
                let factor = if error_norm == 0.0 {
                    DP_MAX_FACTOR
                } else {
                    DP_MAX_FACTOR.min(DP_SAFETY * error_norm.powf(-0.2))
                };
                h_abs = h * if rejected { factor.min(1.0) } else { factor };
                break (t_new, y_new, k, h);
            }
            stats.rejected += 1;
            rejected = true;
            last_failure_non_finite = !error_norm.is_finite();
            let factor = DP_SAFETY * error_norm.powf(-0.2);
            h_abs = h * if factor.is_nan() {
                DP_MIN_FACTOR
            } else {
                factor.max(DP_MIN_FACTOR)
            };
        };
        stats.steps += 1;
        let y_old = y;
        (t, y, f) = (t_new, y_new, k[6]);
        let dense = |ts: f64| dopri_dense(&y_old, &k, h, (ts - (t_new - h)) / h);
        if let Some(y) = samples.report(t, &y, dense, &mut on_sample) {
            return Ok((y, stats));
        }
    }
    Ok((y, stats))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tableau_is_consistent() {
        // Row sums of A equal the nodes c; weights sum to one; b − b̂ sums to zero.
        for (row, c) in DP_A.iter().zip(DP_C) {
            assert!((row.iter().sum::<f64>() - c).abs() < 1e-14);
        }
        assert!((DP_B.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        assert!(DP_E.iter().sum::<f64>().abs() < 1e-15);
        // The continuous extension reproduces the step at θ = 1 and is y' = k_1 at θ = 0.
        for (i, p) in DP_P.iter().enumerate() {
            let b = DP_B.get(i).copied().unwrap_or(0.0);
            assert!((p.iter().sum::<f64>() - b).abs() < 1e-12, "row {i}");
        }
    }

    #[test]
    fn dense_output_matches_the_step_ends() {
        // y' = cos t over one step: the quartic extension must hit both ends.
        let mut sys = crate::ode::FnSystem(|t: f64, _y: &SVector<f64, 1>| SVector::from([t.cos()]));
        let y0 = SVector::from([0.0]);
        let mut stats = Stats::default();
        let h = 0.3;
        let (y1, k) = dopri_step(&mut sys, 0.0, &y0, &SVector::from([1.0]), h, &mut stats).unwrap();
        assert_eq!(stats.rhs_evals, 6);
        assert_eq!(dopri_dense(&y0, &k, h, 0.0), y0);
        assert!((dopri_dense(&y0, &k, h, 1.0) - y1).norm() < 1e-15);
        let mid = dopri_dense(&y0, &k, h, 0.5)[0];
        assert!((mid - 0.15f64.sin()).abs() < 1e-7, "{mid}");
    }
}
