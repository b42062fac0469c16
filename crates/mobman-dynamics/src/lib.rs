//! The assembled model of a skid-steering platform carrying a serial arm: the full model in
//! generalized coordinates `M q̈ + C q̇ + D + F = B_e u + Aᵀλ` (docs/model.md, Full and reduced model) and the reduced model
//! in auxiliary velocities `M_c* ẇ + C_c* w + D_c* + F_c* = B_c* u` (docs/model.md, Full and reduced model).
//!
//! The plant is cut at two trait seams: the arm ([`Arm`]: its M, C, D on the moving base, its
//! mass and the frames of its links) and the terrain ([`rex_model::Terrain`]). The paper's 5R
//! is [`Arm5R`], the default terrain [`rex_model::CoulombTerrain`]. A [`Robot`] joins a
//! [`rex_model::Platform`], an arm of `N` joints and a terrain; it is immutable and `Sync`, so
//! simulations running in parallel share one. [`Robot::reduced`] gives [`Reduced`] (M_c*,
//! C_c*, D_c*, F_c*, B_e*) in fixed-size types without allocating; [`Robot::full`] and
//! [`Robot::reduced_rate`] give the full model and the exact `Ṁ_c*` with the correction
//! matrix C_K (which vanishes identically) in run-time sizes, for inspection and checks.
//!
//! ```
//! use mobman_dynamics::Robot;
//! use nalgebra::SVector;
//!
//! let robot = Robot::default(); // the paper's: 5 joints, 8 body coordinates
//! // Body coordinates (x, y, θ, q1..q5) and reduced velocities (η1, η2, η3, q̇1..q̇5).
//! let q = SVector::<f64, 8>::from_column_slice(&[0.5, -0.5, 0.3, 0.1, 0.5, 0.1, 0.1, 0.3]);
//! let w = SVector::<f64, 8>::from_column_slice(&[0.4, 0.6, -0.05, 0.2, 0.0, 0.0, 0.0, 0.1]);
//! let r = robot.reduced(&q, &w);
//! let rate = robot.reduced_rate(&q, &w);
//! // Property (25) of the paper: Ṁ_c* = C_c* + C_c*ᵀ, so the correction C_K vanishes.
//! assert!(rate.c_k.norm() < 1e-9);
//! assert!(r.m_c.cholesky().is_some());
//! ```
#![deny(missing_docs)]

mod arm;
mod error;
mod reduced;
mod robot;

pub use arm::{Arm, Arm5R, ArmTerms};
pub use error::Error;
pub use reduced::{Reduced, ReducedInertia, ReducedPlant, ReducedRate};
pub use robot::{FullModel, Robot};

/// The paper's robot: the 5R arm, 5 joints and 8 body coordinates.
pub type Robot5R = Robot<5, 8>;
