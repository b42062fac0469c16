//! Errors of the states given to [`crate::terms_at`].

use std::fmt;

use mobman_scenario::ScenarioError;

/// What can be wrong with a state or the scenario of its robot.
#[derive(Debug)]
#[non_exhaustive]
pub enum Error {
    /// `q` or `w` has the wrong number of entries.
    Length {
        /// `q` or `w`.
        name: &'static str,
        /// The number of entries given.
        got: usize,
        /// The number of entries it must have.
        expected: usize,
        /// What the entries are (for `q`: the platform's and the joints' coordinates).
        what: String,
    },
    /// An entry is not a finite number.
    NotFinite {
        /// `q` or `w`.
        name: &'static str,
        /// The entry's index from 0.
        index: usize,
        /// The entry.
        value: f64,
    },
    /// A term at a state is not finite (the state is far out of the model's range): the
    /// first such term in docs/cli.md's order.
    TermNotFinite {
        /// The term's key (`M`, `C_c`, ...).
        term: &'static str,
        /// The entry's index, `[i]` or `[i][j]`.
        at: String,
    },
    /// The scenario's robot cannot be built.
    Scenario(ScenarioError),
}

impl From<ScenarioError> for Error {
    fn from(e: ScenarioError) -> Self {
        Error::Scenario(e)
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Length {
                name,
                got,
                expected,
                what,
            } => write!(
                f,
                "`{name}` has {got} numbers; it must have exactly {expected}{what}"
            ),
            Error::NotFinite { name, index, value } => {
                write!(f, "`{name}[{index}]` = {value} is not a finite number")
            }
            Error::TermNotFinite { term, at } => write!(
                f,
                "the term `{term}` is not finite at this state (`{term}{at}` is infinite or NaN): \
                 the state is out of the model's range"
            ),
            Error::Scenario(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            // Transparent: the scenario error's own text and source.
            Error::Scenario(e) => e.source(),
            Error::Length { .. } | Error::NotFinite { .. } | Error::TermNotFinite { .. } => None,
        }
    }
}
