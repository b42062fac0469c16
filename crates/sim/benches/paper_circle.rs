//! The whole 60 s paper circle (docs/model.md, Controllers: Desired motions), as `mobman run --no-plots` integrates it.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use mobman_controllers::Circle;
use mobman_sim::Solver;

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

criterion_group!(benches, paper_circle);
criterion_main!(benches);
