//! A run directory as `mobman run` writes it, for every front end (the CLI streams a run into
//! it; Python writes a finished result): `trajectory.csv` row by row as the samples arrive,
//! `summary.json`, the figures and the animation of the samples kept, and no file of an
//! earlier run that this one does not write.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use mobman_report::{RunSummary, push_csv_numbers, write_summary};
use mobman_scenario::{Built, Scenario};
use mobman_sim::Columns;

use crate::atomic::{
    AtomicFile, create_output_dir, remove_or_warn, remove_stale_temp_files, write_atomic,
};
use crate::{Thinning, animation, figures};

/// The samples, in a run directory.
pub const TRAJECTORY: &str = "trajectory.csv";
/// The status, scenario and metrics, in a run directory.
pub const SUMMARY: &str = "summary.json";

/// The names of every file a run may write into its directory.
fn output_names() -> Vec<String> {
    [TRAJECTORY, SUMMARY]
        .into_iter()
        .chain(animation::FILES)
        .map(String::from)
        .chain(figures::file_names())
        .collect()
}

/// Removes the files `names` that an earlier run left in `dir` and this run does not write,
/// so that they cannot pass for this run's (only mobman's own files, by name).
fn remove_stale(dir: &Path, names: impl IntoIterator<Item = String>) {
    for name in names {
        remove_or_warn(&dir.join(name));
    }
}

fn write_json(path: &Path, summary: &RunSummary) -> anyhow::Result<()> {
    write_atomic(path, |out| Ok(write_summary(out, summary)?))
}

/// A run directory being written: `trajectory.csv` a row per sample as the samples arrive,
/// renamed into place only if the run finishes; the samples to draw are kept for the figures
/// and the animation if there are to be plots.
pub struct RunWriter {
    dir: PathBuf,
    file: AtomicFile,
    line: Vec<u8>,
    /// `None` without plots; at most `[output] animation_frames` samples (20,000 take 7 MB).
    samples: Option<Thinning>,
    /// The first error writing a row, reported when the run ends.
    error: Option<std::io::Error>,
}

impl RunWriter {
    /// Creates `dir` (refusing one that holds a sweep) and starts its `trajectory.csv` with the
    /// header `columns`; keeps the samples to draw if `keep` is the number of samples expected
    /// and the number to draw.
    pub fn create(
        dir: &Path,
        columns: Columns,
        keep: Option<(usize, usize)>,
    ) -> anyhow::Result<Self> {
        // As `mobman sweep` refuses a run's directory: the two results' files would mix.
        if let Some(f) = ["sweep.json", "results.csv"]
            .iter()
            .find(|f| dir.join(f).exists())
        {
            anyhow::bail!(
                "{} holds a sweep (its {f}): writing a run there would mix their files; choose \
                 another output directory",
                dir.display()
            );
        }
        create_output_dir(dir)?;
        remove_stale_temp_files(dir, &output_names());
        let path = dir.join(TRAJECTORY);
        let mut file = AtomicFile::create(&path)?;
        writeln!(file, "{}", columns.names().join(","))
            .with_context(|| format!("cannot write {}", path.display()))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            file,
            line: Vec::with_capacity(1024),
            samples: keep.map(|(total, frames)| Thinning::new(columns, total, frames)),
            error: None,
        })
    }

    /// Writes the next sample (an error is kept for [`finish`](Self::finish)).
    pub fn push(&mut self, row: &[f64]) {
        if self.error.is_some() {
            return;
        }
        self.line.clear();
        push_csv_numbers(&mut self.line, row);
        self.error = self.file.write_all(&self.line).err();
        if let Some(samples) = &mut self.samples {
            samples.push(row);
        }
    }

    /// Ends the run of `scenario` (built as `built`) that finished: `trajectory.csv` into
    /// place, `summary`, and with plots the figures and the animation (an earlier run's figure
    /// that this one does not draw, the estimates, removed).
    pub fn finish(
        self,
        scenario: &Scenario,
        built: &Built,
        summary: &RunSummary,
    ) -> anyhow::Result<()> {
        if let Some(e) = self.error {
            return Err(e)
                .with_context(|| format!("cannot write {}", self.dir.join(TRAJECTORY).display()));
        }
        remove_stale(
            &self.dir,
            figures::file_names().chain(animation::FILES.map(String::from)),
        );
        self.file.commit()?;
        write_json(&self.dir.join(SUMMARY), summary)?;
        if let Some(samples) = self.samples {
            let drawn = samples.finish();
            // The plant's terrain; the simulation was built from it, so it is valid.
            let terrain = scenario.terrain.plant().context("the scenario's terrain")?;
            figures::write_all(&self.dir, &scenario.name, &drawn.rows, &terrain)?;
            animation::write(&self.dir, scenario, built, &drawn, None)?;
        }
        Ok(())
    }

    /// Ends the run of `scenario` (built as `built`) that did not finish: its `summary`, and with plots the
    /// animation of the samples up to the divergence at `diverged_at` (its time marked) if it
    /// diverged; the outputs of an earlier run must not pass for this one's, so the rest is
    /// removed.
    pub fn fail(
        self,
        scenario: &Scenario,
        built: &Built,
        summary: &RunSummary,
        diverged_at: Option<f64>,
    ) -> anyhow::Result<()> {
        let error = self.error.is_some();
        let animated = (self.samples)
            .map(Thinning::finish)
            .filter(|s| !s.rows.is_empty() && !error)
            .zip(diverged_at);
        let stale_animation = animation::FILES.iter().filter(|_| animated.is_none());
        remove_stale(
            &self.dir,
            figures::file_names()
                .chain(stale_animation.map(|f| f.to_string()))
                .chain([TRAJECTORY.into()]),
        );
        if let Some((samples, t)) = &animated {
            animation::write(&self.dir, scenario, built, samples, Some(*t))?;
        }
        write_json(&self.dir.join(SUMMARY), summary)
    }
}
