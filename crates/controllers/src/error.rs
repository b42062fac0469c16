//! Errors of the controllers.

use std::fmt;

/// What can go wrong when building or running a controller.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is not finite or outside its range.
    InvalidParameter {
        /// The parameter's name, as in the scenario file.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// `B_e*` is singular at the current state.
    SingularInput,
    /// The factitious input cannot be held at zero: `β · M_c* e3` vanished (docs/model.md, Controllers: Factitious force).
    NotSolvable {
        /// The value of `β · M_c* e3`.
        value: f64,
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
            Error::SingularInput => write!(f, "B_e* is singular at this state"),
            Error::NotSolvable { value } => write!(
                f,
                "the factitious input cannot be held at zero: β·M_c*·e3 = {value:e} \
                 (the solvability condition of docs/model.md, Controllers: Factitious force)"
            ),
        }
    }
}

impl std::error::Error for Error {}
