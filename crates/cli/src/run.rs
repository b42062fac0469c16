//! `mobman run`: one closed-loop simulation, written as CSV, JSON and plots.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;

use crate::count;
use crate::progress;
use crate::scenario::{in_file, load_scenario};
use mobman_draw::atomic::{AtomicFile, create_output_dir, remove_stale_temp_files, write_atomic};
use mobman_draw::{Thinning, animation, figures};
use mobman_report::{JointLimits, RunSummary, is_bad_input, push_csv_numbers, write_summary};
use mobman_scenario::Scenario;
use mobman_sim::{Cancel, SimError};

/// Options of `mobman run`.
pub struct RunOptions<'a> {
    /// Scenario file; the built-in paper circle when `None`.
    pub scenario: Option<&'a Path>,
    /// Output directory; `out/<scenario name>` when `None`.
    pub out: Option<PathBuf>,
    /// Skip the PNG/SVG plots and the animation.
    pub no_plots: bool,
    /// Print nothing but errors.
    pub quiet: bool,
}

/// `trajectory.csv` being written, a row per sample as the samples arrive; the samples to draw
/// are kept for the plots and the animation if there are to be plots.
struct TrajectoryWriter {
    file: AtomicFile,
    line: Vec<u8>,
    /// `None` without plots; at most `[output] animation_frames` samples (20,000 take 7 MB).
    samples: Option<Thinning>,
}

impl TrajectoryWriter {
    /// Starts a temporary `path` with the header of `columns`; keeps the samples to draw if
    /// `keep` is the number expected and the number to draw.
    fn create(
        path: &Path,
        columns: mobman_sim::Columns,
        keep: Option<(usize, usize)>,
    ) -> anyhow::Result<Self> {
        let mut file = AtomicFile::create(path)?;
        writeln!(file, "{}", columns.names().join(","))
            .with_context(|| format!("cannot write {}", path.display()))?;
        Ok(Self {
            file,
            line: Vec::with_capacity(1024),
            samples: keep.map(|(total, frames)| Thinning::new(columns, total, frames)),
        })
    }

    fn push(&mut self, row: &[f64]) -> std::io::Result<()> {
        self.line.clear();
        push_csv_numbers(&mut self.line, row);
        self.file.write_all(&self.line)?;
        if let Some(samples) = &mut self.samples {
            samples.push(row);
        }
        Ok(())
    }
}

fn write_json(path: &Path, summary: &RunSummary) -> anyhow::Result<()> {
    write_atomic(path, |out| Ok(write_summary(out, summary)?))
}

/// Removes the files `names` that an earlier run left in `dir` and this run does not write,
/// so that they cannot pass for this run's (only mobman's own files, by name).
fn remove_stale(dir: &Path, names: impl IntoIterator<Item = String>) {
    for name in names {
        let path = dir.join(name);
        match std::fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                eprintln!("warning: cannot remove {}: {e}", path.display());
            }
            _ => {}
        }
    }
}

/// The samples, in a run directory.
const TRAJECTORY: &str = "trajectory.csv";
/// The status, scenario and metrics, in a run directory.
const SUMMARY: &str = "summary.json";

/// The names of every file a run may write into its directory.
fn output_names() -> Vec<String> {
    [TRAJECTORY, SUMMARY]
        .into_iter()
        .chain(animation::FILES)
        .map(String::from)
        .chain(figures::file_names())
        .collect()
}

/// Runs `mobman run`; returns whether the simulation finished.
pub fn run(opts: &RunOptions<'_>) -> anyhow::Result<bool> {
    let scenario: Scenario = load_scenario(opts.scenario)?;
    let built = scenario.build().map_err(in_file(opts.scenario))?;
    let sim = built.run();
    let dir = opts
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&scenario.name));
    create_output_dir(&dir)?;
    remove_stale_temp_files(&dir, &output_names());

    // trajectory.csv is written as the samples arrive, while the integration goes on; it is
    // renamed into place only if the run finishes.
    let trajectory_path = dir.join(TRAJECTORY);
    let keep =
        (!opts.no_plots).then(|| (sim.sample_times().len(), animation::frame_count(&scenario)));
    let mut writer = TrajectoryWriter::create(&trajectory_path, built.layout(), keep)?;
    let mut write_error = None;
    let duration = sim.duration();
    let cancel = Cancel::new();
    let result = progress::while_running(opts.quiet, duration, &cancel, || {
        sim.run_rows_cancellable(&cancel, &mut |row| {
            if write_error.is_none() {
                write_error = writer.push(row).err();
            }
        })
    });
    let report = RunSummary::new(&scenario, built.chain(), &result);
    let summary = match result {
        Ok(summary) => summary,
        // The scenario's checks refuse these before the run; bad input all the same.
        Err(err) if is_bad_input(&err) => {
            return Err(err).with_context(|| format!("scenario {}", scenario.name));
        }
        Err(err) => {
            // The outputs of an earlier run must not pass for this one's. The animation shows
            // the samples up to the divergence, its time marked; the rest is not written.
            let diverged_at = match &err {
                SimError::Diverged { t, .. } => Some(*t),
                _ => None,
            };
            let TrajectoryWriter { samples, .. } = writer;
            let animated = samples
                .map(Thinning::finish)
                .filter(|s| !s.rows.is_empty() && write_error.is_none())
                .zip(diverged_at);
            let stale_animation = animation::FILES.iter().filter(|_| animated.is_none());
            remove_stale(
                &dir,
                figures::file_names()
                    .chain(stale_animation.map(|f| f.to_string()))
                    .chain([TRAJECTORY.into()]),
            );
            if let Some((samples, t)) = &animated {
                animation::write(&dir, &scenario, &built, samples, Some(*t))?;
            }
            write_json(&dir.join(SUMMARY), &report)?;
            eprintln!("error: scenario {}: {err}", scenario.name);
            eprintln!("  (summary written to {})", dir.join(SUMMARY).display());
            return Ok(false);
        }
    };

    if let Some(e) = write_error {
        return Err(e).with_context(|| format!("cannot write {}", trajectory_path.display()));
    }
    let TrajectoryWriter { file, samples, .. } = writer;
    if samples.is_none() {
        remove_stale(
            &dir,
            figures::file_names().chain(animation::FILES.map(String::from)),
        );
    }
    file.commit()?;
    write_json(&dir.join(SUMMARY), &report)?;
    if let Some(samples) = samples {
        let drawn = samples.finish();
        // An earlier run's figure that this one does not draw (the estimates) must not stay.
        remove_stale(&dir, figures::file_names());
        // The plant's terrain; the simulation was built from it, so it is valid.
        let terrain = scenario.terrain.plant().context("the scenario's terrain")?;
        figures::write_all(&dir, &scenario.name, &drawn.rows, &terrain)?;
        animation::write(&dir, &scenario, &built, &drawn, None)?;
    }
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
