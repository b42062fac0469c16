//! One tick of the paper's controller (5R, `K_d = 100 M_c*`, 1 kHz): what a robot's loop pays
//! per call of `Controller::step`.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use mobman_controllers::{Circle, Damping, FactitiousForce};
use mobman_sim::Solver;

fn controller_step(c: &mut Criterion) {
    let mut sim = common::paper(Box::new(Circle::new(10.0, 0.1).unwrap()), Solver::default());
    sim.controller.laws.dynamic =
        Box::new(FactitiousForce::with_damping(Damping::Inertia(100.0)).unwrap());
    let controller = &sim.controller;
    let mut state = controller.initial_state();
    // Off the path, moving: q = (x, y, θ, φ1, φ2, q1..q5) and its rates.
    let q = [0.6, -0.4, 0.1, 3.0, 3.2, 0.2, 0.5, 0.1, 0.1, 0.3];
    let dq = [0.9, 0.1, 0.05, 7.0, 8.0, 0.4, 0.0, 0.0, 0.0, 0.0];
    let mut t = 0.0;
    c.bench_function("controller_step (5R, kd_inertia, one tick)", |b| {
        b.iter(|| {
            t += 1e-3;
            controller
                .step(&mut state, t, std::hint::black_box(&q), &dq)
                .unwrap()
        })
    });
}

criterion_group!(benches, controller_step);
criterion_main!(benches);
