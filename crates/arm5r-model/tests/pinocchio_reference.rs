//! Agreement with Pinocchio (crba, computeCoriolisMatrix, computeGeneralizedGravity) for the
//! default robot at five states. The reference holds the full model M + blockdiag(M_p, 0) in
//! the ten coordinates `(x, y, θ, φ1, φ2, q1..q5)`; the arm's eight are the ten without the
//! wheel angles, which must not couple to the arm at all.

use arm5r_model::{ArmParams, Matrix8, Vector8, dynamics};
use nalgebra::{SMatrix, SVector};
use serde_json::Value;

type Vector10 = SVector<f64, 10>;
type Matrix10 = SMatrix<f64, 10, 10>;

/// Where the arm's coordinates `(x, y, θ, q1..q5)` sit among the full ten.
const ARM: [usize; 8] = [0, 1, 2, 5, 6, 7, 8, 9];
/// The wheel angles φ1, φ2 among the full ten.
const WHEELS: [usize; 2] = [3, 4];

const REFERENCE: &str = include_str!("data/model-default-robot.json");

/// The reference rounds to 12 decimals.
const TOL: f64 = 1e-9;

// Default platform of docs/model.md, Platform.
const PLATFORM_MASS: f64 = 42.0;
const WHEEL_MASS: f64 = 2.38;
const INERTIA_Z: f64 = 5.0;
const WHEEL_INERTIA_Z: f64 = 0.15;
const WHEEL_RADIUS: f64 = 0.127;
const HALF_WIDTH: f64 = 0.387;
const FRONT_AXLE: f64 = 0.365;
const REAR_AXLE: f64 = 0.365;

/// M_p = diag(m_t, m_t, I_p, I_w, I_w) of docs/model.md, Platform.
fn platform_mass_matrix() -> Matrix10 {
    let m_t = PLATFORM_MASS + 4.0 * WHEEL_MASS;
    let d2_front = FRONT_AXLE.powi(2) + HALF_WIDTH.powi(2);
    let d2_rear = REAR_AXLE.powi(2) + HALF_WIDTH.powi(2);
    let i_p = INERTIA_Z + 4.0 * WHEEL_INERTIA_Z + WHEEL_MASS * 2.0 * (d2_front + d2_rear);
    let i_w = 0.5 * WHEEL_MASS * WHEEL_RADIUS.powi(2);
    let mut m = Matrix10::zeros();
    for (k, v) in [m_t, m_t, i_p, i_w, i_w].into_iter().enumerate() {
        m[(k, k)] = v;
    }
    m
}

/// q̇ = (G(θ) η, q̇_r) with the paper's G3 = (−sin θ, cos θ, 0, 0, 0) (docs/model.md, Platform).
fn rates(theta: f64, w: &[f64]) -> Vector10 {
    let (s, c) = theta.sin_cos();
    let (r, half) = (WHEEL_RADIUS, HALF_WIDTH);
    let g = [
        [c, c, -s],
        [s, s, c],
        [-1.0 / half, 1.0 / half, 0.0],
        [2.0 / r, 0.0, 0.0],
        [0.0, 2.0 / r, 0.0],
    ];
    Vector10::from_fn(|i, _| {
        if i < 5 {
            (0..3).map(|k| g[i][k] * w[k]).sum()
        } else {
            w[i - 2]
        }
    })
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn matrix(v: &Value) -> Matrix10 {
    let rows: Vec<Vec<f64>> = v.as_array().expect("rows").iter().map(numbers).collect();
    Matrix10::from_fn(|i, j| rows[i][j])
}

#[test]
fn default_robot_matches_pinocchio() {
    let states: Value = serde_json::from_str(REFERENCE).expect("valid JSON");
    let states = states.as_array().expect("a list of states");
    assert_eq!(states.len(), 5);
    let arm = ArmParams::default();
    for (n, state) in states.iter().enumerate() {
        let q = Vector10::from_vec(numbers(&state["state"]["q"]));
        let w = numbers(&state["state"]["w"]);
        let dq = rates(q[2], &w);
        let arm_vector = |v: &Vector10| Vector8::from_fn(|i, _| v[ARM[i]]);
        let terms = dynamics(&arm, 9.81, &arm_vector(&q), &arm_vector(&dq));

        let m_ref = matrix(&state["M"]) - platform_mass_matrix();
        let c_ref = matrix(&state["C"]);
        let d_ref = Vector10::from_vec(numbers(&state["D"]));
        let arm_block = |m: &Matrix10| Matrix8::from_fn(|i, j| m[(ARM[i], ARM[j])]);
        let (em, ec, ed) = (
            (terms.m - arm_block(&m_ref)).amax(),
            (terms.c - arm_block(&c_ref)).amax(),
            (terms.d - arm_vector(&d_ref)).amax(),
        );
        assert!(
            em < TOL && ec < TOL && ed < TOL,
            "state {n}: |ΔM| {em:e}, |ΔC| {ec:e}, |ΔD| {ed:e}"
        );
        // Beyond the platform's own inertia, nothing in the reference touches the wheels.
        for k in WHEELS {
            let wheel = [
                m_ref.row(k).amax(),
                m_ref.column(k).amax(),
                c_ref.row(k).amax(),
                c_ref.column(k).amax(),
                d_ref[k].abs(),
            ];
            assert!(
                wheel.iter().all(|&v| v < TOL),
                "state {n}: wheel {k} couples to the arm: {wheel:?}"
            );
        }
    }
}
