//! A whole closed-loop run: solver choice, restarts at discontinuities, samples on a fixed
//! grid, divergence reports (docs/model.md, Closed loop and integration).

use std::convert::Infallible;
use std::ops::ControlFlow;
use std::time::Instant;

use mobman_controllers::{Command, Controller, ControllerState};
use mobman_dynamics::Robot;
use mobman_ode::{
    Bdf, BdfOptions, EmbeddedRk, OdeError, OdeSystem, Pair, Rk4, Stats, Stepper, Tolerances,
};
use nalgebra::SVector;

use crate::Cancel;
use crate::closed_loop::{ClosedLoop, Layout, LoopError, Sample};
use crate::grid::{METRICS_PERIOD, Points, Use, grid};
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

/// A setting of a simulation that is out of range, named as in a scenario file.
#[derive(Clone, Debug, PartialEq)]
pub struct InvalidSetting {
    /// The setting (`duration`, `output.sample_period`, `solver.step`, `sensing.rate`, ...).
    pub name: &'static str,
    /// The value given.
    pub value: f64,
    /// What is allowed.
    pub allowed: &'static str,
}

impl std::fmt::Display for InvalidSetting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let InvalidSetting {
            name,
            value,
            allowed,
        } = self;
        write!(f, "`{name}` = {value} is not allowed: it must be {allowed}")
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
    /// The run integrates with [`Solver::Rk4`], whose `solver.step` has a stability limit.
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
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum SimError {
    /// A setting is out of range.
    Invalid(InvalidSetting),
    /// The solver's options are not valid.
    Options(OdeError<Infallible>),
    /// The run diverged or the solver gave up at time `t`.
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
    /// The run was stopped through its [`Cancel`] flag at time `t`.
    Cancelled {
        /// The solver's time when it stopped.
        t: f64,
    },
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SimError::Invalid(e) => write!(f, "invalid simulation setup: {e}"),
            SimError::Options(e) => write!(f, "invalid solver options: {e}"),
            SimError::Cancelled { t } => write!(f, "cancelled at t = {t:.6} s"),
            SimError::Diverged {
                t,
                cause,
                state,
                coordinates,
                advice,
            } => {
                let q: Vec<String> = state
                    .iter()
                    .take(*coordinates)
                    .map(|v| format!("{v:.4}"))
                    .collect();
                write!(f, "diverged at t = {t:.6} s: {cause}")?;
                if cause.blows_up() {
                    write!(f, " ({advice})")?;
                }
                write!(f, " (q = [{}])", q.join(", "))
            }
        }
    }
}

impl std::error::Error for SimError {}

impl SimError {
    /// The same error, with the advice of a divergence set to `advice`.
    pub(crate) fn advised(mut self, to: Advice) -> Self {
        if let SimError::Diverged { advice, .. } = &mut self {
            *advice = to;
        }
        self
    }
}

/// Most samples a run writes (`trajectory.csv` takes about 1 kB a sample).
const MAX_SAMPLES: f64 = 1e7;

/// Most controller ticks in a run (each restarts the integration).
const MAX_TICKS: f64 = 1e8;

fn invalid(name: &'static str, value: f64, allowed: &'static str) -> SimError {
    SimError::Invalid(InvalidSetting {
        name,
        value,
        allowed,
    })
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

    /// Checks every setting, naming the first bad one as a scenario file does; [`Self::run`]
    /// checks them too, before it starts.
    ///
    /// # Errors
    /// [`SimError::Invalid`] or [`SimError::Options`].
    pub fn validate(&self) -> Result<(), SimError> {
        let (duration, sp) = (self.duration, self.sample_period);
        if !(sp.is_finite() && sp > 0.0) {
            return Err(invalid("output.sample_period", sp, "a finite number > 0"));
        }
        if !(duration.is_finite() && duration > 0.0) {
            return Err(invalid("duration", duration, "a finite number > 0"));
        }
        if duration / sp > MAX_SAMPLES {
            let allowed = "at most 1e7 times `output.sample_period` (1e7 samples)";
            return Err(invalid("duration", duration, allowed));
        }
        self.options().validate().map_err(SimError::Options)?;
        if let Solver::Rk4 { step } = self.solver {
            if !(step.is_finite() && step > 0.0) {
                return Err(invalid("solver.step", step, "a finite number > 0"));
            }
        }
        if let Some(sensing) = &self.sensing {
            sensing.check().map_err(SimError::Invalid)?;
            if self.duration * sensing.rate > MAX_TICKS {
                let allowed = "at most 1e8 / `duration` (1e8 controller ticks)";
                return Err(invalid("sensing.rate", sensing.rate, allowed));
            }
        }
        let initial = self.initial.q.iter().chain(&self.initial.w);
        if let Some(&v) = initial.chain(&self.initial.wheels).find(|v| !v.is_finite()) {
            return Err(invalid("initial", v, "finite numbers"));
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
            .map_err(|e| e.advised(self.advice()))
    }

    /// The stability limits of this run's setup, for the message of a blow-up.
    pub fn advice(&self) -> Advice {
        Advice {
            rate: self.sensing.as_ref().map(|s| s.rate),
            rk4: matches!(self.solver, Solver::Rk4 { .. }),
        }
    }

    /// Integrates the loop with one solver for the whole run, handing the state at every sample
    /// and metric time (and what it is for) to `on_point` in time order until it breaks. Gives the solver's work and the number
    /// of pieces it integrated as smooth.
    fn integrate(
        &self,
        cancel: &Cancel,
        on_point: impl FnMut(SamplePoint<'_, N, W>, Use) -> ControlFlow<()>,
    ) -> Result<(Stats, usize), SimError> {
        self.validate()?;
        let closed_loop = self.closed_loop();
        let bounds = self.boundaries();
        // Round-off at the scale of the times; a run shorter than 1 s has a finer scale.
        let scale = self.duration.min(1.0);
        // The boundaries are sorted and further apart than that round-off: the one just before
        // or at `t` and the one after are the only candidates (a search, not a scan: a 60 s
        // run at 1 kHz has 60,000 of them for 6001 samples).
        let near = |t: f64| {
            let after = bounds.partition_point(|b| b.t < t);
            bounds[after.saturating_sub(1)..bounds.len().min(after + 1)]
                .iter()
                .find(|b| (t - b.t).abs() <= 1e-9 * b.t.abs().max(scale))
        };
        // A sample within round-off of a boundary is taken exactly there, on the new piece.
        let snapped = |times: Vec<f64>| -> Vec<f64> {
            times
                .into_iter()
                .map(|t| near(t).map_or(t, |b| b.t))
                .collect()
        };
        let mut points = Points::new(snapped(self.sample_times()), snapped(self.metric_times()));
        let initial = self.initial_state();
        let mut sys = PieceSystem {
            closed_loop: &closed_loop,
            layout: closed_loop.layout(),
            piece: 0,
            held: None,
            replaced: None,
            controller: self.controller.initial_state(),
            last_finite: (0.0, initial.clone()),
            measured: Vec::with_capacity(initial.len()),
            rates: vec![0.0; N + 5],
        };
        // The command of the tick at t = 0 is part of f from the start.
        self.tick(&mut sys, &bounds[0], &initial)?;
        let y0 = initial.as_slice();
        match self.solver {
            Solver::Bdf { .. } => {
                let solver = Bdf::new(&mut sys, 0.0, y0, &self.options())
                    .map_err(|e| solver_failure(&e, &sys))?;
                self.drive(solver, &mut sys, &bounds, &mut points, cancel, on_point)
            }
            Solver::Explicit {
                pair,
                rtol,
                atol,
                max_step,
            } => {
                let tol = Tolerances::new(rtol, atol);
                let solver = EmbeddedRk::new(&mut sys, 0.0, y0, pair, tol, max_step)
                    .map_err(|e| solver_failure(&e, &sys))?;
                self.drive(solver, &mut sys, &bounds, &mut points, cancel, on_point)
            }
            Solver::Rk4 { step } => {
                // Samples come from the steps' continuous extension, as with BDF: steps that
                // ended at the samples would shrink the step to the sample period and make
                // the integration depend on the output.
                let solver = Rk4::new(0.0, y0, step).map_err(|e| solver_failure(&e, &sys))?;
                self.drive(solver, &mut sys, &bounds, &mut points, cancel, on_point)
            }
        }
    }

    /// The stepping loop: from boundary to boundary (stop times), the samples after each step
    /// (dense output, linear in their number), a restart at each jump of the references, and at each controller tick the new
    /// held command and a warm restart ([`Stepper::restart_warm`]); `cancel` is read before
    /// every step and given the solver's time after it (a relaxed load and store, nothing next
    /// to a step).
    ///
    /// At a tick only `f` jumps, by the change of the held command (with noise, by the noise
    /// times the gains), while the state is continuous. Measured with BDF on a 2 s copy of
    /// `studies/circle-sampled` (20 kHz, noisy) and on the paper circle at 20 kHz (10 s, no
    /// noise), each against the same run at rtol 1e-10 (docs/performance.md): a full restart
    /// at every tick took 2.36 s and 13.1 s, 40,000 and 200,000 finite-difference Jacobians;
    /// continuing the method across the ticks 3.86 s (the noisy kinks cost 310,000 rejected
    /// steps) and 3.6 s; order 1 with the last step size and the Jacobian kept 1.29 s and
    /// 5.3 s; the warm restart (the full one without the Jacobian) 1.17 s and 3.9 s, with the
    /// steps of the full restart and its distance to the reference (1.6e-5 and 3.6e-5 m).
    fn drive<M: Stepper>(
        &self,
        mut solver: M,
        sys: &mut PieceSystem<'_, '_, N, W>,
        bounds: &[Boundary],
        points: &mut Points,
        cancel: &Cancel,
        mut on_point: impl FnMut(SamplePoint<'_, N, W>, Use) -> ControlFlow<()>,
    ) -> Result<(Stats, usize), SimError> {
        let mut restarts = 0;
        let mut y = vec![0.0; sys.layout.len()];
        let mut z = y.clone();
        for (i, b) in bounds.iter().enumerate() {
            z.copy_from_slice(solver.state());
            if i > 0 {
                sys.piece += usize::from(b.jump);
                let ticked = self.tick(sys, b, &z)?;
                // No restart at the end: nothing is integrated after it.
                let last = i + 1 == bounds.len();
                let restarted = match (b.jump, ticked) {
                    _ if last => Ok(false),
                    (true, _) => solver.restart(sys, b.t, &z).map(|()| true),
                    (false, true) => solver.restart_warm(sys, b.t, &z).map(|()| true),
                    (false, false) => Ok(false),
                };
                restarts += usize::from(restarted.map_err(|e| solver_failure(&e, sys))?);
            }
            // The samples at a boundary belong to the new piece.
            while let Some((t, used)) = points.next_if(|t| t <= b.t) {
                if on_point(sys.point(t, &z), used).is_break() {
                    return Ok((solver.stats(), restarts + 1));
                }
            }
            let Some(next) = bounds.get(i + 1) else {
                break;
            };
            solver.set_stop_time(next.t);
            while solver.t() < next.t {
                if cancel.is_cancelled() {
                    return Err(SimError::Cancelled { t: solver.t() });
                }
                let t = solver.step(sys).map_err(|e| solver_failure(&e, sys))?;
                cancel.report(t);
                while let Some((t_sample, used)) =
                    points.next_if(|t_sample| t_sample <= t && t_sample < next.t)
                {
                    solver.interpolate(t_sample, &mut y);
                    if on_point(sys.point(t_sample, &y), used).is_break() {
                        return Ok((solver.stats(), restarts + 1));
                    }
                }
            }
        }
        Ok((solver.stats(), restarts + 1))
    }

    /// At a controller tick, [`Controller::step`] on the measured state `z` gives the command
    /// that is held until the next tick; whether `b` is a tick.
    fn tick(
        &self,
        sys: &mut PieceSystem<'_, '_, N, W>,
        b: &Boundary,
        z: &[f64],
    ) -> Result<bool, SimError> {
        let (Some(sensing), Some(k)) = (&self.sensing, b.tick) else {
            return Ok(false);
        };
        sensing.measure(z, sys.layout, k, &mut sys.measured);
        let (q, w) = sys.measured.split_at(N + 5);
        let w = SVector::<f64, W>::from_column_slice(w);
        self.plant.velocity_into(q[2], &w, &mut sys.rates);
        let command = self
            .controller
            .step(&mut sys.controller, b.t, q, &sys.rates)
            .map_err(|e| diverged::<N>(b.t, z, Divergence::Loop(LoopError::Control(e))))?;
        sys.replaced = sys.held.replace(command);
        Ok(true)
    }

    /// Where integration restarts: 0, the references' discontinuities, the controller's ticks
    /// (with sensing) and the end, sorted, a tick within round-off of a jump merged with it.
    fn boundaries(&self) -> Vec<Boundary> {
        let mut bounds = vec![Boundary {
            t: 0.0,
            jump: false,
            tick: self.sensing.map(|_| 0),
        }];
        // A sampled-data controller's jumps change only its commands at its ticks: the plant's
        // rate between two ticks is smooth.
        let jumps = match self.sensing {
            Some(_) => Vec::new(),
            None => self
                .controller
                .references
                .platform
                .discontinuities(self.duration),
        };
        let mut jumps = jumps.into_iter().peekable();
        let period = self.sensing.map_or(f64::INFINITY, |s| 1.0 / s.rate);
        let mut k = 1u64;
        loop {
            let tick = k as f64 * period;
            let tick = (tick < self.duration).then_some(tick);
            let jump = jumps.peek().copied();
            let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
            let next = match (tick, jump) {
                (Some(t), Some(j)) if same(t, j) => {
                    jumps.next();
                    Boundary {
                        t: j,
                        jump: true,
                        tick: Some(k),
                    }
                }
                (Some(t), Some(j)) if t < j => Boundary {
                    t,
                    jump: false,
                    tick: Some(k),
                },
                (_, Some(j)) => {
                    jumps.next();
                    Boundary {
                        t: j,
                        jump: true,
                        tick: None,
                    }
                }
                (Some(t), None) => Boundary {
                    t,
                    jump: false,
                    tick: Some(k),
                },
                (None, None) => break,
            };
            k += u64::from(next.tick.is_some());
            bounds.push(next);
        }
        if bounds.last().is_none_or(|b| b.t < self.duration) {
            bounds.push(Boundary {
                t: self.duration,
                jump: false,
                tick: None,
            });
        }
        bounds
    }
}

/// A time where integration restarts.
#[derive(Clone, Copy, Debug)]
struct Boundary {
    t: f64,
    /// The references jump here (a new smooth piece starts).
    jump: bool,
    /// The controller samples here (tick index).
    tick: Option<u64>,
}

/// The state at a sample time, with what is needed to evaluate the loop there.
struct SamplePoint<'a, const N: usize, const W: usize> {
    t: f64,
    z: &'a [f64],
    piece: usize,
    held: Option<(&'a Command<N, W>, &'a [f64])>,
}

impl<const N: usize, const W: usize> SamplePoint<'_, N, W> {
    /// Every signal at this point; a failure says when, why and in which state.
    fn evaluate(&self, closed_loop: &ClosedLoop<'_, N, W>) -> Result<Sample<N, W>, SimError> {
        closed_loop
            .sample(self.t, self.z, self.piece, self.held)
            .map_err(|e| diverged::<N>(self.t, self.z, Divergence::Loop(e)))
    }
}

/// The loop on its current smooth piece, as an ODE; remembers the last finite state it saw so
/// that a failure can be reported with it.
struct PieceSystem<'a, 'b, const N: usize, const W: usize> {
    closed_loop: &'b ClosedLoop<'a, N, W>,
    layout: Layout,
    piece: usize,
    /// The command held since the last tick (sampled-data control).
    held: Option<Command<N, W>>,
    /// The command held before the last tick, until the stepper's warm restart has shifted its
    /// slope by the change ([`OdeSystem::shift_slope`]).
    replaced: Option<Command<N, W>>,
    /// The controller's own state (sampled-data control).
    controller: ControllerState,
    last_finite: (f64, Vec<f64>),
    /// What the controller measured at the last tick.
    measured: Vec<f64>,
    /// The measured generalized velocities at the last tick.
    rates: Vec<f64>,
}

impl<const N: usize, const W: usize> PieceSystem<'_, '_, N, W> {
    /// The state `z` at sample time `t`, with the piece and the held command it is evaluated
    /// with (a sampled-data controller's piece is the one its ticks see).
    fn point<'s>(&'s self, t: f64, z: &'s [f64]) -> SamplePoint<'s, N, W> {
        match &self.held {
            Some(command) => SamplePoint {
                t,
                z,
                piece: self.closed_loop.controller().piece(t),
                held: Some((command, self.controller.state())),
            },
            None => SamplePoint {
                t,
                z,
                piece: self.piece,
                held: None,
            },
        }
    }
}

impl<const N: usize, const W: usize> OdeSystem for PieceSystem<'_, '_, N, W> {
    type Error = LoopError;

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), LoopError> {
        if y.iter().all(|v| v.is_finite()) {
            self.last_finite.0 = t;
            self.last_finite.1.copy_from_slice(y);
        }
        self.closed_loop
            .evaluate(t, y, self.piece, self.held.as_ref(), dy)?;
        Ok(())
    }

    fn shift_slope(&mut self, _t: f64, y: &[f64], f: &mut [f64]) -> Result<bool, LoopError> {
        match (self.replaced.take(), &self.held) {
            (Some(old), Some(new)) => {
                self.closed_loop.shift_held(y, &old, new, f)?;
                Ok(true)
            }
            _ => Ok(false),
        }
    }
}

/// The summary of a run from its integration, the first failed sample (which comes before any
/// later integration failure) and the metrics of the samples.
fn finish(
    integrated: Result<(Stats, usize), SimError>,
    failure: Option<SimError>,
    metrics: Metrics,
    controller_state: Vec<(&'static str, f64)>,
    start: Instant,
) -> Result<Summary, SimError> {
    if let Some(e) = failure {
        return Err(e);
    }
    let (stats, pieces) = integrated?;
    Ok(Summary {
        stats,
        pieces,
        wall_s: start.elapsed().as_secs_f64(),
        metrics,
        controller_state,
    })
}

/// A solver failure as a divergence, with the last finite state the loop was evaluated at.
fn solver_failure<const N: usize, const W: usize>(
    e: &OdeError<LoopError>,
    sys: &PieceSystem<'_, '_, N, W>,
) -> SimError {
    let (t, z) = &sys.last_finite;
    diverged::<N>(e.time().unwrap_or(*t), z, Divergence::Solver(e.clone()))
}

/// A divergence at `t` in state `z` of a run with an arm of `N` joints.
fn diverged<const N: usize>(t: f64, z: &[f64], cause: Divergence) -> SimError {
    SimError::Diverged {
        t,
        cause,
        state: z.to_vec(),
        coordinates: 5 + N,
        advice: Advice::default(),
    }
}
