//! A simulation of any arm size behind one object-safe interface.

use nalgebra::{Isometry3, SVector, Vector3};

use crate::{Cancel, Columns, SimError, Simulation, Summary};

/// A simulation driven without knowing its arm's size: what a command line, a sweep or a
/// language binding needs. Samples come as rows of numbers in the order of
/// [`Run::layout`] (the columns of `trajectory.csv`). It also gives the plant's arm at a
/// configuration (its link frames and tool point), for whoever draws a run.
pub trait Run: Send + Sync {
    /// Where each signal sits in a sample row.
    fn layout(&self) -> Columns;

    /// The plant arm's link frames in the platform frame at the joint coordinates `joints`
    /// ([`mobman_dynamics::Arm::link_frames`]), `joints` holding [`Columns::joints`] numbers.
    fn link_frames(&self, joints: &[f64]) -> Vec<Isometry3<f64>>;

    /// The plant arm's tool point in the platform frame at the joint coordinates `joints`.
    fn tool_point(&self, joints: &[f64]) -> Vector3<f64>;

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
    fn layout(&self) -> Columns {
        Columns::new(N, self.controller.state_names())
    }

    fn link_frames(&self, joints: &[f64]) -> Vec<Isometry3<f64>> {
        self.plant
            .arm()
            .link_frames(&SVector::from_column_slice(joints))
    }

    fn tool_point(&self, joints: &[f64]) -> Vector3<f64> {
        self.plant
            .arm()
            .tool_point(&SVector::from_column_slice(joints))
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
        let mut row = Vec::with_capacity(self.layout().len());
        self.run_cancellable(cancel, |sample| {
            sample.write_row(&self.plant.tool_point(&sample.q), &mut row);
            sink(&row);
        })
    }

    fn run_summary_cancellable(&self, cancel: &Cancel) -> Result<Summary, SimError> {
        self.run_cancellable(cancel, |_| {})
    }
}
