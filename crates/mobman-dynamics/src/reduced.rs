//! The reduced model in auxiliary velocities (spec §5).

use rex_model::Matrix3;

use crate::{FullModel, Matrix8, Matrix8x2, Matrix10x8, Robot, Vector8, Vector10};

/// The reduced model at one state `(q, w)`:
/// `M_c* ẇ + C_c* w + D_c* + F_c* = (Gᵀ B u_m, u_r)`, with everything the controller needs.
/// The rate terms `Ṁ_c*` and `C_K` are in [`ReducedRate`].
#[derive(Clone, Debug, PartialEq)]
pub struct Reduced {
    /// `M_c* = Tᵀ M T` with `T = blockdiag(G, I5)`; symmetric positive definite.
    pub m_c: Matrix8,
    /// `C_c* = Tᵀ (C T + M Ṫ)`.
    pub c_c: Matrix8,
    /// `D_c* = (Gᵀ D_m, D_r)`.
    pub d_c: Vector8,
    /// `F_c* = (Gᵀ F_m, 0)` (erratum 4).
    pub f_c: Vector8,
    /// `B_e* = Gᵀ B_e`, the upper-left block of `B_c* = blockdiag(B_e*, I5)`.
    pub b_e_star: Matrix3,
    /// How the two real side torques enter the reduced dynamics: rows 0..3 are `Gᵀ B`.
    pub real_input: Matrix8x2,
    /// The full-model velocity `q̇ = (G η, q̇_r)` at this state.
    pub dq: Vector10,
}

/// The rate of the reduced inertia at one state `(q, w)`, and the paper's correction matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct ReducedRate {
    /// The exact `Ṁ_c* = Ṫᵀ M T + Tᵀ Ṁ T + Tᵀ M Ṫ`, with `Ṁ = C + Cᵀ`.
    pub m_c_dot: Matrix8,
    /// The correction `C_K = ½ (Ṁ_c* − C_c* − C_c*ᵀ)`, symmetric (erratum 3). With `Ṁ = C + Cᵀ`
    /// it vanishes identically, `Ṁ_c* = C_c* + C_c*ᵀ`: what is left is round-off.
    pub c_k: Matrix8,
}

/// Index of θ among the full coordinates `(x, y, θ, φ1, φ2, q1..q5)`.
const THETA: usize = 2;

impl Robot {
    /// Everything of spec §5 but the rate terms at `(q, w)`, from the full model evaluated at
    /// `q̇ = (G η, q̇_r)`.
    ///
    /// The products with `T = blockdiag(G, I5)` skip what the full model's structure makes zero
    /// (the property tests check both the structure and the products against dense ones):
    /// * the wheel angles φ couple to nothing in `M` but themselves: the arm does not see them
    ///   and `M_p` is diagonal;
    /// * of the platform's columns of `C`, only θ's is non-zero: `M` depends on neither x, y
    ///   nor φ, and `M_xk = Σ m_l ∂x_l/∂q_k` is a gradient, so its Christoffel terms cancel;
    ///   the φ rows of `C` vanish too.
    pub fn reduced(&self, q: &Vector10, w: &Vector8) -> Reduced {
        let platform = self.platform();
        let heading = platform.heading_terms(q[THETA]);
        let g = &heading.g;
        let mut dq = Vector10::zeros();
        dq.fixed_rows_mut::<5>(0)
            .copy_from(&(g * w.fixed_rows::<3>(0)));
        dq.fixed_rows_mut::<5>(5).copy_from(&w.fixed_rows::<5>(3));
        let g_dot = heading.dg_dtheta * dq[THETA];
        let FullModel { m, c, d, f } = self.full_terms(q, &dq, heading.sin_cos);

        // Rows of G and Ġ for the pose (x, y, θ) and the wheels.
        let g_t = g.transpose();
        let (g_p_t, g_w_t) = (g_t.fixed_columns::<3>(0), g_t.fixed_columns::<2>(3));
        let g_p = g.fixed_rows::<3>(0);
        let g_theta = g.fixed_rows::<1>(THETA);
        let (g_dot_p, g_dot_w) = (g_dot.fixed_rows::<3>(0), g_dot.fixed_rows::<2>(3));
        let m_pp = m.fixed_view::<3, 3>(0, 0);
        let m_ww = m.fixed_view::<2, 2>(3, 3);
        let m_rp = m.fixed_view::<5, 3>(5, 0);

        // M_c* = Tᵀ M T.
        let mut m_c = Matrix8::zeros();
        let g_t_m_pr = g_p_t * m.fixed_view::<3, 5>(0, 5);
        m_c.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(g_p_t * (m_pp * g_p) + g_w_t * (m_ww * g.fixed_rows::<2>(3))));
        m_c.fixed_view_mut::<3, 5>(0, 3).copy_from(&g_t_m_pr);
        m_c.fixed_view_mut::<5, 3>(3, 0)
            .copy_from(&g_t_m_pr.transpose());
        m_c.fixed_view_mut::<5, 5>(3, 3)
            .copy_from(&m.fixed_view::<5, 5>(5, 5));

        // C_c* = Tᵀ C T + Tᵀ M Ṫ, with Ṫ = blockdiag(Ġ, 0).
        let mut c_c = Matrix8::zeros();
        c_c.fixed_view_mut::<3, 3>(0, 0).copy_from(
            &((g_p_t * c.fixed_view::<3, 1>(0, THETA)) * g_theta
                + g_p_t * (m_pp * g_dot_p)
                + g_w_t * (m_ww * g_dot_w)),
        );
        c_c.fixed_view_mut::<3, 5>(0, 3)
            .copy_from(&(g_p_t * c.fixed_view::<3, 5>(0, 5)));
        c_c.fixed_view_mut::<5, 3>(3, 0)
            .copy_from(&(c.fixed_view::<5, 1>(5, THETA) * g_theta + m_rp * g_dot_p));
        c_c.fixed_view_mut::<5, 5>(3, 3)
            .copy_from(&c.fixed_view::<5, 5>(5, 5));

        let mut d_c = Vector8::zeros();
        d_c.fixed_rows_mut::<3>(0)
            .copy_from(&(g_t * d.fixed_rows::<5>(0)));
        d_c.fixed_rows_mut::<5>(3).copy_from(&d.fixed_rows::<5>(5));
        let mut f_c = Vector8::zeros();
        f_c.fixed_rows_mut::<3>(0)
            .copy_from(&(g_t * f.fixed_rows::<5>(0)));
        // Gᵀ B with B = [e4 e5]: the wheel rows of G.
        let mut real_input = Matrix8x2::zeros();
        real_input.fixed_rows_mut::<3>(0).copy_from(&g_w_t);

        Reduced {
            m_c,
            c_c,
            d_c,
            f_c,
            b_e_star: g_t * heading.b_e,
            real_input,
            dq,
        }
    }

    /// `Ṁ_c*` and `C_K` at `(q, w)`. The closed loop does not need them: `C_K` vanishes
    /// identically, and the controller's law drops it (docs/model.md).
    ///
    /// Formed with dense products of `T`, `Ṫ` and the full model, independently of the
    /// structure [`Self::reduced`] relies on.
    pub fn reduced_rate(&self, q: &Vector10, w: &Vector8) -> ReducedRate {
        let reduced = self.reduced(q, w);
        let theta_dot = reduced.dq[THETA];
        let t = self.velocity_map(q[THETA]);
        let mut t_dot = Matrix10x8::zeros();
        t_dot
            .fixed_view_mut::<5, 3>(0, 0)
            .copy_from(&self.platform().kinematics_dot(q[THETA], theta_dot));
        let full = self.full(q, &reduced.dq);
        let m_t_dot = full.m * t_dot;
        let m_c_dot = t.transpose() * (full.c + full.c.transpose()) * t
            + t.transpose() * m_t_dot
            + m_t_dot.transpose() * t;
        let c_c = &reduced.c_c;
        let c_k = 0.5 * (m_c_dot - c_c - c_c.transpose());
        ReducedRate { m_c_dot, c_k }
    }
}
