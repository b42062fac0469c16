//! Tolerances, the options of the BDF integrator, work statistics, and the input checks shared
//! by all integrators.

use crate::OdeError;
use std::ops::{Add, AddAssign};

/// Smallest accepted relative tolerance: below `100 ε` the error estimate is dominated by
/// rounding (SciPy clamps to the same value; here it is an error instead).
pub const MIN_RTOL: f64 = 100.0 * f64::EPSILON;

/// Mixed error tolerance: a component `y_i` is accurate enough when its local error estimate
/// is below `atol + rtol·|y_i|` in the root-mean-square sense over all components.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance, in `[MIN_RTOL, 1)`.
    pub rtol: f64,
    /// Absolute tolerance (same units as the state, for all components), finite and `> 0`.
    pub atol: f64,
}

impl Tolerances {
    /// Tolerances `rtol`, `atol` (checked when an integrator starts).
    #[must_use]
    pub const fn new(rtol: f64, atol: f64) -> Self {
        Self { rtol, atol }
    }

    /// Checks the ranges documented on the fields.
    ///
    /// # Errors
    /// [`OdeError::InvalidOption`] naming the offending field.
    pub fn validate<E>(&self) -> Result<(), OdeError<E>> {
        if !(MIN_RTOL..1.0).contains(&self.rtol) {
            return Err(invalid(
                "rtol",
                self.rtol,
                "a relative tolerance in [2.2e-14, 1)",
            ));
        }
        if !self.atol.is_finite() || self.atol <= 0.0 {
            return Err(invalid(
                "atol",
                self.atol,
                "a finite absolute tolerance > 0",
            ));
        }
        Ok(())
    }

    /// Error weights `atol + rtol·|y_i|` (SciPy's `scale`) into `scale`.
    pub(crate) fn scale(&self, y: &[f64], scale: &mut [f64]) {
        for (s, y_i) in scale.iter_mut().zip(y) {
            *s = self.atol + self.rtol * y_i.abs();
        }
    }
}

impl Default for Tolerances {
    /// `rtol = 1e-6`, `atol = 1e-9`.
    fn default() -> Self {
        Self::new(1e-6, 1e-9)
    }
}

/// Options of the BDF integrator [`Bdf`](crate::Bdf).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BdfOptions {
    /// Error tolerances.
    pub tol: Tolerances,
    /// First trial step; `None` selects it from the derivatives at `t0` (SciPy's
    /// `select_initial_step`, one extra right-hand side call). Clipped to the interval and to
    /// the distance to the stop time and to `max_step`. Used after every (re)start.
    pub first_step: Option<f64>,
    /// Largest step, `> 0`; `f64::INFINITY` for no limit.
    pub max_step: f64,
    /// Absolute floor of the step size, `≥ 0`. The effective floor is the larger of this and
    /// `10 ε max(|t|, |t_stop|)` (the stop time when one is set); a step that must shrink below
    /// it fails with [`OdeError::StepSizeTooSmall`] (or [`OdeError::NonFinite`] when NaN or
    /// infinite values made it shrink).
    pub min_step: f64,
    /// Budget of step attempts (accepted plus rejected) between two calls of
    /// [`Bdf::new`](crate::Bdf::new), [`Bdf::restart`](crate::Stepper::restart) or
    /// [`Bdf::set_stop_time`](crate::Stepper::set_stop_time), `≥ 1`.
    pub max_steps: usize,
    /// Convergence tolerance of the simplified Newton iteration, in units of the error
    /// tolerance, in `(0, 1)`.
    /// `None` is SciPy's `max(10 ε / rtol, min(0.03, √rtol))`, i.e. `1e-4` at `rtol = 1e-8`.
    /// A looser value such as `0.03` accepts a less converged corrector, which still adds
    /// only a few percent of the tolerance to the local error, and so refreshes the Jacobian
    /// less often on strongly nonlinear systems.
    pub newton_tol: Option<f64>,
}

impl BdfOptions {
    /// Options with tolerances `tol`, automatic first step, no step limits, a budget of
    /// 100 000 step attempts, and SciPy's Newton tolerance.
    #[must_use]
    pub const fn new(tol: Tolerances) -> Self {
        Self {
            tol,
            first_step: None,
            max_step: f64::INFINITY,
            min_step: 0.0,
            max_steps: 100_000,
            newton_tol: None,
        }
    }

    /// Checks every field.
    ///
    /// # Errors
    /// [`OdeError::InvalidOption`] naming the offending field.
    pub fn validate<E>(&self) -> Result<(), OdeError<E>> {
        self.tol.validate()?;
        if let Some(h) = self.first_step.filter(|h| !h.is_finite() || *h <= 0.0) {
            return Err(invalid("first_step", h, "a finite step > 0, or None"));
        }
        if self.max_step.is_nan() || self.max_step <= 0.0 {
            return Err(invalid(
                "max_step",
                self.max_step,
                "a step > 0 (may be infinite)",
            ));
        }
        if !self.min_step.is_finite() || self.min_step < 0.0 {
            return Err(invalid("min_step", self.min_step, "a finite step >= 0"));
        }
        if self.min_step > self.max_step {
            return Err(invalid(
                "min_step",
                self.min_step,
                "a floor not above max_step",
            ));
        }
        if let Some(tol) = self.newton_tol.filter(|tol| !(*tol > 0.0 && *tol < 1.0)) {
            return Err(invalid(
                "newton_tol",
                tol,
                "a Newton tolerance in (0, 1), or None",
            ));
        }
        if self.max_steps == 0 {
            return Err(invalid("max_steps", 0.0, "at least one step"));
        }
        Ok(())
    }
}

impl Default for BdfOptions {
    fn default() -> Self {
        Self::new(Tolerances::default())
    }
}

/// Work done by an integrator since it was made; add the work of several with `+=`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected step attempts (error test or, for BDF, Newton failures).
    pub rejected: usize,
    /// Calls of [`OdeSystem::rhs`](crate::OdeSystem::rhs) made by the integrator itself;
    /// the `n` calls per Jacobian of the default finite-difference
    /// [`OdeSystem::jacobian`](crate::OdeSystem::jacobian) are not included.
    pub rhs_evals: usize,
    /// Calls of [`OdeSystem::jacobian`](crate::OdeSystem::jacobian).
    pub jacobian_evals: usize,
    /// LU factorizations of the Newton matrix `I − c J`.
    pub lu_decompositions: usize,
}

impl AddAssign for Stats {
    fn add_assign(&mut self, other: Self) {
        self.steps += other.steps;
        self.rejected += other.rejected;
        self.rhs_evals += other.rhs_evals;
        self.jacobian_evals += other.jacobian_evals;
        self.lu_decompositions += other.lu_decompositions;
    }
}

impl Add for Stats {
    type Output = Self;
    fn add(mut self, other: Self) -> Self {
        self += other;
        self
    }
}

pub(crate) fn invalid<E>(name: &'static str, value: f64, expected: &'static str) -> OdeError<E> {
    OdeError::InvalidOption {
        name,
        value,
        expected,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type Err = OdeError<()>;

    #[test]
    fn tolerances_are_range_checked() {
        assert!(Tolerances::new(1e-8, 1e-12).validate::<()>().is_ok());
        for (rtol, atol) in [
            (0.0, 1.0),
            (1.0, 1.0),
            (f64::NAN, 1.0),
            (1e-15, 1.0),
            (1e-3, 0.0),
        ]
        .into_iter()
        .chain([(1e-3, -1.0), (1e-3, f64::INFINITY), (1e-3, f64::NAN)])
        {
            let err: Err = Tolerances::new(rtol, atol).validate().unwrap_err();
            assert!(
                matches!(err, OdeError::InvalidOption { .. }),
                "{rtol} {atol}"
            );
        }
    }

    #[test]
    fn options_are_range_checked() {
        let ok = BdfOptions::default();
        assert!(ok.validate::<()>().is_ok());
        let bad = [
            BdfOptions {
                first_step: Some(0.0),
                ..ok
            },
            BdfOptions {
                first_step: Some(f64::INFINITY),
                ..ok
            },
            BdfOptions {
                max_step: 0.0,
                ..ok
            },
            BdfOptions {
                max_step: f64::NAN,
                ..ok
            },
            BdfOptions {
                min_step: -1.0,
                ..ok
            },
            BdfOptions {
                min_step: 2.0,
                max_step: 1.0,
                ..ok
            },
            BdfOptions { max_steps: 0, ..ok },
            BdfOptions {
                newton_tol: Some(0.0),
                ..ok
            },
            BdfOptions {
                newton_tol: Some(f64::NAN),
                ..ok
            },
            BdfOptions {
                newton_tol: Some(1.0),
                ..ok
            },
        ];
        for opts in bad {
            assert!(opts.validate::<()>().is_err(), "{opts:?}");
        }
    }

    #[test]
    fn stats_add_up() {
        let a = Stats {
            steps: 1,
            rejected: 2,
            rhs_evals: 3,
            jacobian_evals: 4,
            lu_decompositions: 5,
        };
        let mut sum = a;
        sum += a;
        assert_eq!(
            sum,
            Stats {
                steps: 2,
                rejected: 4,
                rhs_evals: 6,
                jacobian_evals: 8,
                lu_decompositions: 10
            }
        );
        assert_eq!(a + Stats::default(), a);
    }
}
