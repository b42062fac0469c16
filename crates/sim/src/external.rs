//! The scenario's controller on a plant outside mobman (a contact-physics engine such as
//! MuJoCo): its ticks on that plant's state with the scenario's sensing noise, and its samples
//! as the rows of `trajectory.csv` and the run's metrics, computed as the simulation computes
//! its own. Its divergences carry no [`Simulation::advice`], which words mobman's stability
//! bounds: the outside plant's stability is its own.

use std::time::Instant;

use mobman_controllers::{Command, ControllerState, StepOutput};
use mobman_ode::Stats;

use crate::closed_loop::{ClosedLoop, LoopError};
use crate::metrics::Metrics;
use crate::plant::rates;
use crate::simulation::{Divergence, SimError, Simulation, diverged, finish};
use crate::{Columns, InvalidSetting};

/// The columns an outside plant adds to `trajectory.csv` before its own: each side's
/// longitudinal slip `r φ̇_i − (v ∓ c ω)` \[m/s\], which mobman's model holds at zero
/// (`A q̇_m = 0`).
pub const SLIP_COLUMNS: [&str; 2] = ["slip1", "slip2"];

/// A simulation's controller, sensing and report for a plant that something else integrates.
/// The caller steps its plant and calls [`ExternalStep::tick`] at every controller tick and
/// [`ExternalStep::sample`] at every sample time (a tick first where both fall together, as in
/// the simulation, whose sample at a tick shows the new command).
pub struct ExternalRun<const N: usize, const W: usize> {
    sim: Simulation<N, W>,
    state: ControllerState,
    held: Option<Command<N, W>>,
    /// Ticks so far: the next tick's noise stream.
    ticks: u64,
    metrics: Metrics,
    extra: Vec<String>,
    failure: Option<SimError>,
    start: Instant,
}

/// An [`ExternalRun`] of any arm size.
pub trait ExternalStep: Send + Sync {
    /// The row's layout: `trajectory.csv`'s columns, then [`SLIP_COLUMNS`], then the caller's
    /// own.
    fn layout(&self) -> Columns;

    /// The controller's rate \[Hz\].
    fn rate(&self) -> f64;

    /// The times of the samples, as the simulation's.
    fn sample_times(&self) -> Vec<f64>;

    /// One controller tick at `t` on the plant's exact `q` and `q̇` (5 + n entries each), measured
    /// with the scenario's noise of this tick: the command to hold until the next tick. `None`
    /// once the run has failed ([`ExternalStep::failure`]: a state the controller cannot take,
    /// NaN say, ends the run as a divergence).
    ///
    /// # Errors
    /// [`SimError::Invalid`] for a `q` or `q̇` of the wrong length.
    fn tick(&mut self, t: f64, q: &[f64], dq: &[f64]) -> Result<Option<StepOutput>, SimError>;

    /// The sample at `t` of the exact `q`, `q̇` and the caller's `extra` values (one per extra
    /// column) as a row of [`ExternalStep::layout`], taken into the metrics; `None` once the
    /// run has failed.
    ///
    /// # Errors
    /// [`SimError::Invalid`] for inputs of the wrong length or a sample before the first tick.
    fn sample(
        &mut self,
        t: f64,
        q: &[f64],
        dq: &[f64],
        extra: &[f64],
    ) -> Result<Option<Vec<f64>>, SimError>;

    /// Ends the run at `t` with a failure of the plant itself (`message` says what).
    fn fail(&mut self, t: f64, message: String, q: &[f64]);

    /// The first failure, if any.
    fn failure(&self) -> Option<&SimError>;

    /// The summary of the run so far (or its failure): the metrics of the samples, the
    /// controller's state, `steps` plant steps as the solver's statistics.
    fn finish(&self, steps: usize) -> Result<crate::Summary, SimError>;
}

impl<const N: usize, const W: usize> ExternalRun<N, W> {
    /// The controller, sensing and sampling of `sim`, with the caller's `extra` columns; `sim`
    /// must have `sensing` (a rate).
    ///
    /// # Errors
    /// [`SimError::Invalid`] naming `sensing.rate` without sensing.
    pub fn new(sim: Simulation<N, W>, extra: Vec<String>) -> Result<Self, SimError> {
        if sim.sensing.is_none() {
            return Err(InvalidSetting::Range {
                name: "sensing.rate",
                value: f64::NAN,
                allowed: "given: an outside plant is driven at the controller's ticks",
            }
            .into());
        }
        Ok(Self {
            state: sim.controller.initial_state(),
            metrics: Metrics::new(N).with_limits(&sim.controller.limits),
            sim,
            held: None,
            ticks: 0,
            extra,
            failure: None,
            start: Instant::now(),
        })
    }

    /// The loop of the simulation's plant and controller, which holds its own state.
    fn closed_loop(&self) -> ClosedLoop<'_, N, W> {
        ClosedLoop::new(&self.sim.plant, &self.sim.controller, true)
    }

    /// `z = (q, w)` of the exact state at `t`: `w` by least squares from `q̇`, as the
    /// controller finds it.
    fn reduced(&self, t: f64, q: &[f64], dq: &[f64]) -> Result<Vec<f64>, SimError> {
        let (_, w) = self
            .sim
            .controller
            .reduced_coordinates(q, dq)
            .map_err(|e| diverged::<N>(t, q, Divergence::Loop(LoopError::Control(e))))?;
        let mut z = q.to_vec();
        z.extend_from_slice(w.as_slice());
        Ok(z)
    }

    /// The measured `(q, q̇)` of tick `k`: the noise of `Sensing::measure` on `(q, w)`; the
    /// rates are the exact ones with the part the model explains, `G(θ) η`, replaced by the
    /// measured `G(θ̃) η̃`, so that what the model cannot explain (slip) stays in them.
    fn measure(&self, z: &[f64], dq: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let sensing = self.sim.sensing.as_ref().expect("checked in new");
        let layout = self.closed_loop().layout();
        let mut measured = Vec::with_capacity(z.len());
        sensing.measure(z, layout, self.ticks, &mut measured);
        let plant = &self.sim.plant;
        let (model, model_m) = (rates(plant, z), rates(plant, &measured));
        let rates = dq
            .iter()
            .zip(model.iter().zip(&model_m))
            .map(|(&d, (&m, &m_m))| d - m + m_m)
            .collect();
        measured.truncate(N + 5);
        (measured, rates)
    }

    fn try_tick(&mut self, t: f64, q: &[f64], dq: &[f64]) -> Result<StepOutput, SimError> {
        let z = self.reduced(t, q, dq)?;
        let (q_m, dq_m) = self.measure(&z, dq);
        let command = self
            .sim
            .controller
            .step(&mut self.state, t, &q_m, &dq_m)
            .map_err(|e| diverged::<N>(t, q, Divergence::Loop(LoopError::Control(e))))?;
        self.held = Some(command);
        self.ticks += 1;
        Ok(StepOutput {
            u: [command.u[0], command.u[1]],
            tau: command.tau.as_slice().to_vec(),
            saturated: command.saturated,
        })
    }

    /// Bad input of the caller's: lengths, a sample before the first tick.
    fn check(&self, q: &[f64], dq: &[f64], extra: Option<&[f64]>) -> Result<(), SimError> {
        let entries = "5 + n entries";
        InvalidSetting::check("q", q.len() as f64, q.len() == N + 5, entries)?;
        InvalidSetting::check("qdot", dq.len() as f64, dq.len() == N + 5, entries)?;
        if let Some(extra) = extra {
            let (n, columns) = (extra.len(), "one value per extra column");
            InvalidSetting::check("extra", n as f64, n == self.extra.len(), columns)?;
            let ticked = self.held.is_some() || self.failure.is_some();
            InvalidSetting::check("t", 0.0, ticked, "a sample after the first tick")?;
        }
        Ok(())
    }

    fn try_sample(
        &mut self,
        t: f64,
        q: &[f64],
        dq: &[f64],
        extra: &[f64],
    ) -> Result<Vec<f64>, SimError> {
        let z = self.reduced(t, q, dq)?;
        let command = self.held.as_ref().expect("checked: a tick came first");
        let piece = self.sim.controller.piece(t);
        let sample = self
            .closed_loop()
            .sample(t, &z, piece, Some((command, self.state.state())))
            .map_err(|e| diverged::<N>(t, q, Divergence::Loop(e)))?;
        self.metrics.add(&sample);
        let mut row = Vec::new();
        sample.write_row(&self.sim.plant.tool_point(&sample.q), &mut row);
        // Each side's slip: −(A q̇_m)_i, the constraint mobman's model holds at zero.
        let a = self.sim.plant.platform().constraint(q[2]);
        let dq_m = nalgebra::Vector5::from_column_slice(&dq[..5]);
        row.extend((-(a * dq_m)).iter());
        row.extend_from_slice(extra);
        Ok(row)
    }
}

impl<const N: usize, const W: usize> ExternalStep for ExternalRun<N, W> {
    fn layout(&self) -> Columns {
        let extra = SLIP_COLUMNS.map(String::from).into_iter();
        Columns::new(N, self.sim.controller.state_names())
            .with_extra(extra.chain(self.extra.iter().cloned()))
    }

    fn rate(&self) -> f64 {
        self.sim.sensing.map_or(f64::NAN, |s| s.rate)
    }

    fn sample_times(&self) -> Vec<f64> {
        self.sim.sample_times()
    }

    fn tick(&mut self, t: f64, q: &[f64], dq: &[f64]) -> Result<Option<StepOutput>, SimError> {
        self.check(q, dq, None)?;
        if self.failure.is_some() {
            return Ok(None);
        }
        Ok(self
            .try_tick(t, q, dq)
            .map_err(|e| self.failure = Some(e))
            .ok())
    }

    fn sample(
        &mut self,
        t: f64,
        q: &[f64],
        dq: &[f64],
        extra: &[f64],
    ) -> Result<Option<Vec<f64>>, SimError> {
        self.check(q, dq, Some(extra))?;
        if self.failure.is_some() {
            return Ok(None);
        }
        Ok(self
            .try_sample(t, q, dq, extra)
            .map_err(|e| self.failure = Some(e))
            .ok())
    }

    fn fail(&mut self, t: f64, message: String, q: &[f64]) {
        if self.failure.is_none() {
            self.failure = Some(diverged::<N>(t, q, Divergence::Plant(message)));
        }
    }

    fn failure(&self) -> Option<&SimError> {
        self.failure.as_ref()
    }

    fn finish(&self, steps: usize) -> Result<crate::Summary, SimError> {
        let names = self.sim.controller.state_names().iter().copied();
        let state = names.zip(self.state.state().iter().copied()).collect();
        let stats = Stats {
            steps,
            ..Stats::default()
        };
        let (failure, metrics) = (self.failure.clone(), self.metrics.clone());
        finish(Ok((stats, 1)), failure, metrics, state, self.start)
    }
}
