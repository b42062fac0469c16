//! Errors of the controllers.

/// What can go wrong when building or running a controller.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is not finite or outside its range.
    #[error("`{name}` = {value} is not allowed: it must be {allowed}")]
    InvalidParameter {
        /// The parameter's name, as in the scenario file.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// An entry of an array parameter is not finite or outside its range.
    #[error("`{name}[{index}]` = {value} is not allowed: it must be {allowed}")]
    InvalidEntry {
        /// The parameter's name, as in the scenario file.
        name: &'static str,
        /// The entry, from 0 (32 bits: the error then takes no more room than
        /// [`Error::InvalidParameter`], and the errors of a run that hold it stay small).
        index: u32,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// A diagonal `K_d` whose length is not the number of reduced velocities.
    #[error(
        "`kd` has {got} entries: a diagonal K_d needs {expected}, one per reduced velocity (3 + \
         the arm's joints)"
    )]
    GainLength {
        /// Entries given.
        got: usize,
        /// Entries needed: 3 + the arm's joints.
        expected: usize,
    },
    /// `B_e*` is singular at the current state.
    #[error("B_e* is singular at this state")]
    SingularInput,
    /// A measurement handed to [`crate::Controller::step`] has the wrong length.
    #[error(
        "`{name}` has {got} entries, expected {expected} (5 + the arm's joints: x, y, θ, φ1, φ2, \
         q1..qn)"
    )]
    InputLength {
        /// `q` or `qdot`.
        name: &'static str,
        /// Entries given.
        got: usize,
        /// Entries needed: 5 + the arm's joints.
        expected: usize,
    },
    /// A measurement or the time handed to [`crate::Controller::step`] is NaN or infinite.
    #[error("`{name}` entry {index} is NaN or infinite")]
    NotFinite {
        /// `t`, `q` or `qdot`.
        name: &'static str,
        /// The entry.
        index: usize,
    },
    /// [`crate::StepController::step`] computed a command or a state that is not finite: the
    /// measurements are far out of the model's range (`q[0] = 1e308`, say).
    #[error(
        "the command at t = {t} is not finite: `q` and `qdot` are far out of the model's range \
         (the controller's state is left as it was)"
    )]
    NotFiniteCommand {
        /// The time of the call.
        t: f64,
    },
    /// [`crate::Controller::step`] was called at a time before its last call.
    #[error(
        "`t` = {t} goes backwards: the last call was at t = {last} (call `reset` to start again)"
    )]
    TimeBackwards {
        /// The time given.
        t: f64,
        /// The last call's time.
        last: f64,
    },
    /// The factitious input cannot be held at zero: `β · M_c* e3` vanished (docs/model.md, Controllers: Factitious force).
    #[error(
        "the factitious input cannot be held at zero: β·M_c*·e3 = {value:e} (the solvability \
         condition of docs/model.md, Controllers: Factitious force)"
    )]
    NotSolvable {
        /// The value of `β · M_c* e3`.
        value: f64,
    },
    /// A path or table has fewer samples than interpolation needs.
    #[error("{got} samples: at least {needed} are needed")]
    TooFewSamples {
        /// Samples given.
        got: usize,
        /// Samples needed.
        needed: usize,
    },
    /// A table's times (or a path's knots) do not increase strictly.
    #[error(
        "time {value} of sample {index} does not come after {previous}: times must increase \
         strictly"
    )]
    NotIncreasing {
        /// The sample, from 0.
        index: usize,
        /// Its time.
        value: f64,
        /// The time of the sample before it.
        previous: f64,
    },
    /// A sample holds NaN or an infinite number.
    #[error("sample {index} has NaN or an infinite number in column {column}")]
    NotFiniteSample {
        /// The sample, from 0.
        index: usize,
        /// The column, from 0 (the time's).
        column: usize,
    },
    /// Two consecutive waypoints are the same point.
    #[error("point {index} repeats the point before it: consecutive points must differ")]
    RepeatedPoint {
        /// The second of the two, from 0.
        index: usize,
    },
    /// The path's heading is undefined: its speed vanishes (a table without θ stops).
    #[error(
        "the path stops at {at} (its speed vanishes), where its heading is undefined: give the \
         heading θ as a fourth column"
    )]
    Stops {
        /// Where \[s of the table, or m along the waypoints\].
        at: f64,
    },
    /// The path turns by half a turn or more between two samples.
    #[error(
        "the path turns by half a turn or more between samples {piece} and {}: add samples in \
         between",
        .piece + 1
    )]
    TurnsTooFast {
        /// The piece, from 0 (between samples `piece` and `piece + 1`).
        piece: usize,
    },
    /// The waypoints are too close together to speed up and slow down at the acceleration.
    #[error(
        "the path is {length:.3} m long, but speeding up from rest and slowing down to rest \
         need {needed:.3} m at this speed and acceleration: lower the speed or raise the \
         acceleration"
    )]
    TooShort {
        /// The path's length \[m\].
        length: f64,
        /// The length the ramps need \[m\].
        needed: f64,
    },
}

#[cfg(test)]
mod tests {
    use crate::{AntiWindup, Damping, FactitiousForce, Limits};
    use nalgebra::SVector;

    /// A bad entry of an array parameter is named by its index.
    #[test]
    fn a_bad_entry_names_its_index() {
        let limits = Limits::<3> {
            side_torque: None,
            joint_torque: Some(SVector::from([1.0, -2.0, 1.0])),
            anti_windup: AntiWindup::Freeze,
        };
        assert_eq!(
            limits.checked().unwrap_err().to_string(),
            "`joint_torque[1]` = -2 is not allowed: it must be a finite number > 0 [N m]"
        );
        let damping = Damping::Diagonal(vec![300.0, 300.0, f64::NAN]);
        assert_eq!(
            FactitiousForce::with_damping(damping)
                .unwrap_err()
                .to_string(),
            "`kd[2]` = NaN is not allowed: it must be a number in [1e-6, 1e6]"
        );
    }
}
