//! Accuracy of the adaptive integrators on non-stiff problems with exact solutions, and the
//! contract of sample times (dense output).

mod common;

use common::{Fixed, bdf};
use mobman_ode::{BdfOptions, OdeError, OdeSystem, Stats, Tolerances};
use nalgebra::SVector;
use proptest::prelude::*;
use std::convert::Infallible;
use std::ops::ControlFlow;

type Integrator<const N: usize, S> =
    fn(
        &mut S,
        f64,
        SVector<f64, N>,
        f64,
        &[f64],
        &BdfOptions,
        &mut dyn FnMut(f64, &SVector<f64, N>) -> ControlFlow<()>,
    ) -> Result<(SVector<f64, N>, Stats), OdeError<<S as OdeSystem>::Error>>;

fn with_bdf<const N: usize, S: OdeSystem>(
    sys: &mut S,
    t0: f64,
    y0: SVector<f64, N>,
    t1: f64,
    samples: &[f64],
    opts: &BdfOptions,
    on_sample: &mut dyn FnMut(f64, &SVector<f64, N>) -> ControlFlow<()>,
) -> Result<(SVector<f64, N>, Stats), OdeError<S::Error>> {
    bdf(sys, t0, y0, t1, samples, opts, on_sample)
}

fn decay(lambda: f64) -> Fixed<1, impl FnMut(f64, &SVector<f64, 1>) -> SVector<f64, 1>> {
    Fixed(move |_t: f64, y: &SVector<f64, 1>| -lambda * y)
}

/// Harmonic oscillator `x'' = −ω² x` as a rotation of `(x, v/ω)`.
fn oscillator(omega: f64) -> Fixed<2, impl FnMut(f64, &SVector<f64, 2>) -> SVector<f64, 2>> {
    Fixed(move |_t: f64, y: &SVector<f64, 2>| SVector::from([y[1], -omega * omega * y[0]]))
}

fn oscillator_exact(omega: f64, t: f64) -> SVector<f64, 2> {
    SVector::from([(omega * t).cos(), -omega * (omega * t).sin()])
}

fn grid(t0: f64, t1: f64, n: usize) -> Vec<f64> {
    (0..=n)
        .map(|i| t0 + (t1 - t0) * i as f64 / n as f64)
        .collect()
}

/// Largest error over the samples and the end, in units of `rtol·max|y| + atol`, with the
/// final stats.
fn worst_error<const N: usize, S: OdeSystem<Error = Infallible>>(
    integrate: Integrator<N, S>,
    sys: &mut S,
    exact: impl Fn(f64) -> SVector<f64, N>,
    t1: f64,
    tol: Tolerances,
) -> (f64, Stats) {
    let samples = grid(0.0, t1, 400);
    let opts = BdfOptions::new(tol);
    let mut worst = 0.0_f64;
    let mut record = |t: f64, y: &SVector<f64, N>| {
        let y_exact = exact(t);
        let unit = tol.rtol * y_exact.amax() + tol.atol;
        worst = worst.max((y - y_exact).amax() / unit);
        ControlFlow::Continue(())
    };
    let (y, stats) = integrate(sys, 0.0, exact(0.0), t1, &samples, &opts, &mut record).unwrap();
    let y_exact = exact(t1);
    worst = worst.max((y - y_exact).amax() / (tol.rtol * y_exact.amax() + tol.atol));
    (worst, stats)
}

#[test]
fn exponential_decay_matches_the_exact_solution() {
    let exact = |t: f64| SVector::from([(-t).exp()]);
    for tol in [Tolerances::new(1e-6, 1e-9), Tolerances::new(1e-8, 1e-12)] {
        let (worst, stats) = worst_error(with_bdf, &mut decay(1.0), exact, 10.0, tol);
        eprintln!("bdf decay {tol:?}: {worst:.2} tol units, {stats:?}");
        assert!(worst < 60.0, "bdf: {worst}");
    }
}

#[test]
fn harmonic_oscillator_matches_the_rotation() {
    let omega = 2.0;
    let exact = |t: f64| oscillator_exact(omega, t);
    for tol in [Tolerances::new(1e-6, 1e-9), Tolerances::new(1e-8, 1e-11)] {
        let (worst, stats) = worst_error(with_bdf, &mut oscillator(omega), exact, 20.0, tol);
        eprintln!("bdf oscillator {tol:?}: {worst:.2} tol units, {stats:?}");
        assert!(worst < 400.0, "bdf: {worst}");
        assert!(stats.steps < 3000, "{stats:?}");
    }
}

#[test]
fn tightening_rtol_by_100_reduces_the_error() {
    let omega = 1.0;
    let exact = |t: f64| oscillator_exact(omega, t);
    {
        let integrate = with_bdf;
        let mut error = [0.0; 2];
        for (e, rtol) in error.iter_mut().zip([1e-5, 1e-7]) {
            let tol = Tolerances::new(rtol, 1e-14);
            let (worst, _) = worst_error(integrate, &mut oscillator(omega), exact, 10.0, tol);
            *e = worst * rtol;
        }
        eprintln!("errors at rtol 1e-5, 1e-7: {error:?}");
        assert!(error[0] > 20.0 * error[1], "{error:?}");
    }
}

#[test]
fn samples_land_exactly_on_the_requested_times() {
    let omega = 3.0;
    let samples = [
        0.0,
        0.0,
        1e-9,
        0.1234,
        0.5,
        0.5,
        2.0 / 3.0,
        1.7,
        4.99,
        5.0,
        5.0,
    ];
    let tol = Tolerances::new(1e-9, 1e-12);
    let y0 = oscillator_exact(omega, 0.0);
    {
        let integrate = with_bdf;
        let mut seen = Vec::new();
        let mut record = |t: f64, y: &SVector<f64, 2>| {
            seen.push((t, *y));
            ControlFlow::Continue(())
        };
        let opts = BdfOptions::new(tol);
        let (y, _) = integrate(
            &mut oscillator(omega),
            0.0,
            y0,
            5.0,
            &samples,
            &opts,
            &mut record,
        )
        .unwrap();
        let times: Vec<f64> = seen.iter().map(|(t, _)| *t).collect();
        assert_eq!(times, samples);
        assert_eq!(seen[0].1, y0);
        assert_eq!(seen[1].1, y0);
        assert_eq!(seen.last().unwrap().1, y);
        for (t, y) in &seen {
            let err = (y - oscillator_exact(omega, *t)).amax();
            assert!(err < 100.0 * tol.rtol * omega, "t = {t}: {err:e}");
        }
    }
}

#[test]
fn break_stops_at_the_sample() {
    let samples = [0.5, 1.0, 1.5, 2.0];
    {
        let integrate = with_bdf;
        let mut calls = 0;
        let mut stop_at_one = |t: f64, _y: &SVector<f64, 1>| {
            calls += 1;
            if t >= 1.0 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        };
        let opts = BdfOptions::new(Tolerances::new(1e-8, 1e-12));
        let (y, stats) = integrate(
            &mut decay(1.0),
            0.0,
            SVector::from([1.0]),
            2.0,
            &samples,
            &opts,
            &mut stop_at_one,
        )
        .unwrap();
        assert_eq!(calls, 2);
        assert!((y[0] - (-1.0f64).exp()).abs() < 1e-7, "{y}");
        assert!(stats.steps > 0);
    }
}

#[test]
fn restarting_at_an_interior_time_sums_the_stats() {
    let opts = BdfOptions::new(Tolerances::new(1e-8, 1e-12));
    let mut sys = oscillator(1.0);
    let y0 = oscillator_exact(1.0, 0.0);
    let ignore = |_t: f64, _y: &SVector<f64, 2>| ControlFlow::Continue(());
    let (y_mid, mut total) = bdf(&mut sys, 0.0, y0, 3.0, &[], &opts, ignore).unwrap();
    let (y_end, second) = bdf(&mut sys, 3.0, y_mid, 6.0, &[], &opts, ignore).unwrap();
    let first = total;
    total += second;
    assert_eq!(total.steps, first.steps + second.steps);
    assert_eq!(total.rhs_evals, first.rhs_evals + second.rhs_evals);
    assert!((y_end - oscillator_exact(1.0, 6.0)).amax() < 1e-6);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// For any decay rate and tolerance the error stays within a fixed multiple of the
    /// tolerance (relative to the initial value).
    #[test]
    fn decay_error_is_proportional_to_the_tolerance(
        log_lambda in -1.0..2.0f64,
        log_rtol in -10.0..-4.0f64,
    ) {
        let lambda = 10f64.powf(log_lambda);
        let rtol = 10f64.powf(log_rtol);
        let tol = Tolerances::new(rtol, rtol * 1e-3);
        let integrate = with_bdf;
        let samples = grid(0.0, 3.0, 50);
        let opts = BdfOptions::new(tol);
        let mut worst = 0.0_f64;
        let mut record = |t: f64, y: &SVector<f64, 1>| {
            worst = worst.max((y[0] - (-lambda * t).exp()).abs());
            ControlFlow::Continue(())
        };
        integrate(&mut decay(lambda), 0.0, SVector::from([1.0]), 3.0, &samples, &opts, &mut record).unwrap();
        prop_assert!(worst < 20.0 * rtol, "worst {worst:e} at rtol {rtol:e}");
    }

    /// Whatever the sample times, they are reported exactly, in order, once each.
    #[test]
    fn any_sorted_samples_are_reported_exactly(
        mut samples in prop::collection::vec(0.0..7.0f64, 0..40),
    ) {
        samples.sort_by(f64::total_cmp);
        let integrate = with_bdf;
        let mut seen = Vec::new();
        let mut record = |t: f64, y: &SVector<f64, 2>| {
            seen.push(t);
            assert!((y - oscillator_exact(1.0, t)).amax() < 1e-4);
            ControlFlow::Continue(())
        };
        let opts = BdfOptions::new(Tolerances::new(1e-7, 1e-10));
        integrate(&mut oscillator(1.0), 0.0, oscillator_exact(1.0, 0.0), 7.0, &samples, &opts, &mut record)
            .unwrap();
        prop_assert_eq!(seen, samples);
    }
}
