//! The fixed-step classic Runge–Kutta integrator: order of convergence, exact sample times,
//! and its stability limit on a stiff problem.

mod common;

use common::{Fixed, rk4_fixed};
use mobman_ode::OdeError;
use nalgebra::SVector;
use proptest::prelude::*;
use std::ops::ControlFlow;

fn oscillator() -> Fixed<2, impl FnMut(f64, &SVector<f64, 2>) -> SVector<f64, 2>> {
    Fixed(|_t: f64, y: &SVector<f64, 2>| SVector::from([y[1], -y[0]]))
}

fn exact(t: f64) -> SVector<f64, 2> {
    SVector::from([t.cos(), -t.sin()])
}

/// Largest error over the samples and at the end, with the number of steps taken.
fn rk4_error(dt: f64, samples: &[f64]) -> (f64, usize) {
    let mut worst = 0.0_f64;
    let (y, stats) = rk4_fixed(
        &mut oscillator(),
        0.0,
        exact(0.0),
        10.0,
        dt,
        samples,
        |t, y| {
            worst = worst.max((y - exact(t)).amax());
            ControlFlow::Continue(())
        },
    )
    .unwrap();
    (worst.max((y - exact(10.0)).amax()), stats.steps)
}

#[test]
fn halving_the_step_divides_the_error_by_16() {
    let errors: Vec<f64> = [0.1, 0.05, 0.025]
        .iter()
        .map(|&dt| rk4_error(dt, &[]).0)
        .collect();
    eprintln!("RK4 errors {errors:?}");
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!(
            (14.0..18.0).contains(&ratio),
            "ratio {ratio}, errors {errors:?}"
        );
    }
}

#[test]
fn off_grid_samples_are_hit_exactly_without_losing_order() {
    let samples: Vec<f64> = (0..30).map(|i| 0.333 * i as f64).collect();
    let mut seen = Vec::new();
    rk4_fixed(
        &mut oscillator(),
        0.0,
        exact(0.0),
        10.0,
        0.1,
        &samples,
        |t, _y| {
            seen.push(t);
            ControlFlow::Continue(())
        },
    )
    .unwrap();
    assert_eq!(seen, samples);
    let (coarse, steps) = rk4_error(0.1, &samples);
    let (fine, _) = rk4_error(0.05, &samples);
    assert!(
        (14.0..18.0).contains(&(coarse / fine)),
        "{coarse:e} {fine:e}"
    );
    // 100 grid steps plus one extra per sample strictly between grid points.
    assert!((100..=130).contains(&steps), "{steps}");
    // The grid does not drift: the error matches the sample-free run closely.
    let (plain, plain_steps) = rk4_error(0.1, &[]);
    assert_eq!(plain_steps, 100);
    assert!(
        (coarse / plain - 1.0).abs() < 0.5,
        "{coarse:e} vs {plain:e}"
    );
}

#[test]
fn samples_at_the_ends_get_the_exact_states() {
    let y0 = exact(0.0);
    let mut seen = Vec::new();
    let (y, stats) = rk4_fixed(
        &mut oscillator(),
        0.0,
        y0,
        1.05,
        0.1,
        &[0.0, 1.05],
        |t, y| {
            seen.push((t, *y));
            ControlFlow::Continue(())
        },
    )
    .unwrap();
    assert_eq!(seen, vec![(0.0, y0), (1.05, y)]);
    assert_eq!(stats.steps, 11);
    assert_eq!(stats.rhs_evals, 44);
    assert!((y - exact(1.05)).amax() < 1e-5);
}

#[test]
fn stability_limit_on_a_stiff_problem() {
    let lambda = 1e4;
    let pr = || {
        Fixed(move |t: f64, y: &SVector<f64, 1>| {
            SVector::from([-lambda * (y[0] - t.cos()) - t.sin()])
        })
    };
    let ignore = |_t: f64, _y: &SVector<f64, 1>| ControlFlow::Continue(());
    let y0 = SVector::from([1.0]);
    // dt·λ = 2 < 2.78: stable and accurate.
    let (y, _) = rk4_fixed(&mut pr(), 0.0, y0, 1.0, 2e-4, &[], ignore).unwrap();
    assert!((y[0] - 1f64.cos()).abs() < 1e-8, "{y}");
    // dt·λ = 10: the amplification 291 per step overflows long before t = 1.
    match rk4_fixed(&mut pr(), 0.0, y0, 1.0, 1e-3, &[], ignore) {
        Err(OdeError::NonFinite { t }) => assert!(t > 0.0 && t < 1.0, "{t}"),
        other => panic!("expected NonFinite, got {other:?}"),
    }
}

#[test]
fn break_stops_at_the_sample() {
    let mut calls = 0;
    let (y, stats) = rk4_fixed(
        &mut oscillator(),
        0.0,
        exact(0.0),
        10.0,
        0.1,
        &[0.5, 1.0, 2.0],
        |t, _y| {
            calls += 1;
            if t >= 1.0 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        },
    )
    .unwrap();
    assert_eq!(calls, 2);
    assert_eq!(stats.steps, 10);
    assert!((y - exact(1.0)).amax() < 1e-6);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Any interval and step reaches `t1` exactly, on a grid of `ceil((t1 − t0)/dt)` steps.
    #[test]
    fn ends_exactly_at_t1(t0 in -100.0..100.0f64, length in 1e-3..10.0f64, dt in 1e-3..1.0f64) {
        let t1 = t0 + length;
        prop_assume!(t1 > t0);
        let mut last = f64::NAN;
        let (_, stats) = rk4_fixed(&mut oscillator(), t0, exact(0.0), t1, dt, &[t1], |t, _y| {
            last = t;
            ControlFlow::Continue(())
        })
        .unwrap();
        prop_assert_eq!(last, t1);
        let grid_steps = ((t1 - t0) / dt).ceil() as usize;
        prop_assert!(stats.steps.abs_diff(grid_steps) <= 1, "{} vs {}", stats.steps, grid_steps);
    }
}
