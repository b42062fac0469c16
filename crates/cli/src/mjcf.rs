//! `mobman mjcf`: the scenario's robot as MJCF for MuJoCo ([`mobman_mjcf::to_mjcf`];
//! docs/contact.md).

use std::io::Write;
use std::path::Path;

use anyhow::Context;

use crate::scenario::load_scenario;
use mobman_draw::atomic::write_bytes_atomic;

/// Runs `mobman mjcf`: the XML on stdout, or into `out`.
pub fn run(path: Option<&Path>, out: Option<&Path>) -> anyhow::Result<()> {
    let scenario = load_scenario(path)?;
    let xml = mobman_mjcf::to_mjcf(&scenario).map_err(|e| match path {
        Some(path) => e.in_file(path),
        None => e,
    })?;
    match out {
        Some(out) => write_bytes_atomic(out, xml.as_bytes()),
        None => std::io::stdout()
            .lock()
            .write_all(xml.as_bytes())
            .context("cannot write to stdout"),
    }
}
