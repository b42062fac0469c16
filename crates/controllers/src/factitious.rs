//! The dynamic level behind a trait, and the factitious-force controller (docs/model.md, Controllers: Factitious force).

use mobman_dynamics::{Reduced, Robot};
use nalgebra::{SMatrix, SVector};
use rex_model::Vector3;

use crate::{ArmReference, Error, KinematicReference, check, each, gain};

/// Everything a dynamic controller sees at one instant, for an arm of `N` joints and
/// `W = N + 3` reduced velocities.
#[derive(Clone, Copy, Debug)]
pub struct ControlInput<'a, const N: usize, const W: usize> {
    /// The controller's own model of the robot.
    pub robot: &'a Robot<N, W>,
    /// Measured body coordinates `(x, y, θ, q1..qN)`.
    pub q: &'a SVector<f64, W>,
    /// The reduced model of `robot` at the measured state.
    pub model: &'a Reduced<W>,
    /// Measured reduced velocities `w = (η, q̇_r)`.
    pub w: &'a SVector<f64, W>,
    /// The kinematic controller's reference for the platform.
    pub platform: &'a KinematicReference,
    /// The arm's reference.
    pub arm: &'a ArmReference<N>,
    /// The controller's own integrated state, as many entries as it declares.
    pub state: &'a [f64],
}

/// What a dynamic controller commands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlOutput<const N: usize, const W: usize> {
    /// `(u1, u2, u3)`: left and right side torques and the factitious input, which must be 0.
    pub u: Vector3,
    /// Joint torques `u_r`.
    pub tau: SVector<f64, N>,
    /// The reference velocity `w_r` the controller tracks.
    pub w_r: SVector<f64, W>,
}

/// A dynamic controller: reduced model, its own state and the references → torques.
///
/// Only [`control`](Self::control) is required. A controller with a state of its own (an
/// integrated reference, parameter estimates) names its entries in
/// [`state_names`](Self::state_names), which also fixes their number, starts them in
/// [`initial_state`](Self::initial_state) and writes their rate into `state_dot` (as many
/// entries as it names); the simulator integrates them with the plant, or a sampled-data
/// [`crate::Controller`] holds them between its ticks.
pub trait DynamicController<const N: usize, const W: usize>: Send + Sync {
    /// The command at one instant, and the rate of the controller's state into `state_dot`.
    fn control(
        &self,
        input: &ControlInput<'_, N, W>,
        state_dot: &mut [f64],
    ) -> Result<ControlOutput<N, W>, Error>;

    /// The names of the controller's state entries, any number of them; they are also the
    /// names of their output columns. Default: no state.
    fn state_names(&self) -> &[&'static str] {
        &[]
    }

    /// The state at the start of a run. Default: zeros.
    fn initial_state(&self, state: &mut [f64]) {
        state.fill(0.0);
    }

    /// Brings a state that a sampled-data controller advanced by a held rate back into the
    /// set the law keeps it in (a projection's bounds); a held rate can carry it past them
    /// within one tick, where a continuous one cannot. Default: nothing to do.
    fn project_state(&self, state: &mut [f64]) {
        let _ = state;
    }
}

/// The velocity-error gain `K_d` of the factitious-force law (docs/model.md, Controllers:
/// Factitious force).
#[derive(Clone, Debug, PartialEq)]
pub enum Damping {
    /// `K_d = kd I`.
    Scalar(f64),
    /// `K_d = diag(kd)`, one entry per reduced velocity (3 + the arm's joints).
    Diagonal(Vec<f64>),
    /// `K_d = κ M_c*(q)` with `κ` [1/s]: every coordinate's error decays at the rate κ, so a
    /// sampled-data loop of period `T` is stable for `κ T < 2` whatever the inertias.
    Inertia(f64),
}

impl Damping {
    /// Checks the gains: each within [`crate::GAIN_RANGE`].
    fn checked(self) -> Result<Self, Error> {
        match &self {
            Damping::Scalar(kd) => gain("kd", *kd).map(|_| self),
            Damping::Diagonal(kd) => {
                let allowed = "a number or a non-empty array of numbers";
                check("kd", f64::NAN, !kd.is_empty(), allowed)?;
                each("kd", kd, gain)?;
                Ok(self)
            }
            Damping::Inertia(kappa) => gain("kd_inertia", *kappa).map(|_| self),
        }
    }

    /// `K_d e` with the controller's `M_c*`.
    fn times<const W: usize>(
        &self,
        m_c: &SMatrix<f64, W, W>,
        e: &SVector<f64, W>,
    ) -> Result<SVector<f64, W>, Error> {
        match self {
            Damping::Scalar(kd) => Ok(*kd * e),
            Damping::Diagonal(kd) if kd.len() == W => {
                Ok(SVector::<f64, W>::from_fn(|i, _| kd[i] * e[i]))
            }
            Damping::Diagonal(kd) => Err(Error::GainLength {
                got: kd.len(),
                expected: W,
            }),
            Damping::Inertia(kappa) => Ok(*kappa * (m_c * e)),
        }
    }
}

/// `τ = M_c* ẇ_r + C_c* w_r + D_c* + F_c* − (C_K + K_d) e`, `u = (B_c*)⁻¹ τ`, with `η̇3r`
/// chosen so that the factitious input `u3` vanishes. The closed loop is then
/// `M_c* ė + (C_c* + C_K + K_d) e = 0`. `C_K` vanishes identically for the model's `C_c*`
/// ([`mobman_dynamics::ReducedRate`]), so the law leaves it out. Its state is η3r.
#[derive(Clone, Debug, PartialEq)]
pub struct FactitiousForce {
    damping: Damping,
}

impl FactitiousForce {
    /// `K_d = kd I` with `kd > 0`.
    pub fn new(kd: f64) -> Result<Self, Error> {
        Self::with_damping(Damping::Scalar(kd))
    }

    /// The law with any [`Damping`] (each gain finite and > 0).
    pub fn with_damping(damping: Damping) -> Result<Self, Error> {
        Ok(Self {
            damping: damping.checked()?,
        })
    }

    /// The gain `K_d`.
    pub fn damping(&self) -> &Damping {
        &self.damping
    }

    /// The law with the terrain's resistance `f_c` in place of the model's `F_c*` (an adaptive
    /// controller hands its estimate): torques, `u` and `η̇3r`, given `η3r`.
    pub fn law<const N: usize, const W: usize>(
        &self,
        input: &ControlInput<'_, N, W>,
        eta3r: f64,
        f_c: &SVector<f64, W>,
    ) -> Result<(ControlOutput<N, W>, f64), Error> {
        let r = input.model;
        let (kin, arm) = (input.platform, input.arm);
        let mut w_r = SVector::<f64, W>::zeros();
        w_r[0] = kin.eta_r[0];
        w_r[1] = kin.eta_r[1];
        w_r[2] = eta3r;
        w_r.fixed_rows_mut::<N>(3).copy_from(&arm.dq_ref);
        let e = input.w - w_r;
        // ẇ_r with η̇3r = 0; η̇3r enters through column 3 of M_c*.
        let mut dw_r = SVector::<f64, W>::zeros();
        dw_r[0] = kin.eta_r_dot[0];
        dw_r[1] = kin.eta_r_dot[1];
        dw_r.fixed_rows_mut::<N>(3).copy_from(&arm.ddq_ref);
        let damping = self.damping.times(&r.m_c, &e)?;
        let mut tau = r.m_c * dw_r + r.c_c * w_r + r.d_c + f_c - damping;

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

        let out = ControlOutput {
            u: b_inv * tau.fixed_rows::<3>(0),
            tau: tau.fixed_rows::<N>(3).into_owned(),
            w_r,
        };
        Ok((out, eta3r_dot))
    }
}

impl<const N: usize, const W: usize> DynamicController<N, W> for FactitiousForce {
    fn control(
        &self,
        input: &ControlInput<'_, N, W>,
        state_dot: &mut [f64],
    ) -> Result<ControlOutput<N, W>, Error> {
        let (out, eta3r_dot) = self.law(input, input.state[0], &input.model.f_c)?;
        state_dot[0] = eta3r_dot;
        Ok(out)
    }

    fn state_names(&self) -> &[&'static str] {
        &["eta3r"]
    }
}
