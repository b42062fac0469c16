//! Errors of the assembled model.

use std::fmt;

/// What can go wrong when building the parts of a [`crate::Robot`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// An arm parameter is not finite or outside its physical range.
    InvalidArmParameter {
        /// The parameter's name, as in the scenario file (`link_masses`, ...).
        name: &'static str,
        /// The index in that array, from 0.
        index: usize,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::InvalidArmParameter {
                name,
                index,
                value,
                allowed,
            } => {
                write!(
                    f,
                    "arm: `{name}[{index}]` = {value} is not allowed: it must be {allowed}"
                )
            }
        }
    }
}

impl std::error::Error for Error {}
