//! One trial step of [`Bdf`]: the step size within its bounds, the predictor, the corrector
//! (the simplified Newton iteration with its refactorization and Jacobian policy), the error
//! test and the update of the differences on acceptance; [`Bdf`]'s `step` strings them together.

use super::{Accepted, Bdf, Rejected};
use crate::ndf::{MIN_FACTOR, NEWTON_MAXITER, Newton, NewtonProblem, solve_bdf_system};
use crate::support::rms_scaled_by;
use crate::{OdeError, OdeSystem};

impl Bdf {
    /// Brings the step size within `[min_step, max_step]`, re-sampling the history.
    pub(super) fn clamp_step(&mut self, min_step: f64) {
        if self.h_abs > self.opts.max_step {
            self.rescale(self.opts.max_step / self.h_abs);
        } else if self.h_abs < min_step && self.h_abs > 0.0 {
            self.rescale(min_step / self.h_abs);
        }
    }

    /// The end of the trial step from `t`: `t + h`, or the stop time if that is not later
    /// (the history then re-sampled for the shorter step); `h_abs` becomes the step taken.
    pub(super) fn trial_end(&mut self, t: f64) -> f64 {
        let mut t_new = t + self.h_abs;
        if t_new >= self.t_stop {
            t_new = self.t_stop;
            let factor = (t_new - t) / self.h_abs;
            if factor != 1.0 {
                self.rescale(factor);
                self.lu_c = None;
            }
        }
        self.h_abs = t_new - t;
        t_new
    }

    /// The predictor `y_predict`, `ψ` and the error weights `scale` at `y_predict`.
    pub(super) fn predict(&mut self) {
        let (n, order) = (self.n, self.order);
        let (gamma, alpha) = (&self.coef.gamma, &self.coef.alpha);
        // Predictor Σ_{j≤k} ∇^j y_n, and ψ = Σ_j γ_j ∇^j y_n / α_k of the corrector equation
        // (d − c f(t_new, y_predict + d) + ψ = 0, see `solve_bdf_system`). The sums start
        // from zero and run in the order of the former fixed-size code, so that the
        // arithmetic, hence the steps, are the same.
        self.y_predict.fill(0.0);
        self.psi.fill(0.0);
        for (j, d_j) in self.d.chunks_exact(n.max(1)).take(order + 1).enumerate() {
            for (y, d_ji) in self.y_predict.iter_mut().zip(d_j) {
                *y += d_ji;
            }
            if j > 0 {
                for (psi, d_ji) in self.psi.iter_mut().zip(d_j) {
                    *psi += d_ji * gamma[j];
                }
            }
        }
        for psi in &mut self.psi {
            *psi /= alpha[order];
        }
        self.opts.tol.scale(&self.y_predict, &mut self.scale);
    }

    /// The corrector for the step to `t_new`: the simplified Newton iteration with
    /// `c = h / α_k`, refactorizing `I − cJ` and refreshing the Jacobian (once per step, told
    /// by `jacobian_refreshed`) when it fails. Returns its iterations, or the rejection with
    /// the step halved, as SciPy does.
    pub(super) fn correct<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t_new: f64,
        jacobian_refreshed: &mut bool,
    ) -> Result<Result<usize, Rejected>, OdeError<S::Error>> {
        let c = self.h_abs / self.coef.alpha[self.order];
        loop {
            match self.solve(sys, t_new, c)? {
                Newton::Converged { iterations, rate } => {
                    self.newton_rate = rate.map(|rate| (c, rate));
                    return Ok(Ok(iterations));
                }
                Newton::Failed {
                    non_finite,
                    predicted,
                } => {
                    // Departure from SciPy, which refreshes the Jacobian first: if the
                    // factorization is for an older step size (kept after an error-test
                    // rejection), refactorize with the current Jacobian, which costs no
                    // right-hand side calls.
                    if self.lu_c.is_some_and(|lu_c| lu_c != c) {
                        self.lu_c = None;
                        continue;
                    }
                    // Refresh a stale Jacobian once per step, at the predicted point.
                    if !predicted || *jacobian_refreshed {
                        self.stats.rejected += 1;
                        self.rescale(0.5);
                        self.lu_c = None;
                        return Ok(Err(Rejected { non_finite }));
                    }
                    self.stats.jacobian_evals += 1;
                    sys.jacobian(
                        t_new,
                        &mut self.y_predict,
                        &self.newton.f_predict,
                        &mut self.jac,
                    )
                    .map_err(|source| OdeError::Rhs { t: t_new, source })?;
                    self.newton_rate = None;
                    self.lu_c = None;
                    *jacobian_refreshed = true;
                }
            }
        }
    }

    /// One Newton solve for the step to `t_new` with the factorization of `I − cJ`, made
    /// first if there is none; a singular matrix fails like a divergent iteration.
    fn solve<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t_new: f64,
        c: f64,
    ) -> Result<Newton, OdeError<S::Error>> {
        if self.lu_c.is_none() {
            self.stats.lu_decompositions += 1;
            self.lu_c = self.lu.factor_shifted(self.jac.as_slice(), c).then_some(c);
        }
        let Some(lu_c) = self.lu_c else {
            return Ok(Newton::Failed {
                non_finite: false,
                predicted: false,
            });
        };
        let problem = NewtonProblem {
            t_new,
            y_predict: &self.y_predict,
            c,
            psi: &self.psi,
            lu: &self.lu,
            scale: &self.scale,
            tol: self.newton_tol,
            rate_hint: self
                .newton_rate
                .filter(|&(rate_c, _)| rate_c == c && lu_c == c)
                .map(|(_, rate)| rate),
        };
        solve_bdf_system(sys, &problem, &mut self.newton, &mut self.stats)
    }

    /// SciPy's error test of the corrected step that took `iterations`: what order and step
    /// selection needs, or the rejection with the step size reduced for the next trial.
    pub(super) fn error_test(&mut self, iterations: usize) -> Result<Accepted, Rejected> {
        let order = self.order;
        // SciPy's safety factor, for which a step takes at least two iterations.
        let iterations = iterations.max(2);
        let safety =
            0.9 * (2 * NEWTON_MAXITER + 1) as f64 / (2 * NEWTON_MAXITER + iterations) as f64;
        self.opts
            .tol
            .scale(&self.newton.y, &mut self.accepted_scale);
        let error_norm = rms_scaled_by(
            &self.newton.d,
            self.coef.error_const[order],
            &self.accepted_scale,
        );
        if error_norm.is_nan() || error_norm > 1.0 {
            self.stats.rejected += 1;
            let factor = safety * error_norm.powf(-1.0 / (order + 1) as f64);
            // The LU is kept although c changes: it only steers the Newton iteration.
            self.rescale(if factor.is_nan() {
                MIN_FACTOR
            } else {
                factor.max(MIN_FACTOR)
            });
            return Err(Rejected {
                non_finite: !error_norm.is_finite(),
            });
        }
        Ok(Accepted { error_norm, safety })
    }

    /// Takes the corrected step to `t_new`, leaving order and step selection pending.
    pub(super) fn accept(&mut self, t_new: f64, accepted: Accepted) {
        let (n, order) = (self.n, self.order);
        self.stats.steps += 1;
        self.n_equal_steps += 1;
        self.t = t_new;
        // D^{j+1} y_n = D^j y_n − D^j y_{n−1}, with d = D^{k+1} y_n.
        let d = &mut self.d;
        for (i, &corr) in self.newton.d.iter().enumerate() {
            d[(order + 2) * n + i] = corr - d[(order + 1) * n + i];
            d[(order + 1) * n + i] = corr;
        }
        for j in (0..=order).rev() {
            let (low, high) = d.split_at_mut((j + 1) * n);
            for (d_j, next) in low[j * n..].iter_mut().zip(&high[..n]) {
                *d_j += next;
            }
        }
        self.accepted = Some(accepted);
    }
}
