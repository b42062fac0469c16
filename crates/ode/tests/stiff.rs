//! Stiff problems with exact solutions: the BDF solver must meet the tolerance in few steps
//! where an explicit method is bound by stability.

mod common;

use common::{Fixed, bdf, rk4_fixed};
use mobman_ode::{BdfOptions, OdeSystem, Stats, Tolerances};
use nalgebra::{DMatrix, Matrix3, SVector, Vector3};
use std::convert::Infallible;
use std::ops::ControlFlow;

fn grid(t1: f64, n: usize) -> Vec<f64> {
    (0..=n).map(|i| t1 * i as f64 / n as f64).collect()
}

/// Largest error over `samples` and the end, in units of `rtol·|y|_max + atol`.
fn bdf_error<const N: usize, S: OdeSystem<Error = Infallible>>(
    sys: &mut S,
    exact: impl Fn(f64) -> SVector<f64, N>,
    t1: f64,
    tol: Tolerances,
    newton_tol: Option<f64>,
) -> (f64, Stats) {
    let unit = |y: &SVector<f64, N>| tol.rtol * y.amax() + tol.atol;
    let mut worst = 0.0_f64;
    let opts = BdfOptions {
        newton_tol,
        ..BdfOptions::new(tol)
    };
    let (y, stats) = bdf(sys, 0.0, exact(0.0), t1, &grid(t1, 500), &opts, |t, y| {
        let e = exact(t);
        worst = worst.max((y - e).amax() / unit(&e));
        ControlFlow::Continue(())
    })
    .unwrap();
    let e = exact(t1);
    (worst.max((y - e).amax() / unit(&e)), stats)
}

/// Prothero–Robinson: `y' = −λ (y − cos t) − sin t`, exact `y = cos t`.
fn prothero_robinson(
    lambda: f64,
) -> Fixed<1, impl FnMut(f64, &SVector<f64, 1>) -> SVector<f64, 1>> {
    Fixed(move |t: f64, y: &SVector<f64, 1>| SVector::from([-lambda * (y[0] - t.cos()) - t.sin()]))
}

#[test]
fn prothero_robinson_meets_the_tolerance_in_few_steps() {
    let exact = |t: f64| SVector::from([t.cos()]);
    for rtol in [1e-4, 1e-6, 1e-8] {
        let tol = Tolerances::new(rtol, rtol * 1e-2);
        let (worst, stats) = bdf_error(&mut prothero_robinson(1e4), exact, 10.0, tol, None);
        eprintln!("Prothero-Robinson rtol {rtol:e}: {worst:.2} tol units, {stats:?}");
        assert!(worst < 2.0, "{worst}");
        // An explicit method needs ~λ·10/3 ≈ 30 000 steps.
        assert!(stats.steps < 2000, "{stats:?}");
        // The Jacobian is constant: the first one serves the whole run.
        assert_eq!(stats.jacobian_evals, 1, "{stats:?}");
        assert!(stats.lu_decompositions < stats.steps / 2, "{stats:?}");
    }
}

#[test]
fn explicit_method_needs_stability_bound_steps_on_prothero_robinson() {
    let opts = BdfOptions::new(Tolerances::new(1e-6, 1e-8));
    let ignore = |_t: f64, _y: &SVector<f64, 1>| ControlFlow::Continue(());
    let y0 = SVector::from([1.0]);
    let (y, implicit) = bdf(
        &mut prothero_robinson(1e4),
        0.0,
        y0,
        10.0,
        &[],
        &opts,
        ignore,
    )
    .unwrap();
    assert!((y[0] - 10f64.cos()).abs() < 1e-5);
    // RK4 is stable only for dt·λ < 2.78: 3600 steps over [0, 10] at least; at dt·λ = 3 it
    // blows up, with 20 times the BDF's steps.
    let dt = 3e-4;
    assert!(10.0 / dt > 20.0 * implicit.steps as f64, "{implicit:?}");
    let explicit = rk4_fixed(&mut prothero_robinson(1e4), 0.0, y0, 10.0, dt, &[], ignore);
    assert!(explicit.is_err(), "{explicit:?}");
    let (y, stats) = rk4_fixed(
        &mut prothero_robinson(1e4),
        0.0,
        y0,
        10.0,
        2.5e-4,
        &[],
        ignore,
    )
    .unwrap();
    eprintln!("PR bdf {implicit:?}\nPR rk4 {stats:?}");
    assert!((y[0] - 10f64.cos()).abs() < 1e-5);
    assert!(
        stats.steps > 20 * implicit.steps,
        "{implicit:?} vs {stats:?}"
    );
}

/// `y' = A y` with `A = V diag(λ) V⁻¹`, λ = (−1, −50, −10⁴); the Jacobian is supplied.
struct StiffLinear {
    a: Matrix3<f64>,
    jacobian_calls: usize,
}

const EIGENVALUES: [f64; 3] = [-1.0, -50.0, -1e4];

fn eigenbasis() -> Matrix3<f64> {
    Matrix3::new(1.0, 1.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 1.0)
}

impl StiffLinear {
    fn new() -> Self {
        let v = eigenbasis();
        let a = v * Matrix3::from_diagonal(&Vector3::from(EIGENVALUES)) * v.try_inverse().unwrap();
        Self {
            a,
            jacobian_calls: 0,
        }
    }
}

impl OdeSystem for StiffLinear {
    type Error = Infallible;
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Infallible> {
        dy.copy_from_slice((self.a * Vector3::from_column_slice(y)).as_slice());
        Ok(())
    }
    fn jacobian(
        &mut self,
        _t: f64,
        _y: &mut [f64],
        _f: &[f64],
        jac: &mut DMatrix<f64>,
    ) -> Result<(), Infallible> {
        self.jacobian_calls += 1;
        jac.copy_from(&self.a);
        Ok(())
    }
}

/// `y(t) = V exp(Λ t) V⁻¹ y0`, y0 = (1, 2, −1): all three modes excited.
fn stiff_linear_exact(t: f64) -> Vector3<f64> {
    let v = eigenbasis();
    let c = v.try_inverse().unwrap() * Vector3::new(1.0, 2.0, -1.0);
    v * Vector3::from_fn(|i, _| c[i] * (EIGENVALUES[i] * t).exp())
}

#[test]
fn stiff_linear_system_matches_the_eigen_decomposition() {
    for rtol in [1e-5, 1e-8] {
        let tol = Tolerances::new(rtol, rtol * 1e-3);
        let mut sys = StiffLinear::new();
        let (worst, stats) = bdf_error(&mut sys, stiff_linear_exact, 10.0, tol, None);
        eprintln!("stiff linear (exact J) rtol {rtol:e}: {worst:.2} tol units, {stats:?}");
        assert!(worst < 60.0, "{worst}");
        assert!(stats.steps < 2000, "{stats:?}");
        assert_eq!(sys.jacobian_calls, stats.jacobian_evals);
        assert_eq!(stats.jacobian_evals, 1);

        // The same with the default finite-difference Jacobian.
        let a = StiffLinear::new().a;
        let mut fd = Fixed(move |_t: f64, y: &Vector3<f64>| a * y);
        let (worst_fd, stats_fd) = bdf_error(&mut fd, stiff_linear_exact, 10.0, tol, None);
        eprintln!("stiff linear (FD J) rtol {rtol:e}: {worst_fd:.2} tol units, {stats_fd:?}");
        assert!(worst_fd < 60.0, "{worst_fd}");
        assert!(
            stats_fd.steps < 2000 && stats_fd.jacobian_evals <= 3,
            "{stats_fd:?}"
        );
    }
}

/// Kaps' problem, nonlinear and stiff for small ε: exact `y = (e^{−2t}, e^{−t})`.
fn kaps(eps: f64) -> Fixed<2, impl FnMut(f64, &SVector<f64, 2>) -> SVector<f64, 2>> {
    Fixed(move |_t: f64, y: &SVector<f64, 2>| {
        SVector::from([
            -(2.0 + 1.0 / eps) * y[0] + y[1] * y[1] / eps,
            y[0] - y[1] - y[1] * y[1],
        ])
    })
}

#[test]
fn nonlinear_stiff_kaps_problem_meets_the_tolerance() {
    let exact = |t: f64| SVector::from([(-2.0 * t).exp(), (-t).exp()]);
    for rtol in [1e-6, 1e-9] {
        let tol = Tolerances::new(rtol, rtol * 1e-3);
        let (worst, stats) = bdf_error(&mut kaps(1e-6), exact, 5.0, tol, None);
        eprintln!("Kaps rtol {rtol:e}: {worst:.2} tol units, {stats:?}");
        assert!(worst < 60.0, "{worst}");
        assert!(stats.steps < 2000, "{stats:?}");
        assert!(stats.jacobian_evals * 10 < stats.steps, "{stats:?}");
    }
}

#[test]
fn a_looser_newton_tolerance_keeps_the_accuracy() {
    let exact = |t: f64| SVector::from([(-2.0 * t).exp(), (-t).exp()]);
    let tol = Tolerances::new(1e-9, 1e-12);
    let (worst_default, default) = bdf_error(&mut kaps(1e-6), exact, 5.0, tol, None);
    let (worst_loose, loose) = bdf_error(&mut kaps(1e-6), exact, 5.0, tol, Some(0.03));
    eprintln!(
        "Kaps newton_tol default: {worst_default:.2} {default:?}\n  0.03: {worst_loose:.2} {loose:?}"
    );
    assert!(worst_loose < 60.0, "{worst_loose}");
    assert!(
        loose.jacobian_evals < default.jacobian_evals,
        "{loose:?} vs {default:?}"
    );
}

#[test]
fn van_der_pol_agrees_with_the_explicit_method() {
    // μ = 5: stiff enough to exercise Jacobian refreshes, mild enough for RK4 at dt = 1e-4
    // (global error ~1e-10 at the sample times, which end RK4 steps).
    let mu = 5.0;
    let van_der_pol = || {
        Fixed(move |_t: f64, y: &SVector<f64, 2>| {
            SVector::from([y[1], mu * (1.0 - y[0] * y[0]) * y[1] - y[0]])
        })
    };
    let samples = grid(20.0, 200);
    let y0 = SVector::from([2.0, 0.0]);
    let mut reference = Vec::new();
    rk4_fixed(
        &mut van_der_pol(),
        0.0,
        y0,
        20.0,
        1e-4,
        &samples,
        |_t, y| {
            reference.push(*y);
            ControlFlow::Continue(())
        },
    )
    .unwrap();
    let mut worst = 0.0_f64;
    let mut i = 0;
    let opts = BdfOptions::new(Tolerances::new(1e-10, 1e-12));
    let (_, stats) = bdf(
        &mut van_der_pol(),
        0.0,
        y0,
        20.0,
        &samples,
        &opts,
        |_t, y| {
            worst = worst.max((y - reference[i]).amax());
            i += 1;
            ControlFlow::Continue(())
        },
    )
    .unwrap();
    eprintln!("van der Pol: bdf vs rk4 {worst:e}, {stats:?}");
    assert_eq!(i, samples.len());
    assert!(worst < 1e-6, "{worst:e}");
    assert!(
        stats.jacobian_evals > 1 && stats.jacobian_evals * 5 < stats.steps,
        "{stats:?}"
    );
}

/// Step and right-hand side counts of SciPy 1.17.1 on the same problems and options:
/// `solve_ivp(f, (0, t1), y0, method="BDF", rtol=…, atol=…, jac=<exact>)`, read from
/// `len(sol.t) − 1` and `sol.nfev`. The port takes the same step sequence; it may save a few
/// steps where it refactorizes instead of refreshing the Jacobian, and it calls the right-hand
/// side less often, since a remembered contraction rate lets one Newton iteration suffice
/// (module docs of `bdf`).
#[test]
fn step_counts_match_scipy() {
    let ignore = |_t: f64, _y: &SVector<f64, 1>| ControlFlow::Continue(());
    let y0 = SVector::from([1.0]);
    for (rtol, scipy_steps, scipy_rhs) in [(1e-4, 75, 196), (1e-6, 118, 282), (1e-8, 220, 462)] {
        let opts = BdfOptions::new(Tolerances::new(rtol, rtol * 1e-2));
        let (_, stats) = bdf(
            &mut prothero_robinson(1e4),
            0.0,
            y0,
            10.0,
            &[],
            &opts,
            ignore,
        )
        .unwrap();
        assert!(
            stats.steps.abs_diff(scipy_steps) * 10 <= scipy_steps,
            "{rtol:e}: {stats:?}"
        );
        assert!(
            stats.rhs_evals <= scipy_rhs && stats.rhs_evals * 2 > scipy_rhs,
            "{rtol:e}: {stats:?}"
        );
    }
    // Harmonic oscillator x'' = −4x, x(0) = 1, on [0, 20] at rtol 1e-6, atol 1e-9.
    let mut oscillator = Fixed(|_t: f64, y: &SVector<f64, 2>| SVector::from([y[1], -4.0 * y[0]]));
    let opts = BdfOptions::new(Tolerances::new(1e-6, 1e-9));
    let (_, stats) = bdf(
        &mut oscillator,
        0.0,
        SVector::from([1.0, 0.0]),
        20.0,
        &[],
        &opts,
        |_, _| ControlFlow::Continue(()),
    )
    .unwrap();
    assert!(stats.steps.abs_diff(430) * 50 <= 430, "{stats:?}");
    assert!(
        stats.rhs_evals <= 974 && stats.rhs_evals * 2 > 974,
        "{stats:?}"
    );
}
