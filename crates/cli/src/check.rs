//! `mobman check`: a scenario's values checked without running it (the checks of `mobman run`,
//! [`Scenario::build`]); `--print` writes it with every default filled in
//! ([`Scenario::to_toml`], Python's `Scenario.to_toml()`).

use std::io::Write;
use std::path::Path;

use anyhow::Context;
use mobman_scenario::Scenario;

use crate::scenario::{in_file, load_scenario};

/// Runs `mobman check`.
pub fn run(path: &Path, print: bool) -> anyhow::Result<()> {
    let scenario: Scenario = load_scenario(Some(path))?;
    let built = scenario.build().map_err(in_file(Some(path)))?;
    if print {
        return std::io::stdout()
            .lock()
            .write_all(scenario.to_toml().as_bytes())
            .context("cannot write to stdout");
    }
    let joints = built.joints();
    say!(
        "{}: a valid scenario ({}, an arm of {}, {} s)",
        path.display(),
        scenario.name,
        crate::count(joints, "joint"),
        scenario.duration
    );
    Ok(())
}
