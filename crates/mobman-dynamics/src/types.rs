//! Fixed-size types of the assembled model, named once.

use nalgebra::{SMatrix, SVector};

pub use arm5r_model::{Matrix10, Vector10};

/// Reduced velocities `w = (η1, η2, η3, q̇1..q̇5)` and reduced forces.
pub type Vector8 = SVector<f64, 8>;
/// Reduced matrices such as `M_c*`.
pub type Matrix8 = SMatrix<f64, 8, 8>;
/// The map from the two real side torques to reduced forces.
pub type Matrix8x2 = SMatrix<f64, 8, 2>;
/// `T = blockdiag(G, I5)`, the map `q̇ = T w`.
pub type Matrix10x8 = SMatrix<f64, 10, 8>;
