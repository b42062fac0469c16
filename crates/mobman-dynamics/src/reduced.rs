//! The reduced model in auxiliary velocities (docs/model.md, Full and reduced model).

use nalgebra::{DMatrix, SMatrix, SVector, Vector2};
use rex_model::{Heading, HeadingTerms, Matrix3, Matrix5, Matrix5x3};

use crate::{ArmTerms, Robot};

/// The reduced model at one state `(q, w)`:
/// `M_c* ẇ + C_c* w + D_c* + F_c* = (Gᵀ B u_m, u_r)`, with everything the controller needs.
/// The rate terms `Ṁ_c*` and `C_K` are in [`ReducedRate`].
#[derive(Clone, Debug, PartialEq)]
pub struct Reduced<const W: usize> {
    /// `M_c* = Tᵀ M T` with `T = blockdiag(G, I_N)`; symmetric positive definite.
    pub m_c: SMatrix<f64, W, W>,
    /// `C_c* = Tᵀ (C T + M Ṫ)`.
    pub c_c: SMatrix<f64, W, W>,
    /// `D_c* = (Gᵀ D_m, D_r)`.
    pub d_c: SVector<f64, W>,
    /// `F_c* = (Gᵀ F_m, 0)` (erratum 4).
    pub f_c: SVector<f64, W>,
    /// `B_e* = Gᵀ B_e`, the upper-left block of `B_c* = blockdiag(B_e*, I_N)`.
    pub b_e_star: Matrix3,
    /// How the two real side torques enter the reduced dynamics: rows 0..3 are `Gᵀ B`.
    pub real_input: SMatrix<f64, W, 2>,
    /// The body velocity `(ẋ, ẏ, θ̇, q̇1..q̇N) = (G_p η, q̇_r)` at this state.
    pub dq: SVector<f64, W>,
    /// The wheel rates `(φ̇1, φ̇2) = G_w η`.
    pub dphi: Vector2<f64>,
    /// The heading θ = `q[2]` with its sine and cosine, which a kinematic law needs too.
    pub heading: Heading,
}

/// What the plant's forward dynamics needs of the reduced model at `(q, w)`:
/// `M_c* ẇ = Gᵀ B u_m + (0, u_r) − n`, with the bias `n = C_c* w + D_c* + F_c*` formed as a
/// vector (no `C_c*` matrix), and the rates.
#[derive(Clone, Debug, PartialEq)]
pub struct ReducedPlant<const W: usize> {
    /// `M_c*` and `Gᵀ B`.
    pub inertia: ReducedInertia<W>,
    /// `n = C_c* w + D_c* + F_c*`.
    pub bias: SVector<f64, W>,
    /// The body velocity, as [`Reduced::dq`].
    pub dq: SVector<f64, W>,
    /// The wheel rates, as [`Reduced::dphi`].
    pub dphi: Vector2<f64>,
}

/// What a jump of the real inputs meets at body coordinates `q`: `M_c*` and `Gᵀ B`, the
/// inertia and input map of [`Reduced`] without its velocity terms.
#[derive(Clone, Debug, PartialEq)]
pub struct ReducedInertia<const W: usize> {
    /// `M_c* = Tᵀ M T`, as [`Reduced::m_c`].
    pub m_c: SMatrix<f64, W, W>,
    /// `Gᵀ B`, as [`Reduced::real_input`].
    pub real_input: SMatrix<f64, W, 2>,
}

/// The rate of the reduced inertia at one state `(q, w)`, and the paper's correction matrix;
/// sized at run time, for checks.
#[derive(Clone, Debug, PartialEq)]
pub struct ReducedRate {
    /// The exact `Ṁ_c* = Ṫᵀ M T + Tᵀ Ṁ T + Tᵀ M Ṫ`, with `Ṁ = C + Cᵀ`.
    pub m_c_dot: DMatrix<f64>,
    /// The correction `C_K = ½ (Ṁ_c* − C_c* − C_c*ᵀ)`, symmetric (erratum 3). With `Ṁ = C + Cᵀ`
    /// it vanishes identically, `Ṁ_c* = C_c* + C_c*ᵀ`: what is left is round-off.
    pub c_k: DMatrix<f64>,
}

/// What `Robot::body_terms` gives: the heading's terms, the body rates `T w`, the wheel rates,
/// the arm's terms with the pose inertia added to `M`, and the platform's mass matrix.
struct Body<const W: usize>(
    HeadingTerms,
    SVector<f64, W>,
    Vector2<f64>,
    ArmTerms<W>,
    Matrix5,
);

/// Adds the platform's pose inertia (its x, y, θ block) to `M` over the body coordinates.
fn add_pose_inertia<const W: usize>(m: &mut SMatrix<f64, W, W>, m_p: &Matrix5) {
    let mut m_pose = m.fixed_view_mut::<3, 3>(0, 0);
    m_pose += m_p.fixed_view::<3, 3>(0, 0);
}

impl<const W: usize> ReducedInertia<W> {
    /// `M_c* = Tᵀ M T` by blocks, from `M` over the body coordinates with the platform's pose
    /// block added (`m`), the kinematics `G` and the platform's mass matrix (its wheel block);
    /// and `Gᵀ B` with `B = [e4 e5]`, the wheel rows of `G` transposed. Inlined, as
    /// [`Robot::body_terms`], so that the 8×8 terms are built in place rather than copied.
    #[inline(always)]
    fn new<const N: usize>(m: &SMatrix<f64, W, W>, g: &Matrix5x3, m_p: &Matrix5) -> Self {
        let (g_p, g_w) = (g.fixed_rows::<3>(0), g.fixed_rows::<2>(3));
        let m_w = m_p.fixed_view::<2, 2>(3, 3);
        let g_p_t = g_p.transpose();
        let mut m_c = *m;
        let g_t_m_pj = g_p_t * m.fixed_view::<3, N>(0, 3);
        m_c.fixed_view_mut::<3, 3>(0, 0).copy_from(
            &(g_p_t * (m.fixed_view::<3, 3>(0, 0) * g_p) + g_w.transpose() * (m_w * g_w)),
        );
        m_c.fixed_view_mut::<3, N>(0, 3).copy_from(&g_t_m_pj);
        m_c.fixed_view_mut::<N, 3>(3, 0)
            .copy_from(&g_t_m_pj.transpose());
        let mut real_input = SMatrix::<f64, W, 2>::zeros();
        real_input
            .fixed_rows_mut::<3>(0)
            .copy_from(&g_w.transpose());
        Self { m_c, real_input }
    }
}

impl<const N: usize, const W: usize> Robot<N, W> {
    /// Everything of docs/model.md, Full and reduced model but the rate terms, at body coordinates `q = (x, y, θ, q1..qN)`
    /// and reduced velocities `w`.
    ///
    /// `T = blockdiag(G, I_N)` is applied by blocks: the body coordinates take the pose rows
    /// `G_p` of `G` (x, y, θ), the wheels its rows `G_w`. The wheels couple to nothing but
    /// themselves (`M_p` is diagonal, the arm does not see them), so their share is
    /// `G_wᵀ M_w G_w` and `G_wᵀ M_w Ġ_w` in the η block. [`Self::reduced_rate`] forms the
    /// dense products instead, and the property tests compare the two.
    pub fn reduced(&self, q: &SVector<f64, W>, w: &SVector<f64, W>) -> Reduced<W> {
        let Body(terms, dq, dphi, arm, m_p) = self.body_terms(q, w);
        let g_p = terms.g.fixed_rows::<3>(0);
        let g_w = terms.g.fixed_rows::<2>(3);
        let g_dot = terms.dg_dtheta * dq[2];
        let (g_dot_p, g_dot_w) = (g_dot.fixed_rows::<3>(0), g_dot.fixed_rows::<2>(3));
        let m = &arm.m;
        let c = &arm.c;
        let m_w = m_p.fixed_view::<2, 2>(3, 3);
        let g_p_t = g_p.transpose();
        let g_w_t = g_w.transpose();
        let inertia = ReducedInertia::new::<N>(m, &terms.g, &m_p);

        // C_c* = Tᵀ (C T + M Ṫ), with Ṫ = blockdiag(Ġ, 0).
        let mut c_c = *c;
        c_c.fixed_view_mut::<3, 3>(0, 0).copy_from(
            &(g_p_t * (c.fixed_view::<3, 3>(0, 0) * g_p + m.fixed_view::<3, 3>(0, 0) * g_dot_p)
                + g_w_t * (m_w * g_dot_w)),
        );
        c_c.fixed_view_mut::<3, N>(0, 3)
            .copy_from(&(g_p_t * c.fixed_view::<3, N>(0, 3)));
        c_c.fixed_view_mut::<N, 3>(3, 0)
            .copy_from(&(c.fixed_view::<N, 3>(3, 0) * g_p + m.fixed_view::<N, 3>(3, 0) * g_dot_p));

        let mut d_c = arm.d;
        d_c.fixed_rows_mut::<3>(0)
            .copy_from(&(g_p_t * arm.d.fixed_rows::<3>(0)));
        let mut f_c = SVector::<f64, W>::zeros();
        f_c.fixed_rows_mut::<3>(0)
            .copy_from(&(g_p_t * self.resistance(q, terms.heading, &dq)));
        Reduced {
            m_c: inertia.m_c,
            c_c,
            d_c,
            f_c,
            b_e_star: terms.g.transpose() * terms.b_e,
            real_input: inertia.real_input,
            dq,
            dphi,
            heading: terms.heading,
        }
    }

    /// [`Self::reduced`] for the plant alone: `M_c*` and the bias `C_c* w + D_c* + F_c*` as a
    /// vector, `C_c* w = Tᵀ (C T w + M Ṫ w)` with `T w` the body velocity and `Ṫ w = (Ġ_p η, 0)`,
    /// which skips forming `C_c*` and `B_e*`. The property tests compare it with
    /// [`Self::reduced`].
    pub fn reduced_plant(&self, q: &SVector<f64, W>, w: &SVector<f64, W>) -> ReducedPlant<W> {
        let Body(terms, dq, dphi, arm, m_p) = self.body_terms(q, w);
        let (g_p, g_w) = (terms.g.fixed_rows::<3>(0), terms.g.fixed_rows::<2>(3));
        // Ġ η = ∂G/∂θ η θ̇.
        let g_dot_eta = terms.dg_dtheta * w.fixed_rows::<3>(0) * dq[2];
        // C T w + M Ṫ w + D over the body coordinates, then Tᵀ by blocks; the wheels add
        // G_wᵀ M_w Ġ_w η.
        let mut body = arm.c * dq + arm.d;
        body += arm.m.fixed_columns::<3>(0) * g_dot_eta.fixed_rows::<3>(0);
        let mut bias = body;
        let resistance = self.resistance(q, terms.heading, &dq);
        bias.fixed_rows_mut::<3>(0).copy_from(
            &(g_p.transpose() * (body.fixed_rows::<3>(0) + resistance)
                + g_w.transpose() * (m_p.fixed_view::<2, 2>(3, 3) * g_dot_eta.fixed_rows::<2>(3))),
        );
        ReducedPlant {
            inertia: ReducedInertia::new::<N>(&arm.m, &terms.g, &m_p),
            bias,
            dq,
            dphi,
        }
    }

    /// `M_c*` and `Gᵀ B` at body coordinates `q`, from the arm's mass matrix alone (no
    /// velocity terms): what a sampled-data plant needs when its held command changes.
    pub fn reduced_inertia(&self, q: &SVector<f64, W>) -> ReducedInertia<W> {
        let platform = self.platform();
        let terms = platform.heading_terms(q[2]);
        let mut m = self.arm().mass_matrix(terms.heading, q);
        let m_p = platform.mass_matrix();
        add_pose_inertia(&mut m, &m_p);
        ReducedInertia::new::<N>(&m, &terms.g, &m_p)
    }

    /// What [`Self::reduced`] and [`Self::reduced_plant`] start from at `(q, w)`: the heading's
    /// terms, the body and wheel rates `T w`, and the arm's terms at the body rate with the
    /// platform's pose inertia added to `M`. Inlined into both, so that the arm's terms are not
    /// copied out of it.
    #[inline(always)]
    fn body_terms(&self, q: &SVector<f64, W>, w: &SVector<f64, W>) -> Body<W> {
        let platform = self.platform();
        let terms = platform.heading_terms(q[2]);
        let eta = w.fixed_rows::<3>(0);
        let mut dq = *w;
        dq.fixed_rows_mut::<3>(0)
            .copy_from(&(terms.g.fixed_rows::<3>(0) * eta));
        let dphi = terms.g.fixed_rows::<2>(3) * eta;
        let mut arm = self
            .arm()
            .dynamics(self.terrain().gravity(), terms.heading, q, &dq);
        let m_p = platform.mass_matrix();
        add_pose_inertia(&mut arm.m, &m_p);
        Body(terms, dq, dphi, arm, m_p)
    }

    /// `Ṁ_c*` and `C_K` at `(q, w)`. The closed loop does not need them: `C_K` vanishes
    /// identically, and the controller's law drops it (docs/model.md).
    ///
    /// Formed with dense products of `T`, `Ṫ` and the full model, independently of the blocks
    /// [`Self::reduced`] uses.
    pub fn reduced_rate(&self, q: &SVector<f64, W>, w: &SVector<f64, W>) -> ReducedRate {
        let reduced = self.reduced(q, w);
        let theta_dot = reduced.dq[2];
        let t = self.velocity_map(q[2]);
        let mut t_dot = DMatrix::zeros(N + 5, W);
        t_dot
            .view_mut((0, 0), (5, 3))
            .copy_from(&self.platform().kinematics_dot(q[2], theta_dot));
        let dq = &t * w;
        let mut generalized = vec![0.0; N + 5];
        generalized[..3].copy_from_slice(&q.as_slice()[..3]);
        generalized[5..].copy_from_slice(&q.as_slice()[3..]);
        let full = self.full(&generalized, dq.as_slice());
        let m_t_dot = &full.m * &t_dot;
        let m_c_dot = t.transpose() * (&full.c + full.c.transpose()) * &t
            + t.transpose() * &m_t_dot
            + m_t_dot.transpose() * &t;
        let c_c = DMatrix::from_column_slice(W, W, reduced.c_c.as_slice());
        let c_k = 0.5 * (&m_c_dot - &c_c - c_c.transpose());
        ReducedRate { m_c_dot, c_k }
    }
}
