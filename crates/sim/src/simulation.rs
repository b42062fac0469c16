//! A whole closed-loop run: solver choice, restarts at discontinuities, samples on a fixed
//! grid, divergence reports (docs/model.md, Closed loop and integration).

mod boundaries;
mod error;
mod integrate;

use std::ops::ControlFlow;
use std::time::Instant;

use mobman_controllers::Controller;
use mobman_dynamics::Robot;
use mobman_ode::{BdfOptions, Pair, Rk4, Stats, Tolerances};
use nalgebra::SVector;

pub(crate) use self::error::diverged;
pub use self::error::{Advice, Divergence, InvalidSetting, SimError};
use self::error::{MAX_SAMPLES, MAX_TICKS};
pub(crate) use self::integrate::{Method, finish};
use crate::Cancel;
use crate::closed_loop::{ClosedLoop, Sample};
use crate::grid::{METRICS_PERIOD, grid};
use crate::metrics::Metrics;
use crate::sensing::Sensing;

/// How the closed loop is integrated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Solver {
    /// Variable-order BDF with error control (stiff-capable; the default).
    Bdf {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
        /// Largest step \[s\].
        max_step: f64,
    },
    /// An explicit pair with error control, for the plant between the ticks of a sampled-data
    /// controller (not stiff there; a warm restart shifts the last slope by the change of the
    /// held command and costs no right-hand side). In continuous control it is limited by the
    /// gains' stiffness like RK4.
    Explicit {
        /// The pair: Dormand–Prince 5(4), or RK4 with a third-order estimate.
        pair: Pair,
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
        /// Largest step \[s\].
        max_step: f64,
    },
    /// Classic fixed-step Runge-Kutta 4, for comparison: needs `step` below the stiffness limit
    /// (about 1e-4 s for the paper's gains).
    Rk4 {
        /// Step \[s\].
        step: f64,
    },
}

impl Solver {
    /// Default relative tolerance of [`Solver::Bdf`]. On the paper's scenarios it gives
    /// positions within ~3e-7 m and torques within ~3e-5 N·m of an independent LSODA solution
    /// at rtol 1e-9.
    pub const DEFAULT_RTOL: f64 = 1e-7;
    /// Default absolute tolerance of [`Solver::Bdf`].
    pub const DEFAULT_ATOL: f64 = 1e-9;
    /// Default largest step of [`Solver::Bdf`] \[s\].
    pub const DEFAULT_MAX_STEP: f64 = 0.5;
}

impl Default for Solver {
    fn default() -> Self {
        Solver::Bdf {
            rtol: Self::DEFAULT_RTOL,
            atol: Self::DEFAULT_ATOL,
            max_step: Self::DEFAULT_MAX_STEP,
        }
    }
}

/// The initial state of the plant: body coordinates, wheel angles and reduced velocities. The
/// controller's state starts where the controller says.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Initial<const W: usize> {
    /// Body coordinates `(x, y, θ, q1..qN)`.
    pub q: SVector<f64, W>,
    /// Wheel angles `(φ1, φ2)`.
    pub wheels: [f64; 2],
    /// Reduced velocities `(η1, η2, η3, q̇1..q̇N)`.
    pub w: SVector<f64, W>,
}

impl<const W: usize> Initial<W> {
    /// At rest at body coordinates `q`, wheel angles zero.
    pub fn at_rest(q: SVector<f64, W>) -> Self {
        Self {
            q,
            wheels: [0.0; 2],
            w: SVector::zeros(),
        }
    }
}

/// What a finished run reports besides its samples.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Solver work over the whole run.
    pub stats: Stats,
    /// Number of pieces the solver integrated as smooth (its restarts + 1).
    pub pieces: usize,
    /// Wall time of the integration \[s\].
    pub wall_s: f64,
    /// Tracking metrics over the metric times ([`Simulation::metric_times`]).
    pub metrics: Metrics,
    /// The dynamic controller's own state at the last sample, by the names it declares (an
    /// adaptive controller's final estimates).
    pub controller_state: Vec<(&'static str, f64)>,
}

/// A closed-loop simulation of an arm of `N` joints (`W = N + 3`): everything needed for one
/// run. Immutable; `run` can be called from many threads.
pub struct Simulation<const N: usize, const W: usize> {
    /// The simulated robot.
    pub plant: Robot<N, W>,
    /// The controller: desired motions, laws, its model of the robot (a clone of `plant` for
    /// the plant's own model, which then shares the plant's evaluation) and limits.
    pub controller: Controller<N, W>,
    /// Initial state of the plant.
    pub initial: Initial<W>,
    /// Simulated time \[s\].
    pub duration: f64,
    /// Integration method.
    pub solver: Solver,
    /// Samples are reported at every multiple of this period \[s\].
    pub sample_period: f64,
    /// Sampled-data control on noisy measurements; `None` for the continuous controller on the
    /// exact state. With it, the run calls [`Controller::step`] at every tick, as a robot's loop
    /// would, and the controller holds its own state.
    pub sensing: Option<Sensing>,
    /// What the message of a divergence advises, by cause (none by default).
    pub advice: Advice,
}

impl<const N: usize, const W: usize> Simulation<N, W> {
    /// The closed loop of this simulation.
    pub fn closed_loop(&self) -> ClosedLoop<'_, N, W> {
        ClosedLoop::new(&self.plant, &self.controller, self.sensing.is_some())
    }

    /// The closed-loop state `z(0) = (q, w, controller state)`; without the controller's state
    /// when it holds its own (sampled-data control).
    pub fn initial_state(&self) -> Vec<f64> {
        let layout = self.closed_loop().layout();
        let mut z = vec![0.0; layout.len()];
        let (q, rest) = z.split_at_mut(layout.w());
        q[..3].copy_from_slice(&self.initial.q.as_slice()[..3]);
        q[3..5].copy_from_slice(&self.initial.wheels);
        q[5..].copy_from_slice(&self.initial.q.as_slice()[3..]);
        rest[..W].copy_from_slice(self.initial.w.as_slice());
        if layout.controller > 0 {
            rest[W..].copy_from_slice(self.controller.initial_state().state());
        }
        z
    }

    /// Checks every setting, naming the first bad one by its path in this struct; [`Self::run`]
    /// checks them too, before it starts.
    ///
    /// # Errors
    /// [`SimError::Invalid`], or [`SimError::Options`] for the solver's.
    pub fn validate(&self) -> Result<(), SimError> {
        let (duration, sp) = (self.duration, self.sample_period);
        let positive = "a finite number > 0";
        InvalidSetting::check("sample_period", sp, sp > 0.0, positive)?;
        InvalidSetting::check("duration", duration, duration > 0.0, positive)?;
        if duration / sp > MAX_SAMPLES {
            return Err(InvalidSetting::TooManySamples { duration }.into());
        }
        self.options().validate().map_err(SimError::Options)?;
        if let Solver::Rk4 { step } = self.solver {
            Rk4::check_step(step).map_err(SimError::Options)?;
        }
        if let Some(sensing) = &self.sensing {
            sensing.check()?;
            if self.duration * sensing.rate > MAX_TICKS {
                return Err(InvalidSetting::TooManyTicks { rate: sensing.rate }.into());
            }
        }
        let parts: [(_, &[f64]); 3] = [
            ("q", self.initial.q.as_slice()),
            ("wheels", &self.initial.wheels),
            ("w", self.initial.w.as_slice()),
        ];
        for (name, values) in parts {
            if let Some((index, &value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(InvalidSetting::Initial { name, index, value }.into());
            }
        }
        Ok(())
    }

    /// The BDF options of [`Solver::Bdf`] as the run uses them (the library's defaults for RK4):
    /// what an external loop that integrates the plant the same way needs.
    pub fn options(&self) -> BdfOptions {
        match self.solver {
            Solver::Bdf {
                rtol,
                atol,
                max_step,
            }
            | Solver::Explicit {
                rtol,
                atol,
                max_step,
                ..
            } => BdfOptions {
                max_step,
                // A looser Newton tolerance than SciPy's keeps the Jacobian longer: on the paper
                // circle 45 instead of 131 Jacobians, with the same agreement with the reference.
                newton_tol: Some(0.03),
                // No budget of steps: a long run takes as many as it needs (100,000, the
                // library's default, ends a valid run at about 3,600 s). A real failure ends
                // at the step-size floor or a non-finite state, and a slow run shows in the
                // progress line.
                max_steps: usize::MAX,
                ..BdfOptions::new(Tolerances::new(rtol, atol))
            },
            Solver::Rk4 { .. } => BdfOptions::default(),
        }
    }

    /// Sample times: `k · sample_period` up to the duration, each the double nearest the
    /// decimal `k · sample_period` has at the period's precision (0.9, not
    /// 0.8999999999999999, for a period of 0.1), and the duration last, also where the period
    /// does not divide it.
    pub fn sample_times(&self) -> Vec<f64> {
        grid(self.duration, self.sample_period)
    }

    /// The times at which the metrics of [`Summary::metrics`] are taken: the sample times when
    /// `sample_period` is at most [`METRICS_PERIOD`], else the multiples of that period (and the
    /// duration), so that coarser output leaves the metrics as they are. A run of more than
    /// 1e7 such periods has 1e7 + 1 evenly spaced times.
    pub fn metric_times(&self) -> Vec<f64> {
        grid(self.duration, self.metrics_period())
    }

    /// The period of [`Self::metric_times`].
    fn metrics_period(&self) -> f64 {
        if self.sample_period <= METRICS_PERIOD {
            self.sample_period
        } else {
            METRICS_PERIOD.max(self.duration / MAX_SAMPLES)
        }
    }

    /// Runs the simulation, handing every sample to `sink` in time order. Integration restarts
    /// at each discontinuity of the references; a sample at a discontinuity belongs to the new
    /// piece.
    pub fn run(&self, sink: impl FnMut(&Sample<N, W>)) -> Result<Summary, SimError> {
        self.run_cancellable(&Cancel::new(), sink)
    }

    /// [`Self::run`] that stops before its next solver step once `cancel` is set, with
    /// [`SimError::Cancelled`] (the samples before it have gone to `sink`).
    pub fn run_cancellable(
        &self,
        cancel: &Cancel,
        mut sink: impl FnMut(&Sample<N, W>),
    ) -> Result<Summary, SimError> {
        let start = Instant::now();
        let closed_loop = self.closed_loop();
        let mut metrics = Metrics::new(N).with_limits(&self.controller.limits);
        let mut failure = None;
        let mut last_state = Vec::new();
        let integrated = self.integrate(cancel, |point, used| match point.evaluate(&closed_loop) {
            Ok(sample) => {
                if used.metric {
                    metrics.add(&sample);
                }
                if used.sample {
                    last_state.clone_from(&sample.controller_state);
                    sink(&sample);
                }
                ControlFlow::Continue(())
            }
            Err(e) => {
                failure = Some(e);
                ControlFlow::Break(())
            }
        });
        let names = self.controller.state_names();
        let controller_state = names.iter().copied().zip(last_state).collect();
        finish(integrated, failure, metrics, controller_state, start)
            .map_err(|e| e.advised(&self.advice))
    }
}
