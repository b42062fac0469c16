//! The robot description and its full ten-coordinate model (spec §4).

use arm5r_model::{ArmParams, ArmTerms};
use rex_model::{Platform, PlatformParams, Terrain, Vector3, Vector5};

use crate::{Error, Matrix8, Matrix10, Matrix10x8, Vector8, Vector10};

/// Where the arm's coordinates `(x, y, θ, q1..q5)` sit among the full `(x, y, θ, φ1, φ2,
/// q1..q5)`; the wheel angles do not enter the arm's terms.
const ARM_COORDS: [usize; 8] = [0, 1, 2, 5, 6, 7, 8, 9];

fn arm_coords(v: &Vector10) -> Vector8 {
    Vector8::from_fn(|i, _| v[ARM_COORDS[i]])
}

/// The arm's 8×8 matrix placed among the full ten coordinates, zero in the wheel rows.
fn full_matrix(m: &Matrix8) -> Matrix10 {
    let mut full = Matrix10::zeros();
    for (i, &fi) in ARM_COORDS.iter().enumerate() {
        for (j, &fj) in ARM_COORDS.iter().enumerate() {
            full[(fi, fj)] = m[(i, j)];
        }
    }
    full
}

fn full_vector(v: &Vector8) -> Vector10 {
    let mut full = Vector10::zeros();
    for (i, &fi) in ARM_COORDS.iter().enumerate() {
        full[fi] = v[i];
    }
    full
}

/// The platform, the arm it carries and the terrain it drives on. Immutable and `Sync`.
#[derive(Clone, Debug)]
pub struct Robot {
    platform: Platform,
    arm: ArmParams,
    terrain: Terrain,
    total_mass: f64,
}

/// The full model at one state: `M q̈ + C q̇ + D + F = B_e u ⊕ u_r + Aᵀλ`.
#[derive(Clone, Debug, PartialEq)]
pub struct FullModel {
    /// Inertia `M(q)`: the arm on the moving base plus `blockdiag(M_p, 0)`.
    pub m: Matrix10,
    /// Coriolis matrix `C(q, q̇)` from the Christoffel symbols, so `Ṁ = C + Cᵀ`.
    pub c: Matrix10,
    /// Gravity `D(q)`.
    pub d: Vector10,
    /// Terrain resistance `F(q, q̇)`.
    pub f: Vector10,
}

impl Default for Robot {
    /// The paper's robot: Table 1 platform, the spec's arm and terrain.
    fn default() -> Self {
        Self::new(
            Platform::new(PlatformParams::default()).expect("the default platform is valid"),
            ArmParams::default(),
            Terrain::default(),
        )
        .expect("the default robot is valid")
    }
}

fn check_arm(arm: &ArmParams) -> Result<(), Error> {
    let positive = [
        ("link_lengths", &arm.link_lengths[..]),
        ("link_masses", &arm.link_masses[..]),
        ("gripper_box", &arm.gripper_box[..]),
    ];
    for (name, values) in positive {
        if let Some((index, &value)) = values
            .iter()
            .enumerate()
            .find(|(_, v)| !(v.is_finite() && **v > 0.0))
        {
            let allowed = "a finite number > 0";
            return Err(Error::InvalidArmParameter {
                name,
                index,
                value,
                allowed,
            });
        }
    }
    if let Some((index, &value)) = arm.mount.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        let allowed = "a finite number";
        return Err(Error::InvalidArmParameter {
            name: "mount",
            index,
            value,
            allowed,
        });
    }
    Ok(())
}

impl Robot {
    /// Joins a platform, an arm and a terrain, checking the arm's and the terrain's parameters
    /// (the platform checked its own).
    pub fn new(platform: Platform, arm: ArmParams, terrain: Terrain) -> Result<Self, Error> {
        check_arm(&arm)?;
        terrain.validate().map_err(Error::Terrain)?;
        let total_mass = platform.params().m_t() + arm.total_mass();
        Ok(Self {
            platform,
            arm,
            terrain,
            total_mass,
        })
    }

    /// The platform model.
    pub fn platform(&self) -> &Platform {
        &self.platform
    }

    /// The arm's parameters.
    pub fn arm(&self) -> &ArmParams {
        &self.arm
    }

    /// The terrain.
    pub fn terrain(&self) -> &Terrain {
        &self.terrain
    }

    /// Total mass resting on the wheels, `m_t + Σ m_i`.
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }

    /// `T(θ) = blockdiag(G(θ), I5)`, so that `q̇ = T w`.
    pub fn velocity_map(&self, theta: f64) -> Matrix10x8 {
        let mut t = Matrix10x8::zeros();
        t.fixed_view_mut::<5, 3>(0, 0)
            .copy_from(&self.platform.kinematics(theta));
        t.fixed_view_mut::<5, 5>(5, 3).fill_with_identity();
        t
    }

    /// The generalized velocity `q̇ = (G η, q̇_r)` of reduced velocities `w`.
    pub fn velocity(&self, q: &Vector10, w: &Vector8) -> Vector10 {
        let eta: Vector3 = w.fixed_rows::<3>(0).into_owned();
        let mut dq = Vector10::zeros();
        dq.fixed_rows_mut::<5>(0)
            .copy_from(&self.platform.velocity(q[2], &eta));
        dq.fixed_rows_mut::<5>(5).copy_from(&w.fixed_rows::<5>(3));
        dq
    }

    /// The terrain's resistance `F(q, q̇)` on all ten coordinates.
    pub fn resistance(&self, q: &Vector10, dq: &Vector10) -> Vector10 {
        self.resistance_with_heading(dq, q[2].sin_cos())
    }

    fn resistance_with_heading(&self, dq: &Vector10, sin_cos_theta: (f64, f64)) -> Vector10 {
        let dq_m: Vector5 = dq.fixed_rows::<5>(0).into_owned();
        let f_m = self.terrain.resistance_with_heading(
            self.platform.params(),
            self.total_mass,
            sin_cos_theta,
            &dq_m,
        );
        let mut f = Vector10::zeros();
        f.fixed_rows_mut::<5>(0).copy_from(&f_m);
        f
    }

    /// M, C, D and F of the ten-coordinate model at `(q, q̇)`.
    pub fn full(&self, q: &Vector10, dq: &Vector10) -> FullModel {
        self.full_terms(q, dq, q[2].sin_cos())
    }

    /// The full model: the arm's terms placed among the ten coordinates with the platform's
    /// inertia added, and F; given `sin_cos_theta = q[2].sin_cos()`.
    #[inline(always)]
    pub(crate) fn full_terms(
        &self,
        q: &Vector10,
        dq: &Vector10,
        sin_cos_theta: (f64, f64),
    ) -> FullModel {
        let ArmTerms { m, c, d } = arm5r_model::dynamics_with_heading(
            &self.arm,
            self.terrain.gravity,
            &arm_coords(q),
            &arm_coords(dq),
            sin_cos_theta,
        );
        let mut m = full_matrix(&m);
        self.add_platform_inertia(&mut m);
        FullModel {
            m,
            c: full_matrix(&c),
            d: full_vector(&d),
            f: self.resistance_with_heading(dq, sin_cos_theta),
        }
    }

    fn add_platform_inertia(&self, m: &mut Matrix10) {
        let mut m_mm = m.fixed_view_mut::<5, 5>(0, 0);
        m_mm += self.platform.mass_matrix();
    }

    /// Total mechanical energy `½ q̇ᵀ M q̇ + V(q)` at reduced velocities `w`.
    pub fn energy(&self, q: &Vector10, w: &Vector8) -> f64 {
        let dq = self.velocity(q, w);
        let mut m = full_matrix(&arm5r_model::mass_matrix(&self.arm, &arm_coords(q)));
        self.add_platform_inertia(&mut m);
        let kinetic = 0.5 * (dq.transpose() * m * dq)[(0, 0)];
        kinetic + arm5r_model::potential_energy(&self.arm, self.terrain.gravity, &arm_coords(q))
    }
}
