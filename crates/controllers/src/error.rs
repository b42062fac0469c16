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
    /// A diagonal `K_d` whose length is not the number of reduced velocities.
    GainLength {
        /// Entries given.
        got: usize,
        /// Entries needed: 3 + the arm's joints.
        expected: usize,
    },
    /// `B_e*` is singular at the current state.
    SingularInput,
    /// A measurement handed to [`crate::Controller::step`] has the wrong length.
    InputLength {
        /// `q` or `qdot`.
        name: &'static str,
        /// Entries given.
        got: usize,
        /// Entries needed: 5 + the arm's joints.
        expected: usize,
    },
    /// A measurement or the time handed to [`crate::Controller::step`] is NaN or infinite.
    NotFinite {
        /// `t`, `q` or `qdot`.
        name: &'static str,
        /// The entry.
        index: usize,
    },
    /// [`crate::Controller::step`] was called at a time before its last call.
    TimeBackwards {
        /// The time given.
        t: f64,
        /// The last call's time.
        last: f64,
    },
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
            Error::GainLength { got, expected } => write!(
                f,
                "`kd` has {got} entries: a diagonal K_d needs {expected}, one per reduced \
                 velocity (3 + the arm's joints)"
            ),
            Error::SingularInput => write!(f, "B_e* is singular at this state"),
            Error::InputLength {
                name,
                got,
                expected,
            } => write!(
                f,
                "`{name}` has {got} entries, expected {expected} (5 + the arm's joints: x, y, θ, \
                 φ1, φ2, q1..qn)"
            ),
            Error::NotFinite { name, index } => {
                write!(f, "`{name}` entry {index} is NaN or infinite")
            }
            Error::TimeBackwards { t, last } => write!(
                f,
                "`t` = {t} goes backwards: the last call was at t = {last} (call `reset` to start \
                 again)"
            ),
            Error::NotSolvable { value } => write!(
                f,
                "the factitious input cannot be held at zero: β·M_c*·e3 = {value:e} \
                 (the solvability condition of docs/model.md, Controllers: Factitious force)"
            ),
        }
    }
}

impl std::error::Error for Error {}
