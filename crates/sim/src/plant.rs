//! The plant of a simulation alone, for a controller outside it: integrated from one tick to
//! the next under the command held in between, exactly as the sampled-data simulation does.

use mobman_controllers::Command;
use mobman_dynamics::Robot;
use mobman_ode::{OdeError, OdeSystem, Stepper};
use nalgebra::{SVector, Vector3};

use crate::closed_loop::{ClosedLoop, LoopError};
use crate::simulation::{Divergence, InvalidSetting, Method, SimError, Simulation, diverged};

/// The plant under a held command, as an ODE; `replaced` is the command held before it, for the
/// warm restart's shift of the slope (as in the simulation).
struct Held<'a, const N: usize, const W: usize> {
    closed_loop: ClosedLoop<'a, N, W>,
    command: &'a Command<N, W>,
    replaced: Option<Command<N, W>>,
}

impl<const N: usize, const W: usize> OdeSystem for Held<'_, N, W> {
    type Error = LoopError;

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), LoopError> {
        self.closed_loop.evaluate(t, y, 0, Some(self.command), dy)
    }

    fn shift_slope(&mut self, _t: f64, y: &[f64], f: &mut [f64]) -> Result<bool, LoopError> {
        let Some(old) = self.replaced.take() else {
            return Ok(false);
        };
        self.closed_loop.shift_held(y, &old, self.command, f)?;
        Ok(true)
    }
}

/// A plant that an outside controller drives: the simulation's robot, initial state, solver and
/// sensing, without its controller. [`PlantStep::advance`] holds a command from the current
/// time to the next tick; the simulation's own sampled-data run takes the same steps, so a loop
/// of [`PlantStep::measure`], [`mobman_controllers::Controller::step`] and
/// [`PlantStep::advance`] at its ticks gives its numbers bit for bit.
pub struct PlantRun<const N: usize, const W: usize> {
    sim: Simulation<N, W>,
    method: Option<Method>,
    state: Vec<f64>,
    command: Command<N, W>,
    /// Commands applied so far: the index of the next tick (its noise stream).
    ticks: u64,
    /// The divergence that ended the plant, which every later advance returns: the method's
    /// state after a failed step is no start for another.
    diverged: Option<SimError>,
}

/// A [`PlantRun`] of any arm size.
pub trait PlantStep: Send + Sync {
    /// The number of arm joints n.
    fn joints(&self) -> usize;

    /// The current time \[s\].
    fn t(&self) -> f64;

    /// The exact generalized coordinates `q` and rates `q̇` (5 + n entries each).
    fn coordinates(&self) -> (Vec<f64>, Vec<f64>);

    /// What a controller measures now: `q` and `q̇` with the scenario's `[sensing]` noise of
    /// the next tick (exact without noise).
    fn measure(&self) -> (Vec<f64>, Vec<f64>);

    /// Holds the side torques `u` and joint torques `tau` (as applied: no limits here) from
    /// now to `t_next`.
    ///
    /// # Errors
    /// A `tau` of the wrong length or a `t_next` not after now ([`SimError::Invalid`]), or a
    /// divergence of the plant ([`SimError::Diverged`]), now or at an earlier call (a plant
    /// that diverged stays at its last state before it).
    fn advance(&mut self, u: [f64; 2], tau: &[f64], t_next: f64) -> Result<(), SimError>;
}

impl<const N: usize, const W: usize> PlantRun<N, W> {
    /// The plant of `sim` at its initial state.
    pub fn new(sim: Simulation<N, W>) -> Self {
        // The sampled-data layout, z = (q, w): the controller holds its own state.
        let mut state = sim.initial_state();
        state.truncate(2 * N + 8);
        Self {
            state,
            method: None,
            command: Command {
                u: Vector3::zeros(),
                tau: SVector::zeros(),
                w_r: SVector::zeros(),
                saturated: false,
            },
            ticks: 0,
            diverged: None,
            sim,
        }
    }

    fn closed_loop(&self) -> ClosedLoop<'_, N, W> {
        ClosedLoop::new(&self.sim.plant, &self.sim.controller, true)
    }

    fn diverged(&self, e: &OdeError<LoopError>) -> SimError {
        let cause = Divergence::Solver(e.clone());
        diverged::<N>(e.time().unwrap_or(self.t()), &self.state, cause).advised(&self.sim.advice)
    }
}

/// The generalized velocities `q̇` of `plant` (5 + N entries) at the loop state `z = (q, w, ..)`.
pub(crate) fn rates<const N: usize, const W: usize>(plant: &Robot<N, W>, z: &[f64]) -> Vec<f64> {
    let w = SVector::<f64, W>::from_column_slice(&z[N + 5..2 * N + 8]);
    let mut dq = vec![0.0; N + 5];
    plant.velocity_into(z[2], &w, &mut dq);
    dq
}

impl<const N: usize, const W: usize> PlantStep for PlantRun<N, W> {
    fn joints(&self) -> usize {
        N
    }

    fn t(&self) -> f64 {
        match &self.method {
            Some(Method::Bdf(m)) => m.t(),
            Some(Method::Explicit(m)) => m.t(),
            Some(Method::Rk4(m)) => m.t(),
            None => 0.0,
        }
    }

    fn coordinates(&self) -> (Vec<f64>, Vec<f64>) {
        let dq = rates(&self.sim.plant, &self.state);
        (self.state[..N + 5].to_vec(), dq)
    }

    fn measure(&self) -> (Vec<f64>, Vec<f64>) {
        let Some(sensing) = &self.sim.sensing else {
            return self.coordinates();
        };
        let mut measured = Vec::with_capacity(self.state.len());
        sensing.measure(
            &self.state,
            self.closed_loop().layout(),
            self.ticks,
            &mut measured,
        );
        let dq = rates(&self.sim.plant, &measured);
        (measured[..N + 5].to_vec(), dq)
    }

    fn advance(&mut self, u: [f64; 2], tau: &[f64], t_next: f64) -> Result<(), SimError> {
        if let Some(e) = &self.diverged {
            return Err(e.clone());
        }
        let (n, torques) = (tau.len() as f64, "one torque per joint");
        InvalidSetting::check("tau", n, tau.len() == N, torques)?;
        let after = "a finite time after the plant's current time";
        InvalidSetting::check("t_next", t_next, t_next > self.t(), after)?;
        let replaced = self.method.as_ref().map(|_| self.command);
        self.command.u = Vector3::new(u[0], u[1], 0.0);
        self.command.tau = SVector::from_column_slice(tau);
        let t = self.t();
        let mut sys = Held {
            closed_loop: ClosedLoop::new(&self.sim.plant, &self.sim.controller, true),
            command: &self.command,
            replaced,
        };
        // As the simulation does: the method is made with the first command and restarted warm
        // at every later tick; no step crosses the next tick.
        let result = match &mut self.method {
            None => self
                .sim
                .method(&mut sys, t, &self.state)
                .map(|m| self.method = Some(m)),
            Some(Method::Bdf(m)) => m.restart_warm(&mut sys, t, &self.state),
            Some(Method::Explicit(m)) => m.restart_warm(&mut sys, t, &self.state),
            Some(Method::Rk4(m)) => m.restart_warm(&mut sys, t, &self.state),
        }
        .and_then(|()| match &mut self.method {
            Some(Method::Bdf(m)) => step_to(m, &mut sys, t_next, &mut self.state),
            Some(Method::Explicit(m)) => step_to(m, &mut sys, t_next, &mut self.state),
            Some(Method::Rk4(m)) => step_to(m, &mut sys, t_next, &mut self.state),
            None => unreachable!("the method was made above"),
        });
        if let Err(e) = result {
            return Err(self.diverged.insert(self.diverged(&e)).clone());
        }
        self.ticks += 1;
        Ok(())
    }
}

/// Steps `method` up to `t_next` exactly; the state there into `state`.
fn step_to<M: Stepper, S: OdeSystem>(
    method: &mut M,
    sys: &mut S,
    t_next: f64,
    state: &mut [f64],
) -> Result<(), OdeError<S::Error>> {
    method.set_stop_time(t_next);
    while method.t() < t_next {
        method.step(sys)?;
    }
    state.copy_from_slice(method.state());
    Ok(())
}
