//! The runs of a sweep: one run into its row of `results.csv`, and all of them in parallel.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use mobman_report::{metric_fields, metric_names};
use mobman_sim::{Cancel, Run, SimError};
use rayon::prelude::*;
use toml::Value;

use crate::{Error, Sweep};

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// It finished.
    Ok,
    /// The integration diverged.
    Diverged,
    /// Its scenario is not valid, or the solver failed otherwise.
    Failed,
}

impl Status {
    /// `ok`, `diverged` or `failed`, as in `results.csv`.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Diverged => "diverged",
            Status::Failed => "failed",
        }
    }
}

/// One run of a sweep: a row of `results.csv`.
#[derive(Clone, Debug, PartialEq)]
pub struct RunRow {
    /// The run index.
    pub run: usize,
    /// The swept values, in the order of [`Sweep::keys`].
    pub values: Vec<Value>,
    /// How it ended.
    pub status: Status,
    /// Why it did not finish (empty when it did).
    pub message: String,
    /// The metrics ([`metric_fields`]) of a run that finished.
    pub metrics: Option<Vec<(String, f64)>>,
    /// How long it took \[s\].
    pub wall_s: f64,
}

impl RunRow {
    /// The row's fields as `results.csv` writes them, under [`header`]: a failed run has empty
    /// metric fields, one for each of the `joints`-joint arm's metrics.
    pub fn fields(&self, joints: usize) -> Vec<String> {
        let mut row = vec![self.run.to_string()];
        row.extend(self.values.iter().map(value_field));
        row.extend([self.status.as_str().to_string(), self.message.clone()]);
        match &self.metrics {
            Some(metrics) => row.extend(metrics.iter().map(|(_, v)| number_field(*v))),
            None => row.extend(metric_names(joints).iter().map(|_| String::new())),
        }
        row.push(number_field(self.wall_s));
        row
    }
}

/// The header of `results.csv`: the run index, the swept `keys`, status and message, the
/// `metrics`' names and the wall time.
pub fn header(keys: &[String], metrics: &[String]) -> Vec<String> {
    let mut h = vec!["run".to_string()];
    h.extend(keys.iter().cloned());
    h.extend(["status".to_string(), "message".to_string()]);
    h.extend(metrics.iter().cloned());
    h.push("wall_s".into());
    h
}

/// A number as a CSV field: the shortest text that reads back to the same `f64`.
pub fn number_field(v: f64) -> String {
    zmij::Buffer::new().format(v).to_string()
}

/// A swept value as a CSV field.
pub fn value_field(v: &Value) -> String {
    match v {
        Value::Float(f) => number_field(*f),
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

impl Sweep {
    /// Runs run `index`, with its simulation if one was kept by [`Sweep::check`]. A run that
    /// does not finish is a row too, with its status and message; so is a panic inside it
    /// (failed).
    pub fn run_one(&self, index: usize, kept: Option<Box<dyn Run>>) -> RunRow {
        self.run_one_cancellable(index, kept, &Cancel::new())
            .expect("a flag never set cancels nothing")
    }

    /// [`Sweep::run_one`] that gives no row once `cancel` is set: a run that has not started
    /// does not start, and one under way stops before its next solver step.
    pub fn run_one_cancellable(
        &self,
        index: usize,
        kept: Option<Box<dyn Run>>,
        cancel: &Cancel,
    ) -> Option<RunRow> {
        if cancel.is_cancelled() {
            return None;
        }
        let start = Instant::now();
        // Err(None): cancelled, no row.
        let outcome = catch_unwind(AssertUnwindSafe(|| {
            let sim = match kept {
                Some(sim) => sim,
                None => self
                    .simulation(index)
                    .map_err(|e| Some((Status::Failed, e.chain())))?,
            };
            match sim.run_summary_cancellable(cancel) {
                Ok(summary) => Ok(summary.metrics),
                Err(SimError::Cancelled { .. }) => Err(None),
                Err(e @ SimError::Diverged { .. }) => Err(Some((Status::Diverged, e.to_string()))),
                Err(e) => Err(Some((Status::Failed, e.to_string()))),
            }
        }))
        .unwrap_or_else(|_| {
            Err(Some((
                Status::Failed,
                "internal error: the run panicked".to_string(),
            )))
        });
        let (status, message, metrics) = match outcome {
            Ok(metrics) => (Status::Ok, String::new(), Some(metric_fields(&metrics))),
            Err(Some((status, message))) => (status, message, None),
            Err(None) => return None,
        };
        Some(RunRow {
            run: index,
            values: self.values(index),
            status,
            message,
            metrics,
            wall_s: start.elapsed().as_secs_f64(),
        })
    }

    /// Builds and checks the simulations of the runs `indices`, in parallel in the current
    /// rayon pool, counting each in `checked`; keeps them for [`Sweep::run_each`] if `keep`
    /// (about 1.2 kB each), else each is built again when it runs. The first run with a bad
    /// value written in `[grid]` is the error; a run whose fault is a drawn value or a
    /// combination of values (an error keyed by a key that is not a `[grid]` key: a negative
    /// drawn mass, a swept `duration` that gives the base's `sensing.rate` too many ticks) is
    /// not: it is built again when it runs, and its row says `failed` with the reason.
    pub fn check(
        &self,
        indices: &[usize],
        keep: bool,
        checked: &AtomicUsize,
    ) -> Result<Vec<Option<Box<dyn Run>>>, Error> {
        let grid_keys = &self.keys()[..self.grid_dims()];
        indices
            .par_iter()
            .map(|&i| {
                let sim = match self.simulation(i) {
                    Ok(sim) => Ok(keep.then_some(sim)),
                    Err(e)
                        if e.key()
                            .is_some_and(|k| grid_keys.iter().any(|g| within(k, g))) =>
                    {
                        Err(e)
                    }
                    Err(_) => Ok(None),
                };
                checked.fetch_add(1, Ordering::Relaxed);
                sim
            })
            .collect()
    }

    /// Runs the runs `indices` with their simulations `built` (from [`Sweep::check`]) in the
    /// current rayon pool, handing each row to `row` as it finishes; the first error of `row`
    /// stops the rest. The runs are taken in order as threads come free (a simulation is
    /// dropped once its run is done), so rows arrive nearly in run order.
    pub fn run_each<E: Send>(
        &self,
        indices: &[usize],
        built: Vec<Option<Box<dyn Run>>>,
        row: impl Fn(RunRow) -> Result<(), E> + Sync + Send,
    ) -> Result<(), E> {
        self.run_each_cancellable(indices, built, &Cancel::new(), row)
    }

    /// [`Sweep::run_each`] that stops once `cancel` is set: the runs under way stop before
    /// their next solver step and the others do not start, none of them giving a row (the rows
    /// handed out are of runs that finished before). Whether it was cancelled is the flag's.
    pub fn run_each_cancellable<E: Send>(
        &self,
        indices: &[usize],
        built: Vec<Option<Box<dyn Run>>>,
        cancel: &Cancel,
        row: impl Fn(RunRow) -> Result<(), E> + Sync + Send,
    ) -> Result<(), E> {
        indices
            .iter()
            .zip(built)
            .par_bridge()
            .try_for_each(|(&i, sim)| {
                self.run_one_cancellable(i, sim, cancel)
                    .map_or(Ok(()), &row)
            })
    }
}

/// Whether the dotted `key` is `swept` or one of its entries (`arm.link_masses.2` of
/// `arm.link_masses`).
fn within(key: &str, swept: &str) -> bool {
    key.strip_prefix(swept)
        .is_some_and(|rest| rest.is_empty() || rest.starts_with('.'))
}
