//! The platform model: constraints, kinematics and input matrices (docs/model.md, Platform).

use std::f64::consts::PI;
use std::sync::Arc;

use crate::{
    Error, FactitiousColumns, Heading, Matrix2x5, Matrix3, Matrix5, Matrix5x2, Matrix5x3,
    PaperColumns, PlatformParams, Vector3, Vector5,
};

/// Number of headings in `[-π, π)` at which a choice of columns is checked.
const CHECK_HEADINGS: usize = 720;
/// Relative tolerance of those checks.
const CHECK_TOL: f64 = 1e-9;

/// Everything that depends on the heading alone, computed together: `G`, `∂G/∂θ` (so that
/// `Ġ = ∂G/∂θ · θ̇`) and `B_e`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadingTerms {
    /// `G(θ)`.
    pub g: Matrix5x3,
    /// `∂G/∂θ`.
    pub dg_dtheta: Matrix5x3,
    /// `B_e(θ) = [e4 e5 B3]`.
    pub b_e: Matrix5x3,
    /// The heading with its trigonometry, for whoever needs it next.
    pub heading: Heading,
}

/// An immutable, validated platform description with its choice of factitious columns.
#[derive(Clone, Debug)]
pub struct Platform {
    params: PlatformParams,
    columns: Arc<dyn FactitiousColumns>,
}

impl Platform {
    /// Whether `other` is this very description (the same parameters and the same columns
    /// object, as after a clone): a model of the robot then gives the same bits as this one.
    pub fn is(&self, other: &Platform) -> bool {
        self.params == other.params && Arc::ptr_eq(&self.columns, &other.columns)
    }

    /// A platform with the paper's factitious columns ([`PaperColumns`]).
    pub fn new(params: PlatformParams) -> Result<Self, Error> {
        Self::with_columns(params, Arc::new(PaperColumns))
    }

    /// A platform with a user's choice of `(G3, B3)`, checked at 720 headings over a full turn
    /// against the conditions of docs/model.md, Platform: `A G3 = 0`, rank `G` = 3, `det B_e* ≠ 0`, the
    /// solvability `β · M_c* e3 ≠ 0` of docs/model.md, Controllers: Factitious force on the platform's inertia `Gᵀ M_p G`, and
    /// `g3_dtheta` agreeing with a central difference of `g3`. The error names the condition
    /// and the heading where it failed.
    pub fn with_columns(
        params: PlatformParams,
        columns: Arc<dyn FactitiousColumns>,
    ) -> Result<Self, Error> {
        params.validate()?;
        let platform = Self { params, columns };
        let m_p = platform.mass_matrix();
        for i in 0..CHECK_HEADINGS {
            platform.check_columns_at(-PI + 2.0 * PI * i as f64 / CHECK_HEADINGS as f64, &m_p)?;
        }
        Ok(platform)
    }

    fn check_columns_at(&self, theta: f64, m_p: &Matrix5) -> Result<(), Error> {
        let HeadingTerms {
            g, dg_dtheta, b_e, ..
        } = self.heading_terms(theta);
        let g3 = g.column(2);
        let scale = 1.0 + g3.norm();
        let residual = (self.constraint(theta) * g3).norm();
        if !(residual <= CHECK_TOL * scale) {
            return Err(Error::ConstraintViolated { theta, residual });
        }
        let g_t = g.transpose();
        let gram = g_t * g;
        // σ_min² = λ_min(GᵀG) ≥ det / λ_max² ≥ det / ‖GᵀG‖², so a determinant well above
        // round-off proves the rank without the eigenvalues, which are computed otherwise.
        let norm = gram.norm();
        if !(gram.determinant() > 1e-12 * norm.powi(3)) {
            let sigma_min = gram.symmetric_eigenvalues().min().max(0.0).sqrt();
            if !(sigma_min > CHECK_TOL * norm.sqrt()) {
                return Err(Error::RankDeficient { theta, sigma_min });
            }
        }
        let b_e_star = g_t * b_e;
        let det = b_e_star.determinant();
        let b_scale = b_e_star.column_iter().map(|c| c.norm()).product::<f64>();
        let Some(b_inv) = b_e_star
            .try_inverse()
            .filter(|_| det.abs() > CHECK_TOL * b_scale)
        else {
            return Err(Error::SingularBeStar { theta, det });
        };
        let m_c = g_t * m_p * g;
        let value = b_inv.row(2).dot(&m_c.column(2).transpose());
        if !(value.abs() > CHECK_TOL * b_inv.row(2).norm() * m_c.column(2).norm()) {
            return Err(Error::NotSolvable { theta, value });
        }
        let (p, h) = (&self.params, 1e-6);
        let central = (self.columns.g3(p, theta + h) - self.columns.g3(p, theta - h)) / (2.0 * h);
        let difference = (central - dg_dtheta.column(2)).norm();
        if !(difference <= 1e-5 * scale) {
            return Err(Error::WrongDerivative { theta, difference });
        }
        Ok(())
    }

    /// The parameters this platform was built from.
    pub fn params(&self) -> &PlatformParams {
        &self.params
    }

    /// The choice of factitious columns.
    pub fn columns(&self) -> &dyn FactitiousColumns {
        self.columns.as_ref()
    }

    /// The platform's mass matrix `M_p`.
    pub fn mass_matrix(&self) -> Matrix5 {
        self.params.mass_matrix()
    }

    /// The constraint matrix `A(θ)`, with `A q̇_m = 0` (no longitudinal slip of either side).
    pub fn constraint(&self, theta: f64) -> Matrix2x5 {
        let (s, co) = theta.sin_cos();
        let (c, r) = (self.params.half_width, self.params.wheel_radius);
        Matrix2x5::new(co, s, -c, -r, 0.0, co, s, c, 0.0, -r)
    }

    /// `G`, `∂G/∂θ` and `B_e` at heading θ, sharing their trigonometry.
    pub fn heading_terms(&self, theta: f64) -> HeadingTerms {
        let heading = Heading::new(theta);
        let (s, co) = (heading.sin, heading.cos);
        let (c, r) = (self.params.half_width, self.params.wheel_radius);
        let [g3, dg3, b3] = self.columns.all(&self.params, heading);
        let mut g = Matrix5x3::zeros();
        g.set_column(0, &Vector5::new(co, s, -1.0 / c, 2.0 / r, 0.0));
        g.set_column(1, &Vector5::new(co, s, 1.0 / c, 0.0, 2.0 / r));
        g.set_column(2, &g3);
        let mut dg_dtheta = Matrix5x3::zeros();
        dg_dtheta.set_column(0, &Vector5::new(-s, co, 0.0, 0.0, 0.0));
        dg_dtheta.set_column(1, &Vector5::new(-s, co, 0.0, 0.0, 0.0));
        dg_dtheta.set_column(2, &dg3);
        let mut b_e = Matrix5x3::zeros();
        b_e.fixed_view_mut::<5, 2>(0, 0)
            .copy_from(&self.input_matrix());
        b_e.set_column(2, &b3);
        HeadingTerms {
            g,
            dg_dtheta,
            b_e,
            heading,
        }
    }

    /// The kinematics `G(θ) = [G1 G2 G3]` with `q̇_m = G η`; left side first (erratum 1).
    pub fn kinematics(&self, theta: f64) -> Matrix5x3 {
        self.heading_terms(theta).g
    }

    /// The exact time derivative `Ġ = ∂G/∂θ · θ̇`.
    pub fn kinematics_dot(&self, theta: f64, theta_dot: f64) -> Matrix5x3 {
        self.heading_terms(theta).dg_dtheta * theta_dot
    }

    /// The platform velocity `q̇_m = G(θ) η`.
    pub fn velocity(&self, theta: f64, eta: &Vector3) -> Vector5 {
        self.kinematics(theta) * eta
    }

    /// The input matrix `B = [e4 e5]`: u1 drives φ1 (left), u2 drives φ2 (right).
    pub fn input_matrix(&self) -> Matrix5x2 {
        let mut b = Matrix5x2::zeros();
        b[(3, 0)] = 1.0;
        b[(4, 1)] = 1.0;
        b
    }

    /// The extended input matrix `B_e = [e4 e5 B3]` with the factitious column.
    pub fn extended_input_matrix(&self, theta: f64) -> Matrix5x3 {
        let mut b = Matrix5x3::zeros();
        b.fixed_view_mut::<5, 2>(0, 0)
            .copy_from(&self.input_matrix());
        b.set_column(2, &self.columns.b3(&self.params, theta));
        b
    }

    /// `B_e* = Gᵀ B_e`, square and invertible for an admissible choice of columns.
    pub fn b_e_star(&self, theta: f64) -> Matrix3 {
        self.kinematics(theta).transpose() * self.extended_input_matrix(theta)
    }
}
