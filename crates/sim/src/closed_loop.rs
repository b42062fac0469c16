//! The closed loop of spec §7: plant, kinematic, arm and dynamic controllers at one instant.

use mobman_controllers::{
    ControlInput, ControlOutput, DynamicController, JointTrajectory, KinematicController,
    PlatformTrajectory, SlotineLi, Unicycle,
};
use mobman_dynamics::{Reduced, Robot, Vector8, Vector10};
use nalgebra::SVector;
use rex_model::{Vector3, Vector5};

use crate::spd::solve_spd;
use mobman_ode::OdeSystem;

/// The closed-loop state `z = (q (10), w (8), η3r)`.
pub type State = SVector<f64, 19>;

/// A state magnitude beyond which a run is taken to have diverged.
const BLOW_UP: f64 = 1e8;

/// The controllers of a closed loop.
pub struct Controllers {
    /// Platform level.
    pub kinematic: Box<dyn KinematicController>,
    /// Arm reference.
    pub arm: SlotineLi,
    /// Dynamic level.
    pub dynamic: Box<dyn DynamicController>,
}

/// Desired motions of the platform and the joints.
pub struct References {
    /// Desired platform motion.
    pub platform: Box<dyn PlatformTrajectory>,
    /// Desired joint motion.
    pub joints: Box<dyn JointTrajectory>,
}

/// Every signal of the loop at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    /// Time [s].
    pub t: f64,
    /// Generalized coordinates.
    pub q: Vector10,
    /// Reduced velocities `(η, q̇_r)`.
    pub w: Vector8,
    /// The controller's reference lateral velocity η3r.
    pub eta3r: f64,
    /// Desired platform motion.
    pub desired: Unicycle,
    /// Platform errors `(x_e, y_e, θ_e)` in the platform frame.
    pub platform_errors: [f64; 3],
    /// Joint errors `e_q = q_r − q_rd`.
    pub e_q: Vector5,
    /// `(u1, u2, u3)`: side torques and the factitious input.
    pub u: Vector3,
    /// Joint torques.
    pub tau: Vector5,
    /// Velocity error `e = w − w_r` the dynamic controller drives to zero.
    pub e: Vector8,
}

/// Why the loop cannot be evaluated at a state.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum LoopError {
    /// The plant's `M_c*` is not positive definite.
    NotPositiveDefinite,
    /// The controller failed.
    Control(mobman_controllers::Error),
    /// The state grew beyond any physical meaning.
    BlowUp {
        /// The largest absolute entry of the state.
        magnitude: f64,
    },
}

impl std::fmt::Display for LoopError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LoopError::NotPositiveDefinite => {
                write!(f, "the plant's M_c* is not positive definite")
            }
            LoopError::Control(e) => write!(f, "controller: {e}"),
            LoopError::BlowUp { magnitude } => {
                write!(f, "the state grew to {magnitude:e}, beyond {BLOW_UP:e}")
            }
        }
    }
}

impl std::error::Error for LoopError {}

/// The closed loop: the plant, the controller's model of it, references and controllers.
pub struct ClosedLoop<'a> {
    /// The simulated robot.
    pub plant: &'a Robot,
    /// The controller's model of the robot; `None` when it is the plant itself.
    pub model: Option<&'a Robot>,
    /// Desired motions.
    pub references: &'a References,
    /// Controllers.
    pub controllers: &'a Controllers,
}

impl ClosedLoop<'_> {
    /// Evaluates the loop at `(t, z)` on smooth piece `piece` of the references: every signal,
    /// and the state's rate `ż`. With `held`, the controller is not evaluated: its last command
    /// is applied (sampled-data control with zero-order hold).
    #[inline]
    pub fn evaluate(
        &self,
        t: f64,
        z: &State,
        piece: usize,
        held: Option<&ControlOutput>,
    ) -> Result<(Sample, State), LoopError> {
        let (sample, plant, out) = self.signals(t, z, piece, held)?;
        // spec §7: the plant feels the real inputs only; the factitious u3 never acts.
        let mut force = plant.real_input * sample.u.fixed_rows::<2>(0);
        force.fixed_rows_mut::<5>(3).copy_from(&sample.tau);
        force -= plant.c_c * sample.w + plant.d_c + plant.f_c;
        let dw = solve_spd(&plant.m_c, &force).ok_or(LoopError::NotPositiveDefinite)?;

        let mut dz = State::zeros();
        dz.fixed_rows_mut::<10>(0).copy_from(&plant.dq);
        dz.fixed_rows_mut::<8>(10).copy_from(&dw);
        dz[18] = out.state_dot;
        Ok((sample, dz))
    }

    /// Every signal of the loop at `(t, z)`, without the plant's acceleration.
    pub fn sample(
        &self,
        t: f64,
        z: &State,
        piece: usize,
        held: Option<&ControlOutput>,
    ) -> Result<Sample, LoopError> {
        Ok(self.signals(t, z, piece, held)?.0)
    }

    /// The controller's command at a (measured) state.
    pub fn command(&self, t: f64, z: &State, piece: usize) -> Result<ControlOutput, LoopError> {
        Ok(self.signals(t, z, piece, None)?.2)
    }

    /// The signals, the plant's reduced model and the controller's output (or `held`). Inlined
    /// into its three callers, so that what a caller does not use is not copied out.
    #[inline(always)]
    fn signals(
        &self,
        t: f64,
        z: &State,
        piece: usize,
        held: Option<&ControlOutput>,
    ) -> Result<(Sample, Reduced, ControlOutput), LoopError> {
        let magnitude = z.amax();
        if magnitude > BLOW_UP {
            return Err(LoopError::BlowUp { magnitude });
        }
        let q: Vector10 = z.fixed_rows::<10>(0).into_owned();
        let w: Vector8 = z.fixed_rows::<8>(10).into_owned();
        let eta3r = z[18];
        let plant = self.plant.reduced(&q, &w);
        // The controller sees the state through its own model of the robot.
        let own_model;
        let (robot, model) = match self.model {
            Some(robot) => {
                own_model = robot.reduced(&q, &w);
                (robot, &own_model)
            }
            None => (self.plant, &plant),
        };

        let desired = self.references.platform.desired(t, piece);
        let pose = [q[0], q[1], q[2]];
        let velocity = [model.dq[0], model.dq[1], model.dq[2]];
        let platform = self
            .controllers
            .kinematic
            .reference(&desired, &pose, &velocity);
        let q_r: Vector5 = q.fixed_rows::<5>(5).into_owned();
        let dq_r: Vector5 = w.fixed_rows::<5>(3).into_owned();
        let arm = self
            .controllers
            .arm
            .reference(&self.references.joints.desired(t), &q_r, &dq_r);
        let out = match held {
            Some(out) => *out,
            None => {
                let input = ControlInput {
                    robot,
                    q: &q,
                    model,
                    w: &w,
                    platform: &platform,
                    arm: &arm,
                    state: eta3r,
                };
                self.controllers
                    .dynamic
                    .control(&input)
                    .map_err(LoopError::Control)?
            }
        };

        let sample = Sample {
            t,
            q,
            w,
            eta3r,
            desired,
            platform_errors: platform.errors,
            e_q: arm.e_q,
            u: out.u,
            tau: out.tau,
            e: w - out.w_r,
        };
        Ok((sample, plant, out))
    }
}

/// The loop on one smooth piece, as an ODE; remembers the last finite state it saw so that a
/// failure can be reported with it. The driver moves it to the next piece (`piece`) and the next
/// held command (`held`) between steps.
pub(crate) struct PieceSystem<'a, 'b> {
    pub(crate) closed_loop: &'b ClosedLoop<'a>,
    pub(crate) piece: usize,
    pub(crate) held: Option<ControlOutput>,
    pub(crate) last_finite: (f64, State),
}

impl OdeSystem for PieceSystem<'_, '_> {
    type Error = LoopError;

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), LoopError> {
        // Temporary: the loop still works on the fixed-size `State`, the integrator on slices,
        // so the state is copied in and its rate out (19 numbers each way).
        let z = State::from_column_slice(y);
        if z.iter().all(|v| v.is_finite()) {
            self.last_finite = (t, z);
        }
        let dz = self
            .closed_loop
            .evaluate(t, &z, self.piece, self.held.as_ref())?
            .1;
        dy.copy_from_slice(dz.as_slice());
        Ok(())
    }
}
