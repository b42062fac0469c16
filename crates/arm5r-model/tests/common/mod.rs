//! Test-only numeric models of the arm, written from docs/model.md, The arm without the symbolic derivation,
//! and the proptest strategies the tests share.
#![allow(dead_code)] // each test binary uses its own part

pub mod chain;
pub mod dual;
pub mod jacobian;
pub mod rnea;

use arm5r_model::{ArmParams, Matrix8, Vector8};
use proptest::prelude::*;

/// The arm's coordinates `(x, y, θ, q1..q5)`.
pub const N: usize = 8;

/// Random positive geometry and masses, and a mount anywhere near the platform's centre.
pub fn arm_params() -> impl Strategy<Value = ArmParams> {
    (
        prop::array::uniform3(-0.5..0.5f64),
        prop::array::uniform4(0.1..2.0f64),
        prop::array::uniform4(0.1..5.0f64),
        prop::array::uniform3(0.05..1.0f64),
    )
        .prop_map(
            |(mount, link_lengths, link_masses, gripper_box)| ArmParams {
                mount,
                link_lengths,
                link_masses,
                gripper_box,
            },
        )
}

/// Any configuration: base anywhere, every angle over more than a full turn.
pub fn coordinates() -> impl Strategy<Value = [f64; N]> {
    prop::array::uniform8(-4.0..4.0f64)
}

pub fn rates() -> impl Strategy<Value = [f64; N]> {
    prop::array::uniform8(-3.0..3.0f64)
}

pub fn gravity() -> impl Strategy<Value = f64> {
    1.0..20.0f64
}

pub fn vector(v: &[f64; N]) -> Vector8 {
    Vector8::from_column_slice(v)
}

pub fn matrix(m: &[[f64; N]; N]) -> Matrix8 {
    Matrix8::from_fn(|i, j| m[i][j])
}

/// max |a - b| relative to the size of `b` (absolute below 1).
pub fn relative_error<const R: usize, const C: usize>(
    a: &nalgebra::SMatrix<f64, R, C>,
    b: &nalgebra::SMatrix<f64, R, C>,
) -> f64 {
    (a - b).amax() / b.amax().max(1.0)
}
