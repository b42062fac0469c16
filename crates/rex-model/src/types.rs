//! Fixed-size types of the platform model, named once.

use nalgebra::{SMatrix, SVector};

/// A 3-vector: auxiliary velocities `η`, or a pose `(x, y, θ)`.
pub type Vector3 = SVector<f64, 3>;
/// A 5-vector over the platform coordinates `q_m = (x, y, θ, φ1, φ2)`.
pub type Vector5 = SVector<f64, 5>;
/// The 3×3 matrix `B_e*`.
pub type Matrix3 = SMatrix<f64, 3, 3>;
/// A 5×5 matrix over the platform coordinates, such as `M_p`.
pub type Matrix5 = SMatrix<f64, 5, 5>;
/// The constraint matrix `A` (2×5).
pub type Matrix2x5 = SMatrix<f64, 2, 5>;
/// The input matrix `B` (5×2).
pub type Matrix5x2 = SMatrix<f64, 5, 2>;
/// `G` and `B_e` (5×3).
pub type Matrix5x3 = SMatrix<f64, 5, 3>;
