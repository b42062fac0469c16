//! Why a run stops: settings out of range, a divergence with its cause, state and advice, or a
//! cancellation.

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

/// The cause without its time, which [`SimError::Diverged`] states once, and advice that a
/// scenario file can follow, by cause.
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
                 the model that no boundary declares); if the state below is still sound, \
                 loosen `solver.rtol` and `solver.atol`"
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

/// The stability limits that apply to a run's setup, which the message of a blow-up names:
/// the sampled-data bound of a controller rate (docs/model.md, The gain K_d) and the step of
/// RK4; neither for a continuous controller with an adaptive solver.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Advice {
    /// `sensing.rate` \[Hz\] of a sampled-data controller.
    pub rate: Option<f64>,
    /// The run integrates with [`Solver::Rk4`](crate::Solver::Rk4), whose `solver.step` has a stability limit.
    pub rk4: bool,
}

impl std::fmt::Display for Advice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if let Some(rate) = self.rate {
            // The 5R's lightest inertia, docs/model.md: λ_min(M_c*) = 0.0142 kg m².
            write!(
                f,
                "the controller holds each command for T = 1 / `sensing.rate` = {} s, which \
                 is stable only if kd T / λ_min(M_c*) < 2 with `controller.kd` (the paper's 5R \
                 has λ_min(M_c*) = 0.0142 kg m²: kd < {} at this rate) and κ T < 2 with \
                 `controller.kd_inertia` = κ (docs/model.md, The gain K_d): lower the gain or \
                 raise `sensing.rate`; else unstable gains or initial state",
                significant(1.0 / rate),
                significant(2.0 * 0.0142 * rate),
            )?;
        } else {
            write!(f, "unstable gains or initial state")?;
        }
        if self.rk4 {
            write!(
                f,
                "; or a `solver.step` above RK4's stability limit (about 1e-4 s for the paper's \
                 gains in continuous control)"
            )?;
        }
        Ok(())
    }
}

/// `v` rounded to four significant digits, for a message (0.001, 28.4, 0.3333).
fn significant(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let scale = 10f64.powi(3 - v.abs().log10().floor() as i32);
    (v * scale).round() / scale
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
        "diverged at t = {t:.6} s: {cause}{}",
        diverged_tail(.cause, .advice, .state, *.coordinates)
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
        /// What the message advises when the loop blew up.
        advice: Advice,
    },
    /// The run was stopped through its [`Cancel`](crate::Cancel) flag at time `t`.
    #[error("cancelled at t = {t:.6} s")]
    Cancelled {
        /// The solver's time when it stopped.
        t: f64,
    },
}

/// The end of the message of a divergence: the advice when the loop blew up, and the
/// coordinates of the last finite state.
fn diverged_tail(cause: &Divergence, advice: &Advice, state: &[f64], coordinates: usize) -> String {
    let advice = if cause.blows_up() {
        format!(" ({advice})")
    } else {
        String::new()
    };
    let q: Vec<String> = state
        .iter()
        .take(coordinates)
        .map(|v| format!("{v:.4}"))
        .collect();
    format!("{advice} (q = [{}])", q.join(", "))
}

impl From<InvalidSetting> for SimError {
    fn from(e: InvalidSetting) -> Self {
        SimError::Invalid(e)
    }
}

impl SimError {
    /// The same error, with the advice of a divergence set to `advice`.
    pub(crate) fn advised(mut self, to: Advice) -> Self {
        if let SimError::Diverged { advice, .. } = &mut self {
            *advice = to;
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
        advice: Advice::default(),
    }
}
