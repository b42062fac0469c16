//! Structural facts of the numeric model on random chains (1, 3 and 7 joints), each checked by
//! a route that does not share code with the model: finite differences of M and V, and energy
//! along an integrated free motion, whose drift must vanish at RK4's order. Deliberately wrong
//! Coriolis matrices show that the checks fail.

mod common;

use std::path::Path;

use mobman_dynamics::{Arm, ArmTerms};
use mobman_urdf::{Chain, ChainSpec, UrdfArm};
use nalgebra::{SMatrix, SVector};
use proptest::prelude::*;
use rex_model::Heading;

const G: f64 = 9.81;

fn arm<const N: usize, const W: usize>(
    joints: &[common::Joint],
    bodies: &[common::Body],
    on_base: &common::Body,
    mount: [f64; 3],
) -> UrdfArm<N, W> {
    let text = common::urdf(joints, bodies, on_base);
    let spec = ChainSpec {
        tip_link: Some("tip".into()),
        mount,
        mount_rpy: [0.1, -0.2, 0.7],
        ..ChainSpec::default()
    };
    UrdfArm::new(Chain::parse(&text, Path::new("random.urdf"), &spec).unwrap()).unwrap()
}

fn terms<const N: usize, const W: usize>(
    a: &UrdfArm<N, W>,
    q: &SVector<f64, W>,
    dq: &SVector<f64, W>,
) -> ArmTerms<W> {
    a.dynamics(G, Heading::new(q[2]), q, dq)
}

fn mass_matrix<const N: usize, const W: usize>(
    a: &UrdfArm<N, W>,
    q: &SVector<f64, W>,
) -> SMatrix<f64, W, W> {
    terms(a, q, &SVector::zeros()).m
}

/// `Err(message)` unless `condition`: the checks report, so that a test can show they fail.
macro_rules! ensure {
    ($condition:expr, $($message:tt)+) => {
        if !$condition {
            return Err(format!($($message)+));
        }
    };
}

/// M symmetric positive definite, `Ṁ = C + Cᵀ` (so `Ṁ − 2C` is skew), `C q̇` the Lagrangian's
/// velocity terms, C from symmetric Christoffel symbols, `D = ∇V`; M and V differentiated
/// numerically. `coriolis` maps the model's C before the checks.
fn check_structure<const N: usize, const W: usize>(
    a: &UrdfArm<N, W>,
    coriolis: Coriolis<W>,
    q: SVector<f64, W>,
    dq: SVector<f64, W>,
    other: SVector<f64, W>,
) -> Result<(), String> {
    let t = terms(a, &q, &dq);
    let c = coriolis(t.c);
    let scale = 1.0 + t.m.amax();
    ensure!(
        (t.m - t.m.transpose()).amax() <= 1e-14 * scale,
        "M not symmetric"
    );
    // Cholesky succeeds exactly for a symmetric positive definite matrix.
    ensure!(t.m.cholesky().is_some(), "M not positive definite: {}", t.m);

    let h = 1e-6;
    let m_dot = (mass_matrix(a, &(q + h * dq)) - mass_matrix(a, &(q - h * dq))) / (2.0 * h);
    let skew = m_dot - c - c.transpose();
    let tol = 1e-6 * scale * (1.0 + dq.amax()).powi(2);
    ensure!(skew.amax() < tol, "Ṁ − C − Cᵀ = {:e}", skew.amax());

    // Lagrange: C q̇ = Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q.
    let mut grad = SVector::<f64, W>::zeros();
    let mut grad_v = SVector::<f64, W>::zeros();
    for k in 0..W {
        let e = SVector::<f64, W>::from_fn(|i, _| if i == k { h } else { 0.0 });
        let (mp, mm) = (mass_matrix(a, &(q + e)), mass_matrix(a, &(q - e)));
        grad[k] = (dq.dot(&(mp * dq)) - dq.dot(&(mm * dq))) / (4.0 * h);
        grad_v[k] = (a.potential_energy(G, &(q + e)) - a.potential_energy(G, &(q - e))) / (2.0 * h);
    }
    let lagrange = m_dot * dq - grad - c * dq;
    ensure!(
        lagrange.amax() < tol,
        "C q̇ off the Lagrangian by {:e}",
        lagrange.amax()
    );
    let gravity = grad_v - t.d;
    ensure!(
        gravity.amax() < 1e-6 * (1.0 + t.d.amax()),
        "D off ∇V by {:e}",
        gravity.amax()
    );

    // Christoffel symbols of the first kind are symmetric in their last two indices:
    // C(q, x) y = C(q, y) x.
    let c_other = coriolis(terms(a, &q, &other).c);
    let sym = c * other - c_other * dq;
    ensure!(
        sym.amax() < 1e-11 * scale * (1.0 + dq.amax() + other.amax()).powi(2),
        "C(q, x) y − C(q, y) x = {:e}",
        sym.amax()
    );
    Ok(())
}

/// A map applied to the model's C before it is used: the identity for the model, a deliberate
/// error in the tests that show the checks can fail.
type Coriolis<const W: usize> = fn(SMatrix<f64, W, W>) -> SMatrix<f64, W, W>;

/// The free motion's length (s) and RK4's coarsest step count over it; the energy is compared
/// at `SAMPLES` times common to every step size.
const DURATION: f64 = 0.2;
const COARSE_STEPS: usize = 500;
const SAMPLES: usize = 100;

/// The worst energy error `max |E(t) − E(0)|` over the samples of a free motion (no torque)
/// integrated by RK4 in `steps` steps (the worst, since the error at one time may pass through
/// zero and break the ratios), and the size of the energies summed, against which
/// round-off is measured: `T + |V|` at its largest, plus the whole mass's potential energy 1 m
/// up, since V sums terms of either sign that may cancel.
fn energy_drift<const N: usize, const W: usize>(
    a: &UrdfArm<N, W>,
    coriolis: Coriolis<W>,
    (q, dq): (SVector<f64, W>, SVector<f64, W>),
    steps: usize,
) -> (f64, f64) {
    let energy = |q: &SVector<f64, W>, dq: &SVector<f64, W>| {
        (
            0.5 * dq.dot(&(mass_matrix(a, q) * dq)),
            a.potential_energy(G, q),
        )
    };
    // None where Cholesky fails: M is positive definite along any motion that did not blow up.
    let accel = |q: &SVector<f64, W>, dq: &SVector<f64, W>| {
        let t = terms(a, q, dq);
        Some(t.m.cholesky()?.solve(&(-(coriolis(t.c) * dq) - t.d)))
    };
    let step = DURATION / steps as f64;
    let rk4 = |q: SVector<f64, W>, dq: SVector<f64, W>| {
        let (k1q, k1v) = (dq, accel(&q, &dq)?);
        let (k2q, k2v) = (
            dq + 0.5 * step * k1v,
            accel(&(q + 0.5 * step * k1q), &(dq + 0.5 * step * k1v))?,
        );
        let (k3q, k3v) = (
            dq + 0.5 * step * k2v,
            accel(&(q + 0.5 * step * k2q), &(dq + 0.5 * step * k2v))?,
        );
        let (k4q, k4v) = (
            dq + step * k3v,
            accel(&(q + step * k3q), &(dq + step * k3v))?,
        );
        Some((
            q + step / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q),
            dq + step / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v),
        ))
    };
    let (mut q, mut dq) = (q, dq);
    let (t0, v0) = energy(&q, &dq);
    let (mut worst, mut size) = (0.0f64, t0 + v0.abs());
    let lift = a.mass() * G; // × 1 m
    for k in 1..=steps {
        let Some(next) = rk4(q, dq) else {
            return (f64::INFINITY, size + lift);
        };
        (q, dq) = next;
        if k % (steps / SAMPLES) == 0 {
            let (t, v) = energy(&q, &dq);
            let error = (t + v - (t0 + v0)).abs();
            // A motion that blew up has no drift to compare (and `max` would drop a NaN).
            if !error.is_finite() {
                return (f64::INFINITY, size + lift);
            }
            worst = worst.max(error);
            size = size.max(t + v.abs());
        }
    }
    (worst, size + lift)
}

/// Below this relative drift RK4's error is round-off (at most 1.3e-12 in 15 000 random chains,
/// whatever the step), where the ratio of two drifts is noise.
const ROUND_OFF: f64 = 1e-11;
/// RK4 is of order 4: halving the step divides its truncation error by 16, once the step is
/// small enough. A ratio outside these bounds (an order below 3 or above 6) is not that: a
/// drift that does not vanish, or a coarse step still outside RK4's asymptotic range, which
/// could hide one (an unstable coarse run gives any ratio).
const RATIOS: std::ops::Range<f64> = 8.0..64.0;
/// Halvings tried before giving up: a chain with a fast mode (a light link whipped about by
/// heavy ones) may need a step 16 times finer than most (1 in 9000 chains) before its drift
/// falls at RK4's order.
const MAX_HALVINGS: u32 = 6;

/// Free motion (no torque) keeps `T + V`, checked without a bound on the drift, which would
/// depend on the chain's fastest mode: the drift must sit at round-off, or shrink at RK4's
/// order as the step halves. The true model conserves the energy, so its drift is truncation
/// error alone and converges to zero; a model whose dynamics do not conserve it drifts by its
/// own amount whatever the step, and the ratio falls towards 1. Returns the relative drifts
/// (over the size of the energies) at every step tried, from `COARSE_STEPS` steps on, halving
/// at most `max_halvings` times.
fn energy_converges<const N: usize, const W: usize>(
    a: &UrdfArm<N, W>,
    coriolis: Coriolis<W>,
    start: (SVector<f64, W>, SVector<f64, W>),
    max_halvings: u32,
) -> Result<Vec<f64>, Vec<f64>> {
    let mut drifts: Vec<f64> = Vec::new();
    for halving in 0..=max_halvings {
        let (drift, size) = energy_drift(a, coriolis, start, COARSE_STEPS << halving);
        let relative = drift / size;
        let ratio = drifts.last().map_or(f64::NAN, |coarse| coarse / relative);
        drifts.push(relative);
        if relative < ROUND_OFF || RATIOS.contains(&ratio) {
            return Ok(drifts);
        }
    }
    Err(drifts)
}

/// `cases` random chains per test, unless `PROPTEST_CASES` asks for another number.
fn config(cases: u32) -> ProptestConfig {
    let default = ProptestConfig::default();
    let cases = match std::env::var_os("PROPTEST_CASES") {
        Some(_) => default.cases,
        None => cases,
    };
    ProptestConfig { cases, ..default }
}

macro_rules! properties {
    ($name:ident, $n:literal, $w:literal) => {
        mod $name {
            use super::*;

            proptest! {
                #![proptest_config(config(24))]

                /// The structural facts hold for the model, and fail for Cᵀ in place of C: the
                /// power `q̇ᵀ(½Ṁ − C)q̇` sees only C's symmetric part, ½Ṁ for both, so the energy
                /// cannot tell them apart; the structure checks can (the Lagrangian's velocity
                /// terms first).
                #[test]
                fn structure(
                    (joints, bodies, on_base) in common::chain($n),
                    mount in prop::array::uniform3(-0.3..0.3f64),
                    q in prop::array::uniform::<_, $w>(-2.0..2.0f64),
                    dq in prop::array::uniform::<_, $w>(-1.5..1.5f64),
                    other in prop::array::uniform::<_, $w>(-1.5..1.5f64),
                ) {
                    let a = arm::<$n, $w>(&joints, &bodies, &on_base, mount);
                    let checked = check_structure(&a, |c| c, q.into(), dq.into(), other.into());
                    prop_assert!(checked.is_ok(), "{}", checked.unwrap_err());
                    let transposed = check_structure(&a, |c| c.transpose(), q.into(), dq.into(), other.into());
                    prop_assert!(transposed.is_err(), "Cᵀ passed the structure checks");
                }

                /// Energy is conserved by the free motion: RK4's drift converges to zero with
                /// the step. With C doubled the dynamics do not conserve it, and the check fails
                /// at the steps where the true C passes it.
                #[test]
                fn energy(
                    (joints, bodies, on_base) in common::chain($n),
                    q in prop::array::uniform::<_, $w>(-2.0..2.0f64),
                    dq in prop::array::uniform::<_, $w>(-1.0..1.0f64),
                ) {
                    let a = arm::<$n, $w>(&joints, &bodies, &on_base, [0.1, 0.0, 0.3]);
                    let start = (q.into(), dq.into());
                    let exact = energy_converges(&a, |c| c, start, MAX_HALVINGS);
                    prop_assert!(exact.is_ok(), "energy drift does not converge: {:?}", exact);
                    let halvings = exact.map_or(0, |d| d.len() as u32 - 1);
                    let d = energy_converges(&a, |c| 2.0 * c, start, halvings);
                    prop_assert!(d.is_err(), "2 C passed: {:?}", d);
                }
            }
        }
    };
}

properties!(one_joint, 1, 4);
properties!(three_joints, 3, 6);
properties!(seven_joints, 7, 10);

#[test]
fn every_link_counts_in_the_mass() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/rex-5r.urdf"),
    )
    .unwrap();
    let chain = Chain::parse(&text, Path::new("rex-5r.urdf"), &ChainSpec::default()).unwrap();
    assert_eq!(chain.total_mass, 7.0);
}
