//! The numerical differentiation formulas of Shampine & Reichelt, "The MATLAB ODE Suite",
//! SIAM J. Sci. Comput. 18(1), 1997, in the form of SciPy's `bdf.py`: coefficients, the
//! backward-difference history and its re-sampling, the simplified Newton iteration of one
//! step, and dense output. The step control that uses them is in `bdf.rs`.
//!
//! The solution history is kept as the array `D` (one flat buffer, row `j` of length `n` at
//! `j·n`) of backward differences of the
//! interpolating polynomial on an equally spaced grid (`D[0] = y_n`, `D[j] = ∇^j y_n`).
//! A step size change by a factor `ρ` re-samples that polynomial (`change_d`, with the
//! matrices `R(ρ)` and `U = R(1)` of the paper's quasi-constant step size scheme); the step size otherwise stays fixed for `k + 1`
//! steps so that order and step can be re-selected from the differences.

use crate::lu::Lu;
use crate::support::{all_finite, eval, rms_scaled};
use crate::{OdeError, OdeSystem, Stats};

pub(super) const MAX_ORDER: usize = 5;
/// Simplified Newton iterations per step attempt before the Jacobian is refreshed or the step
/// halved.
pub(super) const NEWTON_MAXITER: usize = 4;
pub(super) const MIN_FACTOR: f64 = 0.2;
pub(super) const MAX_FACTOR: f64 = 10.0;
/// NDF coefficients κ_k of Shampine & Reichelt (as in SciPy; κ_5 = 0, so order 5 is the plain
/// BDF).
const KAPPA: [f64; MAX_ORDER + 1] = [0.0, -0.1850, -1.0 / 9.0, -0.0823, -0.0415, 0.0];

/// Rows of the backward differences `D[0..=k+2]` (`k + 2` holds the difference used to try
/// order `k + 1`), each of the state size, stored one after the other.
pub(super) const DIFFERENCES: usize = MAX_ORDER + 3;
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

/// SciPy's `change_D`: rewrites the rows `D[0..=order]` of `d` (rows of length `n`) for the
/// step size `factor · h`, i.e. `D ← (R U)ᵀ D`; `new` is scratch of at least `order + 1` rows.
pub(super) fn change_d(d: &mut [f64], n: usize, order: usize, factor: f64, new: &mut [f64]) {
    let r = compute_r(order, factor);
    let u = compute_r(order, 1.0);
    let rows = (order + 1) * n;
    new[..rows].fill(0.0);
    for (i, new_i) in new[..rows].chunks_exact_mut(n.max(1)).enumerate() {
        for (j, d_j) in d[..rows].chunks_exact(n.max(1)).enumerate() {
            let ru_ji: f64 = (0..=order).map(|m| r[j][m] * u[m][i]).sum();
            for (new_ik, d_jk) in new_i.iter_mut().zip(d_j) {
                *new_ik += ru_ji * d_jk;
            }
        }
    }
    d[..rows].copy_from_slice(&new[..rows]);
}

/// A contraction rate of the Newton iteration: the last ratio of successive corrections, and
/// the norm of the first correction of the iteration that measured it.
#[derive(Clone, Copy, Debug)]
pub(super) struct Rate {
    pub(super) rate: f64,
    pub(super) first_correction: f64,
}

/// Result of SciPy's `solve_bdf_system`; the corrected state and the correction are in the
/// buffers of [`NewtonBuffers`].
pub(super) enum Newton {
    Converged {
        iterations: usize,
        /// The contraction rate this iteration measured, or `rate_hint` if it measured none.
        rate: Option<Rate>,
    },
    /// `predicted` tells whether `f(t_new, y_predict)` from the first iteration is in
    /// `NewtonBuffers::f_predict`, for a Jacobian refresh; `non_finite` whether a NaN or
    /// infinity ended the iteration.
    Failed { non_finite: bool, predicted: bool },
}

/// The state-sized vectors one Newton solve writes.
pub(super) struct NewtonBuffers {
    /// The corrected state `y`.
    pub(super) y: Vec<f64>,
    /// The correction `d = y − y_predict`.
    pub(super) d: Vec<f64>,
    /// `f(t_new, y_predict)`.
    pub(super) f_predict: Vec<f64>,
    f: Vec<f64>,
    residual: Vec<f64>,
    dy: Vec<f64>,
}

impl NewtonBuffers {
    pub(super) fn new(n: usize) -> Self {
        Self {
            y: vec![0.0; n],
            d: vec![0.0; n],
            f_predict: vec![0.0; n],
            f: vec![0.0; n],
            residual: vec![0.0; n],
            dy: vec![0.0; n],
        }
    }
}

/// What one Newton solve is asked: `d − c f(t_new, y_predict + d) + ψ = 0` with the fixed
/// factorization `lu` of `I − c J`.
pub(super) struct NewtonProblem<'a> {
    pub(super) t_new: f64,
    pub(super) y_predict: &'a [f64],
    pub(super) c: f64,
    pub(super) psi: &'a [f64],
    pub(super) lu: &'a Lu,
    pub(super) scale: &'a [f64],
    pub(super) tol: f64,
    pub(super) rate_hint: Option<Rate>,
}

/// Simplified Newton iteration for `d = y − y_predict` solving
/// `d − c f(t_new, y_predict + d) + ψ = 0` with the fixed factorization `lu` of `I − c J`.
///
/// The iteration has converged when `ρ/(1 − ρ) ‖Δ‖ < tol` for its contraction rate `ρ`, the ratio
/// of successive corrections. `rate_hint`, a rate measured with the same `lu` in an earlier step,
/// stands for `ρ` in the first iteration, which has no rate of its own yet. It is scaled up by
/// the ratio of the first corrections when this one is larger: where the Jacobian varies along
/// the iteration, the rate grows with the distance the iteration has to go.
pub(super) fn solve_bdf_system<S: OdeSystem>(
    sys: &mut S,
    problem: &NewtonProblem<'_>,
    out: &mut NewtonBuffers,
    stats: &mut Stats,
) -> Result<Newton, OdeError<S::Error>> {
    let NewtonProblem {
        t_new,
        y_predict,
        c,
        psi,
        lu,
        scale,
        tol,
        rate_hint,
    } = *problem;
    let NewtonBuffers {
        y,
        d,
        f_predict,
        f,
        residual,
        dy,
    } = out;
    d.fill(0.0);
    y.copy_from_slice(y_predict);
    let mut dy_norm_old: Option<f64> = None;
    let mut first_correction = 0.0;
    let mut predicted = false;
    for k in 0..NEWTON_MAXITER {
        eval(sys, t_new, y, f, stats)?;
        if !all_finite(f) {
            return Ok(Newton::Failed {
                non_finite: true,
                predicted,
            });
        }
        if k == 0 {
            f_predict.copy_from_slice(f);
            predicted = true;
        }
        for (((r, f), psi), d) in residual.iter_mut().zip(&*f).zip(psi).zip(&*d) {
            *r = f * c - psi - d;
        }
        lu.solve(residual, dy);
        let dy_norm = rms_scaled(dy, scale);
        if !dy_norm.is_finite() {
            return Ok(Newton::Failed {
                non_finite: true,
                predicted,
            });
        }
        let rate = dy_norm_old.map(|old| dy_norm / old);
        if let Some(rate) = rate {
            // Diverging, or too slow to meet `tol` in the iterations left.
            let left = (NEWTON_MAXITER - k) as i32;
            if rate >= 1.0 || rate.powi(left) / (1.0 - rate) * dy_norm > tol {
                return Ok(Newton::Failed {
                    non_finite: false,
                    predicted,
                });
            }
        }
        for ((y, d), dy) in y.iter_mut().zip(d.iter_mut()).zip(&*dy) {
            *y += dy;
            *d += dy;
        }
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
            });
        }
        dy_norm_old = Some(dy_norm);
    }
    Ok(Newton::Failed {
        non_finite: false,
        predicted,
    })
}

/// Dense output at `t` into `out`: the interpolating polynomial of order `order` through the
/// history `d` (rows of length `out.len()`) that ends at `t_n` with spacing `h`, in Newton's
/// backward-difference form (SciPy's `BdfDenseOutput`).
pub(super) fn interpolate(d: &[f64], order: usize, t_n: f64, h: f64, t: f64, out: &mut [f64]) {
    let n = out.len();
    out.copy_from_slice(&d[..n]);
    let mut p = 1.0;
    for j in 1..=order {
        p *= (t - (t_n - h * (j - 1) as f64)) / (h * j as f64);
        for (y, d_j) in out.iter_mut().zip(&d[j * n..(j + 1) * n]) {
            *y += p * d_j;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::FnSystem;

    /// Differences of `p(t) = 1 + 2t − t² + 0.5t³` on the grid t_n − j h, t_n = 1 (one state).
    fn cubic_differences(h: f64) -> Vec<f64> {
        let p = |t: f64| 1.0 + 2.0 * t - t * t + 0.5 * t * t * t;
        let mut values: Vec<f64> = (0..4).map(|j| p(1.0 - j as f64 * h)).collect();
        let mut d = vec![0.0; DIFFERENCES];
        for d_j in d.iter_mut().take(4) {
            *d_j = values[0];
            values = values.windows(2).map(|w| w[0] - w[1]).collect();
        }
        d
    }

    /// One Newton solve of `d − c f(y_p + d) + ψ = 0` for `f(y) = −10 y − 0.1 y²`, with the
    /// Jacobian at the prediction; gives the result and the corrected state.
    fn newton(rate_hint: Option<Rate>) -> (Newton, f64) {
        let mut sys = FnSystem(|_t: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = -10.0 * y[0] - 0.1 * y[0] * y[0];
        });
        let (c, y_predict, psi) = (0.01, [1.0], [-0.05]);
        let jacobian = [-10.0 - 0.2 * y_predict[0]];
        let mut lu = Lu::new(1);
        assert!(lu.factor_shifted(&jacobian, c));
        let problem = NewtonProblem {
            t_new: 0.0,
            y_predict: &y_predict,
            c,
            psi: &psi,
            lu: &lu,
            scale: &[1e-3],
            tol: 0.03,
            rate_hint,
        };
        let mut out = NewtonBuffers::new(1);
        let mut stats = Stats::default();
        let result = solve_bdf_system(&mut sys, &problem, &mut out, &mut stats).unwrap();
        (result, out.y[0])
    }

    #[test]
    fn a_remembered_rate_lets_one_iteration_suffice() {
        let (
            Newton::Converged {
                iterations,
                rate: Some(measured),
            },
            y,
        ) = newton(None)
        else {
            panic!("no convergence without a hint");
        };
        // Without a rate the first iteration cannot pass the test.
        assert!(iterations >= 2);
        assert!(measured.rate < 0.01, "{measured:?}");
        let (
            Newton::Converged {
                iterations: 1,
                rate: Some(kept),
            },
            y_hinted,
        ) = newton(Some(measured))
        else {
            panic!("the hint did not let the first iteration pass");
        };
        assert_eq!(kept.rate, measured.rate);
        // Within the Newton tolerance of the scale (1e-3) of each other.
        assert!((y_hinted - y).abs() < 0.03 * 1e-3, "{y_hinted} vs {y}");
        // A rate measured on a much smaller first correction is scaled up by their ratio,
        // and then no longer enough.
        let small = Rate {
            first_correction: measured.first_correction * 1e-3,
            ..measured
        };
        match newton(Some(small)).0 {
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
        let mut scratch = vec![0.0; MAX_ORDER + 1];
        for factor in [0.5, 0.2, 1.0, 3.0, 1e-6] {
            let mut changed = d.clone();
            change_d(&mut changed, 1, 3, factor, &mut scratch);
            let expected = cubic_differences(h * factor);
            for j in 0..4 {
                assert!((changed[j] - expected[j]).abs() < 1e-12, "{factor} {j}");
            }
        }
        let mut identity = d.clone();
        change_d(&mut identity, 1, 3, 1.0, &mut scratch);
        assert!((0..4).all(|j| (identity[j] - d[j]).abs() < 1e-15));
    }

    #[test]
    fn dense_output_interpolates_the_history() {
        let h = 0.1;
        let p = |t: f64| 1.0 + 2.0 * t - t * t + 0.5 * t * t * t;
        let d = cubic_differences(h);
        let mut y = [0.0];
        for t in [1.0, 0.97, 0.9, 0.85, 0.7, 0.75] {
            interpolate(&d, 3, 1.0, h, t, &mut y);
            assert!((y[0] - p(t)).abs() < 1e-13, "{t}");
        }
        // A lower order drops the highest differences: exact for the quadratic part only.
        interpolate(&d, 2, 1.0, h, 1.0, &mut y);
        assert_eq!(y[0], d[0]);
    }
}
