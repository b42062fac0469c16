//! `mobman animate DIR` and `mobman compare DIR1 DIR2 ...`: finished runs drawn again from
//! their directories (the scenario in `summary.json`, the samples in `trajectory.csv`). The
//! compare figures overlay the runs (paths, errors, torques), each named by its scenario.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use mobman_draw::atomic::create_output_dir;
use mobman_draw::{Thinning, animation};

use crate::rundir::RunDir;

/// Rebuilds `DIR/animation.html` and `animation.gif` from the run's `summary.json` (its
/// scenario) and `trajectory.csv`.
pub fn animate(dir: &Path, quiet: bool) -> anyhow::Result<()> {
    let run = RunDir::load(dir)?;
    let frames = animation::frame_count(&run.scenario);
    let drawn = Thinning::of(&run.rows, run.rows.len(), frames);
    animation::write(dir, &run.scenario, &run.built, &drawn, None)
        .with_context(|| format!("run directory {}", dir.display()))?;
    if !quiet {
        for file in animation::FILES {
            say!("{}", dir.join(file).display());
        }
    }
    Ok(())
}

/// `mobman compare`: reads every run directory in `dirs`, writes the overlays into `out`.
pub fn compare(dirs: &[PathBuf], out: &Path, quiet: bool) -> anyhow::Result<()> {
    if dirs.len() < 2 {
        bail!(
            "compare needs at least two run directories, got {}",
            dirs.len()
        );
    }
    let runs: Vec<RunDir> = dirs
        .iter()
        .map(|d| RunDir::load(d))
        .collect::<anyhow::Result<_>>()?;
    crate::out_is_no_input(out, dirs, "its figures would mix with the run's own")?;
    create_output_dir(out)?;
    let named: Vec<(&str, &mobman_draw::Rows)> = runs
        .iter()
        .map(|run| (run.scenario.name.as_str(), &run.rows))
        .collect();
    // Two runs of one scenario are told apart by their directories.
    mobman_draw::compare::write_all(out, &named, |i| dirs[i].display().to_string())?;
    if !quiet {
        say!("compared {} runs; figures in {}", runs.len(), out.display());
    }
    Ok(())
}
