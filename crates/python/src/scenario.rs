//! `mobman.Scenario`: a scenario file, as written and as read.

use std::path::PathBuf;
use std::sync::Arc;

use mobman_scenario::{Built, PAPER_CIRCLE, Scenario as Inner, ScenarioError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use toml::Table;

use crate::convert::{to_toml, value_error};

/// A scenario: the robot, terrain, desired motion, controllers, solver and sampling of one
/// run (docs/cli.md, Scenario files). Its schema and values are checked when it is made.
#[pyclass(module = "mobman", frozen, eq)]
#[derive(Clone)]
pub struct Scenario {
    /// The file's table as written: dotted keys set values here, so that a kind set by a key
    /// (`solver.method`, say) takes its own defaults, as in a sweep.
    pub written: Table,
    /// The scenario read from it, every default filled in.
    pub inner: Inner,
    /// Its simulation and robot, built once when the scenario is made (which checks it) and
    /// run by every `mobman.run` of it.
    pub built: Arc<Built>,
}

/// Equal when they describe the same run, however they were written.
impl PartialEq for Scenario {
    fn eq(&self, other: &Self) -> bool {
        self.inner == other.inner
    }
}

impl Scenario {
    /// Reads TOML text; `file` names the file in errors.
    fn read(text: &str, file: Option<&std::path::Path>) -> PyResult<Self> {
        let in_file = |e: ScenarioError| match file {
            Some(path) => e.in_file(path),
            None => e,
        };
        let mut inner = Inner::parse(text).map_err(|e| value_error(&in_file(e)))?;
        // It parsed as a scenario, so it is a TOML table.
        let mut written = text.parse::<Table>().map_err(|e| value_error(&e))?;
        // A relative `[arm] urdf` is relative to the file, as for `mobman run` (text without
        // a file: to the working directory); resolved, the scenario runs from anywhere.
        let dir = file
            .and_then(std::path::Path::parent)
            .unwrap_or(std::path::Path::new(""));
        inner.resolve_paths(dir);
        mobman_scenario::resolve_table_paths(&mut written, dir);
        let built = inner.build().map_err(|e| value_error(&in_file(e)))?;
        Ok(Self {
            written,
            inner,
            built: Arc::new(built),
        })
    }
}

#[pymethods]
impl Scenario {
    /// Reads a scenario file (TOML). Raises ValueError naming the file, the key, the value
    /// and what is allowed, as `mobman run` does.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        let text = std::fs::read_to_string(&path).map_err(|source| {
            value_error(&ScenarioError::Read {
                file: path.clone(),
                cause: source,
            })
        })?;
        Self::read(&text, Some(&path))
    }

    /// Reads a scenario from TOML text; every table may be left out.
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        Self::read(text, None)
    }

    /// The built-in paper circle (`scenarios/paper-circle.toml`), as `mobman run` runs it
    /// without a file.
    #[staticmethod]
    fn default() -> PyResult<Self> {
        Self::read(PAPER_CIRCLE, None)
    }

    /// A copy with the dotted keys of `values` set, the keys of sweep files:
    /// `{"controller.kd": 211.0, "arm.link_masses.2": 1.5}`. An unknown key or a bad value
    /// raises ValueError naming the key.
    fn with_values(&self, values: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut pairs = Vec::with_capacity(values.len());
        for (key, value) in values.iter() {
            let key: String = key.extract()?;
            let value = to_toml(&key, &value)?;
            pairs.push((key, value));
        }
        let base = mobman_sweep::key_base(&self.inner);
        let (written, inner) = mobman_sweep::with_values(
            &self.written,
            &base,
            pairs.iter().map(|(k, v)| (k.as_str(), v.clone())),
        )
        .map_err(|e| value_error(&e))?;
        let built = inner.build().map_err(|e| value_error(&e))?;
        Ok(Self {
            written,
            inner,
            built: Arc::new(built),
        })
    }

    /// The scenario as TOML, every key written; `Scenario.from_toml` reads it back equal.
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// The robot as MJCF XML for MuJoCo (docs/contact.md), as `mobman mjcf` writes it; raises
    /// ValueError naming a key that MuJoCo cannot represent (`terrain.patch`, say).
    fn to_mjcf(&self) -> PyResult<String> {
        mobman_mjcf::to_mjcf(&self.inner).map_err(|e| value_error(&e))
    }

    /// The scenario's name (the CLI's default output directory is `out/<name>`).
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// Simulated time [s].
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration
    }

    /// The number of arm joints.
    #[getter]
    fn joints(&self) -> usize {
        self.built.joints()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario(name={:?}, duration={}, joints={})",
            self.inner.name,
            self.inner.duration,
            self.built.joints(),
        )
    }
}
