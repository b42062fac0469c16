//! A whole closed-loop run: solver choice, restarts at discontinuities, samples on a fixed
//! grid, divergence reports (spec §7).

use std::ops::ControlFlow;
use std::time::Instant;

use mobman_controllers::ControlOutput;
use mobman_dynamics::Robot;
use mobman_ode::{Bdf, BdfOptions, OdeError, Rk4, Stats, Stepper, Tolerances};

use crate::closed_loop::{
    ClosedLoop, Controllers, LoopError, PieceSystem, References, Sample, State,
};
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
        /// Largest step [s].
        max_step: f64,
    },
    /// Classic fixed-step Runge-Kutta 4, for comparison: needs `step` below the stiffness limit
    /// (about 1e-4 s for the paper's gains).
    Rk4 {
        /// Step [s].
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
    /// Default largest step of [`Solver::Bdf`] [s].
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

/// Why a run stopped.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum SimError {
    /// The setup is not valid (bad solver options, sample period, duration).
    Invalid(String),
    /// The run diverged or the solver gave up at time `t`.
    Diverged {
        /// When.
        t: f64,
        /// Why.
        reason: String,
        /// The last finite state the loop was evaluated at, `z = (q, w, η3r)`.
        state: Vec<f64>,
    },
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SimError::Invalid(why) => write!(f, "invalid simulation setup: {why}"),
            SimError::Diverged { t, reason, state } => {
                let q: Vec<String> = state.iter().take(10).map(|v| format!("{v:.4}")).collect();
                write!(
                    f,
                    "diverged at t = {t:.6} s: {reason} (q = [{}])",
                    q.join(", ")
                )
            }
        }
    }
}

impl std::error::Error for SimError {}

/// What a finished run reports besides its samples.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Solver work over the whole run.
    pub stats: Stats,
    /// Number of pieces the solver integrated as smooth (its restarts + 1).
    pub pieces: usize,
    /// Wall time of the integration [s].
    pub wall_s: f64,
    /// Tracking metrics over the samples.
    pub metrics: Metrics,
}

/// A closed-loop simulation: everything needed for one run. Immutable; `run` can be called
/// from many threads.
pub struct Simulation {
    /// The simulated robot.
    pub plant: Robot,
    /// The controller's model of the robot; `None` when it is the plant itself.
    pub model: Option<Robot>,
    /// Desired motions.
    pub references: References,
    /// Controllers.
    pub controllers: Controllers,
    /// Initial state `z(0)`.
    pub initial: State,
    /// Simulated time [s].
    pub duration: f64,
    /// Integration method.
    pub solver: Solver,
    /// Samples are reported at every multiple of this period [s].
    pub sample_period: f64,
    /// Sampled-data control on noisy measurements; `None` for the continuous controller on the
    /// exact state.
    pub sensing: Option<Sensing>,
}

impl Simulation {
    /// The closed loop of this simulation.
    pub fn closed_loop(&self) -> ClosedLoop<'_> {
        ClosedLoop {
            plant: &self.plant,
            model: self.model.as_ref(),
            references: &self.references,
            controllers: &self.controllers,
        }
    }

    fn check(&self) -> Result<(), SimError> {
        let bad = |what: String| Err(SimError::Invalid(what));
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return bad(format!(
                "duration = {} must be a finite number > 0",
                self.duration
            ));
        }
        let sp = self.sample_period;
        if !(sp.is_finite() && sp > 0.0 && sp <= self.duration) {
            return bad(format!(
                "sample_period = {sp} must be > 0 and at most the duration"
            ));
        }
        if self.duration / sp > 1e8 {
            return bad(format!("sample_period = {sp} gives more than 1e8 samples"));
        }
        if let Err(e) = self.options().validate::<()>() {
            return bad(e.to_string());
        }
        if let Solver::Rk4 { step } = self.solver {
            if !(step.is_finite() && step > 0.0 && step <= self.duration) {
                return bad(format!(
                    "step = {step} must be > 0 and at most the duration"
                ));
            }
        }
        if let Some(sensing) = &self.sensing {
            sensing.check().map_err(SimError::Invalid)?;
            if self.duration * sensing.rate > 1e8 {
                return bad(format!(
                    "controller rate = {} Hz gives more than 1e8 ticks",
                    sensing.rate
                ));
            }
        }
        if let Some(i) = self.initial.iter().position(|v| !v.is_finite()) {
            return bad(format!("initial state entry {i} is not finite"));
        }
        Ok(())
    }

    fn options(&self) -> BdfOptions {
        match self.solver {
            Solver::Bdf {
                rtol,
                atol,
                max_step,
            } => BdfOptions {
                max_step,
                // A looser Newton tolerance than SciPy's keeps the Jacobian longer: on the paper
                // circle 45 instead of 131 Jacobians, with the same agreement with the reference.
                newton_tol: Some(0.03),
                ..BdfOptions::new(Tolerances::new(rtol, atol))
            },
            Solver::Rk4 { .. } => BdfOptions::default(),
        }
    }

    /// Sample times `k · sample_period` up to the duration.
    pub fn sample_times(&self) -> Vec<f64> {
        let n = (self.duration / self.sample_period * (1.0 + 1e-12)).floor() as usize;
        (0..=n).map(|k| k as f64 * self.sample_period).collect()
    }

    /// Runs the simulation, handing every sample to `sink` in time order. Integration restarts
    /// at each discontinuity of the references; a sample at a discontinuity belongs to the new
    /// piece.
    pub fn run(&self, mut sink: impl FnMut(&Sample)) -> Result<Summary, SimError> {
        let start = Instant::now();
        let closed_loop = self.closed_loop();
        let mut metrics = Metrics::default();
        let mut failure = None;
        let integrated = self.integrate(|point| match point.evaluate(&closed_loop) {
            Ok(sample) => {
                metrics.add(&sample);
                sink(&sample);
                ControlFlow::Continue(())
            }
            Err(e) => {
                failure = Some(e);
                ControlFlow::Break(())
            }
        });
        finish(integrated, failure, metrics, start)
    }

    /// Integrates the loop with one solver for the whole run, handing the state at every sample
    /// time to `on_point` in time order until it breaks. Gives the solver's work and the number
    /// of pieces it integrated as smooth.
    fn integrate(
        &self,
        on_point: impl FnMut(SamplePoint) -> ControlFlow<()>,
    ) -> Result<(Stats, usize), SimError> {
        self.check()?;
        let closed_loop = self.closed_loop();
        let bounds = self.boundaries();
        let near = |t: f64| {
            bounds
                .iter()
                .find(|b| (t - b.t).abs() <= 1e-9 * b.t.abs().max(1.0))
        };
        // A sample within round-off of a boundary is taken exactly there, on the new piece.
        let times: Vec<f64> = self
            .sample_times()
            .into_iter()
            .map(|t| near(t).map_or(t, |b| b.t))
            .collect();
        let mut sys = PieceSystem {
            closed_loop: &closed_loop,
            piece: 0,
            held: None,
            last_finite: (0.0, self.initial),
        };
        // The command of the tick at t = 0 is part of f from the start.
        self.tick(&mut sys, &bounds[0], &self.initial)?;
        let y0 = self.initial.as_slice();
        match self.solver {
            Solver::Bdf { .. } => {
                let solver = Bdf::new(&mut sys, 0.0, y0, &self.options())
                    .map_err(|e| solver_failure(&e, &sys))?;
                self.drive(solver, &mut sys, &bounds, &times, false, on_point)
            }
            Solver::Rk4 { step } => {
                let solver = Rk4::new(0.0, y0, step).map_err(|e| solver_failure(&e, &sys))?;
                // Samples end RK4 steps, so that their values come from the integration itself
                // (the grid does not move).
                self.drive(solver, &mut sys, &bounds, &times, true, on_point)
            }
        }
    }

    /// The stepping loop: from boundary to boundary (stop times), the samples after each step
    /// (dense output, linear in their number; with `stop_at_samples` a step also ends at each
    /// sample), a restart at each jump of the references, and at each controller tick the new
    /// held command and a warm restart ([`Stepper::restart_warm`]).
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
        sys: &mut PieceSystem<'_, '_>,
        bounds: &[Boundary],
        times: &[f64],
        stop_at_samples: bool,
        mut on_point: impl FnMut(SamplePoint) -> ControlFlow<()>,
    ) -> Result<(Stats, usize), SimError> {
        let mut next_sample = 0;
        let mut restarts = 0;
        let mut y = State::zeros();
        for (i, b) in bounds.iter().enumerate() {
            let z = State::from_column_slice(solver.state());
            if i > 0 {
                sys.piece += usize::from(b.jump);
                let ticked = self.tick(sys, b, &z)?;
                // No restart at the end: nothing is integrated after it.
                let last = i + 1 == bounds.len();
                let restarted = match (b.jump, ticked) {
                    _ if last => Ok(false),
                    (true, _) => solver.restart(sys, b.t, z.as_slice()).map(|()| true),
                    (false, true) => solver.restart_warm(sys, b.t, z.as_slice()).map(|()| true),
                    (false, false) => Ok(false),
                };
                restarts += usize::from(restarted.map_err(|e| solver_failure(&e, sys))?);
            }
            // The samples at a boundary belong to the new piece.
            while let Some(&t) = times.get(next_sample).filter(|&&t| t <= b.t) {
                next_sample += 1;
                let point = SamplePoint {
                    t,
                    z,
                    piece: sys.piece,
                    held: sys.held,
                };
                if on_point(point).is_break() {
                    return Ok((solver.stats(), restarts + 1));
                }
            }
            let Some(next) = bounds.get(i + 1) else {
                break;
            };
            solver.set_stop_time(next.t);
            while solver.t() < next.t {
                if stop_at_samples {
                    let sample = times.get(next_sample).copied();
                    solver.set_stop_time(sample.map_or(next.t, |t| t.min(next.t)));
                }
                let t = solver.step(sys).map_err(|e| solver_failure(&e, sys))?;
                while let Some(&t_sample) = times
                    .get(next_sample)
                    .filter(|&&t_sample| t_sample <= t && t_sample < next.t)
                {
                    next_sample += 1;
                    solver.interpolate(t_sample, y.as_mut_slice());
                    let point = SamplePoint {
                        t: t_sample,
                        z: y,
                        piece: sys.piece,
                        held: sys.held,
                    };
                    if on_point(point).is_break() {
                        return Ok((solver.stats(), restarts + 1));
                    }
                }
            }
        }
        Ok((solver.stats(), restarts + 1))
    }

    /// At a controller tick, the command on the measured state `z` becomes the held one;
    /// whether `b` is a tick.
    fn tick(
        &self,
        sys: &mut PieceSystem<'_, '_>,
        b: &Boundary,
        z: &State,
    ) -> Result<bool, SimError> {
        let (Some(sensing), Some(k)) = (&self.sensing, b.tick) else {
            return Ok(false);
        };
        let measured = sensing.measure(z, k);
        let command = sys
            .closed_loop
            .command(b.t, &measured, sys.piece)
            .map_err(|e| diverged(b.t, z, &e.to_string()))?;
        sys.held = Some(command);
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
        let mut jumps = self
            .references
            .platform
            .discontinuities(self.duration)
            .into_iter()
            .peekable();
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
struct SamplePoint {
    t: f64,
    z: State,
    piece: usize,
    held: Option<ControlOutput>,
}

impl SamplePoint {
    /// Every signal at this point; a failure says when, why and in which state.
    fn evaluate(&self, closed_loop: &ClosedLoop<'_>) -> Result<Sample, SimError> {
        closed_loop
            .sample(self.t, &self.z, self.piece, self.held.as_ref())
            .map_err(|e| diverged(self.t, &self.z, &e.to_string()))
    }
}

/// The summary of a run from its integration, the first failed sample (which comes before any
/// later integration failure) and the metrics of the samples.
fn finish(
    integrated: Result<(Stats, usize), SimError>,
    failure: Option<SimError>,
    metrics: Metrics,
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
    })
}

/// A solver failure as a divergence, with the last finite state the loop was evaluated at.
fn solver_failure(e: &OdeError<LoopError>, sys: &PieceSystem<'_, '_>) -> SimError {
    let (t, z) = sys.last_finite;
    diverged(e.time().unwrap_or(t), &z, &describe(e))
}

fn describe(e: &OdeError<LoopError>) -> String {
    match e {
        OdeError::Rhs { source, .. } => source.to_string(),
        other => other.to_string(),
    }
}

fn diverged(t: f64, z: &State, reason: &str) -> SimError {
    SimError::Diverged {
        t,
        reason: reason.to_string(),
        state: z.iter().copied().collect(),
    }
}
