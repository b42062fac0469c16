//! A simulation of any arm size behind one object-safe interface.

use crate::{Cancel, SimError, Simulation, Summary, columns};

/// A simulation driven without knowing its arm's size: what a command line, a sweep or a
/// language binding needs. Samples come as rows of numbers in the order of
/// [`Run::columns`] (the columns of `trajectory.csv`).
pub trait Run: Send + Sync {
    /// The number of arm joints.
    fn joints(&self) -> usize;

    /// The names of a sample row's entries ([`columns`]).
    fn columns(&self) -> Vec<String>;

    /// Simulated time \[s\].
    fn duration(&self) -> f64;

    /// The times of the samples.
    fn sample_times(&self) -> Vec<f64>;

    /// Runs the simulation, handing every sample to `sink` as a row, in time order.
    fn run_rows(&self, sink: &mut dyn FnMut(&[f64])) -> Result<Summary, SimError> {
        self.run_rows_cancellable(&Cancel::new(), sink)
    }

    /// Runs the simulation for its summary alone (a sweep's run).
    fn run_summary(&self) -> Result<Summary, SimError> {
        self.run_summary_cancellable(&Cancel::new())
    }

    /// [`Run::run_rows`] that stops with [`SimError::Cancelled`] once `cancel` is set
    /// ([`Simulation::run_cancellable`]).
    fn run_rows_cancellable(
        &self,
        cancel: &Cancel,
        sink: &mut dyn FnMut(&[f64]),
    ) -> Result<Summary, SimError>;

    /// [`Run::run_summary`] that stops with [`SimError::Cancelled`] once `cancel` is set.
    fn run_summary_cancellable(&self, cancel: &Cancel) -> Result<Summary, SimError>;
}

impl<const N: usize, const W: usize> Run for Simulation<N, W> {
    fn joints(&self) -> usize {
        N
    }

    fn columns(&self) -> Vec<String> {
        columns(N, self.controller.state_names())
    }

    fn duration(&self) -> f64 {
        self.duration
    }

    fn sample_times(&self) -> Vec<f64> {
        Simulation::sample_times(self)
    }

    fn run_rows_cancellable(
        &self,
        cancel: &Cancel,
        sink: &mut dyn FnMut(&[f64]),
    ) -> Result<Summary, SimError> {
        let mut row = Vec::with_capacity(self.columns().len());
        self.run_cancellable(cancel, |sample| {
            sample.write_row(&self.plant.tool_point(&sample.q), &mut row);
            sink(&row);
        })
    }

    fn run_summary_cancellable(&self, cancel: &Cancel) -> Result<Summary, SimError> {
        self.run_cancellable(cancel, |_| {})
    }
}
