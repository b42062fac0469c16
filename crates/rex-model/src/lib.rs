//! Kinematics and dynamics of the skid-steering platform REX, as docs/model.md states them
//! (Frames and coordinates, Platform).
//!
//! The crate stands alone: it knows the platform's parameters and derived inertias
//! ([`PlatformParams`]), the velocity constraint `A`, the kinematics `q̇_m = G η` with a pluggable
//! third ("factitious") column, the input matrices `B` and `B_e`, the square input matrix
//! `B_e* = Gᵀ B_e`, and the terrain's resistance `F` behind the [`Terrain`] trait, with the smooth Coulomb
//! model [`CoulombTerrain`], whose resistance is linear in its two coefficients
//! ([`LinearInParameters`]). [`PatchedTerrain`] lays rectangular [`Patch`]es of other friction on
//! it, blended smoothly at their edges.
//!
//! A [`Platform`] is an immutable description, cheap to share between threads; every function
//! of it takes the state explicitly and returns fixed-size nalgebra values on the stack.
//!
//! ```
//! use rex_model::{Platform, PlatformParams};
//!
//! let platform = Platform::new(PlatformParams::default())?;
//! let theta = 0.3;
//! // No longitudinal slip: A G = 0 for every heading.
//! let ag = platform.constraint(theta) * platform.kinematics(theta);
//! assert!(ag.norm() < 1e-12);
//! // The paper's factitious column makes B_e* = diag(2/r, 2/r, -1).
//! let b = platform.b_e_star(theta);
//! assert!((b[(0, 0)] - 2.0 / 0.127).abs() < 1e-12 && (b[(2, 2)] + 1.0).abs() < 1e-12);
//! # Ok::<(), rex_model::Error>(())
//! ```
#![deny(missing_docs)]

mod columns;
mod error;
mod friction;
mod heading;
mod params;
mod patches;
mod platform;
mod types;

pub use columns::{FactitiousColumns, PaperColumns};
pub use error::Error;
pub use friction::{CoulombTerrain, LinearInParameters, Terrain};
pub use heading::Heading;
pub use params::{PARAMETER_RANGE, PlatformParams};
pub use patches::{Patch, PatchedTerrain};
pub use platform::{HeadingTerms, Platform};
pub use types::{Matrix2x5, Matrix3, Matrix5, Matrix5x2, Matrix5x3, Vector3, Vector5};
