//! The default robot against independent values from Pinocchio (`tests/data`, made by
//! `benches-baseline/pinocchio_model.py`).

use mobman_dynamics::Robot5R;
use nalgebra::{DMatrix, SVector};
use serde_json::Value;

const REFERENCE: &str = include_str!("data/model-default-robot.json");

fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(items) => items.iter().flat_map(numbers).collect(),
        Value::Number(n) => vec![n.as_f64().unwrap()],
        other => panic!("unexpected {other}"),
    }
}

fn assert_close(name: &str, state: usize, ours: &[f64], theirs: &[f64]) {
    assert_eq!(ours.len(), theirs.len(), "{name}: sizes differ");
    for (i, (a, b)) in ours.iter().zip(theirs).enumerate() {
        let tol = 1e-9 * (1.0 + b.abs());
        assert!(
            (a - b).abs() <= tol,
            "state {state}, {name}[{i}]: ours {a}, reference {b}"
        );
    }
}

/// Row-major entries of a nalgebra matrix, as the reference stores them.
fn row_major<const R: usize, const C: usize>(m: &nalgebra::SMatrix<f64, R, C>) -> Vec<f64> {
    m.transpose().iter().copied().collect()
}

/// Row-major entries of a run-time sized matrix.
fn row_major_dyn(m: &DMatrix<f64>) -> Vec<f64> {
    m.transpose().iter().copied().collect()
}

#[test]
fn every_term_matches_pinocchio_at_the_reference_states() {
    let robot = Robot5R::default();
    let cases: Vec<Value> = serde_json::from_str(REFERENCE).unwrap();
    assert_eq!(cases.len(), 5);
    for (k, case) in cases.iter().enumerate() {
        let generalized = numbers(&case["state"]["q"]);
        let q = Robot5R::body(&generalized);
        let w = SVector::<f64, 8>::from_column_slice(&numbers(&case["state"]["w"]));
        let r = robot.reduced(&q, &w);
        let dq = robot.velocity(q[2], &w);
        let full = robot.full(&generalized, dq.as_slice());
        let check =
            |name: &str, ours: Vec<f64>| assert_close(name, k, &ours, &numbers(&case[name]));
        check("M", row_major_dyn(&full.m));
        check("C", row_major_dyn(&full.c));
        check("D", full.d.iter().copied().collect());
        check("F", full.f.iter().copied().collect());
        check("G", row_major(&robot.platform().kinematics(q[2])));
        check("M_c", row_major(&r.m_c));
        check("C_c", row_major(&r.c_c));
        check("C_K", row_major_dyn(&robot.reduced_rate(&q, &w).c_k));
        check("D_c", r.d_c.iter().copied().collect());
        check("F_c", r.f_c.iter().copied().collect());
    }
}
