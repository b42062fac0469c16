//! `mobman.ExternalRun`: the scenario's controller, sensing and report for a plant that Python
//! steps (MuJoCo in `mobman.contact`), its files written by mobman-report as the CLI's.

use std::path::PathBuf;

use mobman_draw::Rows;
use mobman_report::{OutsidePlant, RunSummary};
use mobman_sim::ExternalStep;
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::controller::{Command, floats};
use crate::convert::value_error;
use crate::run::RunResult;
use crate::scenario::Scenario;

/// A run of a scenario's controller on a plant outside mobman. At every tick `k / rate` call
/// `tick(t, q, qdot)` with the plant's exact state (the scenario's `[sensing]` noise is added
/// here, as `mobman run` adds it) and hold the command it returns; at every time of
/// `sample_times` call `sample(t, q, qdot, extra)` (after the tick at the same time). `finish`
/// gives the RunResult and writes trajectory.csv and summary.json as `mobman run` does.
#[pyclass(module = "mobman")]
pub struct ExternalRun {
    inner: Box<dyn ExternalStep>,
    /// The scenario, and its arm's URDF chain for summary.json's `joint_limits`.
    scenario: Scenario,
    /// The rows so far.
    rows: Rows,
}

#[pymethods]
impl ExternalRun {
    /// The run of `scenario` with the columns `extra` after mobman's and the slips; ValueError
    /// without `sensing.rate`, for a value the scenario's checks refuse, or for an extra name
    /// given twice or that is one of mobman's.
    #[new]
    fn new(scenario: &Scenario, extra: Vec<String>) -> PyResult<Self> {
        let n = extra.len();
        let inner = scenario
            .inner
            .external(extra)
            .map_err(|e| value_error(&e))?;
        // A column is found by its name: each extra one must be new.
        let names = inner.layout().names();
        let own = names.len() - n;
        if let Some(k) = (own..names.len()).find(|&k| names[..k].contains(&names[k])) {
            let clash = if names[..own].contains(&names[k]) {
                "one of mobman's columns (trajectory.csv's, slip1, slip2)"
            } else {
                "given twice"
            };
            let text = format!(
                "extra column `{}` is {clash}: extra names must be new",
                names[k]
            );
            return Err(pyo3::exceptions::PyValueError::new_err(text));
        }
        Ok(Self {
            rows: Rows::new(inner.layout(), 0),
            inner,
            scenario: scenario.clone(),
        })
    }

    /// One tick at `t` on the exact `q`, `qdot` (5 + n each): the command to hold, or None once
    /// the run has failed (a state the controller cannot take ends it as diverged).
    fn tick(
        &mut self,
        py: Python<'_>,
        t: f64,
        q: &Bound<'_, PyAny>,
        qdot: &Bound<'_, PyAny>,
    ) -> PyResult<Option<Command>> {
        let (q, qdot) = (floats("q", q)?, floats("qdot", qdot)?);
        let out = self.inner.tick(t, &q, &qdot).map_err(|e| value_error(&e))?;
        Ok(out.map(|out| Command::new(py, out)))
    }

    /// The sample at `t` of the exact `q`, `qdot` and the extra columns' values; False once the
    /// run has failed.
    fn sample(
        &mut self,
        t: f64,
        q: &Bound<'_, PyAny>,
        qdot: &Bound<'_, PyAny>,
        extra: &Bound<'_, PyAny>,
    ) -> PyResult<bool> {
        let (q, qdot, extra) = (
            floats("q", q)?,
            floats("qdot", qdot)?,
            floats("extra", extra)?,
        );
        let row = self
            .inner
            .sample(t, &q, &qdot, &extra)
            .map_err(|e| value_error(&e))?;
        Ok(row.map(|row| self.rows.push(&row)).is_some())
    }

    /// Ends the run at `t` as diverged: the plant failed, `message` says how, at `q`.
    fn fail(&mut self, t: f64, message: String, q: Vec<f64>) {
        self.inner.fail(t, message, &q);
    }

    /// Whether the run has failed.
    #[getter]
    fn failed(&self) -> bool {
        self.inner.failure().is_some()
    }

    /// The columns of a row: trajectory.csv's, slip1, slip2, then the extra ones.
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.rows.columns().names()
    }

    /// The controller's rate [Hz].
    #[getter]
    fn rate(&self) -> f64 {
        self.inner.rate()
    }

    /// The times of the samples [s], as `mobman run`'s.
    #[getter]
    fn sample_times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.inner.sample_times())
    }

    /// The result, summary.json with `plant` = {engine, version, timestep} and `steps` plant
    /// steps as the solver's; with `out`, trajectory.csv (of a run that finished) and
    /// summary.json are written there as `mobman run` writes them.
    #[pyo3(signature = (steps, engine, version, timestep, out=None))]
    fn finish(
        &self,
        py: Python<'_>,
        steps: usize,
        engine: String,
        version: String,
        timestep: f64,
        out: Option<PathBuf>,
    ) -> PyResult<RunResult> {
        let result = self.inner.finish(steps);
        let scenario = &self.scenario;
        let mut summary = RunSummary::new(&scenario.inner, scenario.built.chain(), &result);
        summary.plant = Some(OutsidePlant {
            engine,
            timestep,
            version,
        });
        let expected = self.inner.sample_times().len();
        // `finish` may be called again: the result gets a copy of the rows.
        let rows = self.rows.clone();
        let run = RunResult::new(py, scenario, summary, rows, expected, &result)?;
        if let Some(dir) = out {
            run.write_files(py, &dir, false)?;
        }
        Ok(run)
    }

    fn __repr__(&self) -> String {
        format!(
            "ExternalRun(joints={}, rate={}, samples={})",
            self.inner.layout().joints(),
            self.inner.rate(),
            self.rows.len()
        )
    }
}
