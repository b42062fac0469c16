//! Cost of the model terms at one state of the paper's robot.

use criterion::{Criterion, criterion_group, criterion_main};
use mobman_dynamics::{FullModel, Robot5R};
use nalgebra::SVector;
use rex_model::Heading;
use std::hint::black_box;

fn model(c: &mut Criterion) {
    let robot = Robot5R::default();
    let q = SVector::<f64, 8>::from_column_slice(&[0.5, -0.5, 0.3, 0.2, 0.6, -0.4, 0.3, 0.1]);
    let w = SVector::<f64, 8>::from_column_slice(&[0.3, 0.7, 0.2, 0.5, -0.4, 0.6, 0.3, 1.0]);
    let generalized = [0.5, -0.5, 0.3, 0.0, 0.0, 0.2, 0.6, -0.4, 0.3, 0.1];
    let dq = robot.velocity(q[2], &w);
    let body_dq = Robot5R::body(dq.as_slice());
    c.bench_function("full_model (M, C, D, F at one state)", |b| {
        b.iter(|| robot.full(black_box(&generalized), black_box(dq.as_slice())))
    });
    let mut full = FullModel::zeros(10);
    c.bench_function(
        "full_model_into (the same, into terms allocated once)",
        |b| {
            b.iter(|| {
                robot.full_into(
                    black_box(&generalized),
                    black_box(dq.as_slice()),
                    black_box(&mut full),
                )
            })
        },
    );
    c.bench_function("full_model_arm_only (generated M, C, D)", |b| {
        b.iter(|| {
            robot
                .arm()
                .dynamics(9.81, Heading::new(q[2]), black_box(&q), black_box(&body_dq))
        })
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
