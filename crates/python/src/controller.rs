//! `mobman.Controller`: the scenario's controller, stepped by the caller's loop.

use mobman_controllers::StepController;
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{IntoPyDict, PyDict};

use crate::convert::value_error;
use crate::scenario::Scenario;

/// The controller of a scenario (desired motions, Samson, Slotine-Li, the dynamic law on the
/// controller's model, `[limits]`) at the scenario's `sensing.rate`, which it needs. Call
/// `step(t, q, qdot)` at every tick of a robot's loop; it holds its own state between calls,
/// integrated with the rate of the last call held (zero-order hold), as `mobman run` does.
#[pyclass(module = "mobman")]
pub struct Controller {
    inner: Box<dyn StepController>,
}

/// What `Controller.step` commands: side torques `u` (u1 left, u2 right) and joint torques
/// `tau` [N m], float64 arrays, after the limits; `saturated` says whether a limit clamped any.
#[pyclass(module = "mobman", frozen, get_all)]
pub struct Command {
    /// (u1, u2) [N m].
    u: Py<PyArray1<f64>>,
    /// Joint torques [N m], one per joint.
    tau: Py<PyArray1<f64>>,
    /// Whether a limit clamped any command.
    saturated: bool,
}

impl Command {
    /// The command of a controller's step.
    pub(crate) fn new(py: Python<'_>, out: mobman_controllers::StepOutput) -> Self {
        Self {
            u: PyArray1::from_slice(py, &out.u).unbind(),
            tau: PyArray1::from_vec(py, out.tau).unbind(),
            saturated: out.saturated,
        }
    }
}

#[pymethods]
impl Command {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "Command(u={}, tau={}, saturated={})",
            self.u.bind(py).repr()?,
            self.tau.bind(py).repr()?,
            if self.saturated { "True" } else { "False" }
        ))
    }
}

/// `value` as a float64 vector: a 1-D numpy array of float64 is read without a copy through
/// numpy, anything else (a list, a tuple, other dtypes) as a sequence of floats.
pub(crate) fn floats(name: &str, value: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    if let Ok(array) = value.extract::<PyReadonlyArray1<f64>>() {
        // A strided view (a column of a 2-D array, `a[::2]`) is copied element by element.
        return Ok(array
            .as_slice()
            .map_or_else(|_| array.as_array().to_vec(), <[f64]>::to_vec));
    }
    value.extract::<Vec<f64>>().map_err(|_| {
        PyValueError::new_err(format!(
            "`{name}` must be a 1-D sequence of numbers, not {}",
            value
                .get_type()
                .name()
                .map_or("?".into(), |n| n.to_string())
        ))
    })
}

#[pymethods]
impl Controller {
    /// The controller of `scenario`; ValueError when the scenario has no `sensing.rate` or a
    /// value is out of range.
    #[new]
    fn new(scenario: &Scenario) -> PyResult<Self> {
        let inner = scenario.inner.controller().map_err(|e| value_error(&e))?;
        Ok(Self { inner })
    }

    /// One tick at time `t` [s] on the measured generalized coordinates `q` and their rates
    /// `qdot` (5 + n entries each: x, y, θ, φ1, φ2, q1..qn; φ1, φ2 the mean wheel angle of the
    /// left and right side). ValueError for wrong lengths, NaN or a time before the last call's.
    fn step(
        &mut self,
        py: Python<'_>,
        t: f64,
        q: &Bound<'_, PyAny>,
        qdot: &Bound<'_, PyAny>,
    ) -> PyResult<Command> {
        let (q, qdot) = (floats("q", q)?, floats("qdot", qdot)?);
        let out = self.inner.step(t, &q, &qdot).map_err(|e| value_error(&e))?;
        Ok(Command::new(py, out))
    }

    /// Back to the initial state, as before the first call.
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// The controller's state by name (trajectory.csv's names: eta3r; mu_hat, f_hat for the
    /// adaptive controller), as of the last call.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let state = self.inner.state_names().iter().zip(self.inner.state());
        state.into_py_dict(py)
    }

    /// The rate the controller runs at [Hz] (the scenario's `sensing.rate`).
    #[getter]
    fn rate(&self) -> f64 {
        self.inner.rate()
    }

    /// The number of arm joints n.
    #[getter]
    fn joints(&self) -> usize {
        self.inner.joints()
    }

    /// The time of the last call [s]; None before the first.
    #[getter]
    fn time(&self) -> Option<f64> {
        self.inner.time()
    }

    fn __repr__(&self) -> String {
        format!(
            "Controller(joints={}, rate={}, state={:?})",
            self.inner.joints(),
            self.inner.rate(),
            self.inner.state_names()
        )
    }
}

/// The scenario's plant for a controller outside mobman (yours, or `Controller`): its robot,
/// initial state, solver and `[sensing]` noise. `advance(u, tau, t_next)` holds the torques
/// from now to `t_next`, integrated as `mobman run` integrates the plant between two ticks, so
/// a loop of `measure`, `Controller.step` and `advance` at the ticks `k / rate` gives
/// `mobman.run`'s numbers bit for bit.
#[pyclass(module = "mobman")]
pub struct Plant {
    inner: Box<dyn mobman_sim::PlantStep>,
}

/// `(q, qdot)` as two float64 arrays.
type Coordinates<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

#[pymethods]
impl Plant {
    /// The plant of `scenario` at its initial state; ValueError when a value is out of range.
    #[new]
    fn new(scenario: &Scenario) -> PyResult<Self> {
        let inner = scenario.inner.plant().map_err(|e| value_error(&e))?;
        Ok(Self { inner })
    }

    /// The exact generalized coordinates and rates `(q, qdot)`, 5 + n entries each.
    fn coordinates<'py>(&self, py: Python<'py>) -> Coordinates<'py> {
        let (q, dq) = self.inner.coordinates();
        (PyArray1::from_vec(py, q), PyArray1::from_vec(py, dq))
    }

    /// What a controller measures now: `(q, qdot)` with the scenario's `[sensing]` noise of the
    /// next tick (the exact state without noise).
    fn measure<'py>(&self, py: Python<'py>) -> Coordinates<'py> {
        let (q, dq) = self.inner.measure();
        (PyArray1::from_vec(py, q), PyArray1::from_vec(py, dq))
    }

    /// Holds the side torques `u` (2) and the joint torques `tau` (n) [N m] from now to
    /// `t_next` [s]. ValueError for wrong lengths or a `t_next` not after now; RuntimeError if
    /// the plant diverges, now or at an earlier call.
    fn advance(
        &mut self,
        u: &Bound<'_, PyAny>,
        tau: &Bound<'_, PyAny>,
        t_next: f64,
    ) -> PyResult<()> {
        let u: [f64; 2] = floats("u", u)?.try_into().map_err(|u: Vec<f64>| {
            PyValueError::new_err(format!("`u` has {} entries, expected 2 (u1, u2)", u.len()))
        })?;
        let tau = floats("tau", tau)?;
        self.inner.advance(u, &tau, t_next).map_err(|e| match e {
            mobman_sim::SimError::Diverged { .. } => {
                pyo3::exceptions::PyRuntimeError::new_err(e.to_string())
            }
            other => value_error(&other),
        })
    }

    /// The plant's time [s].
    #[getter]
    fn t(&self) -> f64 {
        self.inner.t()
    }

    /// The number of arm joints n.
    #[getter]
    fn joints(&self) -> usize {
        self.inner.joints()
    }

    fn __repr__(&self) -> String {
        format!(
            "Plant(joints={}, t={})",
            self.inner.joints(),
            self.inner.t()
        )
    }
}
