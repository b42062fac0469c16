//! The scenario of a command: a file read (its schema checked), or the built-in default.

use std::path::Path;

use mobman_scenario::{Scenario, ScenarioError};

/// Loads the scenario (or the built-in default). A sweep file (its keys `base`, `grid`,
/// `random` are no scenario's) is named as one, with the command that runs it.
pub fn load_scenario(path: Option<&Path>) -> anyhow::Result<Scenario> {
    let Some(path) = path else {
        return Ok(Scenario::default());
    };
    Scenario::load(path).map_err(|e| {
        if let Some(key @ ("base" | "grid" | "random")) = e.key() {
            let hint = format!(
                "{} is a sweep file (it has `{key}`), not a scenario: run it with `mobman sweep {}`",
                path.display(),
                path.display()
            );
            anyhow::Error::new(e).context(hint)
        } else {
            e.into()
        }
    })
}

/// An error of the scenario's values, naming the file it came from (if any).
pub fn in_file(path: Option<&Path>) -> impl Fn(ScenarioError) -> ScenarioError {
    move |e| match path {
        Some(path) => e.in_file(path),
        None => e,
    }
}
