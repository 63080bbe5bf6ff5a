//! Values between Rust and Python: JSON documents as dicts (through Python's own `json`, so a
//! float is the same double on both sides), joint series as numpy arrays.

use nalgebra::DMatrix;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::Serialize;

/// `value` as Python objects: dicts, lists, floats, ints, strings, `None`.
pub(crate) fn to_py(py: Python<'_>, value: &impl Serialize) -> PyResult<PyObject> {
    let text = serde_json::to_string(value)
        .map_err(|e| PyValueError::new_err(format!("cannot be written as JSON: {e}")))?;
    Ok(py.import("json")?.call_method1("loads", (text,))?.unbind())
}

/// The Python value `obj` as JSON (numpy arrays and scalars as lists and numbers); `what` names
/// it in the error (a non-finite number, an object JSON cannot hold).
pub(crate) fn from_py(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<serde_json::Value> {
    let py = obj.py();
    let kwargs = PyDict::new(py);
    kwargs.set_item("allow_nan", false)?;
    kwargs.set_item("default", wrap_pyfunction!(_jsonable, py)?)?;
    let text: String = py
        .import("json")?
        .call_method("dumps", (obj,), Some(&kwargs))
        .map_err(|e| {
            PyValueError::new_err(format!(
                "{what}: expected numbers, strings, lists, dicts or None, all finite ({e})"
            ))
        })?
        .extract()?;
    serde_json::from_str(&text).map_err(|e| PyValueError::new_err(format!("{what}: {e}")))
}

/// `json.dumps`'s `default`: a numpy array or scalar as its list or number.
#[pyfunction]
pub(crate) fn _jsonable(obj: &Bound<'_, PyAny>) -> PyResult<PyObject> {
    if obj.hasattr("tolist")? {
        return Ok(obj.call_method0("tolist")?.unbind());
    }
    Err(PyTypeError::new_err(format!(
        "a {} is not a JSON value (expected numbers, strings, lists, dicts or None)",
        obj.get_type().name()?
    )))
}

/// `data`, `rows` × `cols` in row-major order, as a (rows, cols) array.
pub(crate) fn matrix<'py>(
    py: Python<'py>,
    data: &[f64],
    cols: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows = data.len().checked_div(cols).unwrap_or(0);
    PyArray1::from_slice(py, data).reshape([rows, cols])
}

/// The (samples, n) array `obj` (anything numpy reads as one) as an n × samples matrix, one
/// column per sample; `what` names it in the error.
pub(crate) fn columns(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<DMatrix<f64>> {
    let py = obj.py();
    let array = py
        .import("numpy")?
        .call_method1("ascontiguousarray", (obj, "float64"))
        .map_err(|e| PyValueError::new_err(format!("{what}: not an array of numbers ({e})")))?;
    let ndim: usize = array.getattr("ndim")?.extract()?;
    let array = array.downcast_into::<PyArray2<f64>>().map_err(|_| {
        PyValueError::new_err(format!(
            "{what}: an array of {ndim} dimensions; expected (N+1, n), one row per sample"
        ))
    })?;
    let [samples, n] = [array.shape()[0], array.shape()[1]];
    let view = array.readonly();
    let flat = view.as_slice()?;
    Ok(DMatrix::from_column_slice(n, samples, flat))
}
