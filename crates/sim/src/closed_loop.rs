//! The closed loop of docs/model.md, Closed loop and integration: plant, kinematic, arm and dynamic controllers at one instant.

use mobman_controllers::{Command, Controller, Reference, Unicycle};
use mobman_dynamics::{Reduced, Robot};
use nalgebra::{SMatrix, SVector, Vector2};
use rex_model::Vector3;

/// A state magnitude beyond which a run is taken to have diverged.
const BLOW_UP: f64 = 1e8;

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
#[derive(Clone, Debug, PartialEq)]
pub struct Sample<const N: usize, const W: usize> {
    /// Time \[s\].
    pub t: f64,
    /// Body coordinates `(x, y, θ, q1..qN)`.
    pub q: SVector<f64, W>,
    /// Wheel angles `(φ1, φ2)`.
    pub wheels: [f64; 2],
    /// Reduced velocities `(η, q̇_r)`.
    pub w: SVector<f64, W>,
    /// The dynamic controller's state (with a sampled-data controller, as of its last tick).
    pub controller_state: Vec<f64>,
    /// Desired platform motion.
    pub desired: Unicycle,
    /// Platform errors `(x_e, y_e, θ_e)` in the platform frame.
    pub platform_errors: [f64; 3],
    /// Joint errors `e_q = q_r − q_rd`.
    pub e_q: SVector<f64, N>,
    /// `(u1, u2, u3)`: side torques (as applied, after the limits) and the factitious input.
    pub u: Vector3,
    /// Joint torques, as applied.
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

/// Why the loop cannot be evaluated at a state.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LoopError {
    /// The plant's `M_c*` is not positive definite.
    #[error("the plant's M_c* is not positive definite")]
    NotPositiveDefinite,
    /// The controller failed.
    #[error("controller: {0}")]
    Control(#[source] mobman_controllers::Error),
    /// The state grew beyond any physical meaning.
    #[error("the state grew to {magnitude:.3e}, beyond {BLOW_UP:e}: the closed loop blows up")]
    BlowUp {
        /// The largest absolute entry of the state.
        magnitude: f64,
    },
}

/// The closed loop: the plant and the controller.
pub struct ClosedLoop<'a, const N: usize, const W: usize> {
    plant: &'a Robot<N, W>,
    controller: &'a Controller<N, W>,
    layout: Layout,
    /// The controller computes with the plant's own robot, so the plant's evaluation serves it.
    shared: bool,
}

impl<'a, const N: usize, const W: usize> ClosedLoop<'a, N, W> {
    /// The loop of `plant` and `controller`; with `held_state` the controller holds its own
    /// state (sampled-data control) and the loop's state `z = (q, w)` has no entries for it.
    pub fn new(plant: &'a Robot<N, W>, controller: &'a Controller<N, W>, held_state: bool) -> Self {
        let layout = Layout {
            joints: N,
            controller: if held_state {
                0
            } else {
                controller.state_names().len()
            },
        };
        Self {
            plant,
            controller,
            layout,
            shared: controller.model.is(plant),
        }
    }

    /// Where the parts of the state sit.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// The controller.
    pub fn controller(&self) -> &'a Controller<N, W> {
        self.controller
    }

    /// Evaluates the loop at `(t, z)` on smooth piece `piece` of the references: the state's
    /// rate into `dz`. With `held`, the controller is not evaluated: its last command is
    /// applied (sampled-data control with zero-order hold) and `z` holds no controller state.
    #[inline]
    pub fn evaluate(
        &self,
        t: f64,
        z: &[f64],
        piece: usize,
        held: Option<&Command<N, W>>,
        dz: &mut [f64],
    ) -> Result<(), LoopError> {
        let (q, w) = self.coordinates(z)?;
        let layout = self.layout;
        let (dq, rest) = dz.split_at_mut(layout.w());
        let (dw, state_dot) = rest.split_at_mut(W);
        match held {
            // The plant alone: its bias as a vector, without the controller's terms.
            Some(command) => {
                let plant = self.plant.reduced_plant(&q, &w);
                rates(
                    &plant.inertia.m_c,
                    &plant.inertia.real_input,
                    &plant.bias,
                    command,
                    dw,
                )?;
                body_rates(&plant.dq, &plant.dphi, dq);
            }
            None => {
                let plant = self.plant.reduced(&q, &w);
                let state = &z[layout.controller_start()..];
                let command = self.control(t, piece, &q, &w, &plant, state, state_dot)?.1;
                let bias = plant.c_c * w + plant.d_c + plant.f_c;
                rates(&plant.m_c, &plant.real_input, &bias, &command, dw)?;
                body_rates(&plant.dq, &plant.dphi, dq);
            }
        }
        Ok(())
    }

    /// Turns `dz`, the rate of a held-command state `z` under command `old`, into its rate under
    /// `new`: the plant is affine in its inputs, so only the accelerations change, by
    /// `M_c*⁻¹ (Gᵀ B Δu, Δτ)`, with the reduced inertia alone (no velocity terms). The same as
    /// [`Self::evaluate`] with `Some(new)` up to round-off, for about a fifth of its work.
    pub fn shift_held(
        &self,
        z: &[f64],
        old: &Command<N, W>,
        new: &Command<N, W>,
        dz: &mut [f64],
    ) -> Result<(), LoopError> {
        let (q, _) = self.coordinates(z)?;
        let inertia = self.plant.reduced_inertia(&q);
        let mut force = inertia.real_input * (new.u - old.u).fixed_rows::<2>(0);
        force.fixed_rows_mut::<N>(3).copy_from(&(new.tau - old.tau));
        let change = inertia
            .m_c
            .cholesky()
            .ok_or(LoopError::NotPositiveDefinite)?
            .solve(&force);
        let start = self.layout.w() + W;
        for (rate, delta) in dz[self.layout.w()..start].iter_mut().zip(change.iter()) {
            *rate += delta;
        }
        Ok(())
    }

    /// Every signal of the loop at `(t, z)`. With `held`, the last tick's command and the
    /// controller's state as of that tick; otherwise the controller at this state.
    pub fn sample(
        &self,
        t: f64,
        z: &[f64],
        piece: usize,
        held: Option<(&Command<N, W>, &[f64])>,
    ) -> Result<Sample<N, W>, LoopError> {
        let (q, w) = self.coordinates(z)?;
        let plant = self.plant.reduced(&q, &w);
        let (reference, command, state) = match held {
            Some((command, state)) => {
                let own = self.own_model(&q, &w);
                let model = own.as_ref().unwrap_or(&plant);
                let reference = self.controller.reference(t, piece, &q, &w, model);
                (reference, *command, state.to_vec())
            }
            None => {
                let state = z[self.layout.controller_start()..].to_vec();
                // The state's rate is no signal: on the stack for the usual few entries.
                let (mut stack, mut heap) = ([0.0; 8], Vec::new());
                let rate = match stack.get_mut(..state.len()) {
                    Some(rate) => rate,
                    None => {
                        heap.resize(state.len(), 0.0);
                        &mut heap[..]
                    }
                };
                let (reference, command) = self.control(t, piece, &q, &w, &plant, &state, rate)?;
                (reference, command, state)
            }
        };
        Ok(Sample {
            t,
            q,
            wheels: [z[3], z[4]],
            w,
            controller_state: state,
            desired: reference.desired,
            platform_errors: reference.platform.errors,
            e_q: reference.arm.e_q,
            u: command.u,
            tau: command.tau,
            w_r: command.w_r,
        })
    }

    /// Body coordinates and reduced velocities of `z`, after the blow-up check.
    #[inline(always)]
    fn coordinates(&self, z: &[f64]) -> Result<(SVector<f64, W>, SVector<f64, W>), LoopError> {
        let magnitude = z.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        if !(magnitude <= BLOW_UP) {
            return Err(LoopError::BlowUp { magnitude });
        }
        let q = Robot::<N, W>::body(z);
        let w = SVector::<f64, W>::from_column_slice(&z[self.layout.w()..self.layout.w() + W]);
        Ok((q, w))
    }

    /// The controller's reduced model at `(q, w)`; `None` when it is the plant's own robot,
    /// whose evaluation the loop already has.
    #[inline(always)]
    fn own_model(&self, q: &SVector<f64, W>, w: &SVector<f64, W>) -> Option<Reduced<W>> {
        (!self.shared).then(|| self.controller.model.reduced(q, w))
    }

    /// The controller at the exact state (continuous control): references and command, the
    /// state's rate into `state_dot`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn control(
        &self,
        t: f64,
        piece: usize,
        q: &SVector<f64, W>,
        w: &SVector<f64, W>,
        plant: &Reduced<W>,
        state: &[f64],
        state_dot: &mut [f64],
    ) -> Result<(Reference<N>, Command<N, W>), LoopError> {
        let own = self.own_model(q, w);
        let model = own.as_ref().unwrap_or(plant);
        let reference = self.controller.reference(t, piece, q, w, model);
        let command = self
            .controller
            .command(q, w, model, &reference, state, state_dot)
            .map_err(LoopError::Control)?;
        Ok((reference, command))
    }
}

/// The reduced accelerations `ẇ = M_c*⁻¹ (Gᵀ B u_m + (0, τ) − n)` into `dw`.
/// docs/model.md, Closed loop and integration: the plant feels the real inputs only; the
/// factitious u3 never acts.
#[inline(always)]
fn rates<const N: usize, const W: usize>(
    m_c: &SMatrix<f64, W, W>,
    real_input: &SMatrix<f64, W, 2>,
    bias: &SVector<f64, W>,
    command: &Command<N, W>,
    dw: &mut [f64],
) -> Result<(), LoopError> {
    let mut force = real_input * command.u.fixed_rows::<2>(0);
    force.fixed_rows_mut::<N>(3).copy_from(&command.tau);
    force -= bias;
    let acceleration = m_c
        .cholesky()
        .ok_or(LoopError::NotPositiveDefinite)?
        .solve(&force);
    dw.copy_from_slice(acceleration.as_slice());
    Ok(())
}

/// The coordinates' rates `(ẋ, ẏ, θ̇, φ̇1, φ̇2, q̇1..q̇N)` into `dq`.
#[inline(always)]
fn body_rates<const W: usize>(body: &SVector<f64, W>, dphi: &Vector2<f64>, dq: &mut [f64]) {
    dq[..3].copy_from_slice(&body.as_slice()[..3]);
    dq[3..5].copy_from_slice(dphi.as_slice());
    dq[5..].copy_from_slice(&body.as_slice()[3..]);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loop_errors_say_what_failed() {
        let blow_up = LoopError::BlowUp { magnitude: 2.5e9 };
        assert_eq!(
            blow_up.to_string(),
            "the state grew to 2.500e9, beyond 1e8: the closed loop blows up"
        );
        let control = LoopError::Control(mobman_controllers::Error::SingularInput);
        assert_eq!(
            control.to_string(),
            "controller: B_e* is singular at this state"
        );
        assert!(std::error::Error::source(&control).is_some());
        assert!(std::error::Error::source(&blow_up).is_none());
    }
}
