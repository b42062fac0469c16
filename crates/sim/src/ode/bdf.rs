//! Step-size and order control of the variable-order (1–5) BDF/NDF integrator [`bdf`]: a port
//! of SciPy's `BDF` class (`scipy/integrate/_ivp/bdf.py`, `_step_impl`), forward direction
//! only. The formulas themselves are in `ndf.rs`.
//!
//! With the same options the step sequence is close to SciPy's (a test checks the counts).
//! Departures:
//! * SciPy's Newton iteration measures its contraction rate afresh in every step, so it needs at
//!   least two right-hand side calls per step. Here the rate measured in an earlier step with the
//!   same factorization of `I − cJ` lets the first iteration pass the convergence test, as in
//!   CVODE and RADAU5. The rate is forgotten when the factorization or the Jacobian changes.
//! * After a Newton failure with a factorization of `I − cJ` made for an older step size
//!   (SciPy keeps it across error-test rejections), the matrix is refactorized with the
//!   current Jacobian before the Jacobian itself is refreshed: an LU costs no right-hand side
//!   calls, a finite-difference Jacobian `N` of them.
//! * A Jacobian refresh reuses `f(t_new, y_predict)` from the first Newton iteration.
//! * Dense output between steps uses the polynomial of the order the step was taken with,
//!   not the order selected for the next step.
//! * NaN or infinite values in a trial step count as a Newton failure (step halved, as in
//!   SciPy); if the step size then collapses, the error is [`OdeError::NonFinite`] rather
//!   than [`OdeError::StepSizeTooSmall`]. A step budget bounds the work of one call.

use super::lu::Lu;
use super::ndf::{
    Coefficients, Differences, MAX_FACTOR, MAX_ORDER, MIN_FACTOR, NEWTON_MAXITER, Newton, Rate,
    change_d, interpolate, solve_bdf_system,
};
use super::support::{all_finite, begin, eval, rms_scaled, select_initial_step};
use super::{AdaptiveOptions, OdeError, OdeSystem, Stats};
use nalgebra::{SMatrix, SVector};
use std::ops::ControlFlow;

/// What order and step selection needs from the last accepted step.
#[derive(Clone, Copy)]
struct Accepted<const N: usize> {
    error_norm: f64,
    safety: f64,
    scale: SVector<f64, N>,
}

/// Integrator state between steps (SciPy's `BDF` object, forward direction only).
struct Bdf<'o, const N: usize> {
    opts: &'o AdaptiveOptions,
    coef: Coefficients,
    newton_tol: f64,
    t: f64,
    t_bound: f64,
    h_abs: f64,
    order: usize,
    n_equal_steps: usize,
    d: Differences<N>,
    jac: SMatrix<f64, N, N>,
    /// Factorization of `I − c J` and its `c`.
    lu: Option<(Lu<N>, f64)>,
    accepted: Option<Accepted<N>>,
    /// The `c` of the factorization the Newton iteration last measured its contraction rate
    /// with, and that rate; forgotten when the Jacobian is refreshed.
    newton_rate: Option<(f64, Rate)>,
    stats: Stats,
}

impl<'o, const N: usize> Bdf<'o, N> {
    /// Order-1 start at `(t0, y0)` with `f0 = f(t0, y0)` and first step `h0`.
    #[allow(clippy::too_many_arguments)]
    fn new<S: OdeSystem<N>>(
        sys: &mut S,
        t0: f64,
        y0: SVector<f64, N>,
        f0: SVector<f64, N>,
        h0: f64,
        t_bound: f64,
        opts: &'o AdaptiveOptions,
        mut stats: Stats,
    ) -> Result<Self, OdeError<S::Error>> {
        let rtol = opts.tol.rtol;
        stats.jacobian_evals += 1;
        let jac = sys
            .jacobian(t0, &y0, &f0)
            .map_err(|source| OdeError::Rhs { t: t0, source })?;
        let mut d = [SVector::zeros(); MAX_ORDER + 3];
        d[0] = y0;
        d[1] = f0 * h0;
        Ok(Self {
            opts,
            coef: Coefficients::new(),
            newton_tol: opts
                .newton_tol
                .unwrap_or((10.0 * f64::EPSILON / rtol).max(0.03f64.min(rtol.sqrt()))),
            t: t0,
            t_bound,
            h_abs: h0,
            order: 1,
            n_equal_steps: 0,
            d,
            jac,
            lu: None,
            accepted: None,
            newton_rate: None,
            stats,
        })
    }

    /// The current state `y_n`.
    fn y(&self) -> &SVector<f64, N> {
        &self.d[0]
    }

    /// Re-samples the history for the step size `factor · h` at the current order.
    fn rescale(&mut self, factor: f64) {
        change_d(&mut self.d, self.order, factor);
        self.h_abs *= factor;
        self.n_equal_steps = 0;
    }

    /// One accepted step (SciPy's `_step_impl` up to the update of `D`); order and step
    /// selection are left to [`Self::adapt`] so that dense output in between uses the
    /// polynomial of the step just taken.
    fn step<S: OdeSystem<N>>(&mut self, sys: &mut S) -> Result<(), OdeError<S::Error>> {
        let t = self.t;
        let min_step = self.opts.min_step_at(t);
        if self.h_abs > self.opts.max_step {
            self.rescale(self.opts.max_step / self.h_abs);
        } else if self.h_abs < min_step {
            self.rescale(min_step / self.h_abs);
        }
        let order = self.order;
        let (gamma, alpha) = (self.coef.gamma, self.coef.alpha);
        let mut current_jac = false;
        let mut last_failure_non_finite = false;
        loop {
            if self.h_abs < min_step {
                return Err(if last_failure_non_finite {
                    OdeError::NonFinite { t }
                } else {
                    OdeError::StepSizeTooSmall { t, h: self.h_abs }
                });
            }
            let attempts = self.stats.steps + self.stats.rejected;
            if attempts >= self.opts.max_steps {
                return Err(OdeError::TooManySteps { t, steps: attempts });
            }
            let mut t_new = t + self.h_abs;
            if t_new >= self.t_bound {
                t_new = self.t_bound;
                let factor = (t_new - t) / self.h_abs;
                if factor != 1.0 {
                    self.rescale(factor);
                    self.lu = None;
                }
            }
            let h = t_new - t;
            self.h_abs = h;
            // Predictor Σ_{j≤k} ∇^j y_n, and ψ = Σ_j γ_j ∇^j y_n / α_k of the corrector equation
            // (d − c f(t_new, y_predict + d) + ψ = 0, see `solve_bdf_system`).
            let y_predict: SVector<f64, N> = self.d[..=order].iter().sum();
            let scale = self.opts.tol.scale(&y_predict);
            let psi: SVector<f64, N> = (1..=order)
                .map(|j| self.d[j] * gamma[j])
                .sum::<SVector<f64, N>>()
                / alpha[order];
            let c = h / alpha[order];

            let converged = loop {
                if self.lu.is_none() {
                    self.stats.lu_decompositions += 1;
                    self.lu = Lu::new(SMatrix::identity() - self.jac * c).map(|lu| (lu, c));
                }
                // Borrowed, not copied: the factorization is N² numbers.
                let result = match &self.lu {
                    Some((lu, lu_c)) => solve_bdf_system(
                        sys,
                        t_new,
                        &y_predict,
                        c,
                        &psi,
                        lu,
                        &scale,
                        self.newton_tol,
                        self.newton_rate
                            .filter(|&(rate_c, _)| rate_c == c && *lu_c == c)
                            .map(|(_, rate)| rate),
                        &mut self.stats,
                    )?,
                    None => Newton::Failed {
                        non_finite: false,
                        f_predict: None,
                    },
                };
                match result {
                    Newton::Converged {
                        iterations,
                        rate,
                        y,
                        d,
                    } => {
                        self.newton_rate = rate.map(|rate| (c, rate));
                        break Some((iterations, y, d));
                    }
                    Newton::Failed {
                        non_finite,
                        f_predict,
                    } => {
                        last_failure_non_finite = non_finite;
                        // Departure from SciPy, which refreshes the Jacobian first: if the
                        // factorization is for an older step size (kept after an error-test
                        // rejection), refactorize with the current Jacobian, which costs no
                        // right-hand side calls.
                        if self.lu.is_some_and(|(_, lu_c)| lu_c != c) {
                            self.lu = None;
                            continue;
                        }
                        // Refresh a stale Jacobian once per step, at the predicted point.
                        let Some(f_predict) = f_predict.filter(|_| !current_jac) else {
                            break None;
                        };
                        self.stats.jacobian_evals += 1;
                        self.jac = sys
                            .jacobian(t_new, &y_predict, &f_predict)
                            .map_err(|source| OdeError::Rhs { t: t_new, source })?;
                        self.newton_rate = None;
                        self.lu = None;
                        current_jac = true;
                    }
                }
            };
            let Some((iterations, y_new, d)) = converged else {
                self.stats.rejected += 1;
                self.rescale(0.5);
                self.lu = None;
                continue;
            };

            // SciPy's safety factor, for which a step takes at least two iterations.
            let iterations = iterations.max(2);
            let safety =
                0.9 * (2 * NEWTON_MAXITER + 1) as f64 / (2 * NEWTON_MAXITER + iterations) as f64;
            let scale = self.opts.tol.scale(&y_new);
            let error_norm = rms_scaled(&(d * self.coef.error_const[order]), &scale);
            if error_norm.is_nan() || error_norm > 1.0 {
                self.stats.rejected += 1;
                last_failure_non_finite = !error_norm.is_finite();
                let factor = safety * error_norm.powf(-1.0 / (order + 1) as f64);
                // The LU is kept although c changes: it only steers the Newton iteration.
                self.rescale(if factor.is_nan() {
                    MIN_FACTOR
                } else {
                    factor.max(MIN_FACTOR)
                });
                continue;
            }

            // Accepted. D^{j+1} y_n = D^j y_n − D^j y_{n−1}, with d = D^{k+1} y_n.
            self.stats.steps += 1;
            self.n_equal_steps += 1;
            self.t = t_new;
            self.d[order + 2] = d - self.d[order + 1];
            self.d[order + 1] = d;
            for i in (0..=order).rev() {
                let next = self.d[i + 1];
                self.d[i] += next;
            }
            self.accepted = Some(Accepted {
                error_norm,
                safety,
                scale,
            });
            return Ok(());
        }
    }

    /// Order and step size selection after `k + 1` equal steps (end of SciPy's `_step_impl`).
    fn adapt(&mut self) {
        let Some(Accepted {
            error_norm,
            safety,
            scale,
        }) = self.accepted.take()
        else {
            return;
        };
        let order = self.order;
        if self.n_equal_steps < order + 1 {
            return;
        }
        let error_const = &self.coef.error_const;
        let error_m_norm = if order > 1 {
            rms_scaled(&(self.d[order] * error_const[order - 1]), &scale)
        } else {
            f64::INFINITY
        };
        let error_p_norm = if order < MAX_ORDER {
            rms_scaled(&(self.d[order + 2] * error_const[order + 1]), &scale)
        } else {
            f64::INFINITY
        };
        // Step factor each of the orders k − 1, k, k + 1 would allow; the first maximum wins.
        let mut best = (1, f64::NEG_INFINITY);
        for (i, norm) in [error_m_norm, error_norm, error_p_norm]
            .into_iter()
            .enumerate()
        {
            let factor = norm.powf(-1.0 / (order + i) as f64);
            if factor > best.1 {
                best = (i, factor);
            }
        }
        self.order = order + best.0 - 1;
        self.rescale(MAX_FACTOR.min(safety * best.1.max(1.0)));
        self.lu = None;
    }

    /// Dense output at `t` in the last step: Newton's backward-difference form of the
    /// interpolating polynomial (SciPy's `BdfDenseOutput`).
    fn dense(&self, t: f64) -> SVector<f64, N> {
        interpolate(&self.d, self.order, self.t, self.h_abs, t)
    }
}

/// Integrates the stiff system `sys` from `(t0, y0)` to `t1 > t0` with the variable-order
/// NDF/BDF method (module docs), calling `on_sample(t, &y)` at every time of `samples`.
///
/// `samples` must be sorted (repeats allowed) and lie in `[t0, t1]`. Samples equal to `t0`
/// get `y0` exactly, samples equal to `t1` the returned final state, and the others the
/// dense output of the step containing them (an interpolating polynomial of the step's
/// order, accurate to about the tolerance). The step sequence does not depend on the
/// samples. Returns the state at exactly `t1` and the work done.
///
/// If `on_sample` returns [`ControlFlow::Break`] at the sample time `t_s`, the integration
/// stops there and `y(t_s)` is returned instead.
///
/// Each call starts afresh at order 1 with an automatic or given first step and one
/// Jacobian at `(t0, y0)`; call it once per smooth segment and restart at discontinuities.
/// Later Jacobians are computed only when the simplified Newton iteration converges too
/// slowly, and `I − cJ` is refactorized only when the step size or order changes (at most
/// once per `k + 1` steps while steps are accepted). Nothing is heap-allocated.
///
/// # Errors
/// * [`OdeError::InvalidInterval`], [`OdeError::InvalidSample`], [`OdeError::InvalidOption`]
///   before anything is evaluated;
/// * [`OdeError::Rhs`] with the time of the failing call;
/// * [`OdeError::NonFinite`] if `y0`, `f(t0, y0)` or every trial step is NaN or infinite;
/// * [`OdeError::StepSizeTooSmall`] / [`OdeError::TooManySteps`] when the step control gives
///   up (typically a blow-up or an undeclared discontinuity).
pub fn bdf<const N: usize, S: OdeSystem<N>>(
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
    let f0 = eval(sys, t0, &y0, &mut stats)?;
    if !all_finite(&f0) {
        return Err(OdeError::NonFinite { t: t0 });
    }
    let h0 = match opts.first_step {
        Some(h) => h.min(t1 - t0).min(opts.max_step),
        None => select_initial_step(
            sys,
            t0,
            &y0,
            &f0,
            t1,
            opts.max_step,
            1,
            &opts.tol,
            &mut stats,
        )?,
    };
    let mut state = Bdf::new(sys, t0, y0, f0, h0, t1, opts, stats)?;
    while state.t < t1 {
        state.step(sys)?;
        let stop = samples.report(state.t, state.y(), |t| state.dense(t), &mut on_sample);
        if let Some(y) = stop {
            return Ok((y, state.stats));
        }
        state.adapt();
    }
    Ok((*state.y(), state.stats))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ode::{FnSystem, Tolerances};

    #[test]
    fn order_rises_on_a_smooth_problem() {
        let mut sys = FnSystem(|t: f64, _y: &SVector<f64, 1>| SVector::from([t.cos()]));
        let opts = AdaptiveOptions::new(Tolerances::new(1e-10, 1e-12));
        let y0 = SVector::zeros();
        let f0 = sys.rhs(0.0, &y0).unwrap();
        let mut state =
            Bdf::new(&mut sys, 0.0, y0, f0, 1e-4, 10.0, &opts, Stats::default()).unwrap();
        let mut max_order = 1;
        while state.t < 10.0 {
            state.step(&mut sys).unwrap();
            state.adapt();
            max_order = max_order.max(state.order);
        }
        assert!(max_order >= 4, "{max_order}");
        assert!((state.y()[0] - 10f64.sin()).abs() < 1e-8);
        // No Jacobian refresh needed for a state-independent right-hand side.
        assert_eq!(state.stats.jacobian_evals, 1);
    }
}
