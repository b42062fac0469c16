//! Values between Python, TOML and JSON.

use numpy::{PyArray1, PyArray2, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{IntoPyDict, PyBool, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::Value as Json;
use toml::Value as Toml;

/// A `ValueError` with the whole text of `err` and its sources, as the CLI prints it after
/// `error: `.
pub fn value_error(err: &dyn std::error::Error) -> PyErr {
    let chain: Vec<String> = std::iter::successors(Some(err), |e| e.source())
        .map(ToString::to_string)
        .collect();
    PyValueError::new_err(chain.join(": "))
}

/// A Python value as the TOML value of a scenario key: bool, int, float, str, or a list or
/// tuple of them, or a 1-D numpy array. `key` names it in the error.
pub fn to_toml(key: &str, value: &Bound<'_, PyAny>) -> PyResult<Toml> {
    if let Ok(b) = value.cast::<PyBool>() {
        return Ok(Toml::Boolean(b.is_true()));
    }
    if value.is_instance_of::<PyInt>() {
        return Ok(Toml::Integer(value.extract()?));
    }
    if value.is_instance_of::<PyFloat>() {
        return Ok(Toml::Float(value.extract()?));
    }
    if let Ok(s) = value.cast::<PyString>() {
        return Ok(Toml::String(s.extract()?));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let items = value
            .try_iter()?
            .map(|item| to_toml(key, &item?))
            .collect::<PyResult<_>>()?;
        return Ok(Toml::Array(items));
    }
    // A 1-D numpy array as the list of its entries (numpy's own bool, int or float as Python's).
    if let Ok(array) = value.cast::<PyUntypedArray>() {
        if array.ndim() != 1 {
            return Err(PyTypeError::new_err(format!(
                "`{key}`: a numpy array must be 1-D, this one has shape {:?}",
                array.shape()
            )));
        }
        return to_toml(key, &value.call_method0("tolist")?);
    }
    // numpy scalars and anything else that is a number.
    if let Ok(x) = value.extract::<f64>() {
        return Ok(Toml::Float(x));
    }
    Err(PyTypeError::new_err(format!(
        "`{key}` = {}: a value must be a bool, int, float, str, a list of them or a 1-D numpy array",
        value.repr()?
    )))
}

/// A TOML value as Python: a float, int, str, bool, list or dict.
pub fn toml_to_py<'py>(py: Python<'py>, value: &Toml) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        Toml::Float(x) => x.into_pyobject(py)?.into_any(),
        Toml::Integer(i) => i.into_pyobject(py)?.into_any(),
        Toml::String(s) => s.into_pyobject(py)?.into_any(),
        Toml::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        Toml::Array(a) => PyList::new(
            py,
            a.iter()
                .map(|v| toml_to_py(py, v))
                .collect::<PyResult<Vec<_>>>()?,
        )?
        .into_any(),
        Toml::Table(t) => t
            .iter()
            .map(|(k, v)| Ok((k, toml_to_py(py, v)?)))
            .collect::<PyResult<Vec<_>>>()?
            .into_py_dict(py)?
            .into_any(),
        Toml::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
    })
}

/// JSON text as Python, read by Python's own `json.loads`: objects as dicts, numbers as int or
/// float, strings, lists, null as None.
pub fn json_to_py<'py>(py: Python<'py>, json: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (json,))
}

/// A JSON value as Python, an array of numbers as a 1-D float64 array and an array of rows of
/// numbers as a 2-D one.
pub fn json_to_numpy<'py>(py: Python<'py>, value: &Json) -> PyResult<Bound<'py, PyAny>> {
    let numbers =
        |row: &Json| -> Option<Vec<f64>> { row.as_array()?.iter().map(Json::as_f64).collect() };
    if let Some(v) = numbers(value) {
        return Ok(PyArray1::from_vec(py, v).into_any());
    }
    let rows: Option<Vec<Vec<f64>>> = value
        .as_array()
        .and_then(|r| r.iter().map(numbers).collect());
    match rows {
        Some(rows) => Ok(PyArray2::from_vec2(py, &rows)
            .map_err(|e| PyValueError::new_err(e.to_string()))?
            .into_any()),
        None => json_to_py(py, &value.to_string()),
    }
}
