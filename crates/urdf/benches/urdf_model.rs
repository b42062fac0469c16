//! Cost of the UR5's model on the platform (robots/ur5.urdf on REX), at one state.

use std::path::Path;
use std::sync::Arc;

use criterion::{Criterion, criterion_group, criterion_main};
use mobman_dynamics::{Arm, Robot};
use mobman_urdf::{ChainSpec, UrdfArm};
use nalgebra::SVector;
use rex_model::{CoulombTerrain, Heading, Platform, PlatformParams};
use std::hint::black_box;

fn model(c: &mut Criterion) {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/ur5.urdf");
    let spec = ChainSpec {
        base_link: Some("base_link".into()),
        tip_link: Some("tool0".into()),
        mount: [0.1, 0.0, 0.3],
        ..ChainSpec::default()
    };
    let arm = Arc::new(UrdfArm::<6, 9>::load(&file, &spec).expect("robots/ur5.urdf loads"));
    let platform = Platform::new(PlatformParams::default()).expect("the default platform");
    let robot = Robot::<6, 9>::new(platform, arm.clone(), Arc::new(CoulombTerrain::default()));
    // The state of benches-baseline/pinocchio_urdf.cpp: q, and q̇ = (G η, q̇_r).
    let generalized = [0.5, -0.5, 0.3, 0.0, 0.0, 0.2, -1.1, 1.4, -1.7, -1.5, 0.4];
    let w = SVector::<f64, 9>::from_column_slice(&[0.3, 0.7, 0.2, 0.5, -0.4, 0.6, 0.3, 1.0, -0.8]);
    let q = Robot::<6, 9>::body(&generalized);
    let dq = robot.velocity(q[2], &w);
    let body_dq = Robot::<6, 9>::body(dq.as_slice());
    c.bench_function(
        "urdf_full_model (UR5 on REX: M, C, D, F, 11 coordinates)",
        |b| b.iter(|| robot.full(black_box(&generalized), black_box(dq.as_slice()))),
    );
    c.bench_function(
        "urdf_arm_only (UR5 numeric M, C, D on the moving base, 9 coordinates)",
        |b| b.iter(|| arm.dynamics(9.81, Heading::new(q[2]), black_box(&q), black_box(&body_dq))),
    );
    c.bench_function(
        "urdf_reduced_model (UR5 on REX: M_c*, C_c*, D_c*, F_c*, B_e*)",
        |b| b.iter(|| robot.reduced(black_box(&q), black_box(&w))),
    );
}

criterion_group!(benches, model);
criterion_main!(benches);
