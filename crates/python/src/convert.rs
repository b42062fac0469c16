//! Values between Python, TOML and JSON.

use numpy::{PyArray1, PyArray2, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::Value as Json;
use toml::Value as Toml;

/// A `ValueError` with the whole text of `err` and its sources, as the CLI prints it after
/// `error: `.
pub fn value_error(err: &dyn std::error::Error) -> PyErr {
    let mut text = err.to_string();
    let mut source = err.source();
    while let Some(e) = source {
        text.push_str(": ");
        text.push_str(&e.to_string());
        source = e.source();
    }
    PyValueError::new_err(text)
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
        Toml::Table(t) => {
            let dict = PyDict::new(py);
            for (k, v) in t {
                dict.set_item(k, toml_to_py(py, v)?)?;
            }
            dict.into_any()
        }
        Toml::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
    })
}

/// A JSON value as Python: objects as dicts, numbers as int or float, strings, lists.
pub fn json_to_py<'py>(py: Python<'py>, value: &Json) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        Json::Null => py.None().into_bound(py),
        Json::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Json::Number(n) => match n.as_i64() {
            Some(i) => i.into_pyobject(py)?.into_any(),
            None => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Json::String(s) => s.into_pyobject(py)?.into_any(),
        Json::Array(a) => PyList::new(
            py,
            a.iter()
                .map(|v| json_to_py(py, v))
                .collect::<PyResult<Vec<_>>>()?,
        )?
        .into_any(),
        Json::Object(o) => {
            let dict = PyDict::new(py);
            for (k, v) in o {
                dict.set_item(k, json_to_py(py, v)?)?;
            }
            dict.into_any()
        }
    })
}

/// A JSON array of numbers as a 1-D float64 array, an array of rows as a 2-D one; `None` for
/// anything else.
pub fn json_to_array<'py>(py: Python<'py>, value: &Json) -> PyResult<Option<Bound<'py, PyAny>>> {
    let Json::Array(items) = value else {
        return Ok(None);
    };
    let numbers = |row: &Vec<Json>| row.iter().map(Json::as_f64).collect::<Option<Vec<f64>>>();
    if let Some(v) = numbers(items) {
        return Ok(Some(PyArray1::from_vec(py, v).into_any()));
    }
    let rows = items
        .iter()
        .map(|r| r.as_array().and_then(numbers))
        .collect::<Option<Vec<Vec<f64>>>>();
    match rows {
        Some(rows) => Ok(Some(
            PyArray2::from_vec2(py, &rows)
                .map_err(|e| PyValueError::new_err(e.to_string()))?
                .into_any(),
        )),
        None => Ok(None),
    }
}
