//! Dynamics of a 5R arm on a moving planar base, derived symbolically.
//!
//! This crate can be used on its own: it knows nothing of the platform under the arm. It gives
//! the arm's share of the equations of motion `M(q) q̈ + C(q, q̇) q̇ + D(q) = …` in all ten
//! generalized coordinates `q = (x, y, θ, φ1, φ2, q1, …, q5)` of the model specification (§1):
//! the mass matrix [`mass_matrix`], the Christoffel-form Coriolis matrix and the gravity vector
//! together in [`dynamics`] (or [`dynamics_with_heading`]), and the [`potential_energy`]. The
//! arm itself, described by [`ArmParams`], is the one of spec §3: a vertical rod turned by joint
//! 1 about the platform's z axis, two rods and a massless wrist pitching about their local −y
//! axes, and a box-shaped gripper rolling about the last link.
//!
//! The expressions are derived with SymPy by `derive/derive.py` and emitted as straight-line,
//! allocation-free code; the tests compare them with independent numeric routes (Jacobians,
//! dual-number derivatives, recursive Newton-Euler) and with Pinocchio.
//!
//! The base coordinates x, y, θ couple to the arm; the wheel angles φ1, φ2 do not, so their rows
//! and columns are zero. The platform's own inertia is added by whoever assembles the full
//! model (`M = M_arm + blockdiag(M_p, 0)`, spec §4).
//!
//! ```
//! use arm5r_model::{ArmParams, Vector10, dynamics, mass_matrix};
//!
//! let arm = ArmParams::default();
//! // Arm stretched out along the platform's x axis, platform turning at 1 rad/s.
//! let q = Vector10::zeros();
//! let dq = Vector10::from_column_slice(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
//!
//! let terms = dynamics(&arm, 9.81, &q, &dq);
//! assert_eq!(terms.m, mass_matrix(&arm, &q));
//! // The arm's whole mass moves with the base in x.
//! assert!((terms.m[(0, 0)] - arm.total_mass()).abs() < 1e-12);
//! // Gravity pulls the outstretched arm down: joint 2 must hold m·g times the lever arm.
//! assert!(terms.d[6] > 0.0);
//! // Turning the base flings the arm outwards: a centripetal force along -x is needed.
//! assert!((terms.c * dq)[0] < 0.0);
//! ```
#![deny(missing_docs)]

mod generated;

/// A vector over the ten generalized coordinates `(x, y, θ, φ1, φ2, q1, …, q5)`.
pub type Vector10 = nalgebra::SVector<f64, 10>;
/// A matrix over the ten generalized coordinates, rows and columns ordered as in [`Vector10`].
pub type Matrix10 = nalgebra::SMatrix<f64, 10, 10>;

/// Geometry and masses of the arm (spec §3), in SI units.
///
/// Nothing is validated here; the caller checks that lengths, masses and box sides are
/// positive and finite. With the `serde` feature the field names are the keys of a scenario
/// file's `[arm]` table (spec §10); missing keys take the defaults.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields, default)
)]
pub struct ArmParams {
    /// Position of joint 1 in the platform frame (x forward, y left, z up). Its height has no
    /// effect on the dynamics; the planar offset does.
    pub mount: [f64; 3],
    /// Link lengths `l1..l4`: the vertical rod, the two horizontal rods, and the gripper link.
    /// `l4` does not enter the dynamics: the gripper is modelled by [`Self::gripper_box`].
    pub link_lengths: [f64; 4],
    /// Masses `m1..m4` of the three rods and of the gripper.
    pub link_masses: [f64; 4],
    /// Sides `(b_x, b_y, b_z)` of the gripper box; `b_x` runs along the last link.
    pub gripper_box: [f64; 3],
}

impl Default for ArmParams {
    /// The arm of the paper (spec §3 defaults).
    fn default() -> Self {
        Self {
            mount: [0.0, 0.0, 0.0],
            link_lengths: [1.0, 1.0, 0.5, 0.5],
            link_masses: [3.0, 2.0, 1.0, 1.0],
            gripper_box: [0.5, 0.3, 0.3],
        }
    }
}

impl ArmParams {
    /// The arm's total mass `Σ m_i`, e.g. for the static wheel loads of spec §2.
    pub fn total_mass(&self) -> f64 {
        self.link_masses.iter().sum()
    }
}

/// M, C, D of the arm on the moving base at one state.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmTerms {
    /// The mass matrix `M_arm(q)`: symmetric, positive semidefinite, zero in the φ rows.
    pub m: Matrix10,
    /// The Coriolis matrix `C(q, q̇)` from the Christoffel symbols of the first kind, so that
    /// `Ṁ − 2C` is skew-symmetric (spec §4).
    pub c: Matrix10,
    /// The gravity vector `D(q) = ∂V/∂q`; only the q_r entries can be non-zero.
    pub d: Vector10,
}

/// The arm's mass matrix `M_arm(q)` (spec §4). It depends on θ and q1..q5 only.
pub fn mass_matrix(p: &ArmParams, q: &Vector10) -> Matrix10 {
    generated::mass_matrix(p, q)
}

/// `M_arm(q)`, `C(q, q̇)` and `D(q)` in one pass that shares their subexpressions.
///
/// `gravity` is the magnitude of the gravitational acceleration, which points along −z.
pub fn dynamics(p: &ArmParams, gravity: f64, q: &Vector10, dq: &Vector10) -> ArmTerms {
    generated::dynamics(p, gravity, q, dq, q[2].sin_cos())
}

/// [`dynamics`] for a caller that has the sine and cosine of the base heading already (a
/// platform model needs them too): `sin_cos_theta` must be `q[2].sin_cos()`.
pub fn dynamics_with_heading(
    p: &ArmParams,
    gravity: f64,
    q: &Vector10,
    dq: &Vector10,
    sin_cos_theta: (f64, f64),
) -> ArmTerms {
    debug_assert_eq!(
        sin_cos_theta,
        q[2].sin_cos(),
        "the trigonometry of another heading"
    );
    generated::dynamics(p, gravity, q, dq, sin_cos_theta)
}

/// The arm's potential energy `V(q)`, zero at the height of the platform frame's origin.
pub fn potential_energy(p: &ArmParams, gravity: f64, q: &Vector10) -> f64 {
    generated::potential_energy(p, gravity, q)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_arm_weighs_seven_kilograms() {
        assert_eq!(ArmParams::default().total_mass(), 7.0);
    }

    #[test]
    fn wheel_rows_and_columns_are_zero() {
        let q = Vector10::from_fn(|i, _| 0.3 * i as f64 - 1.0);
        let dq = Vector10::from_fn(|i, _| 0.7 - 0.2 * i as f64);
        let terms = dynamics(&ArmParams::default(), 9.81, &q, &dq);
        for phi in [3, 4] {
            assert!(terms.m.row(phi).iter().all(|&v| v == 0.0));
            assert!(terms.m.column(phi).iter().all(|&v| v == 0.0));
            assert!(terms.c.row(phi).iter().all(|&v| v == 0.0));
            assert!(terms.c.column(phi).iter().all(|&v| v == 0.0));
            assert_eq!(terms.d[phi], 0.0);
        }
    }

    #[test]
    fn the_heading_given_or_not_gives_the_same_terms() {
        let p = ArmParams::default();
        for theta in [-7.0, 0.0, 0.4, 2.5, 40.0] {
            let mut q = Vector10::from_fn(|i, _| 0.3 * i as f64 - 1.0);
            q[2] = theta;
            let dq = Vector10::from_fn(|i, _| 0.7 - 0.2 * i as f64);
            let given = dynamics_with_heading(&p, 9.81, &q, &dq, theta.sin_cos());
            assert_eq!(given, dynamics(&p, 9.81, &q, &dq));
        }
    }
}
