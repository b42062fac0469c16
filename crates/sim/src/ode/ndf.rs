//! The numerical differentiation formulas of Shampine & Reichelt, "The MATLAB ODE Suite",
//! SIAM J. Sci. Comput. 18(1), 1997, in the form of SciPy's `bdf.py`: coefficients, the
//! backward-difference history and its re-sampling, the simplified Newton iteration of one
//! step, and dense output. The step control that uses them is in `bdf.rs`.
//!
//! The solution history is kept as the array `D` of backward differences of the
//! interpolating polynomial on an equally spaced grid (`D[0] = y_n`, `D[j] = ∇^j y_n`).
//! A step size change by a factor `ρ` re-samples that polynomial (`change_d`, with the
//! matrices `R(ρ)` and `U = R(1)` of the paper's quasi-constant step size scheme); the step size otherwise stays fixed for `k + 1`
//! steps so that order and step can be re-selected from the differences.

use super::lu::Lu;
use super::support::{all_finite, eval, rms_scaled};
use super::{OdeError, OdeSystem, Stats};
use nalgebra::SVector;

pub(super) const MAX_ORDER: usize = 5;
/// Simplified Newton iterations per step attempt before the Jacobian is refreshed or the step
/// halved.
pub(super) const NEWTON_MAXITER: usize = 4;
pub(super) const MIN_FACTOR: f64 = 0.2;
pub(super) const MAX_FACTOR: f64 = 10.0;
/// NDF coefficients κ_k of Shampine & Reichelt (as in SciPy; κ_5 = 0, so order 5 is the plain
/// BDF).
const KAPPA: [f64; MAX_ORDER + 1] = [0.0, -0.1850, -1.0 / 9.0, -0.0823, -0.0415, 0.0];

/// Backward differences `D[0..=k+2]` (`k + 2` holds the difference used to try order `k + 1`).
pub(super) type Differences<const N: usize> = [SVector<f64, N>; MAX_ORDER + 3];
type Small = [[f64; MAX_ORDER + 1]; MAX_ORDER + 1];

/// The method coefficients of SciPy's `BDF.__init__`, indexed by the order `k`.
pub(super) struct Coefficients {
    /// `γ_k = Σ_{j=1..k} 1/j`.
    pub(super) gamma: [f64; MAX_ORDER + 1],
    /// `α_k = (1 − κ_k) γ_k`: the Newton matrix is `I − (h/α_k) J`.
    pub(super) alpha: [f64; MAX_ORDER + 1],
    /// Local error `≈ (κ_k γ_k + 1/(k+1)) ∇^{k+1} y_{n+1}`.
    pub(super) error_const: [f64; MAX_ORDER + 1],
}

impl Coefficients {
    pub(super) fn new() -> Self {
        let mut gamma = [0.0; MAX_ORDER + 1];
        for k in 1..=MAX_ORDER {
            gamma[k] = gamma[k - 1] + 1.0 / k as f64;
        }
        let alpha = std::array::from_fn(|k| (1.0 - KAPPA[k]) * gamma[k]);
        let error_const = std::array::from_fn(|k| KAPPA[k] * gamma[k] + 1.0 / (k + 1) as f64);
        Self {
            gamma,
            alpha,
            error_const,
        }
    }
}

/// SciPy's `compute_R`: `R[i][j] = Π_{m=1..i} (m − 1 − ρ j) / m` for `i, j ≤ order`.
fn compute_r(order: usize, factor: f64) -> Small {
    let mut r = [[0.0; MAX_ORDER + 1]; MAX_ORDER + 1];
    r[0][..=order].fill(1.0);
    for i in 1..=order {
        let previous = r[i - 1];
        let m = i as f64;
        for (j, r_ij) in r[i].iter_mut().enumerate().take(order + 1).skip(1) {
            *r_ij = previous[j] * (m - 1.0 - factor * j as f64) / m;
        }
    }
    r
}

/// SciPy's `change_D`: rewrites `D[0..=order]` for the step size `factor · h`, i.e.
/// `D ← (R U)ᵀ D`.
pub(super) fn change_d<const N: usize>(d: &mut Differences<N>, order: usize, factor: f64) {
    let r = compute_r(order, factor);
    let u = compute_r(order, 1.0);
    let mut new = [SVector::<f64, N>::zeros(); MAX_ORDER + 1];
    for (i, new_i) in new.iter_mut().enumerate().take(order + 1) {
        for (j, d_j) in d.iter().enumerate().take(order + 1) {
            let ru_ji: f64 = (0..=order).map(|m| r[j][m] * u[m][i]).sum();
            new_i.axpy(ru_ji, d_j, 1.0);
        }
    }
    d[..=order].copy_from_slice(&new[..=order]);
}

/// A contraction rate of the Newton iteration: the last ratio of successive corrections, and
/// the norm of the first correction of the iteration that measured it.
#[derive(Clone, Copy, Debug)]
pub(super) struct Rate {
    pub(super) rate: f64,
    pub(super) first_correction: f64,
}

/// Result of SciPy's `solve_bdf_system`.
pub(super) enum Newton<const N: usize> {
    Converged {
        iterations: usize,
        /// The contraction rate this iteration measured, or `rate_hint` if it measured none.
        rate: Option<Rate>,
        y: SVector<f64, N>,
        d: SVector<f64, N>,
    },
    /// `f_predict` is `f(t_new, y_predict)` from the first iteration, reused for a Jacobian
    /// refresh; `non_finite` tells whether a NaN or infinity ended the iteration.
    Failed {
        non_finite: bool,
        f_predict: Option<SVector<f64, N>>,
    },
}

/// Simplified Newton iteration for `d = y − y_predict` solving
/// `d − c f(t_new, y_predict + d) + ψ = 0` with the fixed factorization `lu` of `I − c J`.
///
/// The iteration has converged when `ρ/(1 − ρ) ‖Δ‖ < tol` for its contraction rate `ρ`, the ratio
/// of successive corrections. `rate_hint`, a rate measured with the same `lu` in an earlier step,
/// stands for `ρ` in the first iteration, which has no rate of its own yet. It is scaled up by
/// the ratio of the first corrections when this one is larger: where the Jacobian varies along
/// the iteration, the rate grows with the distance the iteration has to go.
#[allow(clippy::too_many_arguments)]
pub(super) fn solve_bdf_system<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t_new: f64,
    y_predict: &SVector<f64, N>,
    c: f64,
    psi: &SVector<f64, N>,
    lu: &Lu<N>,
    scale: &SVector<f64, N>,
    tol: f64,
    rate_hint: Option<Rate>,
    stats: &mut Stats,
) -> Result<Newton<N>, OdeError<S::Error>> {
    let mut d = SVector::<f64, N>::zeros();
    let mut y = *y_predict;
    let mut dy_norm_old: Option<f64> = None;
    let mut first_correction = 0.0;
    let mut f_predict = None;
    for k in 0..NEWTON_MAXITER {
        let f = eval(sys, t_new, &y, stats)?;
        if !all_finite(&f) {
            return Ok(Newton::Failed {
                non_finite: true,
                f_predict,
            });
        }
        if k == 0 {
            f_predict = Some(f);
        }
        let dy = lu.solve(&(f * c - psi - d));
        let dy_norm = rms_scaled(&dy, scale);
        if !dy_norm.is_finite() {
            return Ok(Newton::Failed {
                non_finite: true,
                f_predict,
            });
        }
        let rate = dy_norm_old.map(|old| dy_norm / old);
        if let Some(rate) = rate {
            // Diverging, or too slow to meet `tol` in the iterations left.
            let left = (NEWTON_MAXITER - k) as i32;
            if rate >= 1.0 || rate.powi(left) / (1.0 - rate) * dy_norm > tol {
                return Ok(Newton::Failed {
                    non_finite: false,
                    f_predict,
                });
            }
        }
        y += dy;
        d += dy;
        let test_rate = if k == 0 {
            first_correction = dy_norm;
            rate_hint.map(|hint| hint.rate * (dy_norm / hint.first_correction).max(1.0))
        } else {
            rate
        };
        if dy_norm == 0.0
            || test_rate.is_some_and(|rate| rate < 1.0 && rate / (1.0 - rate) * dy_norm < tol)
        {
            let measured = rate.map(|rate| Rate {
                rate,
                first_correction,
            });
            return Ok(Newton::Converged {
                iterations: k + 1,
                rate: measured.or(rate_hint),
                y,
                d,
            });
        }
        dy_norm_old = Some(dy_norm);
    }
    Ok(Newton::Failed {
        non_finite: false,
        f_predict,
    })
}

/// Dense output at `t`: the interpolating polynomial of order `order` through the history `d`
/// that ends at `t_n` with spacing `h`, in Newton's backward-difference form (SciPy's
/// `BdfDenseOutput`).
pub(super) fn interpolate<const N: usize>(
    d: &Differences<N>,
    order: usize,
    t_n: f64,
    h: f64,
    t: f64,
) -> SVector<f64, N> {
    let mut y = d[0];
    let mut p = 1.0;
    for (j, d_j) in d.iter().enumerate().take(order + 1).skip(1) {
        p *= (t - (t_n - h * (j - 1) as f64)) / (h * j as f64);
        y.axpy(p, d_j, 1.0);
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Differences of `p(t) = 1 + 2t − t² + 0.5t³` on the grid t_n − j h, t_n = 1.
    fn cubic_differences(h: f64) -> Differences<1> {
        let p = |t: f64| 1.0 + 2.0 * t - t * t + 0.5 * t * t * t;
        let mut values: Vec<f64> = (0..4).map(|j| p(1.0 - j as f64 * h)).collect();
        let mut d = [SVector::zeros(); MAX_ORDER + 3];
        for d_j in d.iter_mut().take(4) {
            d_j[0] = values[0];
            values = values.windows(2).map(|w| w[0] - w[1]).collect();
        }
        d
    }

    /// One Newton solve of `d − c f(y_p + d) + ψ = 0` for `f(y) = −10 y − 0.1 y²`, with the
    /// Jacobian at the prediction.
    fn newton(rate_hint: Option<Rate>) -> Newton<1> {
        let mut sys = crate::ode::FnSystem(|_t: f64, y: &SVector<f64, 1>| {
            SVector::from([-10.0 * y[0] - 0.1 * y[0] * y[0]])
        });
        let (c, y_predict, psi) = (0.01, SVector::from([1.0]), SVector::from([-0.05]));
        let jacobian = nalgebra::SMatrix::<f64, 1, 1>::new(-10.0 - 0.2 * y_predict[0]);
        let lu = Lu::new(nalgebra::SMatrix::identity() - jacobian * c).unwrap();
        let scale = SVector::from([1e-3]);
        let mut stats = Stats::default();
        solve_bdf_system(
            &mut sys, 0.0, &y_predict, c, &psi, &lu, &scale, 0.03, rate_hint, &mut stats,
        )
        .unwrap()
    }

    #[test]
    fn a_remembered_rate_lets_one_iteration_suffice() {
        let Newton::Converged {
            iterations,
            rate: Some(measured),
            y,
            ..
        } = newton(None)
        else {
            panic!("no convergence without a hint");
        };
        // Without a rate the first iteration cannot pass the test.
        assert!(iterations >= 2);
        assert!(measured.rate < 0.01, "{measured:?}");
        let Newton::Converged {
            iterations: 1,
            rate: Some(kept),
            y: y_hinted,
            ..
        } = newton(Some(measured))
        else {
            panic!("the hint did not let the first iteration pass");
        };
        assert_eq!(kept.rate, measured.rate);
        // Within the Newton tolerance of the scale (1e-3) of each other.
        assert!((y_hinted - y).amax() < 0.03 * 1e-3, "{y_hinted} vs {y}");
        // A rate measured on a much smaller first correction is scaled up by their ratio,
        // and then no longer enough.
        let small = Rate {
            first_correction: measured.first_correction * 1e-3,
            ..measured
        };
        match newton(Some(small)) {
            Newton::Converged { iterations, .. } => assert!(iterations >= 2),
            Newton::Failed { .. } => panic!("failed"),
        }
    }

    #[test]
    fn coefficients_match_the_paper() {
        let c = Coefficients::new();
        assert!((c.gamma[3] - 11.0 / 6.0).abs() < 1e-15);
        // BDF (κ = 0) error constants are 1/(k+1); order 5 is the plain BDF.
        assert!((c.error_const[5] - 1.0 / 6.0).abs() < 1e-15);
        assert!((c.alpha[1] - 1.185).abs() < 1e-15);
        assert!((c.error_const[1] - (1.0 / 2.0 - 0.185)).abs() < 1e-15);
    }

    #[test]
    fn change_d_resamples_the_interpolating_polynomial() {
        let h = 0.1;
        let d = cubic_differences(h);
        for factor in [0.5, 0.2, 1.0, 3.0, 1e-6] {
            let mut changed = d;
            change_d(&mut changed, 3, factor);
            let expected = cubic_differences(h * factor);
            for j in 0..4 {
                assert!(
                    (changed[j][0] - expected[j][0]).abs() < 1e-12,
                    "{factor} {j}"
                );
            }
        }
        let mut identity = d;
        change_d(&mut identity, 3, 1.0);
        assert!((0..4).all(|j| (identity[j][0] - d[j][0]).abs() < 1e-15));
    }

    #[test]
    fn dense_output_interpolates_the_history() {
        let h = 0.1;
        let p = |t: f64| 1.0 + 2.0 * t - t * t + 0.5 * t * t * t;
        let d = cubic_differences(h);
        for t in [1.0, 0.97, 0.9, 0.85, 0.7, 0.75] {
            assert!(
                (interpolate(&d, 3, 1.0, h, t)[0] - p(t)).abs() < 1e-13,
                "{t}"
            );
        }
        // A lower order drops the highest differences: exact for the quadratic part only.
        assert_eq!(interpolate(&d, 2, 1.0, h, 1.0), d[0]);
    }
}
