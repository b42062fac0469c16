//! Agreement with Pinocchio (crba, computeCoriolisMatrix, computeGeneralizedGravity) for the
//! default robot at five states; the reference holds the full model M + blockdiag(M_p, 0).

use arm5r_model::{ArmParams, Matrix10, Vector10, dynamics};
use serde_json::Value;

const REFERENCE: &str = include_str!("data/model-default-robot.json");

/// The reference rounds to 12 decimals.
const TOL: f64 = 1e-9;

// Default platform of spec §2.
const PLATFORM_MASS: f64 = 42.0;
const WHEEL_MASS: f64 = 2.38;
const INERTIA_Z: f64 = 5.0;
const WHEEL_INERTIA_Z: f64 = 0.15;
const WHEEL_RADIUS: f64 = 0.127;
const HALF_WIDTH: f64 = 0.387;
const FRONT_AXLE: f64 = 0.365;
const REAR_AXLE: f64 = 0.365;

/// M_p = diag(m_t, m_t, I_p, I_w, I_w) of spec §2.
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

/// q̇ = (G(θ) η, q̇_r) with the paper's G3 = (−sin θ, cos θ, 0, 0, 0) (spec §2).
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
        let terms = dynamics(&arm, 9.81, &q, &dq);

        let m_ref = matrix(&state["M"]) - platform_mass_matrix();
        let c_ref = matrix(&state["C"]);
        let d_ref = Vector10::from_vec(numbers(&state["D"]));
        let (em, ec, ed) = (
            (terms.m - m_ref).amax(),
            (terms.c - c_ref).amax(),
            (terms.d - d_ref).amax(),
        );
        assert!(
            em < TOL && ec < TOL && ed < TOL,
            "state {n}: |ΔM| {em:e}, |ΔC| {ec:e}, |ΔD| {ed:e}"
        );
    }
}
