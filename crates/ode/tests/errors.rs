//! Failures are values: blow-ups, model errors, non-finite derivatives and bad input end in
//! an `OdeError` that says when, never in a panic.

mod common;

use common::{Fixed, bdf, rk4_fixed};
use mobman_ode::{BdfOptions, OdeError, OdeSystem, Tolerances};
use nalgebra::{DMatrix, SVector};
use proptest::prelude::*;
use std::error::Error;
use std::fmt;
use std::ops::ControlFlow;

type V1 = SVector<f64, 1>;

fn ignore(_t: f64, _y: &V1) -> ControlFlow<()> {
    ControlFlow::Continue(())
}

fn opts() -> BdfOptions {
    BdfOptions::new(Tolerances::new(1e-8, 1e-10))
}

/// `y' = y²`, `y(0) = 1`: `y = 1/(1 − t)` blows up at `t = 1`.
fn blow_up() -> Fixed<1, impl FnMut(f64, &V1) -> V1> {
    Fixed(|_t: f64, y: &V1| y.component_mul(y))
}

#[test]
fn finite_time_blow_up_is_reported_with_its_time() {
    let y0 = SVector::from([1.0]);
    for (name, result) in [(
        "bdf",
        bdf(&mut blow_up(), 0.0, y0, 2.0, &[], &opts(), ignore),
    )] {
        match result {
            Err(OdeError::StepSizeTooSmall { t, h }) => {
                eprintln!("{name}: step size {h:e} too small at t = {t}");
                assert!((0.999..1.001).contains(&t), "{name}: {t}");
            }
            Err(OdeError::NonFinite { t }) => {
                eprintln!("{name}: non-finite at t = {t}");
                assert!((0.999..1.001).contains(&t), "{name}: {t}");
            }
            other => panic!("{name}: expected a blow-up error, got {other:?}"),
        }
    }
    match rk4_fixed(&mut blow_up(), 0.0, y0, 2.0, 1e-2, &[], ignore) {
        Err(OdeError::NonFinite { t }) => assert!((0.9..2.0).contains(&t), "rk4: {t}"),
        other => panic!("rk4: expected NonFinite, got {other:?}"),
    }
}

#[derive(Debug, Clone, PartialEq)]
struct NotPositiveDefinite {
    t: f64,
}

impl fmt::Display for NotPositiveDefinite {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "mass matrix not positive definite at t = {}", self.t)
    }
}

impl Error for NotPositiveDefinite {}

/// `y' = −y`, failing for `t > t_fail` (or in its Jacobian, if `jacobian_fails`).
struct Failing {
    t_fail: f64,
    jacobian_fails: bool,
}

impl OdeSystem for Failing {
    type Error = NotPositiveDefinite;
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), NotPositiveDefinite> {
        if t > self.t_fail {
            Err(NotPositiveDefinite { t })
        } else {
            dy[0] = -y[0];
            Ok(())
        }
    }
    fn jacobian(
        &mut self,
        t: f64,
        _y: &mut [f64],
        _f: &[f64],
        jac: &mut DMatrix<f64>,
    ) -> Result<(), NotPositiveDefinite> {
        if self.jacobian_fails {
            Err(NotPositiveDefinite { t })
        } else {
            jac[(0, 0)] = -1.0;
            Ok(())
        }
    }
}

#[test]
fn model_errors_are_propagated_with_the_time() {
    let y0 = SVector::from([1.0]);
    let ignore = |_t: f64, _y: &V1| ControlFlow::Continue(());
    let sys = || Failing {
        t_fail: 0.5,
        jacobian_fails: false,
    };
    for (name, result) in [
        ("bdf", bdf(&mut sys(), 0.0, y0, 2.0, &[], &opts(), ignore)),
        (
            "rk4",
            rk4_fixed(&mut sys(), 0.0, y0, 2.0, 0.01, &[], ignore),
        ),
    ] {
        let err = result.unwrap_err();
        let OdeError::Rhs { t, source } = &err else {
            panic!("{name}: {err:?}")
        };
        assert!(*t > 0.5 && *t < 0.6, "{name}: {t}");
        assert_eq!(source.t, *t);
        assert_eq!(err.time(), Some(*t));
        assert!(err.to_string().contains(&format!("t = {t}")), "{err}");
        assert_eq!(err.source().unwrap().to_string(), source.to_string());
    }
    let err = bdf(
        &mut Failing {
            t_fail: 10.0,
            jacobian_fails: true,
        },
        0.0,
        y0,
        2.0,
        &[],
        &opts(),
        ignore,
    );
    assert_eq!(
        err.unwrap_err(),
        OdeError::Rhs {
            t: 0.0,
            source: NotPositiveDefinite { t: 0.0 }
        }
    );
}

#[test]
fn nan_derivatives_are_reported_as_non_finite() {
    // sqrt(1 − t) is NaN after t = 1; the state stays finite, only f goes bad.
    let sqrt = || Fixed(|t: f64, _y: &V1| SVector::from([(1.0 - t).sqrt()]));
    let y0 = SVector::from([0.0]);
    for (name, result) in [
        ("bdf", bdf(&mut sqrt(), 0.0, y0, 2.0, &[], &opts(), ignore)),
        (
            "rk4",
            rk4_fixed(&mut sqrt(), 0.0, y0, 2.0, 0.01, &[], ignore),
        ),
    ] {
        match result {
            Err(OdeError::NonFinite { t }) => assert!((0.9..=1.0).contains(&t), "{name}: {t}"),
            other => panic!("{name}: expected NonFinite, got {other:?}"),
        }
    }
    let nan_at_start = || Fixed(|_t: f64, _y: &V1| SVector::from([f64::NAN]));
    let y0 = SVector::from([1.0]);
    assert_eq!(
        bdf(&mut nan_at_start(), 0.0, y0, 1.0, &[], &opts(), ignore),
        Err(OdeError::NonFinite { t: 0.0 })
    );
    assert_eq!(
        rk4_fixed(&mut nan_at_start(), 0.0, y0, 1.0, 0.1, &[], ignore),
        Err(OdeError::NonFinite { t: 0.0 })
    );
}

#[test]
fn the_step_budget_is_enforced() {
    let opts = BdfOptions {
        max_steps: 5,
        ..opts()
    };
    let mut decay = Fixed(|_t: f64, y: &V1| -y);
    let y0 = SVector::from([1.0]);
    match bdf(&mut decay, 0.0, y0, 10.0, &[], &opts, ignore) {
        Err(OdeError::TooManySteps { t, steps }) => assert!(steps == 5 && t > 0.0 && t < 10.0),
        other => panic!("{other:?}"),
    }
}

#[test]
fn bad_input_is_rejected_before_any_evaluation() {
    let mut calls = 0;
    let mut counting = Fixed(|_t: f64, y: &V1| {
        calls += 1;
        -y
    });
    let y0 = SVector::from([1.0]);
    let good = opts();
    let bad_options = [
        BdfOptions {
            tol: Tolerances::new(0.0, 1e-9),
            ..good
        },
        BdfOptions {
            tol: Tolerances::new(1.0, 1e-9),
            ..good
        },
        BdfOptions {
            tol: Tolerances::new(f64::NAN, 1e-9),
            ..good
        },
        BdfOptions {
            tol: Tolerances::new(1e-6, 0.0),
            ..good
        },
        BdfOptions {
            tol: Tolerances::new(1e-6, -1.0),
            ..good
        },
        BdfOptions {
            first_step: Some(-1.0),
            ..good
        },
        BdfOptions {
            max_step: 0.0,
            ..good
        },
        BdfOptions {
            max_steps: 0,
            ..good
        },
        BdfOptions {
            newton_tol: Some(0.0),
            ..good
        },
    ];
    for opts in &bad_options {
        let err = bdf(&mut counting, 0.0, y0, 1.0, &[], opts, ignore).unwrap_err();
        assert!(matches!(err, OdeError::InvalidOption { .. }), "{err}");
    }
    for (t0, t1) in [
        (0.0, 0.0),
        (1.0, 0.0),
        (f64::NAN, 1.0),
        (0.0, f64::INFINITY),
    ] {
        let err = bdf(&mut counting, t0, y0, t1, &[], &good, ignore).unwrap_err();
        assert!(matches!(err, OdeError::InvalidInterval { .. }), "{err}");
        let err = rk4_fixed(&mut counting, t0, y0, t1, 0.1, &[], ignore).unwrap_err();
        assert!(matches!(err, OdeError::InvalidInterval { .. }), "{err}");
    }
    for dt in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        let err = rk4_fixed(&mut counting, 0.0, y0, 100.0, dt, &[], ignore).unwrap_err();
        assert!(
            matches!(err, OdeError::InvalidOption { name: "dt", .. }),
            "{err}"
        );
    }
    let nan = SVector::from([f64::NAN]);
    assert_eq!(
        bdf(&mut counting, 0.0, nan, 1.0, &[], &good, ignore),
        Err(OdeError::NonFinite { t: 0.0 })
    );
    assert_eq!(calls, 0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Arbitrary (also nonsensical) options and intervals give a result or an error, never a
    /// panic, and a result is finite and ends at t1.
    #[test]
    fn arbitrary_options_never_panic(
        rtol in prop_oneof![Just(f64::NAN), Just(0.0), -1.0..2.0f64, 1e-16..1e-3f64],
        atol in prop_oneof![Just(f64::INFINITY), Just(0.0), -1.0..1.0f64, 1e-300..1e-6f64],
        first_step in prop_oneof![Just(None), (-1.0..10.0f64).prop_map(Some), Just(Some(1e-300))],
        max_step in prop_oneof![Just(f64::INFINITY), Just(f64::NAN), -1.0..10.0f64, Just(1e-300)],
        min_step in prop_oneof![Just(0.0), -1.0..1.0f64, Just(1e-300)],
        t0 in prop_oneof![Just(0.0), -1e6..1e6f64, Just(f64::NEG_INFINITY)],
        length in prop_oneof![-1.0..100.0f64, Just(0.0), Just(1e-300)],
        lambda in -5.0..1e5f64,
        newton_tol in prop_oneof![Just(None), (-0.5..1.5f64).prop_map(Some)],
    ) {
        let opts = BdfOptions {
            tol: Tolerances::new(rtol, atol),
            first_step,
            max_step,
            min_step,
            max_steps: 3000,
            newton_tol,
        };
        let mut sys = Fixed(move |_t: f64, y: &V1| -lambda * y);
        let t1 = t0 + length;
        let y0 = SVector::from([1.0]);
        let mut last = None;
        let record = |t: f64, _y: &V1| {
            last = Some(t);
            ControlFlow::Continue(())
        };
        let samples = [t1];
        let samples: &[f64] = if t1.is_finite() && t1 > t0 { &samples } else { &[] };
        let result = bdf(&mut sys, t0, y0, t1, samples, &opts, record);
        if let Ok((y, _)) = result {
            prop_assert!(y[0].is_finite());
            prop_assert_eq!(last, Some(t1));
        }
    }
}

/// Steps until the stop time `t1` or an error; panics after `budget` steps (a stepper that
/// neither moves on nor fails would otherwise run forever).
fn step_to<M: mobman_ode::Stepper, S: OdeSystem>(
    stepper: &mut M,
    sys: &mut S,
    t1: f64,
    budget: usize,
) -> Result<f64, OdeError<S::Error>> {
    stepper.set_stop_time(t1);
    for _ in 0..budget {
        let t = stepper.step(sys)?;
        if t >= t1 {
            return Ok(t);
        }
    }
    panic!("no end after {budget} steps, at t = {}", stepper.t());
}

/// A runaway gain: `y' = −10³⁰⁰ y` (a controller's `kd = 1e300`). The first-step estimate
/// overflows to a zero or NaN step; each stepper reports that at once, at t = 0, instead of
/// stepping in place forever.
#[test]
fn a_runaway_rate_is_reported_at_once_by_every_stepper() {
    use mobman_ode::{Bdf, EmbeddedRk, FnSystem, Pair, Rk4};
    let runaway = || FnSystem(|_t: f64, y: &[f64], dy: &mut [f64]| dy[0] = -1e300 * y[0]);
    let (y0, tol) = ([1.0], Tolerances::new(1e-7, 1e-9));
    let collapsed =
        |name: &str, result: Result<f64, OdeError<std::convert::Infallible>>| match result {
            Err(OdeError::StepSizeTooSmall { t, .. } | OdeError::NonFinite { t }) => {
                assert_eq!(t, 0.0, "{name}")
            }
            other => panic!("{name}: expected a collapse at t = 0, got {other:?}"),
        };
    let mut sys = runaway();
    let mut bdf = Bdf::new(&mut sys, 0.0, &y0, &opts()).unwrap();
    collapsed("bdf", step_to(&mut bdf, &mut sys, 1.0, 1000));
    for pair in [Pair::DormandPrince54, Pair::Rk4Fsal43] {
        let mut explicit = EmbeddedRk::new(&mut sys, 0.0, &y0, pair, tol, 0.5).unwrap();
        collapsed(
            &format!("{pair:?}"),
            step_to(&mut explicit, &mut sys, 1.0, 1000),
        );
    }
    let mut rk4 = Rk4::new::<std::convert::Infallible>(0.0, &y0, 1e-3).unwrap();
    collapsed("rk4", step_to(&mut rk4, &mut sys, 1.0, 1000));
}
