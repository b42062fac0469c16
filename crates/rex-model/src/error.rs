//! Errors of the platform model.

/// What can go wrong when building a platform model.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is not finite or outside its physical range.
    #[error("`{name}` = {value} is not allowed: it must be {allowed}")]
    InvalidParameter {
        /// The parameter's name, as in the scenario file.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// The third column of `G` violates the constraint: `A G3 ≠ 0` at this heading.
    #[error(
        "the third column of G violates the no-longitudinal-slip constraint at θ = {theta}: \
         |A G3| = {residual:e}; choose G3 with A G3 = 0"
    )]
    ConstraintViolated {
        /// The heading where the check failed.
        theta: f64,
        /// The norm of `A G3`.
        residual: f64,
    },
    /// `G` loses rank (its third column lies in the span of the first two) at this heading.
    #[error(
        "G has rank < 3 at θ = {theta} (smallest singular value {sigma_min:e}); G3 must include \
         lateral motion, independent of G1 and G2"
    )]
    RankDeficient {
        /// The heading where the check failed.
        theta: f64,
        /// The smallest singular value of `G`.
        sigma_min: f64,
    },
    /// `B_e* = Gᵀ B_e` is singular at this heading.
    #[error("B_e* = Gᵀ B_e is singular at θ = {theta} (det = {det:e}); choose B3 with G3ᵀ B3 ≠ 0")]
    SingularBeStar {
        /// The heading where the check failed.
        theta: f64,
        /// The determinant of `B_e*`.
        det: f64,
    },
    /// The factitious input could not be set to zero: `β · M_c* e3 = 0` (docs/model.md, Controllers: Factitious force).
    #[error(
        "the factitious input cannot be held at zero at θ = {theta}: β·M_c*·e3 = {value:e} (the \
         solvability condition of docs/model.md, Controllers: Factitious force)"
    )]
    NotSolvable {
        /// The heading where the check failed.
        theta: f64,
        /// The value of `β · M_c* e3`.
        value: f64,
    },
    /// The derivative of `G3` given by the columns does not match the derivative of `G3`.
    #[error(
        "the derivative of G3 given at θ = {theta} differs from the derivative of G3 by \
         {difference:e}"
    )]
    WrongDerivative {
        /// The heading where the check failed.
        theta: f64,
        /// The difference between the given derivative and a central difference.
        difference: f64,
    },
    /// A key of terrain patch `index` is not finite or outside its range.
    #[error("`patch.{index}.{name}` = {value} is not allowed: it must be {allowed}")]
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
