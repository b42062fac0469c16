//! The error type [`OdeError`] shared by all integrators of this crate.

/// Why an integration stopped before reaching its end time, or never started.
///
/// `E` is the [`OdeSystem::Error`](crate::OdeSystem::Error) of the system being integrated.
/// Every variant raised during the integration carries the time `t` at which it happened
/// ([`OdeError::time`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OdeError<E> {
    /// The right-hand side (or the Jacobian) returned an error when called at time `t`.
    #[error("the right-hand side failed at t = {t} s")]
    Rhs {
        /// Time argument of the failing call (a trial point, not necessarily accepted).
        t: f64,
        /// The model's error, also available through [`std::error::Error::source`].
        source: E,
    },
    /// The state or its derivative became NaN or infinite at time `t` (the last accepted
    /// time for the adaptive methods, where every shorter trial step failed the same way).
    #[error(
        "the solution became NaN or infinite after t = {t} s: the model diverges there \
         (blow-up, division by zero, or an invalid state)"
    )]
    NonFinite {
        /// Time of the last finite state.
        t: f64,
    },
    /// The adaptive step size fell below its floor at time `t`.
    #[error(
        "step size {h:e} s fell below its floor at t = {t} s: the solution may blow up, have a \
         discontinuity that was not declared to the driver, or the tolerances are too tight \
         for f64"
    )]
    StepSizeTooSmall {
        /// Time of the last accepted step.
        t: f64,
        /// The rejected step size.
        h: f64,
    },
    /// The step budget [`BdfOptions::max_steps`](crate::BdfOptions::max_steps) ran out.
    #[error(
        "gave up at t = {t} s after {steps} step attempts: the budget `BdfOptions::max_steps` \
         ran out; raise it, or loosen the tolerances if the steps are needlessly small"
    )]
    TooManySteps {
        /// Time of the last accepted step.
        t: f64,
        /// Step attempts made (accepted and rejected).
        steps: usize,
    },
    /// The interval `[t0, t1]` is empty or not finite; for a stepper, `t0` is its time and `t1`
    /// its stop time, which the step would go past, or a start time that is not finite.
    #[error("invalid time interval [{t0}, {t1}]: both ends must be finite and t1 > t0")]
    InvalidInterval {
        /// Start time given.
        t0: f64,
        /// End time given.
        t1: f64,
    },
    /// An option is out of its range.
    #[error("invalid option {name} = {value}: expected {expected}")]
    InvalidOption {
        /// Field name, e.g. `"rtol"`.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The accepted range, in words.
        expected: &'static str,
    },
}

impl<E> OdeError<E> {
    /// Time at which the integration failed; `None` for errors found before it started
    /// (invalid interval or options).
    #[must_use]
    pub fn time(&self) -> Option<f64> {
        match self {
            Self::Rhs { t, .. }
            | Self::NonFinite { t }
            | Self::StepSizeTooSmall { t, .. }
            | Self::TooManySteps { t, .. } => Some(*t),
            Self::InvalidInterval { .. } | Self::InvalidOption { .. } => None,
        }
    }

    /// Converts the model error with `f`, keeping everything else (for callers that wrap
    /// integrators in their own error type).
    pub fn map_rhs<E2>(self, f: impl FnOnce(E) -> E2) -> OdeError<E2> {
        match self {
            Self::Rhs { t, source } => OdeError::Rhs {
                t,
                source: f(source),
            },
            Self::NonFinite { t } => OdeError::NonFinite { t },
            Self::StepSizeTooSmall { t, h } => OdeError::StepSizeTooSmall { t, h },
            Self::TooManySteps { t, steps } => OdeError::TooManySteps { t, steps },
            Self::InvalidInterval { t0, t1 } => OdeError::InvalidInterval { t0, t1 },
            Self::InvalidOption {
                name,
                value,
                expected,
            } => OdeError::InvalidOption {
                name,
                value,
                expected,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::error::Error;
    use std::fmt;

    #[derive(Debug, PartialEq)]
    struct Singular;
    impl fmt::Display for Singular {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("mass matrix not positive definite")
        }
    }
    impl Error for Singular {}

    #[test]
    fn rhs_errors_expose_their_source_and_time() {
        let err = OdeError::Rhs {
            t: 1.5,
            source: Singular,
        };
        assert_eq!(err.time(), Some(1.5));
        assert!(err.to_string().contains("t = 1.5"));
        let source = err.source().expect("source");
        assert_eq!(source.to_string(), "mass matrix not positive definite");
        let mapped = err.map_rhs(|s| format!("{s}"));
        assert_eq!(
            mapped,
            OdeError::Rhs {
                t: 1.5,
                source: "mass matrix not positive definite".into()
            }
        );
    }

    #[test]
    fn messages_carry_the_numbers() {
        let e: OdeError<Singular> = OdeError::StepSizeTooSmall { t: 0.25, h: 1e-15 };
        assert!(e.to_string().contains("1e-15") && e.to_string().contains("0.25"));
        assert!(e.source().is_none());
        let e: OdeError<Singular> = OdeError::InvalidOption {
            name: "rtol",
            value: 2.0,
            expected: "x",
        };
        assert_eq!(e.time(), None);
        assert!(e.to_string().contains("rtol = 2"));
        let e: OdeError<Singular> = OdeError::TooManySteps { t: 3.0, steps: 17 };
        assert!(e.to_string().contains("17") && e.to_string().contains("t = 3"));
    }
}
