//! `mobman inspect`: every model term at given states, as JSON.

use std::io::Write;
use std::path::Path;

use anyhow::{Context, bail};
use mobman_dynamics::Robot;
use nalgebra::{Dim, Matrix, RawStorage};
use serde::Deserialize;
use serde_json::{Value, json};

use mobman_scenario::{Scenario, ScenarioError, WithRobot};

/// One state as given in the file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct State {
    q: Vec<f64>,
    w: Vec<f64>,
}

/// Loads the scenario (or the built-in default).
pub fn load_scenario(path: Option<&Path>) -> anyhow::Result<Scenario> {
    Ok(match path {
        Some(path) => Scenario::load(path)?,
        None => Scenario::default(),
    })
}

/// An error of the scenario's values, naming the file it came from (if any).
pub fn in_file(path: Option<&Path>) -> impl Fn(ScenarioError) -> ScenarioError {
    move |e| match path {
        Some(path) => e.in_file(path),
        None => e,
    }
}

fn to_fixed<const N: usize>(
    name: &str,
    values: &[f64],
) -> anyhow::Result<nalgebra::SVector<f64, N>> {
    if values.len() != N {
        bail!(
            "`{name}` has {} numbers; it must have exactly {N}",
            values.len()
        );
    }
    if let Some((i, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        bail!("`{name}[{i}]` = {v} is not a finite number");
    }
    Ok(nalgebra::SVector::from_column_slice(values))
}

/// States of an arm of `N` joints: `q` with `5 + N` entries, `w` with `W = 3 + N`.
type States<const W: usize> = Vec<(Vec<f64>, nalgebra::SVector<f64, W>)>;

fn parse_states<const N: usize, const W: usize>(text: &str) -> anyhow::Result<(States<W>, bool)> {
    let value: Value = serde_json::from_str(text).context("not valid JSON")?;
    let (items, many) = match value {
        Value::Array(items) => (items, true),
        one @ Value::Object(_) => (vec![one], false),
        _ => bail!("expected an object {{\"q\": [...], \"w\": [...]}} or an array of them"),
    };
    let parse = |item: Value| -> anyhow::Result<(Vec<f64>, nalgebra::SVector<f64, W>)> {
        let state: State = serde_json::from_value(item)?;
        if state.q.len() != N + 5 {
            bail!(
                "`q` has {} numbers; it must have exactly {} (x, y, θ, φ1, φ2 and {N} joints)",
                state.q.len(),
                N + 5
            );
        }
        if let Some((i, v)) = state.q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            bail!("`q[{i}]` = {v} is not a finite number");
        }
        Ok((state.q, to_fixed::<W>("w", &state.w)?))
    };
    let states = items
        .into_iter()
        .enumerate()
        .map(|(i, item)| {
            if many {
                parse(item).with_context(|| format!("state [{i}]"))
            } else {
                parse(item)
            }
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    Ok((states, many))
}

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
/// `mobman inspect` documents them.
pub fn terms<const N: usize, const W: usize>(
    robot: &Robot<N, W>,
    q: &[f64],
    w: &nalgebra::SVector<f64, W>,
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

/// The terms at the states of a state file, for the plant's size of arm.
struct Inspect<'a> {
    state: &'a Path,
    text: String,
}

impl WithRobot for Inspect<'_> {
    type Output = anyhow::Result<(Vec<Value>, bool)>;

    fn with<const N: usize, const W: usize>(
        self,
        robot: Robot<N, W>,
    ) -> Result<Self::Output, ScenarioError> {
        Ok(parse_states::<N, W>(&self.text)
            .with_context(|| format!("in state file {}", self.state.display()))
            .map(|(states, many)| {
                let out = states.iter().map(|(q, w)| terms(&robot, q, w)).collect();
                (out, many)
            }))
    }
}

/// Runs `mobman inspect`.
pub fn run(path: Option<&Path>, state: &Path) -> anyhow::Result<()> {
    let scenario = load_scenario(path)?;
    let text = std::fs::read_to_string(state)
        .with_context(|| format!("cannot read state file {}", state.display()))?;
    let (mut out, many) = scenario
        .with_robot(Inspect { state, text })
        .map_err(in_file(path))??;
    let value = if many {
        Value::from(out)
    } else {
        out.remove(0)
    };
    let mut out = std::io::stdout().lock();
    writeln!(out, "{}", serde_json::to_string_pretty(&value)?).context("cannot write to stdout")?;
    Ok(())
}
