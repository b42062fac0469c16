//! The run loop: one stepper for the whole run, from boundary to boundary, with the samples
//! from its dense output and the controller's ticks.

use std::ops::ControlFlow;
use std::time::Instant;

use mobman_controllers::{Command, ControllerState};
use mobman_ode::{Bdf, EmbeddedRk, OdeError, OdeSystem, Rk4, Stats, Stepper, Tolerances};
use nalgebra::SVector;

use super::boundaries::Boundary;
use super::error::{Divergence, SimError, diverged};
use super::{Simulation, Solver, Summary};
use crate::Cancel;
use crate::closed_loop::{ClosedLoop, Layout, LoopError, Sample};
use crate::grid::{Points, Use};
use crate::metrics::Metrics;

impl<const N: usize, const W: usize> Simulation<N, W> {
    /// Integrates the loop with one solver for the whole run, handing the state at every sample
    /// and metric time (and what it is for) to `on_point` in time order until it breaks. Gives
    /// the solver's work and the number of pieces it integrated as smooth.
    pub(super) fn integrate(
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
        let method = self.method(&mut sys, 0.0, &initial);
        match method.map_err(|e| solver_failure(&e, &sys))? {
            Method::Bdf(m) => self.drive(m, &mut sys, &bounds, &mut points, cancel, on_point),
            Method::Explicit(m) => self.drive(m, &mut sys, &bounds, &mut points, cancel, on_point),
            Method::Rk4(m) => self.drive(m, &mut sys, &bounds, &mut points, cancel, on_point),
        }
    }

    /// The method of [`Self::solver`], started on `sys` at `(t, y0)`.
    pub(crate) fn method<S: OdeSystem>(
        &self,
        sys: &mut S,
        t: f64,
        y0: &[f64],
    ) -> Result<Method, OdeError<S::Error>> {
        Ok(match self.solver {
            Solver::Bdf { .. } => Method::Bdf(Bdf::new(sys, t, y0, &self.options())?),
            Solver::Explicit {
                pair,
                rtol,
                atol,
                max_step,
            } => {
                let tol = Tolerances::new(rtol, atol);
                Method::Explicit(EmbeddedRk::new(sys, t, y0, pair, tol, max_step)?)
            }
            // Samples come from the steps' continuous extension, as with BDF: steps that ended
            // at the samples would shrink the step to the sample period and make the
            // integration depend on the output.
            Solver::Rk4 { step } => Method::Rk4(Rk4::new(t, y0, step)?),
        })
    }

    /// The stepping loop: from boundary to boundary (stop times), the samples after each step
    /// (dense output, linear in their number), a restart at each jump of the references, and at
    /// each controller tick the new held command and a warm restart ([`Stepper::restart_warm`]);
    /// `cancel` is read before every step and given the solver's time after it (a relaxed load
    /// and store, nothing next to a step).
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

    /// At a controller tick, [`Controller::step`](mobman_controllers::Controller::step) on the measured state `z` gives the command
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
}

/// The integration method of a [`Solver`], one per run (never moved in a loop: the variants'
/// sizes do not matter).
#[allow(clippy::large_enum_variant)]
pub(crate) enum Method {
    Bdf(Bdf),
    Explicit(EmbeddedRk),
    Rk4(Rk4),
}

/// The state at a sample time, with what is needed to evaluate the loop there.
pub(super) struct SamplePoint<'a, const N: usize, const W: usize> {
    t: f64,
    z: &'a [f64],
    piece: usize,
    held: Option<(&'a Command<N, W>, &'a [f64])>,
}

impl<const N: usize, const W: usize> SamplePoint<'_, N, W> {
    /// Every signal at this point; a failure says when, why and in which state.
    pub(super) fn evaluate(
        &self,
        closed_loop: &ClosedLoop<'_, N, W>,
    ) -> Result<Sample<N, W>, SimError> {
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
pub(crate) fn finish(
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
