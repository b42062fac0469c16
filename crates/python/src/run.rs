//! `mobman.run` and its result, and `mobman.inspect`.

use mobman_report::RunSummary;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::Serialize;
use serde_json::Value as Json;

use crate::convert::{json_to_array, json_to_py, value_error};
use crate::interrupt::interruptible;
use crate::scenario::Scenario;

/// The result of a run: `status` "ok" or "diverged", the CLI's `summary.json` `message`,
/// `metrics`, `solver`, `controller_state` (its `controller_state_final`), `joint_limits`
/// (URDF arms), and the
/// `trajectory.csv` columns.
#[pyclass(module = "mobman", frozen, get_all)]
pub struct RunResult {
    /// "ok" when the run finished, "diverged" when the integration did not.
    status: String,
    /// Why the run did not finish; None when it did.
    message: Option<String>,
    /// summary.json's metrics (empty for a diverged run).
    metrics: Py<PyDict>,
    /// summary.json's solver statistics (empty for a diverged run).
    solver: Py<PyDict>,
    /// summary.json's controller_state_final: the dynamic controller's state at the end by
    /// name (eta3r; an adaptive controller's estimates mu_hat, f_hat); empty for a diverged
    /// run.
    controller_state: Py<PyDict>,
    /// summary.json's joint_limits for an arm from a URDF file: each joint's sampled range
    /// against its position limits and its peak |τ| against its effort limit, and the two
    /// verdicts; empty for the 5R or a diverged run.
    joint_limits: Py<PyDict>,
    /// trajectory.csv's columns by name, 1-D float64 arrays (for a diverged run, the samples
    /// before it diverged).
    columns: Py<PyDict>,
}

#[pymethods]
impl RunResult {
    /// The columns as a pandas DataFrame (needs pandas), in trajectory.csv's order.
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas")?;
        pandas.getattr("DataFrame")?.call1((self.columns.bind(py),))
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let samples = self
            .columns
            .bind(py)
            .values()
            .iter()
            .next()
            .and_then(|c| c.len().ok())
            .unwrap_or(0);
        format!("RunResult(status={:?}, samples={samples})", self.status)
    }
}

/// Runs `scenario` as `mobman run` does, without writing files and without the GIL. A run
/// that diverges is a result with status "diverged"; a scenario that cannot run raises
/// ValueError with the CLI's message. Ctrl-C stops the run within about 50 ms with
/// KeyboardInterrupt (on Python's main thread, which alone handles signals).
#[pyfunction]
pub fn run(py: Python<'_>, scenario: &Scenario) -> PyResult<RunResult> {
    let inner = &scenario.inner;
    let built = &scenario.built;
    let sim = built.run();
    // The columns are allocated here, not on the run's thread: glibc gives a new thread an
    // arena of its own, where every run's large columns would be fresh pages (+7 % on a 600 s
    // run, measured).
    let columns = built.columns();
    let samples = sim.sample_times().len();
    let mut data: Vec<Vec<f64>> = columns
        .iter()
        .map(|_| Vec::with_capacity(samples))
        .collect();
    let result = interruptible(py, |cancel| {
        sim.run_rows_cancellable(cancel, &mut |row| {
            for (column, &v) in data.iter_mut().zip(row) {
                column.push(v);
            }
        })
    })?;
    if let Err(err) = &result
        && mobman_report::is_bad_input(err)
    {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "scenario {}: {err}",
            inner.name
        )));
    }
    let summary = RunSummary::new(inner, built.chain(), &result);
    RunResult::new(py, &summary, columns, data)
}

impl RunResult {
    /// The result of a run from its `summary.json` and its `trajectory.csv` columns `names`
    /// with their values `data` (one vector per column).
    pub fn new(
        py: Python<'_>,
        summary: &RunSummary,
        names: Vec<String>,
        data: Vec<Vec<f64>>,
    ) -> PyResult<Self> {
        // A part that the run does not have is an empty dict.
        fn dict<T: Serialize>(py: Python<'_>, part: Option<&T>) -> PyResult<Py<PyDict>> {
            let Some(part) = part else {
                return Ok(PyDict::new(py).unbind());
            };
            let json = serde_json::to_value(part).map_err(|e| value_error(&e))?;
            Ok(json_to_py(py, &json)?.cast_into::<PyDict>()?.unbind())
        }
        let table = PyDict::new(py);
        for (name, values) in names.into_iter().zip(data) {
            table.set_item(name, PyArray1::from_vec(py, values))?;
        }
        Ok(RunResult {
            status: summary.status.as_str().to_string(),
            message: summary.message.clone(),
            metrics: dict(py, summary.metrics.as_ref())?,
            solver: dict(py, summary.solver.as_ref())?,
            controller_state: dict(py, summary.controller_state_final.as_ref())?,
            joint_limits: dict(py, summary.joint_limits.as_ref())?,
            columns: table.unbind(),
        })
    }
}

/// Every model term of `mobman inspect` at the state `q` (x, y, θ, φ1, φ2 and the joints)
/// and `w` (the reduced velocities, 3 + joints): a dict of float64 arrays, vectors 1-D and
/// matrices 2-D, keyed as the CLI's JSON, computed without the GIL. Raises ValueError for
/// states of the wrong size or with entries that are not finite, and naming the term for a
/// state far out of the model's range where a term is not finite.
#[pyfunction]
pub fn inspect<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    q: Vec<f64>,
    w: Vec<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let inner = &scenario.inner;
    let terms = py
        .detach(|| mobman_report::terms_at(inner, &q, &w))
        .map_err(|e| value_error(&e))?;
    let out = PyDict::new(py);
    if let Json::Object(map) = &terms {
        for (key, value) in map {
            match json_to_array(py, value)? {
                Some(array) => out.set_item(key, array)?,
                None => out.set_item(key, json_to_py(py, value)?)?,
            }
        }
    }
    Ok(out)
}
