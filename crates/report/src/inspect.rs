//! Every model term at a state, as `mobman inspect` prints it (docs/cli.md).

use mobman_dynamics::Robot;
use mobman_scenario::{Scenario, WithRobot};
use nalgebra::{Dim, Matrix, RawStorage, SVector};
use serde_json::{Value, json};

use crate::Error;

fn rows<R: Dim, C: Dim, S: RawStorage<f64, R, C>>(m: &Matrix<f64, R, C, S>) -> Value {
    Value::from(
        m.row_iter()
            .map(|r| r.iter().copied().collect::<Vec<_>>())
            .collect::<Vec<_>>(),
    )
}

fn column<R: Dim, S: RawStorage<f64, R>>(v: &Matrix<f64, R, nalgebra::U1, S>) -> Value {
    Value::from(v.iter().copied().collect::<Vec<_>>())
}

/// All terms at one state (generalized coordinates `q`, reduced velocities `w`), keyed as
/// `mobman inspect` documents them: vectors as arrays, matrices as arrays of rows.
pub fn terms<const N: usize, const W: usize>(
    robot: &Robot<N, W>,
    q: &[f64],
    w: &SVector<f64, W>,
) -> Value {
    let body = Robot::<N, W>::body(q);
    let reduced = robot.reduced(&body, w);
    let rate = robot.reduced_rate(&body, w);
    let full = robot.full(q, robot.velocity(q[2], w).as_slice());
    let theta = q[2];
    let platform = robot.platform();
    json!({
        "q": Value::from(q.to_vec()),
        "w": column(w),
        "M": rows(&full.m),
        "C": rows(&full.c),
        "D": column(&full.d),
        "F": column(&full.f),
        "G": rows(&platform.kinematics(theta)),
        "G_dot": rows(&platform.kinematics_dot(theta, reduced.dq[2])),
        "B_e_star": rows(&reduced.b_e_star),
        "M_c": rows(&reduced.m_c),
        "C_c": rows(&reduced.c_c),
        "C_K": rows(&rate.c_k),
        "D_c": column(&reduced.d_c),
        "F_c": column(&reduced.f_c),
    })
}

/// The keys of [`terms`] in the order docs/cli.md gives them.
const TERMS: [&str; 14] = [
    "q", "w", "M", "C", "D", "F", "G", "G_dot", "B_e_star", "M_c", "C_c", "C_K", "D_c", "F_c",
];

/// Where `value` (a number, an array of numbers or of rows) holds a JSON `null`, the value
/// that a non-finite number becomes: `[i]` or `[i][j]`, `""` for a bare number.
fn non_finite_at(value: &Value) -> Option<String> {
    match value {
        Value::Null => Some(String::new()),
        Value::Array(items) => items
            .iter()
            .enumerate()
            .find_map(|(i, v)| non_finite_at(v).map(|at| format!("[{i}]{at}"))),
        _ => None,
    }
}

/// Refuses terms with an entry that is not finite (a state far out of the model's range,
/// `q[0]` = 1e308 say), naming the first such term in docs/cli.md's order.
fn check_terms(terms: Value) -> Result<Value, Error> {
    for term in TERMS {
        if let Some(at) = terms.get(term).and_then(non_finite_at) {
            return Err(Error::TermNotFinite { term, at });
        }
    }
    Ok(terms)
}

/// Checks that `values` has exactly `expected` finite entries.
fn check(name: &'static str, values: &[f64], expected: usize, what: String) -> Result<(), Error> {
    if values.len() != expected {
        return Err(Error::Length {
            name,
            got: values.len(),
            expected,
            what,
        });
    }
    match values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        Some((index, &value)) => Err(Error::NotFinite { name, index, value }),
        None => Ok(()),
    }
}

/// [`terms`] of the plant of `scenario` (its `[platform]`, `[arm]` and `[terrain]`) at `q`
/// (x, y, θ, φ1, φ2 and the joints) and `w` (3 + joints entries), their sizes and values
/// checked, and the terms too: a term with an entry that is not finite (a state far out of the
/// model's range) is [`Error::TermNotFinite`].
pub fn terms_at(scenario: &Scenario, q: &[f64], w: &[f64]) -> Result<Value, Error> {
    scenario.with_robot(TermsAt { q, w })
}

/// [`terms_at`] for the plant's size of arm.
struct TermsAt<'a> {
    q: &'a [f64],
    w: &'a [f64],
}

impl WithRobot for TermsAt<'_> {
    type Output = Value;
    type Error = Error;

    fn with<const N: usize, const W: usize>(self, robot: Robot<N, W>) -> Result<Value, Error> {
        let (q, w) = (self.q, self.w);
        check("q", q, N + 5, format!(" (x, y, θ, φ1, φ2 and {N} joints)"))?;
        check("w", w, N + 3, String::new())?;
        check_terms(terms(&robot, q, &SVector::<f64, W>::from_column_slice(w)))
    }
}
