//! The paper's scenarios (docs/model.md, Controllers: Desired motions) against the independent SciPy/Pinocchio reference.

mod common;

/// The reference README expects ~1e-6 m agreement from a correct implementation at rtol ~1e-8.
const REFERENCE_SOLVER: Solver = Solver::Bdf {
    rtol: 1e-8,
    atol: 1e-10,
    max_step: 0.5,
};

use common::paper;
use mobman_controllers::{Circle, Square};
use mobman_sim::{Sample, Simulation, Solver};

/// Reference rows: (column names, rows of numbers).
fn reference(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

fn value(s: &Sample<5, 8>, name: &str) -> f64 {
    let idx = |prefix: &str| name[prefix.len()..].parse::<usize>().unwrap() - 1;
    match name {
        "t" => s.t,
        "x" => s.q[0],
        "y" => s.q[1],
        "theta" => s.q[2],
        "eta1" | "eta2" | "eta3" => s.w[idx("eta")],
        "x_e" => s.platform_errors[0],
        "y_e" => s.platform_errors[1],
        "theta_e" => s.platform_errors[2],
        "u1" | "u2" | "u3" => s.u[idx("u")],
        n if n.starts_with("e_q") => s.e_q[idx("e_q")],
        n if n.starts_with("tau") => s.tau[idx("tau")],
        n if n.starts_with('q') => s.q[3 + idx("q")],
        other => panic!("unknown column {other}"),
    }
}

fn compare(sim: &Simulation<5, 8>, csv: &str, pos_tol: f64, torque_tol: f64) -> Vec<Sample<5, 8>> {
    let mut samples = Vec::new();
    let summary = sim.run(|s| samples.push(s.clone())).unwrap();
    assert_eq!(samples.len(), 6001);
    let (header, rows) = reference(csv);
    let mut worst = vec![0.0f64; header.len()];
    for row in &rows {
        let s = &samples[(row[0] * 100.0).round() as usize];
        assert!((s.t - row[0]).abs() < 1e-12);
        for (k, name) in header.iter().enumerate().skip(1) {
            worst[k] = worst[k].max((value(s, name) - row[k]).abs());
        }
    }
    for (k, name) in header.iter().enumerate().skip(1) {
        let tol = if name.starts_with('u') || name.starts_with("tau") {
            torque_tol
        } else {
            pos_tol
        };
        assert!(
            worst[k] <= tol,
            "{name}: worst difference {:e} > {tol:e}",
            worst[k]
        );
    }
    eprintln!(
        "steps {:?}, worst {:?}",
        summary.stats,
        header.iter().zip(&worst).collect::<Vec<_>>()
    );
    samples
}

#[test]
fn paper_circle_matches_the_reference() {
    let sim = paper(Box::new(Circle::new(10.0, 0.1).unwrap()), REFERENCE_SOLVER);
    let samples = compare(
        &sim,
        include_str!("data/paper-circle-reference.csv"),
        1e-6,
        1e-4,
    );
    let last = samples.last().unwrap();
    assert!(last.platform_errors[0].hypot(last.platform_errors[1]) < 0.03);
}

#[test]
fn paper_square_matches_the_reference() {
    let sim = paper(Box::new(Square::new(10.0, 1.0).unwrap()), REFERENCE_SOLVER);
    compare(
        &sim,
        include_str!("data/paper-square-reference.csv"),
        1e-6,
        1e-4,
    );
}
