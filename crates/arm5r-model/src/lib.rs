//! Dynamics and kinematics of a 5R arm on a moving planar base, derived symbolically.
//!
//! This crate can be used on its own: it knows nothing of the platform under the arm. It gives
//! the arm's share of the equations of motion `M(q) q̈ + C(q, q̇) q̇ + D(q) = …` in the arm's
//! own eight coordinates `q = (x, y, θ, q1, …, q5)`: the pose of the base it stands on
//! (docs/model.md, Frames and coordinates) and its five joints. The mass matrix is [`mass_matrix`]; the Christoffel-form Coriolis
//! matrix and the gravity vector come with it from [`dynamics`] (or [`Coefficients::dynamics`]),
//! and [`potential_energy`] gives `V`. The arm itself, described by [`ArmParams`], is the one of
//! docs/model.md, The arm: a vertical rod turned by joint 1 about the platform's z axis, two rods and a
//! massless wrist pitching about their local −y axes, and a box-shaped gripper rolling about
//! the last link. [`link_frames`] and [`tool_point`] place it in the platform frame.
//!
//! The dynamics are derived with SymPy by `derive/derive.py` and emitted as straight-line,
//! allocation-free code; the tests compare them with independent numeric routes (Jacobians,
//! dual-number derivatives, recursive Newton-Euler) and with Pinocchio.
//!
//! Whatever else the base has (a skid-steering platform's wheel angles, say) the arm does not
//! see; whoever assembles the full model places these eight rows and columns among its own
//! coordinates and adds the platform's inertia (`M = M_arm ⊕ M_p`, docs/model.md, Full and reduced model).
//!
//! ```
//! use arm5r_model::{ArmParams, Vector8, dynamics, mass_matrix, tool_point};
//!
//! let arm = ArmParams::default();
//! // Arm stretched out along the platform's x axis, platform turning at 1 rad/s.
//! let q = Vector8::zeros();
//! let dq = Vector8::from_column_slice(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
//!
//! let terms = dynamics(&arm, 9.81, &q, &dq);
//! assert_eq!(terms.m, mass_matrix(&arm, &q));
//! // The arm's whole mass moves with the base in x.
//! assert!((terms.m[(0, 0)] - arm.total_mass()).abs() < 1e-12);
//! // Gravity pulls the outstretched arm down: joint 2 must hold m·g times the lever arm.
//! assert!(terms.d[4] > 0.0);
//! // Turning the base flings the arm outwards: a centripetal force along -x is needed.
//! assert!((terms.c * dq)[0] < 0.0);
//! // The gripper's far end: l2 + l3 + b_x ahead of joint 1, at the height l1.
//! let tip = tool_point(&arm, &[0.0; 5]);
//! assert!((tip - nalgebra::Vector3::new(2.0, 0.0, 1.0)).norm() < 1e-15);
//! ```
#![deny(missing_docs)]

mod generated;
mod kinematics;

pub use kinematics::{link_frames, tool_point};

/// A vector over the arm's coordinates on the moving base, `(x, y, θ, q1, …, q5)`.
pub type Vector8 = nalgebra::SVector<f64, 8>;
/// A matrix over the arm's coordinates, rows and columns ordered as in [`Vector8`].
pub type Matrix8 = nalgebra::SMatrix<f64, 8, 8>;

/// Geometry and masses of the arm (docs/model.md, The arm), in SI units.
///
/// Nothing is validated here; the caller checks that lengths, masses and box sides are
/// positive and finite. With the `serde` feature the field names are the keys of a scenario
/// file's `[arm]` table (docs/cli.md, Scenario files); missing keys take the defaults.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields, default)
)]
pub struct ArmParams {
    /// Position of joint 1 in the platform frame (x forward, y left, z up). Its height has no
    /// effect on the dynamics (it has on [`link_frames`]); the planar offset does.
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
    /// The arm of the paper (docs/model.md, The arm defaults).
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
    /// The arm's total mass `Σ m_i`, e.g. for the static wheel loads of docs/model.md, Platform.
    pub fn total_mass(&self) -> f64 {
        self.link_masses.iter().sum()
    }
}

/// M, C, D of an arm on the moving base at one state, over its `W` body coordinates
/// `(x, y, θ, q1, …)`: eight for this crate's 5R. Other arms (a `mobman-dynamics` arm from a
/// URDF, say) use the same type with their own `W`, so that an assembled model takes this
/// crate's terms as they are, without a copy.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmTerms<const W: usize = 8> {
    /// The mass matrix `M_arm(q)`: symmetric, positive semidefinite (the base's x, y, θ carry
    /// the arm's whole mass and inertia about the platform's z axis).
    pub m: nalgebra::SMatrix<f64, W, W>,
    /// The Coriolis matrix `C(q, q̇)` from the Christoffel symbols of the first kind, so that
    /// `Ṁ − 2C` is skew-symmetric (docs/model.md, Full and reduced model).
    pub c: nalgebra::SMatrix<f64, W, W>,
    /// The gravity vector `D(q) = ∂V/∂q`; only the joint entries can be non-zero.
    pub d: nalgebra::SVector<f64, W>,
}

/// An arm's parameters combined, once, into the coefficients its M, C and D are linear in (the
/// generated code's `k<n>`: masses times lengths, the box's inertias, ...), so that evaluating
/// the terms at a state does not redo that arithmetic: 447 operations for M, C and D instead
/// of 762. Build it when the parameters are set, evaluate it at every state.
#[derive(Clone, Debug, PartialEq)]
pub struct Coefficients {
    k: [f64; generated::COEFFICIENTS],
}

impl Coefficients {
    /// The coefficients of the arm of `p`.
    pub fn new(p: &ArmParams) -> Self {
        Self {
            k: generated::coefficients(p),
        }
    }

    /// The arm's mass matrix `M_arm(q)`, as [`mass_matrix`].
    pub fn mass_matrix(&self, q: &Vector8) -> Matrix8 {
        generated::mass_matrix(&self.k, q)
    }

    /// [`dynamics`] for a caller that has the sine and cosine of the base heading already (a
    /// platform model needs them too): `sin_cos_theta` must be `q[2].sin_cos()`.
    ///
    /// Inlined, so that the generated code writes its terms where the caller keeps them.
    #[inline]
    pub fn dynamics(
        &self,
        gravity: f64,
        q: &Vector8,
        dq: &Vector8,
        sin_cos_theta: (f64, f64),
    ) -> ArmTerms {
        debug_assert_eq!(
            sin_cos_theta,
            q[2].sin_cos(),
            "the trigonometry of another heading"
        );
        generated::dynamics(&self.k, gravity, q, dq, sin_cos_theta)
    }
}

/// The arm's mass matrix `M_arm(q)` (docs/model.md, Full and reduced model). It depends on θ and q1..q5 only.
pub fn mass_matrix(p: &ArmParams, q: &Vector8) -> Matrix8 {
    Coefficients::new(p).mass_matrix(q)
}

/// `M_arm(q)`, `C(q, q̇)` and `D(q)` in one pass that shares their subexpressions.
///
/// `gravity` is the magnitude of the gravitational acceleration, which points along −z.
/// [`Coefficients::dynamics`] does the same without combining the parameters at every call.
pub fn dynamics(p: &ArmParams, gravity: f64, q: &Vector8, dq: &Vector8) -> ArmTerms {
    Coefficients::new(p).dynamics(gravity, q, dq, q[2].sin_cos())
}

/// The arm's potential energy `V(q)`, zero at the height of the platform frame's origin.
pub fn potential_energy(p: &ArmParams, gravity: f64, q: &Vector8) -> f64 {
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
    fn the_heading_given_or_not_gives_the_same_terms() {
        let p = ArmParams::default();
        for theta in [-7.0, 0.0, 0.4, 2.5, 40.0] {
            let mut q = Vector8::from_fn(|i, _| 0.3 * i as f64 - 1.0);
            q[2] = theta;
            let dq = Vector8::from_fn(|i, _| 0.7 - 0.2 * i as f64);
            let given = Coefficients::new(&p).dynamics(9.81, &q, &dq, theta.sin_cos());
            assert_eq!(given, dynamics(&p, 9.81, &q, &dq));
        }
    }
}
