//! A whole closed-loop run: solver choice, restarts at discontinuities, samples on a fixed
//! grid, divergence reports (spec §7).

use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Instant;

use mobman_controllers::ControlOutput;
use mobman_dynamics::Robot;

use crate::closed_loop::{
    ClosedLoop, Controllers, LoopError, PieceSystem, References, Sample, State,
};
use crate::metrics::Metrics;
use crate::ode::{self, AdaptiveOptions, OdeError, Stats, Tolerances};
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
    /// Solver work, summed over the smooth pieces.
    pub stats: Stats,
    /// Number of smooth pieces (restarts + 1).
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

    fn options(&self) -> AdaptiveOptions {
        match self.solver {
            Solver::Bdf {
                rtol,
                atol,
                max_step,
            } => AdaptiveOptions {
                max_step,
                // A looser Newton tolerance than SciPy's keeps the Jacobian longer: on the paper
                // circle 45 instead of 131 Jacobians, with the same agreement with the reference.
                newton_tol: Some(0.03),
                ..AdaptiveOptions::new(Tolerances::new(rtol, atol))
            },
            Solver::Rk4 { .. } => AdaptiveOptions::default(),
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

    /// [`Simulation::run`] with the samples evaluated, and `sink` called, on a second thread
    /// while the integration goes on: the same samples in the same order and the same summary
    /// (but for the wall time). When the second thread falls behind, the integrating one
    /// evaluates samples too, and leaves only `sink` to the other. It pays where the samples cost
    /// about as much as the steps, as on the paper circle at 100 Hz. For one run on an idle
    /// machine; a sweep that keeps every core busy gains nothing from it.
    pub fn run_overlapped(&self, mut sink: impl FnMut(&Sample) + Send) -> Result<Summary, SimError>
    where
        Self: Sync,
    {
        /// Points handed over at a time: few channel operations, little latency.
        const BATCH: usize = 64;
        /// Batches handed over and not yet done beyond which the second thread is behind.
        const BEHIND: usize = 2;
        let start = Instant::now();
        let stop = AtomicBool::new(false);
        let pending = AtomicUsize::new(0);
        let (sender, receiver) = mpsc::sync_channel::<Vec<Handed>>(1024);
        let (stop, pending) = (&stop, &pending);
        std::thread::scope(|scope| {
            let worker = scope.spawn(move || {
                let closed_loop = self.closed_loop();
                let mut metrics = Metrics::default();
                for batch in receiver.iter() {
                    for handed in batch {
                        let evaluated = match handed {
                            Handed::Point(point) => point.evaluate(&closed_loop),
                            Handed::Sample(evaluated) => evaluated,
                        };
                        match evaluated {
                            Ok(sample) => {
                                metrics.add(&sample);
                                sink(&sample);
                            }
                            Err(e) => {
                                stop.store(true, Ordering::Relaxed);
                                return (metrics, Some(e));
                            }
                        }
                    }
                    pending.fetch_sub(1, Ordering::Relaxed);
                }
                (metrics, None)
            });
            let closed_loop = self.closed_loop();
            let mut batch = Vec::with_capacity(BATCH);
            let mut evaluate_here = false;
            let integrated = self.integrate(|point| {
                batch.push(if evaluate_here {
                    Handed::Sample(point.evaluate(&closed_loop))
                } else {
                    Handed::Point(point)
                });
                if batch.len() == BATCH {
                    let full = std::mem::replace(&mut batch, Vec::with_capacity(BATCH));
                    pending.fetch_add(1, Ordering::Relaxed);
                    // A closed channel means the worker stopped at a failed sample.
                    if stop.load(Ordering::Relaxed) || sender.send(full).is_err() {
                        return ControlFlow::Break(());
                    }
                    evaluate_here = pending.load(Ordering::Relaxed) >= BEHIND;
                }
                ControlFlow::Continue(())
            });
            let _ = sender.send(batch);
            drop(sender);
            let (metrics, failure) = match worker.join() {
                Ok(result) => result,
                Err(panic) => std::panic::resume_unwind(panic),
            };
            // The integration may have gone on past a failed sample; the failure comes first.
            finish(integrated, failure, metrics, start)
        })
    }

    /// Integrates the loop, handing the state at every sample time to `on_point` in time order
    /// until it breaks. Gives the solver's work and the number of smooth pieces.
    fn integrate(
        &self,
        mut on_point: impl FnMut(SamplePoint) -> ControlFlow<()>,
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
        let mut stats = Stats::default();
        let mut z = self.initial;
        let (mut piece, mut held) = (0, None);
        // A discontinuity at the very end opens a last segment of zero length: its only sample
        // is the end state, seen with the new piece's references.
        let ends_on_jump = bounds.last().is_some_and(|b| b.jump);
        let segments = bounds.len() - 1 + usize::from(ends_on_jump);
        for segment in 0..segments {
            let b = &bounds[segment];
            let (t0, t1) = (b.t, bounds.get(segment + 1).map_or(b.t, |n| n.t));
            piece += usize::from(b.jump);
            if let (Some(sensing), Some(k)) = (&self.sensing, b.tick) {
                let measured = sensing.measure(&z, k);
                held = Some(
                    closed_loop
                        .command(t0, &measured, piece)
                        .map_err(|e| diverged(t0, &z, &e.to_string()))?,
                );
            }
            let last = segment + 1 == segments;
            let samples: Vec<f64> = times
                .iter()
                .copied()
                .filter(|&t| t >= t0 && (t < t1 || last && t <= t1))
                .collect();
            let mut sys = PieceSystem {
                closed_loop: &closed_loop,
                piece,
                held,
                last_finite: (t0, z),
            };
            let mut stopped = false;
            let mut on_sample = |t: f64, y: &State| {
                let flow = on_point(SamplePoint {
                    t,
                    z: *y,
                    piece,
                    held,
                });
                stopped |= flow.is_break();
                flow
            };
            let result = if t1 == t0 {
                let _ = samples.iter().try_for_each(|&t| on_sample(t, &z));
                Ok((z, Stats::default()))
            } else {
                match self.solver {
                    Solver::Bdf { .. } => {
                        ode::bdf(&mut sys, t0, z, t1, &samples, &self.options(), on_sample)
                    }
                    Solver::Rk4 { step } => {
                        ode::rk4_fixed(&mut sys, t0, z, t1, step, &samples, on_sample)
                    }
                }
            };
            let (z1, segment_stats) = result.map_err(|e| {
                let (t, y) = sys.last_finite;
                diverged(e.time().unwrap_or(t), &y, &describe(&e))
            })?;
            stats += segment_stats;
            if stopped {
                break;
            }
            z = z1;
        }
        Ok((stats, segments))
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

/// What the integrating thread hands to the one that calls the sink: a point to evaluate, or
/// one it evaluated itself.
enum Handed {
    Point(SamplePoint),
    Sample(Result<Sample, SimError>),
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
