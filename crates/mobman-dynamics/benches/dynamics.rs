//! Cost of the model terms at one state of the paper's robot.

use criterion::{Criterion, criterion_group, criterion_main};
use mobman_dynamics::{Robot, Vector8, Vector10};
use std::hint::black_box;

fn model(c: &mut Criterion) {
    let robot = Robot::default();
    let q = Vector10::from_column_slice(&[0.5, -0.5, 0.3, 0.0, 0.0, 0.2, 0.6, -0.4, 0.3, 0.1]);
    let w = Vector8::from_column_slice(&[0.3, 0.7, 0.2, 0.5, -0.4, 0.6, 0.3, 1.0]);
    let dq = robot.velocity(&q, &w);
    c.bench_function("full_model (M, C, D, F at one state)", |b| {
        b.iter(|| robot.full(black_box(&q), black_box(&dq)))
    });
    // The arm's coordinates (x, y, θ, q1..q5): the full ones without the wheel angles.
    let arm_coords = |v: &Vector10| Vector8::from_fn(|i, _| v[[0, 1, 2, 5, 6, 7, 8, 9][i]]);
    let (arm_q, arm_dq) = (arm_coords(&q), arm_coords(&dq));
    c.bench_function("full_model_arm_only (generated M, C, D)", |b| {
        b.iter(|| arm5r_model::dynamics(robot.arm(), 9.81, black_box(&arm_q), black_box(&arm_dq)))
    });
    c.bench_function(
        "reduced_model (M_c*, C_c*, D_c*, F_c*, B_e*, with the full model)",
        |b| b.iter(|| robot.reduced(black_box(&q), black_box(&w))),
    );
    c.bench_function("reduced_rate (exact Ṁ_c* and C_K)", |b| {
        b.iter(|| robot.reduced_rate(black_box(&q), black_box(&w)))
    });
}

criterion_group!(benches, model);
criterion_main!(benches);
