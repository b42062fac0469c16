//! `mobman inspect`: every model term at given states, as JSON (the terms are
//! [`mobman_report::terms_at`]'s).

use std::io::Write;
use std::path::Path;

use anyhow::{Context, bail};
use mobman_report::terms_at;
use serde::Deserialize;
use serde_json::Value;

use mobman_scenario::{Scenario, ScenarioError};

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

/// The states of a state file: one object or an array of them (`true`).
fn parse_states(text: &str) -> anyhow::Result<(Vec<State>, bool)> {
    let value: Value = serde_json::from_str(text).context("not valid JSON")?;
    let (items, many) = match value {
        Value::Array(items) => (items, true),
        one @ Value::Object(_) => (vec![one], false),
        _ => bail!("expected an object {{\"q\": [...], \"w\": [...]}} or an array of them"),
    };
    let states = items
        .into_iter()
        .enumerate()
        .map(|(i, item)| {
            let state = serde_json::from_value(item);
            if many {
                state.with_context(|| format!("state [{i}]"))
            } else {
                Ok(state?)
            }
        })
        .collect::<anyhow::Result<_>>()?;
    Ok((states, many))
}

/// Runs `mobman inspect`.
pub fn run(path: Option<&Path>, state: &Path) -> anyhow::Result<()> {
    let scenario = load_scenario(path)?;
    // The scenario's errors before the state file's.
    scenario.plant_joints().map_err(in_file(path))?;
    let text = std::fs::read_to_string(state)
        .with_context(|| format!("cannot read state file {}", state.display()))?;
    let in_state_file = || format!("in state file {}", state.display());
    let (states, many) = parse_states(&text).with_context(in_state_file)?;
    let mut out = states
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let terms = terms_at(&scenario, &s.q, &s.w);
            if many {
                terms.with_context(|| format!("state [{i}]"))
            } else {
                Ok(terms?)
            }
        })
        .collect::<anyhow::Result<Vec<Value>>>()
        .with_context(in_state_file)?;
    let value = if many {
        Value::from(out)
    } else {
        out.remove(0)
    };
    let mut out = std::io::stdout().lock();
    writeln!(out, "{}", serde_json::to_string_pretty(&value)?).context("cannot write to stdout")?;
    Ok(())
}
