//! The assembled model of the REX platform carrying a 5R arm: the full ten-coordinate model
//! `M q̈ + C q̇ + D + F = B_e u + Aᵀλ` (spec §4) and the reduced model in auxiliary velocities
//! `M_c* ẇ + C_c* w + D_c* + F_c* = B_c* u` (spec §5).
//!
//! A [`Robot`] joins a [`rex_model::Platform`], the arm's [`arm5r_model::ArmParams`] and the
//! [`rex_model::Terrain`]; it is immutable and `Sync`, so simulations running in parallel share
//! one. [`Robot::full`] gives [`FullModel`] (M, C, D, F) and [`Robot::reduced`] gives
//! [`Reduced`] (M_c*, C_c*, D_c*, F_c*, B_e*); [`Robot::reduced_rate`] gives the exact `Ṁ_c*` and
//! the correction matrix C_K, which vanishes identically. Nothing on these paths allocates.
//!
//! ```
//! use mobman_dynamics::{Robot, Vector10, Vector8};
//!
//! let robot = Robot::default();
//! let q = Vector10::from_column_slice(&[0.5, -0.5, 0.3, 0.0, 0.0, 0.1, 0.5, 0.1, 0.1, 0.3]);
//! let w = Vector8::from_column_slice(&[0.4, 0.6, -0.05, 0.2, 0.0, 0.0, 0.0, 0.1]);
//! let r = robot.reduced(&q, &w);
//! let rate = robot.reduced_rate(&q, &w);
//! // Property (25) of the paper: Ṁ_c* = (C_c* + C_K) + (C_c* + C_K)ᵀ, with C_K = 0.
//! let c = r.c_c + rate.c_k;
//! assert!((rate.m_c_dot - c - c.transpose()).norm() < 1e-9);
//! assert!(rate.c_k.norm() < 1e-9);
//! assert!(r.m_c.cholesky().is_some());
//! ```
#![deny(missing_docs)]

mod error;
mod reduced;
mod robot;
mod types;

pub use error::Error;
pub use reduced::{Reduced, ReducedRate};
pub use robot::{FullModel, Robot};
pub use types::{Matrix8, Matrix8x2, Matrix10, Matrix10x8, Vector8, Vector10};
