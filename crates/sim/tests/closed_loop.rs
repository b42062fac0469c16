//! Closed-loop behaviour the spec promises (§6.3, §7, §8), and failures reported, not panics.

mod common;

use common::paper;
use mobman_controllers::{Circle, Square};
use mobman_sim::{Sample, SimError, Solver};

fn run(sim: &common::Paper) -> Vec<Sample<5, 8>> {
    let mut samples = Vec::new();
    sim.run(|s| samples.push(*s)).unwrap();
    samples
}

#[test]
fn velocity_errors_decay_as_the_error_equation_says() {
    // V = ½ eᵀ M_c* e obeys V̇ = −eᵀ K_d e ≤ −(2 k_d / λ_max(M_c*)) V.
    let mut sim = paper(Box::new(Circle::new(10.0, 0.1).unwrap()), Solver::default());
    sim.duration = 3.0;
    let samples = run(&sim);
    let lyapunov = |s: &Sample<5, 8>| {
        let m_c = sim.plant.reduced(&s.q, &s.w).m_c;
        (0.5 * s.e().transpose() * m_c * s.e())[(0, 0)]
    };
    let lambda_max = samples
        .iter()
        .map(|s| {
            sim.plant
                .reduced(&s.q, &s.w)
                .m_c
                .symmetric_eigenvalues()
                .max()
        })
        .fold(0.0, f64::max);
    let rate = 2.0 * 300.0 / (lambda_max * 1.001);
    let mut previous = lyapunov(&samples[0]);
    assert!(
        previous > 1.0,
        "the run should start with a velocity error, V(0) = {previous}"
    );
    for pair in samples.windows(2) {
        let v = lyapunov(&pair[1]);
        let bound = previous * (-rate * (pair[1].t - pair[0].t)).exp();
        assert!(
            v <= bound * (1.0 + 1e-6) + 1e-18,
            "t = {}: V = {v:e} > bound {bound:e}",
            pair[1].t
        );
        previous = v;
    }
    let v0 = lyapunov(&samples[0]);
    assert!(previous < v0 * (-rate * 3.0).exp(), "V(3 s) = {previous:e}");
}

#[test]
fn the_factitious_input_stays_zero_and_the_circle_converges() {
    let sim = paper(Box::new(Circle::new(10.0, 0.1).unwrap()), Solver::default());
    let samples = run(&sim);
    let max_u3 = samples.iter().map(|s| s.u[2].abs()).fold(0.0, f64::max);
    assert!(max_u3 < 1e-10, "max |u3| = {max_u3:e}");
    let late = samples.iter().filter(|s| s.t >= 30.0);
    let worst = late
        .map(|s| s.platform_errors[0].hypot(s.platform_errors[1]))
        .fold(0.0, f64::max);
    assert!(worst < 0.05, "position error after 30 s up to {worst} m");
}

#[test]
fn the_square_shows_an_impulse_at_each_corner() {
    let sim = paper(Box::new(Square::new(10.0, 1.0).unwrap()), Solver::default());
    let samples = run(&sim);
    let at = |t: f64| samples[(t * 100.0).round() as usize];
    for corner in [10.0, 20.0, 30.0, 40.0] {
        let before = at(corner - 0.01).platform_errors[2].abs();
        let after = at(corner).platform_errors[2].abs();
        assert!(
            before < 0.05 && after > 1.4,
            "corner {corner}: |θ_e| {before} → {after}"
        );
        let max_u3 = samples.iter().map(|s| s.u[2].abs()).fold(0.0, f64::max);
        assert!(max_u3 < 1e-10);
    }
}

#[test]
fn fixed_step_rk4_agrees_with_bdf() {
    let mut bdf = paper(Box::new(Circle::new(10.0, 0.1).unwrap()), Solver::default());
    bdf.duration = 2.0;
    let mut rk4 = paper(
        Box::new(Circle::new(10.0, 0.1).unwrap()),
        Solver::Rk4 { step: 2e-5 },
    );
    rk4.duration = 2.0;
    let (a, b) = (run(&bdf), run(&rk4));
    assert_eq!(a.len(), b.len());
    // Ten times BDF's rtol of 1e-7, relative to each coordinate: the wheel angles reach 14 rad.
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.t, y.t);
        for (i, (ours, theirs)) in x.q.iter().zip(y.q.iter()).enumerate() {
            assert!(
                (ours - theirs).abs() < 1e-6 * (1.0 + theirs.abs()),
                "t = {}: q[{i}] {ours} (BDF) vs {theirs} (RK4)",
                x.t
            );
        }
    }
}

#[test]
fn an_explicit_step_beyond_the_stiffness_limit_is_reported_as_divergence() {
    let mut sim = paper(
        Box::new(Circle::new(10.0, 0.1).unwrap()),
        Solver::Rk4 { step: 2e-3 },
    );
    sim.duration = 5.0;
    match sim.run(|_| {}) {
        Err(SimError::Diverged { t, cause, state }) => {
            assert!(t > 0.0 && t < 5.0, "t = {t}");
            assert!(!cause.to_string().is_empty());
            assert_eq!(state.len(), 19);
            assert!(state.iter().all(|v| v.is_finite()));
        }
        other => panic!("expected divergence, got {other:?}"),
    }
}

#[test]
fn identical_input_gives_identical_output() {
    let mut sim = paper(Box::new(Square::new(10.0, 1.0).unwrap()), Solver::default());
    sim.duration = 12.0;
    let (a, b) = (run(&sim), run(&sim));
    assert!(a.iter().zip(&b).all(|(x, y)| x == y));
}

/// Every sample time gets one sample, in order (times within round-off), also where the controller ticks at 20 kHz
/// and the solver stops 10,000 times; a diverging run is an error.
#[test]
fn samples_come_once_each_in_order_through_ticks_and_divergence() {
    let mut sampled = paper(Box::new(Circle::new(10.0, 0.1).unwrap()), Solver::default());
    sampled.duration = 0.5;
    sampled.sensing = Some(mobman_sim::Sensing {
        rate: 20_000.0,
        noise: mobman_sim::Noise {
            velocities: 1e-3,
            ..Default::default()
        },
        seed: 3,
    });
    for solver in [Solver::default(), Solver::Rk4 { step: 2e-5 }] {
        sampled.solver = solver;
        let mut times = Vec::new();
        sampled.run(|s| times.push(s.t)).unwrap();
        // A sample within round-off of a tick is taken at the tick.
        let expected = sampled.sample_times();
        assert_eq!(times.len(), expected.len(), "{solver:?}");
        for (t, e) in times.iter().zip(&expected) {
            assert!((t - e).abs() <= 1e-9 * e.max(1.0), "{solver:?}: {t} vs {e}");
        }
    }

    let mut diverging = paper(
        Box::new(Circle::new(10.0, 0.1).unwrap()),
        Solver::Rk4 { step: 2e-3 },
    );
    diverging.duration = 5.0;
    diverging.sample_period = 1e-3;
    assert!(matches!(
        diverging.run(|_| {}),
        Err(SimError::Diverged { .. })
    ));
}

#[test]
fn bad_setups_are_errors() {
    let mut sim = paper(Box::new(Circle::new(10.0, 0.1).unwrap()), Solver::default());
    sim.sample_period = 0.0;
    match sim.run(|_| {}) {
        Err(SimError::Invalid(e)) => assert_eq!(e.name, "output.sample_period"),
        other => panic!("expected an invalid sample period, got {other:?}"),
    }
    sim.sample_period = 0.01;
    sim.solver = Solver::Bdf {
        rtol: -1.0,
        atol: 1e-9,
        max_step: 1.0,
    };
    assert!(matches!(sim.run(|_| {}), Err(SimError::Options(_))));
    sim.solver = Solver::Rk4 { step: f64::NAN };
    match sim.run(|_| {}) {
        Err(SimError::Invalid(e)) => assert_eq!(e.name, "solver.step"),
        other => panic!("expected an invalid step, got {other:?}"),
    }
}
