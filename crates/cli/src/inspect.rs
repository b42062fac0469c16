//! `mobman inspect`: every model term at given states, as JSON (the terms are
//! [`mobman_report::terms_at`]'s).

use std::io::Write;
use std::path::Path;

use anyhow::Context;
use mobman_report::terms_at;
use serde::Deserialize;
use serde_json::Value;
use serde_json::error::Category;

use crate::scenario::{in_file, load_scenario};

/// One state as given in the file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct State {
    q: Vec<f64>,
    w: Vec<f64>,
}

/// A state file: one state, or an array of them. Read straight from the text (not through a
/// `serde_json::Value`, whose maps keep the last of two equal keys): serde's derive then refuses
/// a key given twice (`"q"` twice) as a duplicate field.
enum StateFile {
    One(State),
    Many(Vec<State>),
}

impl<'de> Deserialize<'de> for StateFile {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;

        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = StateFile;

            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("an object {\"q\": [...], \"w\": [...]} or an array of them")
            }

            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<StateFile, A::Error> {
                State::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(StateFile::One)
            }

            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<StateFile, A::Error> {
                let mut states = Vec::new();
                loop {
                    match seq.next_element::<State>() {
                        Ok(Some(state)) => states.push(state),
                        Ok(None) => return Ok(StateFile::Many(states)),
                        Err(e) => {
                            let i = states.len();
                            return Err(serde::de::Error::custom(format!("state [{i}]: {e}")));
                        }
                    }
                }
            }
        }

        d.deserialize_any(Visitor)
    }
}

/// The states of a state file: one object or an array of them (`true`).
fn parse_states(text: &str) -> anyhow::Result<(Vec<State>, bool)> {
    let file: StateFile = serde_json::from_str(text).map_err(|e| match e.classify() {
        Category::Data => anyhow::Error::from(e),
        Category::Syntax | Category::Eof | Category::Io => {
            anyhow::Error::from(e).context("not valid JSON")
        }
    })?;
    Ok(match file {
        StateFile::One(state) => (vec![state], false),
        StateFile::Many(states) => (states, true),
    })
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
