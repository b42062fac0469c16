//! `mobman run`: one closed-loop simulation, written as CSV, JSON and plots.

use std::path::{Path, PathBuf};

use anyhow::Context;

use crate::count;
use crate::progress;
use crate::scenario::{in_file, load_scenario};
use mobman_draw::animation;
use mobman_draw::rundir::{RunWriter, SUMMARY};
use mobman_report::{JointLimits, RunSummary, is_bad_input};
use mobman_scenario::Scenario;
use mobman_sim::{Cancel, SimError};

/// Options of `mobman run`.
#[derive(clap::Args)]
pub struct RunOptions {
    /// Scenario file (TOML); the built-in paper circle when absent.
    scenario: Option<PathBuf>,
    /// Output directory [default: out/SCENARIO_NAME, the scenario's `name`].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Do not write PNG/SVG plots nor animation.html and animation.gif.
    #[arg(long)]
    no_plots: bool,
    /// Print nothing but errors.
    #[arg(long)]
    quiet: bool,
}

/// Runs `mobman run`; returns whether the simulation finished.
pub fn run(opts: &RunOptions) -> anyhow::Result<bool> {
    let scenario: Scenario = load_scenario(opts.scenario.as_deref())?;
    let built = scenario
        .build()
        .map_err(in_file(opts.scenario.as_deref()))?;
    let sim = built.run();
    let dir = opts
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&scenario.name));
    let keep =
        (!opts.no_plots).then(|| (sim.sample_times().len(), animation::frame_count(&scenario)));
    let mut writer = RunWriter::create(&dir, built.layout(), keep)?;
    let duration = sim.duration();
    let cancel = Cancel::new();
    let result = progress::while_running(opts.quiet, duration, &cancel, || {
        sim.run_rows_cancellable(&cancel, &mut |row| writer.push(row))
    });
    let report = RunSummary::new(&scenario, built.chain(), &result);
    let summary = match result {
        Ok(summary) => summary,
        // The scenario's checks refuse these before the run; bad input all the same.
        Err(err) if is_bad_input(&err) => {
            return Err(err).with_context(|| format!("scenario {}", scenario.name));
        }
        Err(err) => {
            let diverged_at = match &err {
                SimError::Diverged { t, .. } => Some(*t),
                _ => None,
            };
            writer.fail(&scenario, &built, &report, diverged_at)?;
            eprintln!("error: scenario {}: {err}", scenario.name);
            eprintln!("  (summary written to {})", dir.join(SUMMARY).display());
            return Ok(false);
        }
    };
    writer.finish(&scenario, &built, &report)?;
    if !opts.quiet {
        let m = &summary.metrics;
        let s = &summary.stats;
        say!(
            "{}: {duration} s simulated in {:.1} ms ({}, {})",
            scenario.name,
            summary.wall_s * 1e3,
            count(s.steps, "step"),
            count(s.rhs_evals, "right-hand side")
        );
        say!(
            "  platform position error: rms {:.4} m, max {:.4} m, final {:.4} m",
            m.position.rms,
            m.position.max,
            m.position.last
        );
        say!(
            "  heading error:           rms {:.4} rad, final {:.4} rad",
            m.heading.rms,
            m.heading.last
        );
        say!(
            "  joint error |e_q|:       rms {:.4} rad, final {:.2e} rad",
            m.joints.rms,
            m.joints.last
        );
        say!(
            "  max |u1|,|u2| {:.2} N·m, max |tau| {:.2} N·m, max |u3| {:.1e} (factitious, must be 0)",
            m.max_side_torque,
            m.max_joint_torque,
            m.max_factitious
        );
        if let Some(limits) = &report.joint_limits {
            say!("  URDF limits:             {}", limits_line(limits));
        }
        say!("  results in {}", dir.display());
    }
    Ok(true)
}

/// One line on the URDF limits of summary.json's `joint_limits`: which joints left their
/// position range, which exceeded their effort.
fn limits_line(limits: &JointLimits) -> String {
    let part = |flag: fn(&mobman_report::JointLimit) -> bool, good: &str, bad: &str| {
        let names: Vec<&str> = limits
            .joints
            .iter()
            .filter(|j| flag(j))
            .map(|j| j.name.as_str())
            .collect();
        if names.is_empty() {
            good.to_string()
        } else {
            format!("{bad} ({})", names.join(", "))
        }
    };
    format!(
        "{}; {}",
        part(
            |j| j.left_position_limits,
            "positions within",
            "positions LEFT the limits"
        ),
        part(
            |j| j.exceeds_effort_limit,
            "torques within effort",
            "torques EXCEED effort"
        )
    )
}
