//! The whole 60 s paper circle (docs/model.md, Controllers: Desired motions), as `mobman run --no-plots` integrates it.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use mobman_controllers::{Circle, Damping, FactitiousForce};
use mobman_sim::{Noise, Pair, Sensing, Solver};

fn paper_circle(c: &mut Criterion) {
    let sim = common::paper(Box::new(Circle::new(10.0, 0.1).unwrap()), Solver::default());
    let mut group = c.benchmark_group("sim");
    group.sample_size(20);
    group.bench_function(
        "paper_circle (60 s, BDF rtol 1e-7, samples at 100 Hz)",
        |b| b.iter(|| sim.run(|s| assert!(s.t.is_finite())).unwrap()),
    );
    let closed_loop = sim.closed_loop();
    let z = sim.initial_state();
    let mut dz = vec![0.0; z.len()];
    group.bench_function("paper_circle_rhs (one closed-loop evaluation)", |b| {
        b.iter(|| {
            closed_loop
                .evaluate(1.0, std::hint::black_box(&z), 0, None, &mut dz)
                .unwrap()
        })
    });
    group.finish();
}

/// The 60 s paper circle with a 1 kHz controller on `studies/circle-sampled.toml`'s noise, at
/// the scalar kd = 20 (stable at 1 kHz) and at `kd_inertia = 20`, with the BDF (the default
/// before) and Dormand–Prince 5(4) (the default for sampled-data control now).
fn sampled_1khz_circle(c: &mut Criterion) {
    let mut group = c.benchmark_group("sampled_1khz_circle");
    group.sample_size(10);
    for (gain, damping) in [
        ("kd 20", Damping::Scalar(20.0)),
        ("kd_inertia 20", Damping::Inertia(20.0)),
    ] {
        for (method, solver) in [
            ("bdf", Solver::default()),
            ("dopri5", explicit(Pair::DormandPrince54)),
            ("rk43", explicit(Pair::Rk4Fsal43)),
        ] {
            let mut sim = common::paper(Box::new(Circle::new(10.0, 0.1).unwrap()), solver);
            sim.controller.laws.dynamic =
                Box::new(FactitiousForce::with_damping(damping.clone()).unwrap());
            sim.sensing = Some(Sensing {
                rate: 1000.0,
                noise: Noise {
                    position: 0.002,
                    heading: 0.002,
                    joints: 0.001,
                    velocities: 0.0,
                },
                seed: 1,
            });
            group.bench_function(format!("{gain}, {method}"), |b| {
                b.iter(|| sim.run(|s| assert!(s.t.is_finite())).unwrap())
            });
        }
    }
    group.finish();
}

/// An explicit pair at the default tolerances.
fn explicit(pair: Pair) -> Solver {
    Solver::Explicit {
        pair,
        rtol: Solver::DEFAULT_RTOL,
        atol: Solver::DEFAULT_ATOL,
        max_step: Solver::DEFAULT_MAX_STEP,
    }
}

criterion_group!(benches, paper_circle, sampled_1khz_circle);
criterion_main!(benches);
