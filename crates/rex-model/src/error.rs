//! Errors of the platform model.

use std::fmt;

/// What can go wrong when building a platform model.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is not finite or outside its physical range.
    InvalidParameter {
        /// The parameter's name, as in the scenario file.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// The third column of `G` violates the constraint: `A G3 ≠ 0` at this heading.
    ConstraintViolated {
        /// The heading where the check failed.
        theta: f64,
        /// The norm of `A G3`.
        residual: f64,
    },
    /// `G` loses rank (its third column lies in the span of the first two) at this heading.
    RankDeficient {
        /// The heading where the check failed.
        theta: f64,
        /// The smallest singular value of `G`.
        sigma_min: f64,
    },
    /// `B_e* = Gᵀ B_e` is singular at this heading.
    SingularBeStar {
        /// The heading where the check failed.
        theta: f64,
        /// The determinant of `B_e*`.
        det: f64,
    },
    /// The factitious input could not be set to zero: `β · M_c* e3 = 0` (docs/model.md, Controllers: Factitious force).
    NotSolvable {
        /// The heading where the check failed.
        theta: f64,
        /// The value of `β · M_c* e3`.
        value: f64,
    },
    /// The derivative of `G3` given by the columns does not match the derivative of `G3`.
    WrongDerivative {
        /// The heading where the check failed.
        theta: f64,
        /// The difference between the given derivative and a central difference.
        difference: f64,
    },
    /// A key of terrain patch `index` is not finite or outside its range.
    InvalidPatch {
        /// The patch's place in its list, from 0.
        index: usize,
        /// The key, as in the scenario file (`x.0`, `blend`, ...).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::InvalidParameter {
                name,
                value,
                allowed,
            } => {
                write!(f, "`{name}` = {value} is not allowed: it must be {allowed}")
            }
            Error::ConstraintViolated { theta, residual } => write!(
                f,
                "the third column of G violates the no-longitudinal-slip constraint at \
                 θ = {theta}: |A G3| = {residual:e}; choose G3 with A G3 = 0"
            ),
            Error::RankDeficient { theta, sigma_min } => write!(
                f,
                "G has rank < 3 at θ = {theta} (smallest singular value {sigma_min:e}); \
                 G3 must include lateral motion, independent of G1 and G2"
            ),
            Error::SingularBeStar { theta, det } => write!(
                f,
                "B_e* = Gᵀ B_e is singular at θ = {theta} (det = {det:e}); choose B3 with \
                 G3ᵀ B3 ≠ 0"
            ),
            Error::NotSolvable { theta, value } => write!(
                f,
                "the factitious input cannot be held at zero at θ = {theta}: \
                 β·M_c*·e3 = {value:e} (the solvability condition of docs/model.md, Controllers: Factitious force)"
            ),
            Error::WrongDerivative { theta, difference } => write!(
                f,
                "the derivative of G3 given at θ = {theta} differs from the derivative of G3 \
                 by {difference:e}"
            ),
            Error::InvalidPatch {
                index,
                name,
                value,
                allowed,
            } => write!(
                f,
                "`patch.{index}.{name}` = {value} is not allowed: it must be {allowed}"
            ),
        }
    }
}

impl std::error::Error for Error {}
