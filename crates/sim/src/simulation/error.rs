//! Why a run stops: settings out of range, a divergence with its cause, state and its
//! builder's advice, or a cancellation.

use std::convert::Infallible;

use mobman_ode::OdeError;

use crate::closed_loop::LoopError;

/// A setting of a simulation out of its range, named by its path in [`crate::Simulation`]
/// (`duration`, `sample_period`, `sensing.rate`, `sensing.noise.joints`, ...) or, for a call of
/// [`crate::ExternalStep`] or [`crate::PlantStep`], by its argument; a scenario file names it by
/// its own key.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum InvalidSetting {
    /// A value outside its range.
    #[error("`{name}` = {value} is not allowed: it must be {allowed}")]
    Range {
        /// The setting.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// An entry of the initial state that is not finite.
    #[error("`initial.{name}.{index}` = {value} is not allowed: it must be a finite number")]
    Initial {
        /// The part of [`crate::Initial`]: `q`, `wheels` or `w`.
        name: &'static str,
        /// The entry, from 0.
        index: usize,
        /// The value given.
        value: f64,
    },
    /// More than 1e7 samples: `duration` over `sample_period`.
    #[error(
        "`duration` = {duration} is not allowed: it must be at most 1e7 times `sample_period` \
         (1e7 samples)"
    )]
    TooManySamples {
        /// The duration given.
        duration: f64,
    },
    /// More than 1e8 controller ticks: `sensing.rate` times `duration`.
    #[error(
        "`sensing.rate` = {rate} is not allowed: it must be at most 1e8 / `duration` (1e8 \
         controller ticks)"
    )]
    TooManyTicks {
        /// The rate given.
        rate: f64,
    },
}

/// Most samples a run writes (`trajectory.csv` takes about 1 kB a sample).
pub(crate) const MAX_SAMPLES: f64 = 1e7;

/// Most controller ticks in a run (each restarts the integration).
pub(crate) const MAX_TICKS: f64 = 1e8;

impl InvalidSetting {
    /// `Ok` if `value` is finite and `ok`, else [`InvalidSetting::Range`].
    pub(crate) fn check(
        name: &'static str,
        value: f64,
        ok: bool,
        allowed: &'static str,
    ) -> Result<(), Self> {
        if value.is_finite() && ok {
            Ok(())
        } else {
            Err(InvalidSetting::Range {
                name,
                value,
                allowed,
            })
        }
    }
}

/// Why a run diverged.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Divergence {
    /// The loop could not be evaluated (at a sample or at a controller tick).
    Loop(LoopError),
    /// The integrator gave up.
    Solver(OdeError<LoopError>),
    /// A plant outside mobman failed ([`crate::ExternalRun`]): what it reported.
    Plant(String),
}

/// The cause without its time, which [`SimError::Diverged`] states once.
impl std::fmt::Display for Divergence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Divergence::Loop(e) | Divergence::Solver(OdeError::Rhs { source: e, .. }) => {
                write!(f, "{e}")
            }
            Divergence::Solver(OdeError::NonFinite { .. }) => write!(
                f,
                "the state became NaN or infinite: the closed loop blows up"
            ),
            Divergence::Solver(OdeError::StepSizeTooSmall { h, .. }) => write!(
                f,
                "the step size collapsed to {h:e} s: the solution changes faster than a \
                 double can follow (a blow-up in the making, gains far too high, or a kink of \
                 the model that no boundary declares)"
            ),
            Divergence::Solver(OdeError::TooManySteps { steps, .. }) => write!(
                f,
                "the budget of {steps} step attempts (`BdfOptions::max_steps`) ran out"
            ),
            Divergence::Solver(e) => write!(f, "{e}"),
            Divergence::Plant(message) => write!(f, "the plant: {message}"),
        }
    }
}

impl Divergence {
    /// Whether the closed loop blew up (as opposed to a controller's or the solver's failure
    /// on a finite state): then the stability limits of the run's setup are what to check.
    fn blows_up(&self) -> bool {
        matches!(
            self,
            Divergence::Loop(LoopError::BlowUp { .. })
                | Divergence::Solver(
                    OdeError::NonFinite { .. }
                        | OdeError::Rhs {
                            source: LoopError::BlowUp { .. },
                            ..
                        }
                )
        )
    }
}

/// What the message of a divergence adds right after its cause ([`Advice::on`]), in the words
/// of whoever built the [`crate::Simulation`] (a scenario file's keys), each text with its own
/// separator (` (...)`, `; ...`); empty by default: the simulation states the cause and the
/// state only.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Advice {
    /// After a blow-up of the closed loop (the stability limits of the run's setup).
    pub blow_up: String,
    /// After a collapse of the step size ([`OdeError::StepSizeTooSmall`]).
    pub step_collapse: String,
}

impl Advice {
    /// The text that follows `cause`: [`Advice::blow_up`] after a blow-up of the closed loop
    /// (a state beyond its bound or not finite), [`Advice::step_collapse`] after a collapsed
    /// step, none after another cause.
    pub fn on(&self, cause: &Divergence) -> &str {
        match cause {
            _ if cause.blows_up() => &self.blow_up,
            Divergence::Solver(OdeError::StepSizeTooSmall { .. }) => &self.step_collapse,
            _ => "",
        }
    }
}

/// Why a run stopped.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A setting is out of range.
    #[error("invalid simulation setup: {0}")]
    Invalid(InvalidSetting),
    /// The solver's options are not valid.
    #[error("invalid solver options: {0}")]
    Options(OdeError<Infallible>),
    /// The run diverged or the solver gave up at time `t`.
    #[error(
        "diverged at t = {t:.6} s: {cause}{advice} (q = [{}])",
        coordinates_of(.state, *.coordinates)
    )]
    Diverged {
        /// When.
        t: f64,
        /// Why.
        cause: Divergence,
        /// The last finite state the loop was evaluated at, `z = (q, w, controller state)`.
        state: Vec<f64>,
        /// How many entries of `state` are the generalized coordinates `q`: 5 + the number of
        /// joints (10 for the 5R). The message shows those.
        coordinates: usize,
        /// The builder's advice on `cause` ([`Advice::on`]), which the message adds after it.
        advice: String,
    },
    /// The run was stopped through its [`Cancel`](crate::Cancel) flag at time `t`.
    #[error("cancelled at t = {t:.6} s")]
    Cancelled {
        /// The solver's time when it stopped.
        t: f64,
    },
}

/// The first `coordinates` entries of `state`, for the message of a divergence.
fn coordinates_of(state: &[f64], coordinates: usize) -> String {
    let q: Vec<String> = state
        .iter()
        .take(coordinates)
        .map(|v| format!("{v:.4}"))
        .collect();
    q.join(", ")
}

impl From<InvalidSetting> for SimError {
    fn from(e: InvalidSetting) -> Self {
        SimError::Invalid(e)
    }
}

impl SimError {
    /// The same error, a divergence with the text of `to` on its cause as its advice.
    pub(crate) fn advised(mut self, to: &Advice) -> Self {
        if let SimError::Diverged { advice, cause, .. } = &mut self {
            *advice = to.on(cause).to_string();
        }
        self
    }
}

/// A divergence at `t` in state `z` of a run with an arm of `N` joints.
pub(crate) fn diverged<const N: usize>(t: f64, z: &[f64], cause: Divergence) -> SimError {
    SimError::Diverged {
        t,
        cause,
        state: z.to_vec(),
        coordinates: 5 + N,
        advice: String::new(),
    }
}
