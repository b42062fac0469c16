//! The reduced model in auxiliary velocities (spec §5).

use rex_model::{Matrix3, Matrix5x3};

use crate::{FullModel, Matrix8, Matrix8x2, Robot, Vector8, Vector10};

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

/// `Tᵀ X T` for `T = blockdiag(G, I5)`, block by block:
/// `[Gᵀ X_mm G, Gᵀ X_mr; X_rm G, X_rr]`.
#[inline(always)]
fn congruence(x: &crate::Matrix10, g: &Matrix5x3) -> Matrix8 {
    let gt = g.transpose();
    let mut out = Matrix8::zeros();
    let x_mm_g = x.fixed_view::<5, 5>(0, 0) * g;
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&(gt * x_mm_g));
    out.fixed_view_mut::<3, 5>(0, 3)
        .copy_from(&(gt * x.fixed_view::<5, 5>(0, 5)));
    out.fixed_view_mut::<5, 3>(3, 0)
        .copy_from(&(x.fixed_view::<5, 5>(5, 0) * g));
    out.fixed_view_mut::<5, 5>(3, 3)
        .copy_from(&x.fixed_view::<5, 5>(5, 5));
    out
}

/// What [`Robot::reduced`] and [`Robot::reduced_rate`] share.
struct Parts {
    reduced: Reduced,
    full: FullModel,
    g: Matrix5x3,
    /// `Tᵀ M Ṫ`.
    t_m_t_dot: Matrix8,
}

impl Robot {
    /// Everything of spec §5 but the rate terms at `(q, w)`, from the full model evaluated at
    /// `q̇ = (G η, q̇_r)`.
    pub fn reduced(&self, q: &Vector10, w: &Vector8) -> Reduced {
        self.parts(q, w).reduced
    }

    /// `Ṁ_c*` and `C_K` at `(q, w)`. The closed loop does not need them: `C_K` vanishes
    /// identically, and the controller's law drops it (docs/model.md).
    pub fn reduced_rate(&self, q: &Vector10, w: &Vector8) -> ReducedRate {
        let Parts {
            reduced,
            full,
            g,
            t_m_t_dot,
        } = self.parts(q, w);
        let m_c_dot =
            congruence(&(full.c + full.c.transpose()), &g) + t_m_t_dot + t_m_t_dot.transpose();
        let c_c = &reduced.c_c;
        let c_k = 0.5 * (m_c_dot - c_c - c_c.transpose());
        ReducedRate { m_c_dot, c_k }
    }

    #[inline(always)]
    fn parts(&self, q: &Vector10, w: &Vector8) -> Parts {
        let theta = q[2];
        let platform = self.platform();
        let heading = platform.heading_terms(theta);
        let g = heading.g;
        let mut dq = Vector10::zeros();
        dq.fixed_rows_mut::<5>(0)
            .copy_from(&(g * w.fixed_rows::<3>(0)));
        dq.fixed_rows_mut::<5>(5).copy_from(&w.fixed_rows::<5>(3));
        let g_dot = heading.dg_dtheta * dq[2];
        let full = self.full(q, &dq);

        let m_c = congruence(&full.m, &g);
        // Tᵀ M Ṫ with Ṫ = blockdiag(Ġ, 0): only its first three columns are non-zero.
        let m_g_dot = full.m.fixed_columns::<5>(0) * g_dot;
        let g_t = g.transpose();
        let mut t_m_t_dot = Matrix8::zeros();
        t_m_t_dot
            .fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(g_t * m_g_dot.fixed_rows::<5>(0)));
        t_m_t_dot
            .fixed_view_mut::<5, 3>(3, 0)
            .copy_from(&m_g_dot.fixed_rows::<5>(5));
        let c_c = congruence(&full.c, &g) + t_m_t_dot;

        let mut d_c = Vector8::zeros();
        d_c.fixed_rows_mut::<3>(0)
            .copy_from(&(g_t * full.d.fixed_rows::<5>(0)));
        d_c.fixed_rows_mut::<5>(3)
            .copy_from(&full.d.fixed_rows::<5>(5));
        let mut f_c = Vector8::zeros();
        f_c.fixed_rows_mut::<3>(0)
            .copy_from(&(g_t * full.f.fixed_rows::<5>(0)));
        let mut real_input = Matrix8x2::zeros();
        real_input
            .fixed_rows_mut::<3>(0)
            .copy_from(&(g_t * platform.input_matrix()));

        Parts {
            reduced: Reduced {
                m_c,
                c_c,
                d_c,
                f_c,
                b_e_star: g_t * heading.b_e,
                real_input,
                dq,
            },
            full,
            g,
            t_m_t_dot,
        }
    }
}
