//! The whole controller as one value: the desired motions, the kinematic, arm and dynamic laws,
//! the controller's own model of the robot and the actuators' limits. [`Controller::step`] is
//! what a robot's control loop (or a ROS node, or another simulator) calls at every tick, and
//! what mobman's sampled-data simulation calls too.

use mobman_dynamics::{Reduced, Robot};
use nalgebra::{Matrix3, SVector};
use rex_model::Vector3;

use crate::{
    ArmReference, ArmReferenceLaw, ControlInput, DynamicController, Error, JointTrajectory,
    KinematicController, KinematicReference, PlatformTrajectory, Unicycle, each, positive_in,
};

/// The laws of a controller for an arm of `N` joints, `W = N + 3`.
pub struct Controllers<const N: usize, const W: usize> {
    /// Platform level.
    pub kinematic: Box<dyn KinematicController>,
    /// Arm reference.
    pub arm: Box<dyn ArmReferenceLaw<N>>,
    /// Dynamic level.
    pub dynamic: Box<dyn DynamicController<N, W>>,
}

/// Desired motions of the platform and the joints.
pub struct References<const N: usize> {
    /// Desired platform motion.
    pub platform: Box<dyn PlatformTrajectory>,
    /// Desired joint motion.
    pub joints: Box<dyn JointTrajectory<N>>,
}

/// What the integrated states of a controller do while an actuator is at its limit
/// (docs/model.md, Controllers: Actuator limits).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "lowercase")
)]
pub enum AntiWindup {
    /// Conditional integration: the controller's state (η3r, the adaptive estimates) is held
    /// while any command is clamped.
    #[default]
    Freeze,
    /// The state integrates its rate as if nothing were clamped (for comparison).
    Off,
}

/// Symmetric limits on the commands: `|u1|, |u2| ≤ side_torque`, `|τ_i| ≤ joint_torque_i`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Limits<const N: usize> {
    /// Side torque limit \[N m\]; `None`: unlimited.
    pub side_torque: Option<f64>,
    /// Joint torque limits \[N m\]; `None`: unlimited.
    pub joint_torque: Option<SVector<f64, N>>,
    /// What the controller's state does while a command is clamped.
    pub anti_windup: AntiWindup,
}

impl<const N: usize> Limits<N> {
    /// Checks the limits: each finite and > 0.
    pub fn checked(self) -> Result<Self, Error> {
        let allowed = "a finite number > 0 [N m]";
        if let Some(limit) = self.side_torque {
            positive_in("side_torque", limit, allowed)?;
        }
        if let Some(limits) = &self.joint_torque {
            each("joint_torque", limits.as_slice(), |name, v| {
                positive_in(name, v, allowed)
            })?;
        }
        Ok(self)
    }

    /// Clamps the side torques `u[0..2]` and the joint torques into their limits; whether any
    /// was clamped. `u3` is never applied and never clamped.
    pub fn clamp(&self, u: &mut Vector3, tau: &mut SVector<f64, N>) -> bool {
        let mut clamped = false;
        let mut clamp = |v: &mut f64, limit: f64| {
            if v.abs() > limit {
                *v = limit.copysign(*v);
                clamped = true;
            }
        };
        if let Some(limit) = self.side_torque {
            clamp(&mut u[0], limit);
            clamp(&mut u[1], limit);
        }
        if let Some(limits) = &self.joint_torque {
            for (t, &limit) in tau.iter_mut().zip(limits.iter()) {
                clamp(t, limit);
            }
        }
        clamped
    }
}

/// The desired motion and the references at one instant, before the dynamic law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference<const N: usize> {
    /// Desired platform motion.
    pub desired: Unicycle,
    /// The kinematic controller's reference and the platform errors.
    pub platform: KinematicReference,
    /// The arm's reference and the joint errors.
    pub arm: ArmReference<N>,
}

/// What the controller commands, after its limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command<const N: usize, const W: usize> {
    /// `(u1, u2, u3)`: the side torques sent to the drives and the factitious input, which the
    /// law holds at 0 and no actuator applies.
    pub u: Vector3,
    /// Joint torques sent to the drives.
    pub tau: SVector<f64, N>,
    /// The reference velocity `w_r` the controller tracks.
    pub w_r: SVector<f64, W>,
    /// Whether a limit clamped any command.
    pub saturated: bool,
}

/// The controller's own changing state: its integrated entries, the rate they hold until the
/// next call, and the time of the last call. Made by [`Controller::initial_state`].
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerState {
    state: Vec<f64>,
    rate: Vec<f64>,
    last: Option<f64>,
    /// The next state and rate, kept only when the call succeeds.
    next: (Vec<f64>, Vec<f64>),
}

impl ControllerState {
    /// The integrated entries, named by [`Controller::state_names`].
    pub fn state(&self) -> &[f64] {
        &self.state
    }

    /// The time of the last [`Controller::step`]; `None` before the first.
    pub fn time(&self) -> Option<f64> {
        self.last
    }
}

/// The whole controller of docs/model.md, Controllers: desired motions, Samson (or another
/// kinematic law), Slotine-Li, the dynamic law on the controller's own model of the robot, and
/// the actuators' limits. Immutable, like a model; its changing part is a [`ControllerState`].
pub struct Controller<const N: usize, const W: usize> {
    /// What the controller believes about the robot.
    pub model: Robot<N, W>,
    /// Desired motions.
    pub references: References<N>,
    /// The laws.
    pub laws: Controllers<N, W>,
    /// Actuator limits.
    pub limits: Limits<N>,
    /// The times where the platform's desired motion jumps, within the horizon it was made for.
    jumps: Vec<f64>,
}

impl<const N: usize, const W: usize> Controller<N, W> {
    /// The controller; `horizon` \[s\] is how far its desired motion's jumps (the square's
    /// corners) are looked up: past it, the last piece goes on.
    pub fn new(
        model: Robot<N, W>,
        references: References<N>,
        laws: Controllers<N, W>,
        limits: Limits<N>,
        horizon: f64,
    ) -> Self {
        let jumps = references.platform.discontinuities(horizon);
        Self {
            model,
            references,
            laws,
            limits,
            jumps,
        }
    }

    /// The names of the controller's state entries.
    pub fn state_names(&self) -> &[&'static str] {
        self.laws.dynamic.state_names()
    }

    /// The state at the start: the dynamic law's initial state, no rate held, no call yet.
    pub fn initial_state(&self) -> ControllerState {
        let mut state = vec![0.0; self.state_names().len()];
        self.laws.dynamic.initial_state(&mut state);
        ControllerState {
            rate: vec![0.0; state.len()],
            next: (state.clone(), vec![0.0; state.len()]),
            state,
            last: None,
        }
    }

    /// The smooth piece of the desired motion at `t`: the number of jumps at or before `t`, a
    /// jump within round-off of `t` counted as passed (a tick at a corner sees the new side).
    pub fn piece(&self, t: f64) -> usize {
        self.jumps
            .partition_point(|&j| j <= t || (t - j).abs() <= 1e-9 * j.abs().max(1.0))
    }

    /// The desired motion and the references at `t` on piece `piece`, at body coordinates
    /// `q`, with `model` the controller's reduced model there (its `q̇_m = G η`).
    pub fn reference(
        &self,
        t: f64,
        piece: usize,
        q: &SVector<f64, W>,
        w: &SVector<f64, W>,
        model: &Reduced<W>,
    ) -> Reference<N> {
        let (desired, sin_cos_d) = self.references.platform.desired_with_heading(t, piece);
        let pose = [q[0], q[1], q[2]];
        let velocity = [model.dq[0], model.dq[1], model.dq[2]];
        let sin_cos = (model.heading.sin, model.heading.cos);
        let platform = self
            .laws
            .kinematic
            .reference_with_heading(&desired, sin_cos_d, &pose, sin_cos, &velocity);
        let q_r = q.fixed_rows::<N>(3).into_owned();
        let dq_r = w.fixed_rows::<N>(3).into_owned();
        let arm = self
            .laws
            .arm
            .reference(&self.references.joints.desired(t), &q_r, &dq_r);
        Reference {
            desired,
            platform,
            arm,
        }
    }

    /// The dynamic law at body coordinates `q` and reduced velocities `w` (its reduced model
    /// `model`, the references `reference`, the controller's state `state`), clamped into the
    /// limits; the state's rate goes into `state_dot`, held at zero while a command is clamped
    /// and [`AntiWindup::Freeze`] is chosen.
    pub fn command(
        &self,
        q: &SVector<f64, W>,
        w: &SVector<f64, W>,
        model: &Reduced<W>,
        reference: &Reference<N>,
        state: &[f64],
        state_dot: &mut [f64],
    ) -> Result<Command<N, W>, Error> {
        let input = ControlInput {
            robot: &self.model,
            q,
            model,
            w,
            platform: &reference.platform,
            arm: &reference.arm,
            state,
        };
        let out = self.laws.dynamic.control(&input, state_dot)?;
        let (mut u, mut tau) = (out.u, out.tau);
        let saturated = self.limits.clamp(&mut u, &mut tau);
        if saturated && self.limits.anti_windup == AntiWindup::Freeze {
            state_dot.fill(0.0);
        }
        Ok(Command {
            u,
            tau,
            w_r: out.w_r,
            saturated,
        })
    }

    /// Body coordinates `(x, y, θ, q_r)` and reduced velocities `w = (η, q̇_r)` from the
    /// generalized coordinates `q = (x, y, θ, φ1, φ2, q_r)` and their rates `q̇`:
    /// `η = (GᵀG)⁻¹ Gᵀ q̇_m`, which is exact for a `q̇_m = G η` and the least-squares `η` for
    /// one that breaks the model's constraint (a slipping robot).
    pub fn reduced_coordinates(
        &self,
        q: &[f64],
        dq: &[f64],
    ) -> Result<(SVector<f64, W>, SVector<f64, W>), Error> {
        for (name, values) in [("q", q), ("qdot", dq)] {
            if values.len() != N + 5 {
                return Err(Error::InputLength {
                    name,
                    got: values.len(),
                    expected: N + 5,
                });
            }
            if let Some(index) = values.iter().position(|v| !v.is_finite()) {
                return Err(Error::NotFinite { name, index });
            }
        }
        let body = Robot::<N, W>::body(q);
        let g = self.model.platform().heading_terms(q[2]).g;
        let dq_m = nalgebra::Vector5::from_column_slice(&dq[..5]);
        let gram: Matrix3<f64> = g.transpose() * g;
        let eta = gram
            .cholesky()
            .ok_or(Error::SingularInput)?
            .solve(&(g.transpose() * dq_m));
        let mut w = SVector::<f64, W>::zeros();
        w.fixed_rows_mut::<3>(0).copy_from(&eta);
        w.fixed_rows_mut::<N>(3).copy_from_slice(&dq[5..]);
        Ok((body, w))
    }

    /// One tick of the controller at time `t` on the measured generalized coordinates `q` and
    /// rates `q̇` (5 + N entries each, docs/model.md's order): its state first advances from
    /// the last call with the rate held since (zero-order hold, as the drives hold the
    /// command), then the command is computed, clamped and returned, and the new rate is held.
    ///
    /// # Errors
    /// Wrong lengths or non-finite entries of `q`, `q̇` or `t`, a `t` before the last call's,
    /// and the law's own failures; a failed call leaves the state as it was.
    pub fn step(
        &self,
        s: &mut ControllerState,
        t: f64,
        q: &[f64],
        dq: &[f64],
    ) -> Result<Command<N, W>, Error> {
        if !t.is_finite() {
            return Err(Error::NotFinite {
                name: "t",
                index: 0,
            });
        }
        if let Some(last) = s.last.filter(|&last| t < last) {
            return Err(Error::TimeBackwards { t, last });
        }
        let (body, w) = self.reduced_coordinates(q, dq)?;
        let (next, next_rate) = &mut s.next;
        next.copy_from_slice(&s.state);
        if let Some(last) = s.last {
            let dt = t - last;
            for (x, rate) in next.iter_mut().zip(&s.rate) {
                *x += dt * rate;
            }
            self.laws.dynamic.project_state(next);
        }
        let model = self.model.reduced(&body, &w);
        let reference = self.reference(t, self.piece(t), &body, &w, &model);
        let command = self.command(&body, &w, &model, &reference, next, next_rate)?;
        std::mem::swap(&mut s.state, next);
        std::mem::swap(&mut s.rate, next_rate);
        s.last = Some(t);
        Ok(command)
    }
}

/// What [`StepController::step`] returns: the commands to send, sized at run time.
#[derive(Clone, Debug, PartialEq)]
pub struct StepOutput {
    /// Side torques `(u1, u2)` \[N m\], after the limits.
    pub u: [f64; 2],
    /// Joint torques \[N m\], after the limits.
    pub tau: Vec<f64>,
    /// Whether a limit clamped any command.
    pub saturated: bool,
}

/// A controller with its state, whatever its arm's size: what a robot's loop, a binding or
/// another simulator holds and calls at every tick.
pub trait StepController: Send + Sync {
    /// The number of arm joints n.
    fn joints(&self) -> usize;

    /// The rate the controller was designed for \[Hz\].
    fn rate(&self) -> f64;

    /// The names of its state entries.
    fn state_names(&self) -> &[&'static str];

    /// Its state as of the last call.
    fn state(&self) -> &[f64];

    /// The time of the last call; `None` before the first.
    fn time(&self) -> Option<f64>;

    /// Back to the initial state, as before the first call.
    fn reset(&mut self);

    /// One tick at time `t` on the measured `q` and `q̇` (5 + n entries each):
    /// [`Controller::step`].
    fn step(&mut self, t: f64, q: &[f64], dq: &[f64]) -> Result<StepOutput, Error>;
}

/// A [`Controller`] with its [`ControllerState`] and its rate: a [`StepController`].
pub struct Stepped<const N: usize, const W: usize> {
    controller: Controller<N, W>,
    state: ControllerState,
    rate: f64,
}

impl<const N: usize, const W: usize> Stepped<N, W> {
    /// `controller` at `rate` \[Hz\], finite and > 0, in its initial state.
    pub fn new(controller: Controller<N, W>, rate: f64) -> Result<Self, Error> {
        positive_in("rate", rate, "a finite number > 0 [Hz]")?;
        let state = controller.initial_state();
        Ok(Self {
            controller,
            state,
            rate,
        })
    }

    /// The controller.
    pub fn controller(&self) -> &Controller<N, W> {
        &self.controller
    }
}

impl<const N: usize, const W: usize> StepController for Stepped<N, W> {
    fn joints(&self) -> usize {
        N
    }

    fn rate(&self) -> f64 {
        self.rate
    }

    fn state_names(&self) -> &[&'static str] {
        self.controller.state_names()
    }

    fn state(&self) -> &[f64] {
        self.state.state()
    }

    fn time(&self) -> Option<f64> {
        self.state.time()
    }

    fn reset(&mut self) {
        self.state = self.controller.initial_state();
    }

    fn step(&mut self, t: f64, q: &[f64], dq: &[f64]) -> Result<StepOutput, Error> {
        let before = self.state.clone();
        let command = self.controller.step(&mut self.state, t, q, dq)?;
        // A robot's loop would send NaN torques, and a NaN state would make every later
        // command NaN too: the call fails and the state stays as it was.
        let s = &self.state;
        let mut values = command
            .u
            .iter()
            .chain(&command.tau)
            .chain(&s.state)
            .chain(&s.rate);
        if !values.all(|v| v.is_finite()) {
            self.state = before;
            return Err(Error::NotFiniteCommand { t });
        }
        Ok(StepOutput {
            u: [command.u[0], command.u[1]],
            tau: command.tau.as_slice().to_vec(),
            saturated: command.saturated,
        })
    }
}
