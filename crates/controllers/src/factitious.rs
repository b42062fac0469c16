//! The dynamic level: the factitious-force controller (spec §6.3).

use mobman_dynamics::{Reduced, Robot, Vector8, Vector10};
use rex_model::{Vector3, Vector5};

use crate::{ArmReference, Error, KinematicReference, positive};

/// Everything a dynamic controller sees at one instant.
#[derive(Clone, Copy, Debug)]
pub struct ControlInput<'a> {
    /// The controller's own model of the robot.
    pub robot: &'a Robot,
    /// Measured generalized coordinates.
    pub q: &'a Vector10,
    /// The reduced model of `robot` at the measured state.
    pub model: &'a Reduced,
    /// Measured reduced velocities `w = (η, q̇_r)`.
    pub w: &'a Vector8,
    /// The kinematic controller's reference for the platform.
    pub platform: &'a KinematicReference,
    /// The arm's reference.
    pub arm: &'a ArmReference,
    /// The controller's own integrated state (η3r for the factitious force).
    pub state: f64,
}

/// What a dynamic controller commands.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ControlOutput {
    /// `(u1, u2, u3)`: left and right side torques and the factitious input, which must be 0.
    pub u: Vector3,
    /// Joint torques `u_r`.
    pub tau: Vector5,
    /// Rate of the controller's state.
    pub state_dot: f64,
    /// The reference velocity `w_r` the controller tracks.
    pub w_r: Vector8,
}

/// A dynamic controller: reduced model, state and references → torques.
pub trait DynamicController: Send + Sync {
    /// The command at one instant.
    fn control(&self, input: &ControlInput<'_>) -> Result<ControlOutput, Error>;
}

/// `τ = M_c* ẇ_r + C_c* w_r + D_c* + F_c* − (C_K + K_d) e`, `u = (B_c*)⁻¹ τ`, with `η̇3r`
/// chosen so that the factitious input `u3` vanishes. The closed loop is then
/// `M_c* ė + (C_c* + C_K + K_d) e = 0`. `C_K` vanishes identically for the model's `C_c*`
/// ([`mobman_dynamics::ReducedRate`]), so the law leaves it out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FactitiousForce {
    kd: f64,
}

impl FactitiousForce {
    /// `K_d = kd I_8` with `kd > 0`.
    pub fn new(kd: f64) -> Result<Self, Error> {
        Ok(Self {
            kd: positive("kd", kd)?,
        })
    }
}

impl DynamicController for FactitiousForce {
    fn control(&self, input: &ControlInput<'_>) -> Result<ControlOutput, Error> {
        let r = input.model;
        let (kin, arm) = (input.platform, input.arm);
        let mut w_r = Vector8::zeros();
        w_r[0] = kin.eta_r[0];
        w_r[1] = kin.eta_r[1];
        w_r[2] = input.state;
        w_r.fixed_rows_mut::<5>(3).copy_from(&arm.dq_ref);
        let e = input.w - w_r;
        // ẇ_r with η̇3r = 0; η̇3r enters through column 3 of M_c*.
        let mut dw_r = Vector8::zeros();
        dw_r[0] = kin.eta_r_dot[0];
        dw_r[1] = kin.eta_r_dot[1];
        dw_r.fixed_rows_mut::<5>(3).copy_from(&arm.ddq_ref);
        let mut tau = r.m_c * dw_r + r.c_c * w_r + r.d_c + r.f_c - self.kd * e;

        let b_inv = r.b_e_star.try_inverse().ok_or(Error::SingularInput)?;
        // β = row 3 of (B_c*)⁻¹ = (row 3 of B_e*⁻¹, 0): u3 = β·τ = 0 fixes η̇3r.
        let beta = b_inv.row(2);
        let m_c_e3 = r.m_c.fixed_view::<3, 1>(0, 2);
        let a = (beta * m_c_e3)[(0, 0)];
        let scale = beta.norm() * m_c_e3.norm();
        if !(a.abs() > 1e-12 * scale) {
            return Err(Error::NotSolvable { value: a });
        }
        let eta3r_dot = -(beta * tau.fixed_rows::<3>(0))[(0, 0)] / a;
        tau += r.m_c.column(2) * eta3r_dot;

        Ok(ControlOutput {
            u: b_inv * tau.fixed_rows::<3>(0),
            tau: tau.fixed_rows::<5>(3).into_owned(),
            state_dot: eta3r_dot,
            w_r,
        })
    }
}
