//! Random robots and states for the property tests.

use arm5r_model::ArmParams;
use mobman_dynamics::{Robot, Vector8, Vector10};
use proptest::prelude::*;
use rex_model::{Platform, PlatformParams, Terrain};

/// A robot with random positive parameters around the paper's.
pub fn robot() -> impl Strategy<Value = Robot> {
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
            Robot::new(Platform::new(platform).unwrap(), arm, Terrain::default()).unwrap()
        })
}

/// A random state `(q, w)`.
pub fn state() -> impl Strategy<Value = (Vector10, Vector8)> {
    (
        prop::array::uniform10(-3.0..3.0f64),
        prop::array::uniform8(-2.0..2.0f64),
    )
        .prop_map(|(q, w)| (Vector10::from(q), Vector8::from(w)))
}
