//! Errors of the assembled model.

use std::fmt;

/// What can go wrong when building a [`crate::Robot`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// The platform's parameters or its factitious columns are not admissible.
    Platform(rex_model::Error),
    /// A terrain parameter is out of range.
    Terrain(rex_model::Error),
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
            Error::Platform(e) => write!(f, "platform: {e}"),
            Error::Terrain(e) => write!(f, "terrain: {e}"),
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

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Platform(e) | Error::Terrain(e) => Some(e),
            Error::InvalidArmParameter { .. } => None,
        }
    }
}
