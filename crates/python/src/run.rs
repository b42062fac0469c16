//! `mobman.run` and its result (its files written and drawn as the CLI's), `mobman.compare`
//! and `mobman.inspect`.

use std::path::{Path, PathBuf};

use mobman_draw::atomic::create_output_dir;
use mobman_draw::rundir::RunWriter;
use mobman_draw::{Rows, Thinning, animation};
use mobman_report::{RunSummary, Status};
use mobman_sim::{SimError, Summary};
use numpy::PyArray1;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{IntoPyDict, PyDict};
use serde::Serialize;

use crate::convert::{json_to_numpy, json_to_py, value_error};
use crate::interrupt::interruptible;
use crate::scenario::Scenario;

/// The result of a run: `status` "ok" or "diverged", the CLI's `summary.json` `message`,
/// `metrics`, `solver`, `controller_state` (its `controller_state_final`), `joint_limits`
/// (URDF arms), and the `trajectory.csv` columns; with the scenario, the summary and the rows
/// kept, it writes and draws what `mobman run` does.
#[pyclass(module = "mobman", frozen)]
pub struct RunResult {
    /// "ok" when the run finished, "diverged" when the integration did not.
    #[pyo3(get)]
    status: String,
    /// Why the run did not finish; None when it did.
    #[pyo3(get)]
    message: Option<String>,
    /// summary.json's metrics (empty for a diverged run).
    #[pyo3(get)]
    metrics: Py<PyDict>,
    /// summary.json's solver statistics (empty for a diverged run).
    #[pyo3(get)]
    solver: Py<PyDict>,
    /// summary.json's controller_state_final: the dynamic controller's state at the end by
    /// name (eta3r; an adaptive controller's estimates mu_hat, f_hat); empty for a diverged
    /// run.
    #[pyo3(get)]
    controller_state: Py<PyDict>,
    /// summary.json's joint_limits for an arm from a URDF file: each joint's sampled range
    /// against its position limits and its peak |τ| against its effort limit, and the two
    /// verdicts; empty for the 5R or a diverged run.
    #[pyo3(get)]
    joint_limits: Py<PyDict>,
    /// trajectory.csv's columns by name, 1-D float64 arrays (for a diverged run, the samples
    /// before it diverged).
    #[pyo3(get)]
    columns: Py<PyDict>,
    /// What the run's files are written from: the scenario that ran, summary.json and the
    /// rows of trajectory.csv (the columns above may be changed by the caller; these are not).
    scenario: Scenario,
    summary: RunSummary,
    rows: Rows,
    /// The number of samples the run was to have, which sets the frames drawn (as the CLI's).
    expected: usize,
    /// The time the run diverged at, marked in its animation.
    diverged_at: Option<f64>,
}

/// An error of writing or drawing, as an OSError with its causes.
fn os_error(err: anyhow::Error) -> PyErr {
    PyOSError::new_err(format!("{err:#}"))
}

#[pymethods]
impl RunResult {
    /// The columns as a pandas DataFrame (needs pandas), in trajectory.csv's order.
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas")?;
        pandas.getattr("DataFrame")?.call1((self.columns.bind(py),))
    }

    /// Writes into `dir` what `mobman run` writes for the scenario, byte for byte but the wall
    /// time: trajectory.csv, summary.json, the figures and the animation (a diverged run: its
    /// summary and the animation up to the divergence), removing an earlier run's files.
    fn write(&self, py: Python<'_>, dir: PathBuf) -> PyResult<()> {
        self.write_files(py, &dir, true)
    }

    /// The page `animation.html` that `mobman run` writes, as a string.
    fn animation_html(&self, py: Python<'_>) -> PyResult<String> {
        py.detach(|| {
            let (scenario, built) = (&self.scenario.inner, &self.scenario.built);
            let frames = animation::frame_count(scenario);
            let drawn = Thinning::of(&self.rows, self.expected, frames);
            // The page is written with its GIF, atomically, into a directory of its own.
            let dir = tempfile::tempdir()?;
            animation::write(dir.path(), scenario, built, &drawn, self.diverged_at)?;
            Ok(std::fs::read_to_string(dir.path().join(animation::FILE))?)
        })
        .map_err(os_error)
    }

    /// The animation inline in Jupyter: the page in an iframe's `srcdoc`, where its scripts
    /// run, self-contained as the file.
    fn _repr_html_(&self, py: Python<'_>) -> PyResult<String> {
        let page = self.animation_html(py)?;
        let quoted = page.replace('&', "&amp;").replace('"', "&quot;");
        Ok(format!(
            "<iframe srcdoc=\"{quoted}\" style=\"width: 100%; height: 600px; border: 0\"></iframe>"
        ))
    }

    fn __repr__(&self) -> String {
        format!(
            "RunResult(status={:?}, samples={})",
            self.status,
            self.rows.len()
        )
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
    // The rows are allocated here, not on the run's thread: glibc gives a new thread an arena
    // of its own, where every run's large rows would be fresh pages (+7 % on a 600 s run,
    // measured).
    let expected = sim.sample_times().len();
    let mut rows = Rows::new(built.layout(), expected);
    let result = interruptible(py, |cancel| {
        sim.run_rows_cancellable(cancel, &mut |row| rows.push(row))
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
    RunResult::new(py, scenario, summary, rows, expected, &result)
}

impl RunResult {
    /// Writes `mobman run`'s files into `dir`, without the figures and the animation unless
    /// `plots`; ValueError for an empty `dir`.
    pub fn write_files(&self, py: Python<'_>, dir: &Path, plots: bool) -> PyResult<()> {
        // As the CLI's `--out ''`: an empty path is no directory (the files would land in the
        // working directory).
        if dir.as_os_str().is_empty() {
            return Err(pyo3::exceptions::PyValueError::new_err(
                "the output directory is empty: give a directory (\".\" for the current one)",
            ));
        }
        py.detach(|| {
            let (scenario, built) = (&self.scenario.inner, &self.scenario.built);
            let keep = plots.then(|| (self.expected, animation::frame_count(scenario)));
            let mut writer = RunWriter::create(dir, self.rows.columns().clone(), keep)?;
            for row in self.rows.iter() {
                writer.push(row);
            }
            match self.summary.status {
                Status::Ok => writer.finish(scenario, built, &self.summary),
                Status::Diverged => writer.fail(scenario, built, &self.summary, self.diverged_at),
            }
        })
        .map_err(os_error)
    }

    /// The result of a run of `scenario` from its `summary.json`, the rows of its
    /// `trajectory.csv` (`expected` of them if it finished) and how it ended.
    pub fn new(
        py: Python<'_>,
        scenario: &Scenario,
        summary: RunSummary,
        rows: Rows,
        expected: usize,
        result: &Result<Summary, SimError>,
    ) -> PyResult<Self> {
        // A part that the run does not have is an empty dict.
        fn dict<T: Serialize>(py: Python<'_>, part: Option<&T>) -> PyResult<Py<PyDict>> {
            let Some(part) = part else {
                return Ok(PyDict::new(py).unbind());
            };
            let json = serde_json::to_string(part).map_err(|e| value_error(&e))?;
            Ok(json_to_py(py, &json)?.cast_into::<PyDict>()?.unbind())
        }
        let names = rows.columns().names().into_iter().enumerate();
        let table = names
            .map(|(c, name)| (name, PyArray1::from_iter(py, rows.iter().map(|row| row[c]))))
            .into_py_dict(py)?;
        Ok(RunResult {
            status: summary.status.as_str().to_string(),
            message: summary.message.clone(),
            metrics: dict(py, summary.metrics.as_ref())?,
            solver: dict(py, summary.solver.as_ref())?,
            controller_state: dict(py, summary.controller_state_final.as_ref())?,
            joint_limits: dict(py, summary.joint_limits.as_ref())?,
            columns: table.unbind(),
            scenario: scenario.clone(),
            summary,
            rows,
            expected,
            diverged_at: match result {
                Err(SimError::Diverged { t, .. }) => Some(*t),
                _ => None,
            },
        })
    }
}

/// `mobman compare` of `results` into `out`: the overlays of two or more runs that finished,
/// each named by its scenario (and its place in `results`, 1 first, where two share a name).
#[pyfunction]
pub fn compare(py: Python<'_>, results: Vec<Py<RunResult>>, out: PathBuf) -> PyResult<()> {
    if results.len() < 2 {
        return Err(PyValueError::new_err(format!(
            "compare needs at least two results, got {}",
            results.len()
        )));
    }
    let runs: Vec<&RunResult> = results.iter().map(Py::get).collect();
    for (i, run) in runs.iter().enumerate() {
        if run.summary.status != Status::Ok {
            return Err(PyValueError::new_err(format!(
                "results[{i}]: the run of {} diverged and has no whole trajectory",
                run.scenario.inner.name
            )));
        }
    }
    py.detach(|| {
        create_output_dir(&out)?;
        let named: Vec<(&str, &Rows)> = runs
            .iter()
            .map(|run| (run.scenario.inner.name.as_str(), &run.rows))
            .collect();
        // Two runs of one scenario are told apart by their places in `results`, 1 first.
        mobman_draw::compare::write_all(&out, &named, |i| (i + 1).to_string())
    })
    .map_err(os_error)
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
    // The terms are an object: its keys and values as a dict.
    (terms.as_object().into_iter().flatten())
        .map(|(key, value)| Ok((key, json_to_numpy(py, value)?)))
        .collect::<PyResult<Vec<_>>>()?
        .into_py_dict(py)
}
