//! The stepper contract shared by `Bdf` and `Rk4`: stop times are met exactly and never passed,
//! dense output agrees with the steps, a restart handles a jump of `f`, any state size works.

use mobman_ode::{Bdf, BdfOptions, FnSystem, OdeError, Rk4, Stepper, Tolerances};
use proptest::prelude::*;

/// `n` decoupled decays `y_i' = −(i + 1) y_i + u`, with a forcing `u` the test switches.
fn decays(u: f64) -> FnSystem<impl FnMut(f64, &[f64], &mut [f64])> {
    FnSystem(move |_t: f64, y: &[f64], dy: &mut [f64]| {
        for (i, (dy, y)) in dy.iter_mut().zip(y).enumerate() {
            *dy = -((i + 1) as f64) * y + u;
        }
    })
}

/// `y_i(t)` from `y_i(t0) = y0` under the forcing `u`.
fn decay_exact(i: usize, y0: f64, u: f64, t: f64) -> f64 {
    let lambda = (i + 1) as f64;
    u / lambda + (y0 - u / lambda) * (-lambda * t).exp()
}

fn options() -> BdfOptions {
    BdfOptions::new(Tolerances::new(1e-9, 1e-12))
}

/// Steps to each stop in turn; checks that no step passes a stop and the stop is hit exactly.
fn step_through<M: Stepper>(solver: &mut M, sys: &mut impl mobman_ode::OdeSystem, stops: &[f64]) {
    for &stop in stops {
        solver.set_stop_time(stop);
        while solver.t() < stop {
            let t_before = solver.t();
            let t = solver.step(sys).ok().expect("step");
            assert!(t > t_before && t <= stop, "{t_before} -> {t}, stop {stop}");
            assert_eq!(t, solver.t());
        }
        assert_eq!(solver.t(), stop);
    }
}

#[test]
fn stop_times_are_met_exactly_and_a_step_at_the_stop_is_an_error() {
    let stops = [1e-3, 0.1, 0.1 + 1e-9, 0.7, 3.0];
    let y0 = [1.0; 7];
    let mut sys = decays(0.0);
    let mut bdf = Bdf::new(&mut sys, 0.0, &y0, &options()).unwrap();
    step_through(&mut bdf, &mut sys, &stops);
    let mut rk4 = Rk4::new::<()>(0.0, &y0, 1e-3).unwrap();
    step_through(&mut rk4, &mut sys, &stops);
    for (i, (&b, &r)) in bdf.state().iter().zip(rk4.state()).enumerate() {
        let exact = decay_exact(i, 1.0, 0.0, 3.0);
        assert!((b - exact).abs() < 1e-8, "bdf {i}: {b} vs {exact}");
        assert!((r - exact).abs() < 1e-9, "rk4 {i}: {r} vs {exact}");
    }
    assert!(matches!(
        bdf.step(&mut sys),
        Err(OdeError::InvalidInterval { t0: 3.0, t1: 3.0 })
    ));
    assert!(matches!(
        rk4.step(&mut sys),
        Err(OdeError::InvalidInterval { .. })
    ));
}

#[test]
fn a_restart_after_a_jump_of_f_keeps_the_accuracy() {
    // The forcing switches from 0 to 2 at t = 1: a kink in y that the history must not smooth.
    let y0 = [1.0, -1.0, 0.5];
    let mut sys = decays(0.0);
    let mut solver = Bdf::new(&mut sys, 0.0, &y0, &options()).unwrap();
    step_through(&mut solver, &mut sys, &[1.0]);
    let y1 = solver.state().to_vec();
    let before = solver.stats();
    let mut sys = decays(2.0);
    solver.restart(&mut sys, 1.0, &y1).unwrap();
    // The restart evaluated f and the Jacobian, and the statistics go on.
    assert_eq!(solver.stats().jacobian_evals, before.jacobian_evals + 1);
    assert_eq!(solver.stats().steps, before.steps);
    step_through(&mut solver, &mut sys, &[4.0]);
    for (i, &y) in solver.state().iter().enumerate() {
        let exact = decay_exact(i, decay_exact(i, y0[i], 0.0, 1.0), 2.0, 3.0);
        assert!((y - exact).abs() < 1e-8, "{i}: {y} vs {exact}");
    }
}

/// Integrates the decays with the forcing `u = t0` on each of 100 pieces `[t0, t0 + 0.01]`,
/// restarting warm or in full at each; gives the largest error at the end and the work.
fn forced_pieces(warm: bool) -> (f64, mobman_ode::Stats) {
    let y0 = [1.0, -1.0, 0.5];
    let mut sys = decays(0.0);
    let mut solver = Bdf::new(&mut sys, 0.0, &y0, &options()).unwrap();
    let mut exact = y0;
    for k in 0..100 {
        let (t0, u) = (0.01 * k as f64, 0.01 * k as f64);
        if k > 0 {
            let y = solver.state().to_vec();
            let before = solver.stats();
            sys = decays(u);
            if warm {
                solver.restart_warm(&mut sys, t0, &y).unwrap();
                // One right-hand side (the first step's probe follows), no Jacobian.
                let after = solver.stats();
                assert_eq!(after.rhs_evals, before.rhs_evals + 1);
                assert_eq!(after.jacobian_evals, before.jacobian_evals);
            } else {
                solver.restart(&mut sys, t0, &y).unwrap();
            }
        }
        step_through(&mut solver, &mut sys, &[t0 + 0.01]);
        for (i, e) in exact.iter_mut().enumerate() {
            *e = decay_exact(i, *e, u, 0.01);
        }
    }
    let error = solver
        .state()
        .iter()
        .zip(exact)
        .map(|(y, e)| (y - e).abs())
        .fold(0.0, f64::max);
    (error, solver.stats())
}

#[test]
fn a_warm_restart_takes_the_steps_of_a_full_one_without_its_jacobians() {
    let (warm, warm_stats) = forced_pieces(true);
    let (full, full_stats) = forced_pieces(false);
    eprintln!("warm {warm:e} {warm_stats:?}\nfull {full:e} {full_stats:?}");
    assert_eq!(warm_stats.jacobian_evals, 1);
    assert_eq!(full_stats.jacobian_evals, 100);
    // The Jacobian is constant, so keeping it changes nothing but the work.
    assert_eq!(warm, full);
    assert_eq!(warm_stats.steps, full_stats.steps);
    assert_eq!(warm_stats.rhs_evals, full_stats.rhs_evals);
}

#[test]
fn the_step_budget_starts_again_at_each_stop_time() {
    let opts = BdfOptions {
        max_steps: 40,
        ..options()
    };
    let mut sys = decays(0.0);
    let mut solver = Bdf::new(&mut sys, 0.0, &[1.0], &opts).unwrap();
    // 100 stops of 0.01, a handful of steps each: far more than 40 steps in all.
    let stops: Vec<f64> = (1..=100).map(|i| 0.01 * i as f64).collect();
    step_through(&mut solver, &mut sys, &stops);
    assert!(solver.stats().steps > 40, "{:?}", solver.stats());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// Dense output anywhere in the last step is within the tolerance of the exact solution
    /// and exact at the step's end, for any state size from 1 to 8.
    #[test]
    fn dense_output_follows_the_solution(n in 1usize..=8, theta in 0.0..1.0f64, t_end in 0.05..2.0f64) {
        let y0 = vec![1.0; n];
        let mut sys = decays(0.5);
        let mut solver = Bdf::new(&mut sys, 0.0, &y0, &options()).unwrap();
        solver.set_stop_time(t_end);
        let mut t_prev = 0.0;
        let mut out = vec![0.0; n];
        while solver.t() < t_end {
            t_prev = solver.t();
            solver.step(&mut sys).unwrap();
        }
        solver.interpolate(t_end, &mut out);
        prop_assert_eq!(&out[..], solver.state());
        let t = t_prev + theta * (t_end - t_prev);
        solver.interpolate(t, &mut out);
        for (i, y) in out.iter().enumerate() {
            let exact = decay_exact(i, 1.0, 0.5, t);
            prop_assert!((y - exact).abs() < 1e-7, "{} at {}: {} vs {}", i, t, y, exact);
        }
    }
}
