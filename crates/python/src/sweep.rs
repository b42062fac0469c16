//! `mobman.sweep`: every run of a sweep file in Rust's thread pool.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::AtomicUsize;

use mobman_report::metric_names;
use mobman_sim::Cancel;
use mobman_sweep::{RunRow, Sweep};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{IntoPyDict, PyBool, PyDict, PyInt, PyList, PyString};

use crate::convert::{toml_to_py, value_error};
use crate::interrupt::interruptible;

/// Where a sweep comes from: a file, or TOML text whose `base` is relative to the current
/// directory.
enum Source {
    File(PathBuf),
    /// The text, and whether it could have been meant as a path (a single line).
    Text(String, bool),
}

impl Source {
    /// A `str` naming an existing file is that file (`"kd=sweep.toml"` too); any other `str`
    /// with a line break or a `=` is TOML text; any other `str` or path-like object is a file.
    fn of(value: &Bound<'_, PyAny>) -> PyResult<Self> {
        if let Ok(s) = value.cast::<PyString>() {
            let s: String = s.extract()?;
            if !Path::new(&s).is_file() && (s.contains('\n') || s.contains('=')) {
                let one_line = !s.contains('\n');
                return Ok(Source::Text(s, one_line));
            }
        }
        Ok(Source::File(value.extract()?))
    }
}

/// `jobs` as a number of threads: None (all cores) or an int ≥ 1, else ValueError naming it
/// (TypeError for a value that is not an int).
fn jobs_of(jobs: Option<&Bound<'_, PyAny>>) -> PyResult<Option<usize>> {
    let Some(jobs) = jobs.filter(|j| !j.is_none()) else {
        return Ok(None);
    };
    if !jobs.is_instance_of::<PyInt>() || jobs.is_instance_of::<PyBool>() {
        return Err(PyTypeError::new_err(format!(
            "`jobs` = {}: it must be an int ≥ 1 or None (all cores)",
            jobs.repr()?
        )));
    }
    match jobs.extract::<usize>() {
        Ok(n) if n >= 1 => Ok(Some(n)),
        _ => Err(PyValueError::new_err(format!(
            "`jobs` = {} is not allowed: it must be an int ≥ 1 or None (all cores)",
            jobs.repr()?
        ))),
    }
}

/// Runs every run of a sweep as `mobman sweep` does (the same rows as its results.csv, without
/// files, resuming or shards), in a pool of `jobs` threads (all cores when None) and without
/// the GIL. `path_or_toml` is a sweep file (a `str` naming an existing file is always a
/// file), or its TOML text with `base` relative to the current directory. Returns the rows, one dict per run in run order with results.csv's
/// columns (the metrics None for a run that did not finish), or with `dataframe=True` a
/// pandas DataFrame of them. A bad sweep file or run raises ValueError with the CLI's message.
/// Ctrl-C stops the runs under way and skips the rest with KeyboardInterrupt, returning no
/// rows.
#[pyfunction]
#[pyo3(signature = (path_or_toml, jobs=None, dataframe=false))]
pub fn sweep<'py>(
    py: Python<'py>,
    path_or_toml: &Bound<'py, PyAny>,
    jobs: Option<&Bound<'py, PyAny>>,
    dataframe: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let jobs = jobs_of(jobs)?;
    let source = Source::of(path_or_toml)?;
    let sweep = match &source {
        Source::File(path) => Sweep::load(path).map_err(|e| value_error(&e)),
        Source::Text(text, one_line) => Sweep::parse(Path::new(""), text).map_err(|e| {
            let error = value_error(&e);
            if *one_line {
                // Perhaps a path with a `=` in it, mistyped.
                PyValueError::new_err(format!(
                    "{text:?} is not a file, and as a sweep's TOML text: {}",
                    error.value(path_or_toml.py())
                ))
            } else {
                error
            }
        }),
    }?;
    let file = match &source {
        Source::File(path) => Some(path.as_path()),
        Source::Text(..) => None,
    };
    let rows = interruptible(py, |cancel| run_all(&sweep, jobs, file, cancel))??;

    let keys = sweep.keys();
    let header = mobman_sweep::header(&keys, &metric_names(sweep.joints()));
    let metrics = &header[keys.len() + 3..header.len() - 1];
    let list = PyList::empty(py);
    for row in &rows {
        let dict = PyDict::new(py);
        dict.set_item("run", row.run)?;
        for (key, value) in keys.iter().zip(&row.values) {
            dict.set_item(key, toml_to_py(py, value)?)?;
        }
        dict.set_item("status", row.status.as_str())?;
        dict.set_item("message", &row.message)?;
        match &row.metrics {
            Some(values) => values.iter().try_for_each(|(k, v)| dict.set_item(k, v))?,
            None => metrics
                .iter()
                .try_for_each(|k| dict.set_item(k, py.None()))?,
        }
        dict.set_item("wall_s", row.wall_s)?;
        list.append(dict)?;
    }
    if dataframe {
        let pandas = py.import("pandas")?;
        let kwargs = [("columns", header)].into_py_dict(py)?;
        return pandas.getattr("DataFrame")?.call((list,), Some(&kwargs));
    }
    Ok(list.into_any())
}

/// Checks and runs every run in a pool of `jobs` threads; the rows in run order (those that
/// finished before `cancel` was set, if it was).
fn run_all(
    sweep: &Sweep,
    jobs: Option<usize>,
    file: Option<&Path>,
    cancel: &Cancel,
) -> PyResult<Vec<RunRow>> {
    let pool = mobman_sweep::pool(jobs, sweep.len())
        .map_err(|e| PyValueError::new_err(format!("cannot start the worker threads: {e}")))?;
    let all: Vec<usize> = (0..sweep.len()).collect();
    // Every run is built and checked before the first starts, as in `mobman sweep`.
    let built = pool
        .install(|| sweep.check(&all, true, &AtomicUsize::new(0)))
        .map_err(|e| match file {
            Some(path) => value_error(&e.in_file(path)),
            None => value_error(&e),
        })?;
    let rows = Mutex::new(Vec::with_capacity(all.len()));
    pool.install(|| {
        sweep.run_each_cancellable(&all, built, cancel, |row| {
            rows.lock().unwrap_or_else(|p| p.into_inner()).push(row);
            Ok::<(), ()>(())
        })
    })
    .ok();
    let mut rows = rows.into_inner().unwrap_or_else(|p| p.into_inner());
    rows.sort_unstable_by_key(|r| r.run);
    Ok(rows)
}
