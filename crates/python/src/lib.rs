//! The Python module `mobman._mobman`, re-exported by the package `mobman`
//! (`python/mobman/__init__.py`; docs/python.md): scenarios with the sweep files' dotted keys,
//! runs with the CLI's `trajectory.csv` columns and `summary.json` numbers, the model terms of
//! `mobman inspect` and sweeps in Rust's thread pool. Every number comes from the same library
//! code as the CLI's (`mobman-scenario`, `mobman-report`, `mobman-sweep`), so both give the
//! same bits; runs release the GIL, and Ctrl-C stops them with KeyboardInterrupt.
//!
//! Bad input raises `ValueError` with the CLI's message (the text after its `error: `).
#![deny(missing_docs)]

mod controller;
mod convert;
mod external;
mod interrupt;
mod run;
mod scenario;
mod sweep;

use pyo3::prelude::*;

/// mobman: simulate and control skid-steering mobile manipulators from Python.
#[pymodule]
fn _mobman(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<run::RunResult>()?;
    m.add_class::<controller::Controller>()?;
    m.add_class::<controller::Command>()?;
    m.add_class::<controller::Plant>()?;
    m.add_class::<external::ExternalRun>()?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(run::compare, m)?)?;
    m.add_function(wrap_pyfunction!(run::inspect, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    Ok(())
}
