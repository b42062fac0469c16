//! Closed-loop behaviour docs/model.md promises (Controllers, Closed loop and integration), and
//! failures reported, not panics.

mod common;

use common::paper;
use mobman_controllers::{Circle, Square};
use mobman_ode::OdeError;
use mobman_sim::{Advice, Divergence, InvalidSetting, Sample, SimError, Solver};

fn run(sim: &common::Paper) -> Vec<Sample<5, 8>> {
    let mut samples = Vec::new();
    sim.run(|s| samples.push(s.clone())).unwrap();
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
    let at = |t: f64| samples[(t * 100.0).round() as usize].clone();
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
        Err(error) => {
            let SimError::Diverged {
                t,
                ref state,
                coordinates,
                ..
            } = error
            else {
                panic!("expected divergence, got {error}");
            };
            assert!(t > 0.0 && t < 5.0, "t = {t}");
            assert_eq!(state.len(), 19);
            assert_eq!(coordinates, 10);
            assert!(state.iter().all(|v| v.is_finite()));
            let message = error.to_string();
            assert_eq!(message.matches("t =").count(), 1, "{message}");
            // The message shows q, the first ten entries of the state.
            let q = message.split("(q = [").nth(1).expect("the state is shown");
            assert_eq!(q.split(", ").count(), 10, "{message}");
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
        Err(SimError::Invalid(InvalidSetting::Range { name, .. })) => {
            assert_eq!(name, "sample_period")
        }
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
        Err(SimError::Options(OdeError::InvalidOption { name, .. })) => assert_eq!(name, "dt"),
        other => panic!("expected an invalid step, got {other:?}"),
    }
}

/// No hidden budget: 4,000 s of the paper circle take about 150,000 step attempts, more than
/// the library's default budget of 100,000, which used to end such a run as "diverged".
#[test]
fn a_long_run_is_not_cut_short_by_a_step_budget() {
    let mut sim = paper(Box::new(Circle::new(10.0, 0.1).unwrap()), Solver::default());
    sim.duration = 4000.0;
    sim.sample_period = 50.0;
    let mut last = 0.0;
    let summary = sim.run(|s| last = s.t).unwrap();
    assert_eq!(last, 4000.0);
    let attempts = summary.stats.steps + summary.stats.rejected;
    assert!(attempts > 100_000, "{attempts} step attempts");
}

/// A blow-up, a collapsing step and a spent budget are told apart, each with its own advice
/// of the builder's right after the cause, and the time is said once, by the run's error.
#[test]
fn divergence_messages_differ_by_cause_and_do_not_repeat_the_time() {
    let causes = [
        OdeError::NonFinite { t: 1.25 },
        OdeError::StepSizeTooSmall { t: 1.25, h: 1e-15 },
        OdeError::TooManySteps {
            t: 1.25,
            steps: 100,
        },
    ];
    let advice = Advice {
        blow_up: " (BLOW-UP)".into(),
        step_collapse: "; COLLAPSE".into(),
    };
    let messages: Vec<String> = causes
        .into_iter()
        .map(|e| {
            let cause = Divergence::Solver(e);
            assert!(!cause.to_string().contains("1.25"), "{cause}");
            SimError::Diverged {
                t: 1.25,
                advice: advice.on(&cause).to_string(),
                cause,
                state: vec![0.0; 19],
                coordinates: 10,
            }
            .to_string()
        })
        .collect();
    for m in &messages {
        assert_eq!(m.matches("1.25").count(), 1, "{m}");
    }
    let state = " (q = [0.0000, 0.0000, 0.0000, 0.0000, 0.0000, 0.0000, 0.0000, 0.0000, 0.0000, \
                 0.0000])";
    let ends = [
        "NaN or infinite: the closed loop blows up (BLOW-UP)",
        "or a kink of the model that no boundary declares); COLLAPSE",
        "(`BdfOptions::max_steps`) ran out",
    ];
    for (m, end) in messages.iter().zip(ends) {
        assert!(m.ends_with(&format!("{end}{state}")), "{m}");
    }
}

/// The last sample is at the duration also where the period does not divide it, and the times
/// are the decimals of `k · period` (0.9, not 0.8999999999999999).
#[test]
fn sample_times_are_decimal_and_end_at_the_duration() {
    let mut sim = paper(Box::new(Circle::new(10.0, 0.1).unwrap()), Solver::default());
    sim.duration = 1.0;
    sim.sample_period = 0.3;
    assert_eq!(sim.sample_times(), [0.0, 0.3, 0.6, 0.9, 1.0]);
    sim.sample_period = 0.1;
    let times = sim.sample_times();
    assert_eq!(times.len(), 11);
    for (k, t) in times.iter().enumerate() {
        assert_eq!(t.to_string(), format!("{}", k as f64 / 10.0), "{t}");
    }
    assert_eq!(times[9], 0.9);
    sim.duration = 60.0;
    sim.sample_period = 0.01;
    let times = sim.sample_times();
    assert_eq!((times.len(), times[35], times[6000]), (6001, 0.35, 60.0));
    // A period without a short decimal: its multiples, the duration last.
    sim.duration = 1.0;
    sim.sample_period = 1.0 / 3.0;
    assert_eq!(sim.sample_times(), [0.0, 1.0 / 3.0, 2.0 * (1.0 / 3.0), 1.0]);
    // A period longer than the duration: the start and the end.
    sim.duration = 1e-12;
    assert_eq!(sim.sample_times(), [0.0, 1e-12]);
    let mut last = None;
    sim.run(|s| last = Some(s.t)).unwrap();
    assert_eq!(last, Some(1e-12));
}

/// RK4's samples come from its steps' continuous extension: the sample period neither shortens
/// the step nor changes the integration (the samples on the grid are the same numbers).
#[test]
fn the_rk4_step_does_not_depend_on_the_sample_period() {
    let mut sim = paper(
        Box::new(Circle::new(10.0, 0.1).unwrap()),
        Solver::Rk4 { step: 1e-4 },
    );
    sim.duration = 0.1;
    sim.sample_period = 0.01;
    let mut coarse = Vec::new();
    let coarse_stats = sim.run(|s| coarse.push(s.clone())).unwrap().stats;
    sim.sample_period = 3e-5;
    let mut fine = Vec::new();
    let fine_stats = sim.run(|s| fine.push(s.clone())).unwrap().stats;
    assert_eq!(coarse_stats.steps, 1000);
    assert_eq!(fine_stats.steps, coarse_stats.steps);
    assert_eq!(fine.len(), 3335);
    // 0.03 = 1000 · 3e-5 is on both sample grids and on the step grid.
    let at = |samples: &[Sample<5, 8>], t: f64| samples.iter().find(|s| s.t == t).unwrap().clone();
    assert_eq!(at(&coarse, 0.03), at(&fine, 0.03));
    assert_eq!(at(&coarse, 0.1), at(&fine, 0.1));
}

#[test]
fn a_held_command_shifted_equals_the_loop_evaluated_with_the_new_one() {
    // The plant is affine in its inputs: the warm restart at a tick shifts the old slope by
    // M_c*⁻¹ (Gᵀ B Δu, Δτ) instead of evaluating the loop again.
    use mobman_controllers::Command;
    use nalgebra::{SVector, Vector3};
    let mut sim = paper(Box::new(Circle::new(10.0, 0.1).unwrap()), Solver::default());
    sim.sensing = Some(mobman_sim::Sensing {
        rate: 1000.0,
        noise: mobman_sim::Noise::default(),
        seed: 1,
    });
    let closed_loop = sim.closed_loop();
    let mut z = sim.initial_state();
    for (i, v) in z.iter_mut().enumerate() {
        *v += 0.1 * (i as f64).sin();
    }
    let command = |u: [f64; 3], tau: [f64; 5]| Command::<5, 8> {
        u: Vector3::from(u),
        tau: SVector::from(tau),
        w_r: SVector::zeros(),
        saturated: false,
    };
    let old = command([3.0, -2.0, 0.0], [1.0, 20.0, -5.0, 2.0, 0.5]);
    let new = command([-7.0, 11.0, 0.0], [-3.0, 35.0, 4.0, -1.0, 0.2]);
    let mut shifted = vec![0.0; z.len()];
    closed_loop
        .evaluate(0.0, &z, 0, Some(&old), &mut shifted)
        .unwrap();
    closed_loop
        .shift_held(&z, &old, &new, &mut shifted)
        .unwrap();
    let mut fresh = vec![0.0; z.len()];
    closed_loop
        .evaluate(0.0, &z, 0, Some(&new), &mut fresh)
        .unwrap();
    for (a, b) in shifted.iter().zip(&fresh) {
        assert!(
            (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
            "{shifted:?} vs {fresh:?}"
        );
    }
    assert_ne!(shifted, vec![0.0; z.len()]);
}

/// The metrics are taken on a grid that coarser output does not change: the samples when the
/// period is at most 0.01 s, else the 0.01 s grid. A run written every 0.5 s (or 0.013 s, not a
/// multiple) has the metrics of the run written every 0.01 s, bit for bit; a finer output
/// refines them.
#[test]
fn coarser_output_leaves_the_metrics_as_they_are() {
    let mut sim = paper(Box::new(Circle::new(10.0, 0.1).unwrap()), Solver::default());
    sim.duration = 3.0;
    let mut metrics = |period: f64| {
        sim.sample_period = period;
        let mut samples = 0;
        let summary = sim.run(|_| samples += 1).unwrap();
        (summary.metrics, summary.controller_state, samples)
    };
    let (fine, state, n) = metrics(0.01);
    assert_eq!(n, 301);
    for period in [0.5, 0.013, 2.5] {
        let (coarse, coarse_state, _) = metrics(period);
        assert_eq!(coarse, fine, "sample period {period}");
        assert_eq!(coarse_state, state, "sample period {period}");
    }
    let (finer, _, n) = metrics(0.005);
    assert_eq!(n, 601);
    assert_ne!(finer, fine);
    assert!(finer.max_side_torque >= fine.max_side_torque);
}
