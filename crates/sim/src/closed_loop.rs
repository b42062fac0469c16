//! The closed loop of docs/model.md, Closed loop and integration: plant, kinematic, arm and dynamic controllers at one instant.

use mobman_controllers::{
    ArmReferenceLaw, ControlInput, ControlOutput, DynamicController, JointTrajectory,
    KinematicController, MAX_CONTROLLER_STATE, PlatformTrajectory, Unicycle,
};
use mobman_dynamics::{Reduced, Robot};
use nalgebra::SVector;
use rex_model::Vector3;

/// A state magnitude beyond which a run is taken to have diverged.
const BLOW_UP: f64 = 1e8;

/// The controllers of a closed loop for an arm of `N` joints, `W = N + 3`.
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

/// Where the parts of the closed-loop state `z = (q, w, c)` sit: the generalized coordinates
/// `q = (x, y, θ, φ1, φ2, q1..qN)`, the reduced velocities `w = (η1, η2, η3, q̇1..q̇N)` and the
/// dynamic controller's own state `c`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    /// Number of arm joints `N`.
    pub joints: usize,
    /// Number of controller state entries.
    pub controller: usize,
}

impl Layout {
    /// Where `q` starts.
    pub const Q: usize = 0;

    /// Where `w` starts: after the `5 + N` coordinates.
    pub fn w(&self) -> usize {
        self.joints + 5
    }

    /// Where the controller's state starts: after the `3 + N` velocities.
    pub fn controller_start(&self) -> usize {
        2 * self.joints + 8
    }

    /// The size of `z`.
    pub fn len(&self) -> usize {
        self.controller_start() + self.controller
    }

    /// Never empty: `z` holds at least the platform's eight entries.
    pub fn is_empty(&self) -> bool {
        false
    }
}

/// Every signal of the loop at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample<const N: usize, const W: usize> {
    /// Time \[s\].
    pub t: f64,
    /// Body coordinates `(x, y, θ, q1..qN)`.
    pub q: SVector<f64, W>,
    /// Wheel angles `(φ1, φ2)`.
    pub wheels: [f64; 2],
    /// Reduced velocities `(η, q̇_r)`.
    pub w: SVector<f64, W>,
    /// The dynamic controller's state; entries past its declared size are zero.
    pub controller_state: [f64; MAX_CONTROLLER_STATE],
    /// Desired platform motion.
    pub desired: Unicycle,
    /// Platform errors `(x_e, y_e, θ_e)` in the platform frame.
    pub platform_errors: [f64; 3],
    /// Joint errors `e_q = q_r − q_rd`.
    pub e_q: SVector<f64, N>,
    /// `(u1, u2, u3)`: side torques and the factitious input.
    pub u: Vector3,
    /// Joint torques.
    pub tau: SVector<f64, N>,
    /// The reference velocity `w_r` the dynamic controller tracks.
    pub w_r: SVector<f64, W>,
}

impl<const N: usize, const W: usize> Sample<N, W> {
    /// The velocity error `e = w − w_r` the dynamic controller drives to zero.
    pub fn e(&self) -> SVector<f64, W> {
        self.w - self.w_r
    }
}

/// What a blow-up of the closed loop usually means, for the messages of [`LoopError::BlowUp`]
/// and of a state that became NaN.
pub(crate) const BLOW_UP_ADVICE: &str = "(unstable gains or initial state; with `solver.method = \
     \"rk4\"`, a `solver.step` above its stability limit, about 1e-4 s for the paper's gains)";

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
            LoopError::BlowUp { magnitude } => write!(
                f,
                "the state grew to {magnitude:e}, beyond {BLOW_UP:e}: the closed loop blows up \
                 {BLOW_UP_ADVICE}"
            ),
        }
    }
}

impl std::error::Error for LoopError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            LoopError::Control(e) => Some(e),
            _ => None,
        }
    }
}

/// The closed loop: the plant, the controller's model of it, references and controllers.
pub struct ClosedLoop<'a, const N: usize, const W: usize> {
    /// The simulated robot.
    pub plant: &'a Robot<N, W>,
    /// The controller's model of the robot; `None` when it is the plant itself.
    pub model: Option<&'a Robot<N, W>>,
    /// Desired motions.
    pub references: &'a References<N>,
    /// Controllers.
    pub controllers: &'a Controllers<N, W>,
}

impl<const N: usize, const W: usize> ClosedLoop<'_, N, W> {
    /// Where the parts of the state sit.
    pub fn layout(&self) -> Layout {
        Layout {
            joints: N,
            controller: self.controllers.dynamic.state_names().len(),
        }
    }

    /// Evaluates the loop at `(t, z)` on smooth piece `piece` of the references: every signal,
    /// and the state's rate into `dz`. With `held`, the controller is not evaluated: its last
    /// command is applied (sampled-data control with zero-order hold).
    #[inline]
    pub fn evaluate(
        &self,
        t: f64,
        z: &[f64],
        piece: usize,
        held: Option<&ControlOutput<N, W>>,
        dz: &mut [f64],
    ) -> Result<Sample<N, W>, LoopError> {
        let (sample, plant, out) = self.signals(t, z, piece, held)?;
        // docs/model.md, Closed loop and integration: the plant feels the real inputs only; the factitious u3 never acts.
        let mut force = plant.real_input * sample.u.fixed_rows::<2>(0);
        force.fixed_rows_mut::<N>(3).copy_from(&sample.tau);
        force -= plant.c_c * sample.w + plant.d_c + plant.f_c;
        let dw = plant
            .m_c
            .cholesky()
            .ok_or(LoopError::NotPositiveDefinite)?
            .solve(&force);

        let layout = self.layout();
        let (dq, rest) = dz.split_at_mut(layout.w());
        dq[..3].copy_from_slice(&plant.dq.as_slice()[..3]);
        dq[3..5].copy_from_slice(plant.dphi.as_slice());
        dq[5..].copy_from_slice(&plant.dq.as_slice()[3..]);
        rest[..W].copy_from_slice(dw.as_slice());
        rest[W..].copy_from_slice(&out.state_dot[..layout.controller]);
        Ok(sample)
    }

    /// Every signal of the loop at `(t, z)`, without the plant's acceleration.
    pub fn sample(
        &self,
        t: f64,
        z: &[f64],
        piece: usize,
        held: Option<&ControlOutput<N, W>>,
    ) -> Result<Sample<N, W>, LoopError> {
        Ok(self.signals(t, z, piece, held)?.0)
    }

    /// The controller's command at a (measured) state.
    pub fn command(
        &self,
        t: f64,
        z: &[f64],
        piece: usize,
    ) -> Result<ControlOutput<N, W>, LoopError> {
        Ok(self.signals(t, z, piece, None)?.2)
    }

    /// The signals, the plant's reduced model and the controller's output (or `held`).
    #[inline(always)]
    fn signals(
        &self,
        t: f64,
        z: &[f64],
        piece: usize,
        held: Option<&ControlOutput<N, W>>,
    ) -> Result<(Sample<N, W>, Reduced<W>, ControlOutput<N, W>), LoopError> {
        let magnitude = z.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        if !(magnitude <= BLOW_UP) {
            return Err(LoopError::BlowUp { magnitude });
        }
        let layout = self.layout();
        let q = Robot::<N, W>::body(z);
        let w = SVector::<f64, W>::from_column_slice(&z[layout.w()..layout.controller_start()]);
        let state = &z[layout.controller_start()..];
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
        let q_r = q.fixed_rows::<N>(3).into_owned();
        let dq_r = w.fixed_rows::<N>(3).into_owned();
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
                    state,
                };
                self.controllers
                    .dynamic
                    .control(&input)
                    .map_err(LoopError::Control)?
            }
        };

        let mut controller_state = [0.0; MAX_CONTROLLER_STATE];
        controller_state[..state.len()].copy_from_slice(state);
        let sample = Sample {
            t,
            q,
            wheels: [z[3], z[4]],
            w,
            controller_state,
            desired,
            platform_errors: platform.errors,
            e_q: arm.e_q,
            u: out.u,
            tau: out.tau,
            w_r: out.w_r,
        };
        Ok((sample, plant, out))
    }
}
