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
//! velocities `w_a = (η1, η2, q̇_r)`, with `T_a = blockdiag(G_a, I5)`:
//! `M_a = T_aᵀ M T_a`, `C_a = T_aᵀ (C T_a + M Ṫ_a)`, `D_a = T_aᵀ D`, `F_a = T_aᵀ F`, all at the
//! assumed motion `q̇ = T_a w_a`, and the computed-torque law
//! `τ_a = M_a ẇ_r + C_a w_r + D_a + F_a − K_d e` with `e = w_a − w_r`. The side torques follow
//! from `(G_aᵀ B) u_m = τ_a[0..2]`, the joint torques are `τ_a[2..7]`. Where the real platform
//! slips differently from the assumed constraint, the law is built on a wrong model: that is
//! what the comparison with the factitious force measures.

use mobman_dynamics::{Vector8, Vector10};
use nalgebra::{SMatrix, SVector};
use rex_model::{Matrix5x3, Vector3, Vector5};

use crate::{
    ControlInput, ControlOutput, DynamicController, Error, KinematicController, KinematicReference,
    Samson, Unicycle, finite, positive,
};

type Vector7 = SVector<f64, 7>;
type Matrix7 = SMatrix<f64, 7, 7>;
type Matrix10x7 = SMatrix<f64, 10, 7>;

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
    /// Gain `kd > 0` (`K_d = kd I_7`) and the assumed centre-of-rotation offset `x0` (finite).
    pub fn new(kd: f64, x0: f64) -> Result<Self, Error> {
        positive("kd", kd)?;
        finite("x0", x0)?;
        Ok(Self { kd, x0 })
    }

    /// `T_a` and `Ṫ_a` at heading θ with rate θ̇, from the platform's `G` and `∂G/∂θ`.
    fn velocity_maps(
        &self,
        g: &Matrix5x3,
        dg: &Matrix5x3,
        c: f64,
        dtheta: f64,
    ) -> (Matrix10x7, Matrix10x7) {
        let k = self.x0 / c;
        let (mut t, mut t_dot) = (Matrix10x7::zeros(), Matrix10x7::zeros());
        for (m, src, scale) in [(&mut t, g, 1.0), (&mut t_dot, dg, dtheta)] {
            m.set_column(
                0,
                &(scale * (src.column(0) + k * src.column(2))).insert_fixed_rows::<5>(5, 0.0),
            );
            m.set_column(
                1,
                &(scale * (src.column(1) - k * src.column(2))).insert_fixed_rows::<5>(5, 0.0),
            );
        }
        t.fixed_view_mut::<5, 5>(5, 2).fill_with_identity();
        (t, t_dot)
    }
}

impl DynamicController for ArtificialConstraint {
    fn control(&self, input: &ControlInput<'_>) -> Result<ControlOutput, Error> {
        let (robot, q, w) = (input.robot, input.q, input.w);
        let platform = robot.platform();
        let c = platform.params().half_width;
        let heading = platform.heading_terms(q[2]);
        // The motion the constraint assumes: the measured side velocities and joint rates.
        let mut w_a = Vector7::zeros();
        w_a[0] = w[0];
        w_a[1] = w[1];
        w_a.fixed_rows_mut::<5>(2).copy_from(&w.fixed_rows::<5>(3));
        let dtheta = (w[1] - w[0]) / c;
        let (t, t_dot) = self.velocity_maps(&heading.g, &heading.dg_dtheta, c, dtheta);
        let dq: Vector10 = t * w_a;
        let full = robot.full(q, &dq);
        let tt = t.transpose();
        let m_a: Matrix7 = tt * full.m * t;
        let c_a: Matrix7 = tt * (full.c * t + full.m * t_dot);
        let d_a = tt * full.d;
        let f_a = tt * full.f;

        let (kin, arm) = (input.platform, input.arm);
        let mut w_r = Vector7::zeros();
        w_r[0] = kin.eta_r[0];
        w_r[1] = kin.eta_r[1];
        w_r.fixed_rows_mut::<5>(2).copy_from(&arm.dq_ref);
        let mut dw_r = Vector7::zeros();
        dw_r[0] = kin.eta_r_dot[0];
        dw_r[1] = kin.eta_r_dot[1];
        dw_r.fixed_rows_mut::<5>(2).copy_from(&arm.ddq_ref);
        let e = w_a - w_r;
        let tau = m_a * dw_r + c_a * w_r + d_a + f_a - self.kd * e;

        let input_map = t.fixed_view::<5, 2>(0, 0).transpose() * platform.input_matrix();
        let u_m = input_map.try_inverse().ok_or(Error::SingularInput)? * tau.fixed_rows::<2>(0);
        let lateral_r = -self.x0 * (w_r[1] - w_r[0]) / c;
        let mut full_w_r = Vector8::zeros();
        full_w_r[0] = w_r[0];
        full_w_r[1] = w_r[1];
        full_w_r[2] = lateral_r;
        full_w_r.fixed_rows_mut::<5>(3).copy_from(&arm.dq_ref);
        Ok(ControlOutput {
            u: Vector3::new(u_m[0], u_m[1], 0.0),
            tau: Vector5::from(tau.fixed_rows::<5>(2)),
            state_dot: 0.0,
            w_r: full_w_r,
        })
    }
}
