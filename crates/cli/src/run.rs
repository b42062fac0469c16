//! `mobman run`: one closed-loop simulation, written as CSV, JSON and plots.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::Context;
use mobman_sim::Sample;
use serde_json::json;

use crate::atomic::write_atomic;
use crate::report::{
    metrics_json, solver_json, trajectory_header, trajectory_row, write_csv_numbers,
};
use crate::scenario::Scenario;
use crate::{figures, inspect::load_scenario};

/// Options of `mobman run`.
pub struct RunOptions<'a> {
    /// Scenario file; the built-in paper circle when `None`.
    pub scenario: Option<&'a Path>,
    /// Output directory; `out/<scenario name>` when `None`.
    pub out: Option<PathBuf>,
    /// Skip the PNG/SVG plots.
    pub no_plots: bool,
    /// Print nothing but errors.
    pub quiet: bool,
}

/// Progress on a terminal: simulated time against the duration, at most ten times a second.
struct Progress {
    enabled: bool,
    duration: f64,
    last: Instant,
}

impl Progress {
    fn tick(&mut self, t: f64) {
        if self.enabled && self.last.elapsed() > Duration::from_millis(100) {
            self.last = Instant::now();
            eprint!("\r  simulating: t = {t:7.2} s of {:.2} s", self.duration);
        }
    }

    fn finish(&self) {
        if self.enabled {
            eprint!("\r{:60}\r", "");
        }
    }
}

fn write_trajectory(path: &Path, samples: &[Sample]) -> anyhow::Result<()> {
    write_atomic(path, |out| {
        writeln!(out, "{}", trajectory_header().join(","))?;
        for s in samples {
            write_csv_numbers(out, &trajectory_row(s))?;
        }
        Ok(())
    })
}

fn write_json(path: &Path, value: &serde_json::Value) -> anyhow::Result<()> {
    write_atomic(path, |out| {
        Ok(serde_json::to_writer_pretty(&mut *out, value)?)
    })
}

/// Runs `mobman run`; returns whether the simulation finished.
pub fn run(opts: &RunOptions<'_>) -> anyhow::Result<bool> {
    let scenario: Scenario = load_scenario(opts.scenario)?;
    let sim = scenario.simulation().context("scenario")?;
    let dir = opts
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&scenario.name));
    std::fs::create_dir_all(&dir)
        .with_context(|| format!("cannot create output directory {}", dir.display()))?;

    let mut progress = Progress {
        enabled: !opts.quiet && std::io::stderr().is_terminal(),
        duration: sim.duration,
        last: Instant::now(),
    };
    let mut samples = Vec::with_capacity(sim.sample_times().len());
    let result = sim.run(|s| {
        progress.tick(s.t);
        samples.push(*s);
    });
    progress.finish();
    let scenario_json = serde_json::to_value(&scenario)?;
    let summary = match result {
        Ok(summary) => summary,
        Err(err) => {
            let report = json!({"status": "diverged", "message": err.to_string(), "scenario": scenario_json});
            write_json(&dir.join("summary.json"), &report)?;
            eprintln!("error: scenario {}: {err}", scenario.name);
            eprintln!(
                "  (summary written to {})",
                dir.join("summary.json").display()
            );
            return Ok(false);
        }
    };

    write_trajectory(&dir.join("trajectory.csv"), &samples)?;
    let report = json!({
        "status": "ok",
        "scenario": scenario_json,
        "solver": solver_json(&summary),
        "metrics": metrics_json(&summary.metrics),
    });
    write_json(&dir.join("summary.json"), &report)?;
    if !opts.no_plots {
        figures::write_all(&dir, &samples)?;
    }
    if !opts.quiet {
        let m = &summary.metrics;
        let s = &summary.stats;
        say!(
            "{}: {:.1} s simulated in {:.1} ms ({} steps, {} right-hand sides)",
            scenario.name,
            sim.duration,
            summary.wall_s * 1e3,
            s.steps,
            s.rhs_evals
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
        say!("  results in {}", dir.display());
    }
    Ok(true)
}
