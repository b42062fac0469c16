//! The rival: a dynamic controller designed on an artificial nonholonomic constraint on lateral
//! slip (after Caracciolo, De Luca and Iannitti, ICRA 1999), and the kinematic controller acting
//! on the point ahead of the centre of mass that the constraint turns into a unicycle.
//!
//! The controller assumes that the instantaneous centre of rotation stays at the longitudinal
//! offset `x0` in the platform frame: `v_y + x0 ω = 0`, with `v_y = nᵀq̇_m` the lateral velocity
//! of the centre of mass, `n = (−sinθ, cosθ, 0, 0, 0)`. With `ω = (v2 − v1)/c` (v1, v2 the side
//! velocities `r φ̇/2`) the lateral velocity is no longer free, `v_y = −(x0/c)(v2 − v1)`, and the
//! platform keeps two degrees of freedom: `q̇_m = G_a(θ) (v1, v2)` with
//! `G_a = [G1 + (x0/c) n, G2 − (x0/c) n]`. The point `P = (x, y) + x0 (cosθ, sinθ)` then moves
//! like a unicycle (its lateral velocity `v_y + x0 ω` is zero), so Samson's law applies to P. On
//! the reduced velocities `w_a = (v1, v2, q̇_r)`, with `T_a = blockdiag(G_a, I_N)`:
//! `M_a = T_aᵀ M T_a`, `C_a = T_aᵀ (C T_a + M Ṫ_a)`, `D_a = T_aᵀ D`, `F_a = T_aᵀ F`, all at the
//! assumed motion `q̇ = T_a w_a`, and the computed-torque law
//! `τ_a = M_a ẇ_r + C_a w_r + D_a + F_a − K_d e` with `e = w_a − w_r`. The side torques follow
//! from `(G_aᵀ B) u_m = τ_a[0..2]`, the joint torques are its joint entries. Where the real
//! platform slips differently from the assumed constraint, the law is built on a wrong model:
//! that is what the comparison with the factitious force measures.
//!
//! The law is defined on the physical motion, so the model's factitious column `G3` enters only
//! where the model's `w = (η, q̇_r)` is read and `w_r` is reported: `G3 = α G1 + β G2 + γ n`
//! ([`decompose_g3`]), and `G_a = G S` with `S` the map from `(v1, v2)` to the model's η. The
//! terms on `w_a` are then those of the reduced model: `M_a = Sᵀ M_c* S`,
//! `C_a = Sᵀ (C_c* S + M_c* Ṡ)`. For the paper's `G3 = n`, `S` is constant.

use nalgebra::{Matrix2, Matrix3x2, SVector, Vector2};
use rex_model::{Heading, Vector3, Vector5};

use crate::{
    ControlInput, ControlOutput, DynamicController, Error, KinematicController, KinematicReference,
    Samson, Unicycle, finite, gain,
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
    /// Gain `kd` in [`crate::GAIN_RANGE`] (`K_d = kd I`) and the assumed centre-of-rotation offset `x0` (finite).
    pub fn new(kd: f64, x0: f64) -> Result<Self, Error> {
        gain("kd", kd)?;
        finite("x0", x0)?;
        Ok(Self { kd, x0 })
    }
}

/// `G3 = α G1 + β G2 + γ n` for an admissible `G3` (`A G3 = 0`, `γ ≠ 0` by rank `G` = 3): the
/// model's η relates to the side velocities `(r φ̇1/2, r φ̇2/2)` and the lateral velocity `v_y`
/// by `(η1 + α η3, η2 + β η3, γ η3)`. G1, G2 carry the wheel rates `2/r` and G3's share of them
/// gives α, β; γ is read off the larger entry of `n` in the `(x, y)` rows, which makes it
/// exactly 1 (and α = β = 0) for the paper's `G3 = n`.
fn decompose_g3(g3: &Vector5, half_r: f64, h: Heading) -> [f64; 3] {
    let (s, co) = (h.sin, h.cos);
    let (alpha, beta) = (half_r * g3[3], half_r * g3[4]);
    let along = alpha + beta;
    let gamma = if co.abs() >= s.abs() {
        (g3[1] - along * s) / co
    } else {
        (g3[0] - along * co) / -s
    };
    [alpha, beta, gamma]
}

/// The θ-derivatives of `(α, β, γ)` from `∂G3/∂θ`; `γ = nᵀ G3` on the `(x, y)` rows.
fn decompose_g3_dtheta(g3: &Vector5, dg3: &Vector5, half_r: f64, h: Heading) -> [f64; 3] {
    let (s, co) = (h.sin, h.cos);
    // ∂γ/∂θ = (∂n/∂θ)ᵀ G3 + nᵀ ∂G3/∂θ with ∂n/∂θ = −(cosθ, sinθ).
    let dgamma = -(co * g3[0] + s * g3[1]) + (-s * dg3[0] + co * dg3[1]);
    [half_r * dg3[3], half_r * dg3[4], dgamma]
}

/// `S` of the map `η = S v` from the side velocities `v = (v1, v2)` of a motion that obeys
/// the constraint to the model's η: `η3 = κ (v1 − v2)`, `η1 = v1 − α η3`, `η2 = v2 − β η3`,
/// `κ = k/γ`.
fn constraint_map(alpha: f64, beta: f64, kappa: f64) -> Matrix3x2<f64> {
    Matrix3x2::new(
        1.0 - alpha * kappa,
        alpha * kappa,
        -beta * kappa,
        1.0 + beta * kappa,
        kappa,
        -kappa,
    )
}

/// `S v ⊕ v_r` as reduced velocities: the η block mapped, the joint block as it is.
fn lift<const W: usize>(
    s: &Matrix3x2<f64>,
    v: &Vector2<f64>,
    joints: &SVector<f64, W>,
) -> SVector<f64, W> {
    let mut w = *joints;
    w.fixed_rows_mut::<3>(0).copy_from(&(s * v));
    w
}

impl<const N: usize, const W: usize> DynamicController<N, W> for ArtificialConstraint {
    /// On `w_a = (v1, v2, q̇_r)` with `T_a = T blockdiag(S, I)`: `M_a = Sᵀ M_c* S`,
    /// `C_a = Sᵀ (C_c* S + M_c* Ṡ)`, `D_a = Sᵀ D_c*`, `F_a = Sᵀ F_c*`, with the reduced model
    /// evaluated at the assumed motion; `Sᵀ` acts on the η block of a reduced vector.
    fn control(
        &self,
        input: &ControlInput<'_, N, W>,
        _state_dot: &mut [f64],
    ) -> Result<ControlOutput<N, W>, Error> {
        let (robot, q, w) = (input.robot, input.q, input.w);
        let platform = robot.platform();
        let (c, half_r) = (
            platform.params().half_width,
            0.5 * platform.params().wheel_radius,
        );
        let terms = platform.heading_terms(q[2]);
        let (g3, dg3) = (
            terms.g.column(2).into_owned(),
            terms.dg_dtheta.column(2).into_owned(),
        );
        let [alpha, beta, gamma] = decompose_g3(&g3, half_r, terms.heading);
        let [d_alpha, d_beta, d_gamma] = decompose_g3_dtheta(&g3, &dg3, half_r, terms.heading);
        let k = self.x0 / c;
        let kappa = k / gamma;
        let s = constraint_map(alpha, beta, kappa);

        // The motion the constraint assumes: the measured side velocities and joint rates.
        let v_a = Vector2::new(w[0] + alpha * w[2], w[1] + beta * w[2]);
        let model = robot.reduced(q, &lift(&s, &v_a, w));
        // Ṡ = ∂S/∂θ θ̇; with A q̇_m = 0, θ̇ is the difference of the side velocities.
        let theta_dot = (v_a[1] - v_a[0]) / c;
        let d_kappa = -k * d_gamma / (gamma * gamma);
        let s_dot = Matrix3x2::new(
            -(d_alpha * kappa + alpha * d_kappa),
            d_alpha * kappa + alpha * d_kappa,
            -(d_beta * kappa + beta * d_kappa),
            d_beta * kappa + beta * d_kappa,
            d_kappa,
            -d_kappa,
        ) * theta_dot;

        let (kin, arm) = (input.platform, input.arm);
        let (v_r, dv_r) = (Vector2::from(kin.eta_r), Vector2::from(kin.eta_r_dot));
        let mut joints_r = SVector::<f64, W>::zeros();
        joints_r.fixed_rows_mut::<N>(3).copy_from(&arm.dq_ref);
        let mut joints_dr = SVector::<f64, W>::zeros();
        joints_dr.fixed_rows_mut::<N>(3).copy_from(&arm.ddq_ref);
        let w_r = lift(&s, &v_r, &joints_r);
        let dw_r = lift(&s, &dv_r, &joints_dr) + lift(&s_dot, &v_r, &SVector::zeros());
        let x = model.m_c * dw_r + model.c_c * w_r + model.d_c + model.f_c;
        // τ_a = Sᵀ x − K_d e on (v1, v2), x − K_d e on the joints.
        let tau_v = s.transpose() * x.fixed_rows::<3>(0) - self.kd * (v_a - v_r);
        let tau_r = x.fixed_rows::<N>(3) - self.kd * (w.fixed_rows::<N>(3) - arm.dq_ref);

        // (G_aᵀ B) u_m = τ_a on (v1, v2), with G_a's wheel rows G_w S.
        let g_w_s = terms.g.fixed_rows::<2>(3) * s;
        let input_map: Matrix2<f64> = g_w_s.transpose();
        let u_m = input_map.try_inverse().ok_or(Error::SingularInput)? * tau_v;
        Ok(ControlOutput {
            u: Vector3::new(u_m[0], u_m[1], 0.0),
            tau: tau_r.into_owned(),
            w_r,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ArmReference, KinematicReference};
    use mobman_dynamics::Robot5R;

    type Vector8 = SVector<f64, 8>;

    /// Generalized coordinates `(x, y, θ, φ1, φ2, q1..q5)` → body coordinates.
    fn body(q: [f64; 10]) -> Vector8 {
        Robot5R::body(&q)
    }

    /// Three states: at rest off the path, turning with lateral slip, fast with the arm moving.
    fn states() -> [(Vector8, Vector8, KinematicReference, ArmReference<5>); 3] {
        let kin = |eta_r: [f64; 2], eta_r_dot: [f64; 2]| KinematicReference {
            eta_r,
            eta_r_dot,
            errors: [0.0; 3],
        };
        let arm = |dq: f64, ddq: f64| ArmReference {
            e_q: Vector5::zeros(),
            dq_ref: Vector5::new(dq, -0.5 * dq, 0.3 * dq, 0.0, dq),
            ddq_ref: Vector5::new(ddq, 0.2 * ddq, -ddq, 0.7 * ddq, 0.0),
        };
        [
            (
                body([0.7, -0.5, 0.0, 0.0, 0.0, 0.0, 0.3, -0.4, 0.2, 0.0]),
                Vector8::zeros(),
                kin([0.45, 0.55], [0.1, 0.12]),
                arm(0.0, 0.0),
            ),
            (
                body([3.0, 9.5, 2.1, 40.0, 43.0, 0.4, 0.1, -0.8, 0.5, -0.3]),
                Vector8::from([0.48, 0.52, -0.016, 0.05, -0.02, 0.01, 0.0, 0.03]),
                kin([0.47, 0.53], [-0.02, 0.03]),
                arm(0.04, -0.01),
            ),
            (
                body([-2.0, 1.0, -1.3, -5.0, 7.0, -1.0, 0.6, 0.9, -0.7, 1.2]),
                Vector8::from([1.1, 0.7, 0.08, -0.4, 0.3, 0.5, -0.2, 0.6]),
                kin([1.0, 0.8], [0.5, -0.3]),
                arm(0.3, 0.4),
            ),
        ]
    }

    /// The law before it read the columns (commit f146e3e) at [`states`]: `(u1, u2)`, τ, `w_r`.
    const RECORDED: [([f64; 2], [f64; 5], [f64; 8]); 3] = [
        (
            [9.300745605902137, 11.450800394097865],
            [
                0.2186202898263343,
                37.692482075778685,
                9.771972537208583,
                2.4347568774287827,
                7.739024546265746e-5,
            ],
            [0.45, 0.55, -0.05167958656330751, 0.0, -0.0, 0.0, 0.0, 0.0],
        ),
        (
            [-13.610758820018928, 20.967382081359403],
            [
                -2.183195195013484,
                37.31104455923281,
                8.631253352003963,
                2.403606634705298,
                2.999621427861953,
            ],
            [
                0.47,
                0.53,
                -0.031007751937984523,
                0.04,
                -0.02,
                0.012,
                0.0,
                0.04,
            ],
        ),
        (
            [20.79091430329034, -11.701974894863321],
            [
                204.68824013885427,
                -111.42390683508249,
                -121.88057436452827,
                61.51025792256872,
                -90.01816970043613,
            ],
            [1.0, 0.8, 0.10335917312661497, 0.3, -0.15, 0.09, 0.0, 0.3],
        ),
    ];

    fn assert_close(ours: &[f64], recorded: &[f64]) {
        for (a, b) in ours.iter().zip(recorded) {
            assert!(
                (a - b).abs() <= 1e-10 * (1.0 + b.abs()),
                "{ours:?} vs {recorded:?}"
            );
        }
    }

    /// The law as computed on `T_aᵀ M T_a` before it was written on the reduced model: the same
    /// numbers up to round-off.
    #[test]
    fn on_the_paper_columns_the_law_is_unchanged() {
        let robot = Robot5R::default();
        let ctl = ArtificialConstraint::new(300.0, 0.2).unwrap();
        for ((q, w, platform, arm), (u, tau, w_r)) in states().into_iter().zip(RECORDED) {
            let model = robot.reduced(&q, &w);
            let input = ControlInput {
                robot: &robot,
                q: &q,
                model: &model,
                w: &w,
                platform: &platform,
                arm: &arm,
                state: &[],
            };
            let out = ctl.control(&input, &mut []).unwrap();
            assert_close(&out.u.as_slice()[..2], &u);
            assert_eq!(out.u[2], 0.0, "u3 = {}", out.u[2]);
            assert_close(out.tau.as_slice(), &tau);
            assert_close(out.w_r.as_slice(), &w_r);
        }
    }
}
