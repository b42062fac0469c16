//! The rival: a dynamic controller designed on an artificial nonholonomic constraint on lateral
//! slip (after Caracciolo, De Luca and Iannitti, ICRA 1999), and the kinematic controller acting
//! on the point ahead of the centre of mass that the constraint turns into a unicycle.
//!
//! The controller assumes that the instantaneous centre of rotation stays at the longitudinal
//! offset `x0` in the platform frame: `v_y + x0 ω = 0`. With `ω = (η2 − η1)/c` the lateral
//! velocity is no longer free, `η3 = −(x0/c)(η2 − η1)`, and the platform keeps two degrees of
//! freedom: `q̇_m = G_a(θ) (η1, η2)` with `G_a = [G1 + (x0/c) G3, G2 − (x0/c) G3]` (G3 the
//! lateral column). The point `P = (x, y) + x0 (cosθ, sinθ)` then moves like a unicycle (its
//! lateral velocity `v_y + x0 ω` is zero), so Samson's law applies to P. On the 7 reduced
//! velocities `w_a = (η1, η2, q̇_r)`, with `T_a = blockdiag(G_a, I_N)`:
//! `M_a = T_aᵀ M T_a`, `C_a = T_aᵀ (C T_a + M Ṫ_a)`, `D_a = T_aᵀ D`, `F_a = T_aᵀ F`, all at the
//! assumed motion `q̇ = T_a w_a`, and the computed-torque law
//! `τ_a = M_a ẇ_r + C_a w_r + D_a + F_a − K_d e` with `e = w_a − w_r`. The side torques follow
//! from `(G_aᵀ B) u_m = τ_a[0..2]`, the joint torques are its joint entries. Where the real platform
//! slips differently from the assumed constraint, the law is built on a wrong model: that is
//! what the comparison with the factitious force measures.

use nalgebra::SVector;
use rex_model::Vector3;

use crate::{
    ControlInput, ControlOutput, DynamicController, Error, KinematicController, KinematicReference,
    MAX_CONTROLLER_STATE, Samson, Unicycle, finite, positive,
};

/// Samson's law applied to the point `x0` ahead of the centre of mass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointAhead {
    inner: Samson,
    x0: f64,
}

impl PointAhead {
    /// Tracks with `inner` the point at longitudinal offset `x0` (finite, may be 0).
    pub fn new(inner: Samson, x0: f64) -> Result<Self, Error> {
        finite("x0", x0)?;
        Ok(Self { inner, x0 })
    }
}

impl KinematicController for PointAhead {
    fn reference(
        &self,
        desired: &Unicycle,
        pose: &[f64; 3],
        velocity: &[f64; 3],
    ) -> KinematicReference {
        let [x, y, theta] = *pose;
        let [dx, dy, dtheta] = *velocity;
        let (s, c) = theta.sin_cos();
        let point = [x + self.x0 * c, y + self.x0 * s, theta];
        let point_velocity = [dx - self.x0 * s * dtheta, dy + self.x0 * c * dtheta, dtheta];
        self.inner.reference(desired, &point, &point_velocity)
    }
}

/// The computed-torque controller on the artificial constraint `v_y + x0 ω = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArtificialConstraint {
    kd: f64,
    x0: f64,
}

impl ArtificialConstraint {
    /// Gain `kd > 0` (`K_d = kd I`) and the assumed centre-of-rotation offset `x0` (finite).
    pub fn new(kd: f64, x0: f64) -> Result<Self, Error> {
        positive("kd", kd)?;
        finite("x0", x0)?;
        Ok(Self { kd, x0 })
    }

    /// `S w_a`: the reduced velocities `(η1, η2, η3, q̇_r)` of the assumed motion
    /// `w_a = (η1, η2, q̇_r)` held in `w` (its η3 ignored), `η3 = k (η1 − η2)`, `k = x0/c`.
    fn assumed<const W: usize>(&self, k: f64, w: &SVector<f64, W>) -> SVector<f64, W> {
        let mut assumed = *w;
        assumed[2] = k * (w[0] - w[1]);
        assumed
    }
}

impl<const N: usize, const W: usize> DynamicController<N, W> for ArtificialConstraint {
    /// On `T_a = T S` with `S w_a = (η1, η2, k (η1 − η2), q̇_r)`: the terms on `w_a` are
    /// `Sᵀ (·) S` of the reduced model at the assumed motion, and `Sᵀ x = (x1 + k x3,
    /// x2 − k x3, x_r)`. Vectors over `w_a` are held in `W` entries with the η3 slot at zero.
    fn control(&self, input: &ControlInput<'_, N, W>) -> Result<ControlOutput<N, W>, Error> {
        let (robot, q) = (input.robot, input.q);
        let platform = robot.platform();
        let k = self.x0 / platform.params().half_width;
        let model = robot.reduced(q, &self.assumed(k, input.w));
        let project = |x: SVector<f64, W>| {
            let mut p = x;
            p[0] += k * x[2];
            p[1] -= k * x[2];
            p[2] = 0.0;
            p
        };

        let (kin, arm) = (input.platform, input.arm);
        let mut w_r = SVector::<f64, W>::zeros();
        w_r[0] = kin.eta_r[0];
        w_r[1] = kin.eta_r[1];
        w_r.fixed_rows_mut::<N>(3).copy_from(&arm.dq_ref);
        let w_r = self.assumed(k, &w_r);
        let mut dw_r = SVector::<f64, W>::zeros();
        dw_r[0] = kin.eta_r_dot[0];
        dw_r[1] = kin.eta_r_dot[1];
        dw_r.fixed_rows_mut::<N>(3).copy_from(&arm.ddq_ref);
        let dw_r = self.assumed(k, &dw_r);
        let mut e = input.w - w_r;
        e[2] = 0.0;
        let tau = project(model.m_c * dw_r + model.c_c * w_r + model.d_c + model.f_c) - self.kd * e;

        // (G_aᵀ B) u_m = τ_a[0..2], with G_a's wheel rows G_w S.
        let g = platform.kinematics(q[2]);
        let (g1, g2, g3) = (g.column(0), g.column(1), g.column(2));
        let (a1, a2) = (g1 + k * g3, g2 - k * g3);
        let input_map = nalgebra::Matrix2::new(a1[3], a1[4], a2[3], a2[4]);
        let u_m = input_map.try_inverse().ok_or(Error::SingularInput)? * tau.fixed_rows::<2>(0);
        Ok(ControlOutput {
            u: Vector3::new(u_m[0], u_m[1], 0.0),
            tau: tau.fixed_rows::<N>(3).into_owned(),
            w_r,
            state_dot: [0.0; MAX_CONTROLLER_STATE],
        })
    }
}
