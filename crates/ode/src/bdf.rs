//! The variable-order (1–5) BDF/NDF stepper [`Bdf`]: step-size and order control of SciPy's
//! `BDF` class (`scipy/integrate/_ivp/bdf.py`, `_step_impl`), forward direction only. The
//! formulas themselves are in `ndf.rs`.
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
//!   calls, a finite-difference Jacobian `n` of them.
//! * A Jacobian refresh reuses `f(t_new, y_predict)` from the first Newton iteration.
//! * Dense output between steps uses the polynomial of the order the step was taken with,
//!   not the order selected for the next step: order and step selection run at the start of
//!   the next step.
//! * NaN or infinite values in a trial step count as a Newton failure (step halved, as in
//!   SciPy); if the step size then collapses, the error is [`OdeError::NonFinite`] rather
//!   than [`OdeError::StepSizeTooSmall`]. A step budget bounds the work between stop times.

mod trial;

use crate::lu::Lu;
use crate::ndf::{
    Coefficients, DIFFERENCES, MAX_FACTOR, MAX_ORDER, NewtonBuffers, Rate, change_d, interpolate,
};
use crate::support::{
    InitialStepScratch, all_finite, check_before_stop, check_start, check_step, eval,
    rms_scaled_by, select_initial_step, step_floor,
};
use crate::{BdfOptions, OdeError, OdeSystem, Stats, Stepper};
use nalgebra::DMatrix;

/// What order and step selection needs from the last accepted step; its error weights are in
/// `Bdf::accepted_scale`.
#[derive(Clone, Copy)]
struct Accepted {
    error_norm: f64,
    safety: f64,
}

/// A rejected trial step; `non_finite` tells whether NaN or infinite values caused it, for the
/// error if the step size then collapses.
#[derive(Clone, Copy)]
struct Rejected {
    non_finite: bool,
}

/// The variable-order NDF/BDF method (crate docs) as a stepper: one accepted step per
/// [`step`](Bdf::step), dense output on the last step, restarts at discontinuities of `f`.
///
/// It owns the history of backward differences, the Jacobian, the factorization of `I − cJ` and
/// every scratch vector, all allocated in [`new`](Bdf::new) for the state size `n`; stepping,
/// interpolating and restarting allocate nothing.
///
/// Jacobians are computed at each (re)start and then only when the simplified Newton iteration
/// converges too slowly, and `I − cJ` is refactorized only when the step size or order
/// changes (at most once per `k + 1` steps while steps are accepted).
pub struct Bdf {
    opts: BdfOptions,
    coef: Coefficients,
    newton_tol: f64,
    n: usize,
    t: f64,
    t_stop: f64,
    h_abs: f64,
    order: usize,
    n_equal_steps: usize,
    /// Backward differences, `DIFFERENCES` rows of `n`.
    d: Vec<f64>,
    jac: DMatrix<f64>,
    lu: Lu,
    /// The `c` of the factorization in `lu`, if it is current.
    lu_c: Option<f64>,
    accepted: Option<Accepted>,
    accepted_scale: Vec<f64>,
    /// The `c` of the factorization the Newton iteration last measured its contraction rate
    /// with, and that rate; forgotten when the Jacobian is refreshed.
    newton_rate: Option<(f64, Rate)>,
    /// Set by a (re)start: the first step size is still to be chosen, from `f0`, against the
    /// stop time in force at the first step.
    first_step_pending: bool,
    f0: Vec<f64>,
    /// Step attempts before the current budget started.
    attempts_base: usize,
    stats: Stats,
    // Scratch, each `n` long except `change`.
    y_predict: Vec<f64>,
    psi: Vec<f64>,
    scale: Vec<f64>,
    newton: NewtonBuffers,
    initial: InitialStepScratch,
    /// `MAX_ORDER + 1` rows, for re-sampling the differences.
    change: Vec<f64>,
}

impl Bdf {
    /// A solver at `(t0, y0)` for the state size `y0.len()`: validates the options, evaluates
    /// `f(t0, y0)` and the Jacobian there. The first step size is chosen at the first
    /// [`step`](Bdf::step) (given, or SciPy's automatic choice, clipped to the stop time then
    /// in force and to `max_step`); no stop time is set.
    ///
    /// # Errors
    /// [`OdeError::InvalidOption`]; [`OdeError::InvalidInterval`] for a `t0` that is not
    /// finite; [`OdeError::NonFinite`] if `y0` or `f(t0, y0)` is not finite;
    /// [`OdeError::Rhs`].
    pub fn new<S: OdeSystem>(
        sys: &mut S,
        t0: f64,
        y0: &[f64],
        options: &BdfOptions,
    ) -> Result<Self, OdeError<S::Error>> {
        options.validate()?;
        let n = y0.len();
        let rtol = options.tol.rtol;
        let mut solver = Self {
            opts: *options,
            coef: Coefficients::new(),
            newton_tol: options
                .newton_tol
                .unwrap_or((10.0 * f64::EPSILON / rtol).max(0.03f64.min(rtol.sqrt()))),
            n,
            t: t0,
            t_stop: f64::INFINITY,
            h_abs: 0.0,
            order: 1,
            n_equal_steps: 0,
            d: vec![0.0; DIFFERENCES * n],
            jac: DMatrix::zeros(n, n),
            lu: Lu::new(n),
            lu_c: None,
            accepted: None,
            accepted_scale: vec![0.0; n],
            newton_rate: None,
            first_step_pending: true,
            f0: vec![0.0; n],
            attempts_base: 0,
            stats: Stats::default(),
            y_predict: vec![0.0; n],
            psi: vec![0.0; n],
            scale: vec![0.0; n],
            newton: NewtonBuffers::new(n),
            initial: InitialStepScratch::new(n),
            change: vec![0.0; (MAX_ORDER + 1) * n],
        };
        solver.restart(sys, t0, y0)?;
        Ok(solver)
    }

    /// Order-1 start at `(t0, y0)` with `f0` and a fresh history, the Jacobian left as it is.
    fn start_keeping_jacobian<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: &[f64],
    ) -> Result<(), OdeError<S::Error>> {
        check_start(t0, y0, self.n, self.t_stop)?;
        self.t = t0;
        self.d.fill(0.0);
        self.d[..self.n].copy_from_slice(y0);
        eval(sys, t0, y0, &mut self.f0, &mut self.stats)?;
        if !all_finite(&self.f0) {
            return Err(OdeError::NonFinite { t: t0 });
        }
        self.order = 1;
        self.n_equal_steps = 0;
        self.lu_c = None;
        self.accepted = None;
        self.newton_rate = None;
        self.first_step_pending = true;
        self.attempts_base = self.stats.steps + self.stats.rejected;
        Ok(())
    }

    /// Re-samples the history for the step size `factor · h` at the current order.
    fn rescale(&mut self, factor: f64) {
        change_d(&mut self.d, self.n, self.order, factor, &mut self.change);
        self.h_abs *= factor;
        self.n_equal_steps = 0;
    }

    /// The first step size after a (re)start, and the history `D[1] = h f0` that goes with it.
    fn first_step<S: OdeSystem>(&mut self, sys: &mut S) -> Result<(), OdeError<S::Error>> {
        let (t0, n) = (self.t, self.n);
        let interval = self.t_stop - t0;
        let h0 = match self.opts.first_step {
            Some(h) => h.min(interval).min(self.opts.max_step),
            None => select_initial_step(
                sys,
                t0,
                &self.d[..n],
                &self.f0,
                interval,
                self.opts.max_step,
                1,
                &self.opts.tol,
                &mut self.initial,
                &mut self.stats,
            )?,
        };
        for (d1, f0) in self.d[n..2 * n].iter_mut().zip(&self.f0) {
            *d1 = f0 * h0;
        }
        self.h_abs = h0;
        self.first_step_pending = false;
        Ok(())
    }

    /// Order and step size selection after `k + 1` equal steps (end of SciPy's `_step_impl`),
    /// pending from the last accepted step.
    fn adapt(&mut self) {
        let Some(Accepted { error_norm, safety }) = self.accepted.take() else {
            return;
        };
        let (order, n) = (self.order, self.n);
        if self.n_equal_steps < order + 1 {
            return;
        }
        let error_const = &self.coef.error_const;
        let scale = &self.accepted_scale;
        let error_m_norm = if order > 1 {
            rms_scaled_by(
                &self.d[order * n..(order + 1) * n],
                error_const[order - 1],
                scale,
            )
        } else {
            f64::INFINITY
        };
        let error_p_norm = if order < MAX_ORDER {
            rms_scaled_by(
                &self.d[(order + 2) * n..(order + 3) * n],
                error_const[order + 1],
                scale,
            )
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
        self.lu_c = None;
    }
}

impl Stepper for Bdf {
    /// Starts the method afresh at `(t, y)` at order 1 (`f0`, the Jacobian there, a fresh
    /// history), as [`new`](Bdf::new) does, keeping the buffers, the stop time and the
    /// statistics: for a jump of `f` (a new smooth piece), where the history of differences no
    /// longer describes the solution. Costs a right-hand side, a Jacobian and, at the next step,
    /// the automatic first step's extra call.
    ///
    /// # Errors
    /// As for [`new`](Bdf::new), but for the options.
    ///
    /// # Panics
    /// If `y.len()` is not the state size.
    fn restart<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
    ) -> Result<(), OdeError<S::Error>> {
        self.start_keeping_jacobian(sys, t, y)?;
        self.stats.jacobian_evals += 1;
        self.y_predict.copy_from_slice(y);
        sys.jacobian(t, &mut self.y_predict, &self.f0, &mut self.jac)
            .map_err(|source| OdeError::Rhs { t, source })
    }

    /// A cheaper restart at `(t, y)` for a small jump of `f`: [`restart`](Bdf::restart) but for
    /// the Jacobian, which is kept (no finite differences: 2 right-hand side calls with the
    /// automatic first step instead of `n + 2`). The Jacobian only steers the Newton
    /// iteration, so the steps are those of a full restart as long as the iteration converges
    /// with it; it is refreshed when it does not.
    ///
    /// # Errors
    /// As for [`restart`](Bdf::restart).
    ///
    /// # Panics
    /// If `y.len()` is not the state size.
    fn restart_warm<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
    ) -> Result<(), OdeError<S::Error>> {
        self.start_keeping_jacobian(sys, t, y)
    }

    /// Steps end exactly at `t_stop`, none goes past it; also starts a new step budget
    /// ([`BdfOptions::max_steps`]). A step asked for at or after the stop time is an error.
    fn set_stop_time(&mut self, t_stop: f64) {
        self.t_stop = t_stop;
        self.attempts_base = self.stats.steps + self.stats.rejected;
    }

    /// The time of the last accepted step (or of the start).
    fn t(&self) -> f64 {
        self.t
    }

    /// The state at [`t`](Bdf::t).
    fn state(&self) -> &[f64] {
        &self.d[..self.n]
    }

    /// Work done since the solver was made, over all restarts.
    fn stats(&self) -> Stats {
        self.stats
    }

    /// The state at `t` in the last step `[t − h, t_now]` into `out` (`n` long): Newton's
    /// backward-difference form of the step's interpolating polynomial (SciPy's
    /// `BdfDenseOutput`), accurate to about the tolerance; exactly the state at `t_now`.
    /// Outside the last step it extrapolates.
    fn interpolate(&self, t: f64, out: &mut [f64]) {
        if t == self.t || self.first_step_pending {
            out.copy_from_slice(self.state());
        } else {
            interpolate(&self.d, self.order, self.t, self.h_abs, t, out);
        }
    }

    /// One accepted step (SciPy's `_step_impl`), after the order and step selection that the
    /// previous accepted step left pending; returns the new time.
    ///
    /// # Errors
    /// [`OdeError::InvalidInterval`] at or after the stop time; [`OdeError::Rhs`] with the
    /// time of the failing call; [`OdeError::NonFinite`] if every trial step is NaN or
    /// infinite; [`OdeError::StepSizeTooSmall`] / [`OdeError::TooManySteps`] when the step
    /// control gives up (typically a blow-up or an undeclared discontinuity).
    fn step<S: OdeSystem>(&mut self, sys: &mut S) -> Result<f64, OdeError<S::Error>> {
        let t = self.t;
        check_before_stop(t, self.t_stop)?;
        if self.first_step_pending {
            self.first_step(sys)?;
        }
        self.adapt();
        let min_step = step_floor(t, self.t_stop, self.opts.min_step);
        self.clamp_step(min_step);
        let mut jacobian_refreshed = false;
        let mut last_failure_non_finite = false;
        loop {
            // A NaN step size (from an overflowing first-step estimate, say) is caught here too.
            check_step(t, self.h_abs, min_step, last_failure_non_finite)?;
            let attempts = self.stats.steps + self.stats.rejected - self.attempts_base;
            if attempts >= self.opts.max_steps {
                return Err(OdeError::TooManySteps { t, steps: attempts });
            }
            let t_new = self.trial_end(t);
            self.predict();
            let corrected = self.correct(sys, t_new, &mut jacobian_refreshed)?;
            match corrected.and_then(|iterations| self.error_test(iterations)) {
                Ok(accepted) => {
                    self.accept(t_new, accepted);
                    return Ok(t_new);
                }
                Err(Rejected { non_finite }) => last_failure_non_finite = non_finite,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{FnSystem, Tolerances};

    #[test]
    fn order_rises_on_a_smooth_problem() {
        let mut sys = FnSystem(|t: f64, _y: &[f64], dy: &mut [f64]| dy[0] = t.cos());
        let opts = BdfOptions {
            first_step: Some(1e-4),
            ..BdfOptions::new(Tolerances::new(1e-10, 1e-12))
        };
        let mut solver = Bdf::new(&mut sys, 0.0, &[0.0], &opts).unwrap();
        solver.set_stop_time(10.0);
        let mut max_order = 1;
        while solver.t() < 10.0 {
            solver.step(&mut sys).unwrap();
            max_order = max_order.max(solver.order);
        }
        assert!(max_order >= 4, "{max_order}");
        assert!((solver.state()[0] - 10f64.sin()).abs() < 1e-8);
        // No Jacobian refresh needed for a state-independent right-hand side.
        assert_eq!(solver.stats().jacobian_evals, 1);
    }
}
