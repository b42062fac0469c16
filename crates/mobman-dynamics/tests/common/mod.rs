//! Random robots and states for the property tests.

use std::sync::Arc;

use arm5r_model::ArmParams;
use mobman_dynamics::{Arm5R, Robot5R};
use nalgebra::SVector;
use proptest::prelude::*;
use rex_model::{CoulombTerrain, Platform, PlatformParams};

/// Body coordinates or reduced velocities of the 5R robot.
pub type Vector8 = SVector<f64, 8>;

/// A robot with random positive parameters around the paper's.
pub fn robot() -> impl Strategy<Value = Robot5R> {
    (
        prop::array::uniform8(0.5..2.0f64),
        prop::array::uniform4(0.2..1.5f64),
        prop::array::uniform4(0.3..4.0f64),
        prop::array::uniform3(0.1..0.6f64),
        prop::array::uniform3(-0.3..0.3f64),
    )
        .prop_map(|(p, l, m, b, mount)| {
            let d = PlatformParams::default();
            let platform = PlatformParams {
                mass: d.mass * p[0],
                wheel_mass: d.wheel_mass * p[1],
                inertia_z: d.inertia_z * p[2],
                wheel_inertia_z: d.wheel_inertia_z * p[3],
                wheel_radius: d.wheel_radius * p[4],
                half_width: d.half_width * p[5],
                front_axle_distance: d.front_axle_distance * p[6],
                rear_axle_distance: d.rear_axle_distance * p[7],
            };
            let arm = ArmParams {
                mount,
                link_lengths: l,
                link_masses: m,
                gripper_box: b,
            };
            Robot5R::new(
                Platform::new(platform).unwrap(),
                Arc::new(Arm5R::new(arm).unwrap()),
                Arc::new(CoulombTerrain::default()),
            )
        })
}

/// A random state: body coordinates `(x, y, θ, q1..q5)`, wheel angles and reduced velocities.
pub fn state() -> impl Strategy<Value = (Vector8, [f64; 2], Vector8)> {
    (
        prop::array::uniform8(-3.0..3.0f64),
        prop::array::uniform2(-3.0..3.0f64),
        prop::array::uniform8(-2.0..2.0f64),
    )
        .prop_map(|(q, wheels, w)| (Vector8::from(q), wheels, Vector8::from(w)))
}

/// The generalized coordinates `(x, y, θ, φ1, φ2, q1..q5)` of body coordinates and wheels.
pub fn generalized(q: &Vector8, wheels: [f64; 2]) -> Vec<f64> {
    let mut g = q.as_slice()[..3].to_vec();
    g.extend_from_slice(&wheels);
    g.extend_from_slice(&q.as_slice()[3..]);
    g
}
