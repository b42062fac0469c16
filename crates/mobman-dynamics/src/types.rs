//! Fixed-size types of the assembled model, named once.

use nalgebra::{SMatrix, SVector};

/// The full model's generalized coordinates `q = (x, y, θ, φ1, φ2, q1..q5)` (spec §1).
pub type Vector10 = SVector<f64, 10>;
/// Matrices over the full coordinates, such as `M` and `C`.
pub type Matrix10 = SMatrix<f64, 10, 10>;

/// Reduced velocities `w = (η1, η2, η3, q̇1..q̇5)` and reduced forces.
pub type Vector8 = SVector<f64, 8>;
/// Reduced matrices such as `M_c*`.
pub type Matrix8 = SMatrix<f64, 8, 8>;
/// The map from the two real side torques to reduced forces.
pub type Matrix8x2 = SMatrix<f64, 8, 2>;
/// `T = blockdiag(G, I5)`, the map `q̇ = T w`.
pub type Matrix10x8 = SMatrix<f64, 10, 8>;
