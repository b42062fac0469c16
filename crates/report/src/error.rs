//! Errors of the states given to [`crate::terms_at`].

use mobman_scenario::ScenarioError;

/// What can be wrong with a state or the scenario of its robot.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// `q` or `w` has the wrong number of entries.
    #[error("`{name}` has {got} numbers; it must have exactly {expected}{what}")]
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
    #[error("`{name}[{index}]` = {value} is not a finite number")]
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
    #[error(
        "the term `{term}` is not finite at this state (`{term}{at}` is infinite or NaN): the \
         state is out of the model's range"
    )]
    TermNotFinite {
        /// The term's key (`M`, `C_c`, ...).
        term: &'static str,
        /// The entry's index, `[i]` or `[i][j]`.
        at: String,
    },
    /// The scenario's robot cannot be built (its own text and source).
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
}
