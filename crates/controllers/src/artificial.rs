//! The rival: a dynamic controller designed on an artificial nonholonomic constraint on lateral
//! slip (after Caracciolo, De Luca and Iannitti, ICRA 1999), and the kinematic controller acting
//! on the point ahead of the centre of mass that the constraint turns into a unicycle.
//!
//! The controller assumes that the instantaneous centre of rotation stays at the longitudinal
//! offset `x0` in the platform frame: `v_y + x0 ω = 0`, with `v_y = nᵀq̇_m` the lateral velocity
//! of the centre of mass, `n = (−sinθ, cosθ, 0, 0, 0)`. With `ω = (η2 − η1)/c` (η1, η2 the side
//! velocities `r φ̇/2`) the lateral velocity is no longer free, `v_y = −(x0/c)(η2 − η1)`, and
//! the platform keeps two degrees of freedom: `q̇_m = G_a(θ) (η1, η2)` with
//! `G_a = [G1 + (x0/c) n, G2 − (x0/c) n]`. The point `P = (x, y) + x0 (cosθ, sinθ)` then moves
//! like a unicycle (its lateral velocity `v_y + x0 ω` is zero), so Samson's law applies to P. On
//! the 7 reduced velocities `w_a = (η1, η2, q̇_r)`, with `T_a = blockdiag(G_a, I5)`:
//! `M_a = T_aᵀ M T_a`, `C_a = T_aᵀ (C T_a + M Ṫ_a)`, `D_a = T_aᵀ D`, `F_a = T_aᵀ F`, all at the
//! assumed motion `q̇ = T_a w_a`, and the computed-torque law
//! `τ_a = M_a ẇ_r + C_a w_r + D_a + F_a − K_d e` with `e = w_a − w_r`. The side torques follow
//! from `(G_aᵀ B) u_m = τ_a[0..2]`, the joint torques are `τ_a[2..7]`. Where the real platform
//! slips differently from the assumed constraint, the law is built on a wrong model: that is
//! what the comparison with the factitious force measures.
//!
//! The law is defined on the physical motion, so the model's factitious column `G3` enters only
//! where the model's `w = (η, q̇_r)` is read and `w_r` is reported: for the paper's `G3 = n` the
//! model's η1, η2 are the side velocities and η3 is `v_y`; for another admissible `G3` they are
//! converted ([`decompose_g3`]). The torques are the same for every choice.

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

    /// `T_a` and `Ṫ_a` from `G1`, `G2`, their θ-derivatives (columns 0 and 1 of `g`, `dg`) and
    /// the lateral direction `n = (−sinθ, cosθ, 0, 0, 0)`: the constraint is on the physical
    /// lateral velocity `nᵀq̇_m`, not on η3, so the model's own `G3` does not enter.
    fn velocity_maps(
        &self,
        g: &Matrix5x3,
        dg: &Matrix5x3,
        (s, co): (f64, f64),
        c: f64,
        dtheta: f64,
    ) -> (Matrix10x7, Matrix10x7) {
        let k = self.x0 / c;
        let n = Vector5::new(-s, co, 0.0, 0.0, 0.0);
        let dn = Vector5::new(-co, -s, 0.0, 0.0, 0.0);
        let (mut t, mut t_dot) = (Matrix10x7::zeros(), Matrix10x7::zeros());
        for (m, src, lateral, scale) in [(&mut t, g, &n, 1.0), (&mut t_dot, dg, &dn, dtheta)] {
            m.set_column(
                0,
                &(scale * (src.column(0) + k * lateral)).insert_fixed_rows::<5>(5, 0.0),
            );
            m.set_column(
                1,
                &(scale * (src.column(1) - k * lateral)).insert_fixed_rows::<5>(5, 0.0),
            );
        }
        t.fixed_view_mut::<5, 5>(5, 2).fill_with_identity();
        (t, t_dot)
    }
}

/// `G3 = α G1 + β G2 + γ n` for an admissible `G3` (`A G3 = 0`, `γ ≠ 0` by rank `G` = 3): the
/// model's η relates to the side velocities `(r φ̇1/2, r φ̇2/2)` and the lateral velocity `v_y`
/// by `(η1 + α η3, η2 + β η3, γ η3)`. G1, G2 carry the wheel rates `2/r` and G3's share of them
/// gives α, β; γ is read off the larger entry of `n` in the `(x, y)` rows, which makes it
/// exactly 1 (and α = β = 0) for the paper's `G3 = n`.
fn decompose_g3(g3: &Vector5, half_r: f64, (s, co): (f64, f64)) -> [f64; 3] {
    let (alpha, beta) = (half_r * g3[3], half_r * g3[4]);
    let along = alpha + beta;
    let gamma = if co.abs() >= s.abs() {
        (g3[1] - along * s) / co
    } else {
        (g3[0] - along * co) / -s
    };
    [alpha, beta, gamma]
}

impl DynamicController for ArtificialConstraint {
    fn control(&self, input: &ControlInput<'_>) -> Result<ControlOutput, Error> {
        let (robot, q, w) = (input.robot, input.q, input.w);
        let platform = robot.platform();
        let c = platform.params().half_width;
        let heading = platform.heading_terms(q[2]);
        let [alpha, beta, gamma] = decompose_g3(
            &heading.g.column(2).into_owned(),
            0.5 * platform.params().wheel_radius,
            heading.sin_cos,
        );
        // The motion the constraint assumes: the measured side velocities and joint rates.
        let mut w_a = Vector7::zeros();
        w_a[0] = w[0] + alpha * w[2];
        w_a[1] = w[1] + beta * w[2];
        w_a.fixed_rows_mut::<5>(2).copy_from(&w.fixed_rows::<5>(3));
        // A q̇_m = 0 makes θ̇ the difference of the side velocities, whatever v_y is.
        let dtheta = (w_a[1] - w_a[0]) / c;
        let (t, t_dot) =
            self.velocity_maps(&heading.g, &heading.dg_dtheta, heading.sin_cos, c, dtheta);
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
        // The assumed reference motion G_a w_r, in the model's own η.
        let eta3_r = -self.x0 * (w_r[1] - w_r[0]) / c / gamma;
        let mut full_w_r = Vector8::zeros();
        full_w_r[0] = w_r[0] - alpha * eta3_r;
        full_w_r[1] = w_r[1] - beta * eta3_r;
        full_w_r[2] = eta3_r;
        full_w_r.fixed_rows_mut::<5>(3).copy_from(&arm.dq_ref);
        Ok(ControlOutput {
            u: Vector3::new(u_m[0], u_m[1], 0.0),
            tau: Vector5::from(tau.fixed_rows::<5>(2)),
            state_dot: 0.0,
            w_r: full_w_r,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ArmReference, KinematicReference};
    use mobman_dynamics::Robot;

    /// Three states: at rest off the path, turning with lateral slip, fast with the arm moving.
    fn states() -> [(Vector10, Vector8, KinematicReference, ArmReference); 3] {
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
                Vector10::from([0.7, -0.5, 0.0, 0.0, 0.0, 0.0, 0.3, -0.4, 0.2, 0.0]),
                Vector8::zeros(),
                kin([0.45, 0.55], [0.1, 0.12]),
                arm(0.0, 0.0),
            ),
            (
                Vector10::from([3.0, 9.5, 2.1, 40.0, 43.0, 0.4, 0.1, -0.8, 0.5, -0.3]),
                Vector8::from([0.48, 0.52, -0.016, 0.05, -0.02, 0.01, 0.0, 0.03]),
                kin([0.47, 0.53], [-0.02, 0.03]),
                arm(0.04, -0.01),
            ),
            (
                Vector10::from([-2.0, 1.0, -1.3, -5.0, 7.0, -1.0, 0.6, 0.9, -0.7, 1.2]),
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

    fn bits(values: &[f64]) -> Vec<u64> {
        values.iter().map(|v| v.to_bits()).collect()
    }

    #[test]
    fn on_the_paper_columns_the_law_is_unchanged_bit_for_bit() {
        let robot = Robot::default();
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
                state: 0.0,
            };
            let out = ctl.control(&input).unwrap();
            assert_eq!(bits(&out.u.as_slice()[..2]), bits(&u));
            assert_eq!(out.u[2].to_bits(), 0.0f64.to_bits(), "u3 = {}", out.u[2]);
            assert_eq!(bits(out.tau.as_slice()), bits(&tau));
            assert_eq!(bits(out.w_r.as_slice()), bits(&w_r));
        }
    }
}
