//! A learning law written in Python: any object with `update(k, e, de, dhat)` returning the next
//! d̂, called between iterations in place of the scenario's law.

use std::sync::{Arc, Mutex};

use nalgebra::DMatrix;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

use ::mj_ilc::control::{Learned, LearningError, LearningLaw, StopRun, UpdateInput};
use ::mj_ilc::dynamics::NominalModel;

use crate::convert::{columns, matrix};

/// Where the law's Python error waits for the caller, once the run has stopped.
pub(crate) type ErrorSlot = Arc<Mutex<Option<PyErr>>>;

/// Keeps `e` (the first error only) for the caller, and asks the run to stop with `message`.
fn stop(slot: &ErrorSlot, e: PyErr, message: String) -> LearningError {
    if let Ok(mut slot) = slot.lock() {
        slot.get_or_insert(e);
    }
    LearningError::new(StopRun(message))
}

/// The Python object and the iteration it learns from next.
pub(crate) struct PyLaw {
    law: Py<PyAny>,
    k: usize,
    error: ErrorSlot,
}

impl std::fmt::Debug for PyLaw {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "PyLaw(k = {})", self.k)
    }
}

impl PyLaw {
    /// The law `law`, which must have a callable `update`; its exception is kept in `error`.
    pub(crate) fn new(law: &Bound<'_, PyAny>, error: ErrorSlot) -> PyResult<Self> {
        let callable = law
            .getattr("update")
            .map(|u| u.is_callable())
            .unwrap_or(false);
        if !callable {
            return Err(PyTypeError::new_err(format!(
                "law: a {} has no method update(k, e, de, dhat); expected an object with one, \
                 returning the next d̂ as an (N+1, n) array",
                law.get_type().name()?
            )));
        }
        Ok(PyLaw {
            law: law.clone().unbind(),
            k: 0,
            error,
        })
    }

    /// Calls `update` with the record of iteration `self.k` and writes what it returns into
    /// `next` (n × (N + 1), one column per sample).
    fn call(
        &self,
        py: Python<'_>,
        input: &UpdateInput<'_>,
        next: &mut DMatrix<f64>,
    ) -> PyResult<()> {
        let (n, samples) = next.shape();
        let r = input.record;
        let e = matrix(py, r.e.as_slice(), n)?;
        let de = matrix(py, r.ed.as_slice(), n)?;
        let dhat = matrix(py, input.dhat.as_slice(), n)?;
        let out = self
            .law
            .bind(py)
            .call_method1("update", (self.k, e, de, dhat))?;
        let what = format!("law.update(k = {}) returned", self.k);
        let array = columns(&out, &what)?;
        if array.shape() != (n, samples) {
            return Err(PyValueError::new_err(format!(
                "{what} an array of shape ({}, {}); expected the next d̂, shape (N+1, n) = \
                 ({samples}, {n})",
                array.ncols(),
                array.nrows()
            )));
        }
        next.copy_from(&array);
        Ok(())
    }
}

impl LearningLaw for PyLaw {
    fn update(
        &mut self,
        input: &UpdateInput<'_>,
        _: &mut dyn NominalModel,
        next: &mut DMatrix<f64>,
    ) -> Result<Learned, LearningError> {
        self.k += 1;
        Python::with_gil(|py| self.call(py, input, next)).map_err(|e| {
            let message = format!("law.update(k = {}) raised {e}", self.k);
            stop(&self.error, e, message)
        })?;
        Ok(Learned::default())
    }

    fn writes_estimate(&self) -> bool {
        true
    }
}

/// The scenario's own law, with Python's signals checked before each update: a Ctrl-C (a
/// notebook's interrupt) ends a run without a Python law at the end of the iteration it falls
/// in, as `KeyboardInterrupt`.
pub(crate) struct Interruptible {
    inner: Box<dyn LearningLaw>,
    error: ErrorSlot,
}

impl std::fmt::Debug for Interruptible {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Interruptible({:?})", self.inner)
    }
}

impl Interruptible {
    /// `inner`, and where a signal's exception is kept.
    pub(crate) fn new(inner: Box<dyn LearningLaw>, error: ErrorSlot) -> Self {
        Interruptible { inner, error }
    }
}

impl LearningLaw for Interruptible {
    fn update(
        &mut self,
        input: &UpdateInput<'_>,
        model: &mut dyn NominalModel,
        delta: &mut DMatrix<f64>,
    ) -> Result<Learned, LearningError> {
        if let Err(e) = Python::with_gil(|py| py.check_signals()) {
            let message = format!("interrupted: {e}");
            return Err(stop(&self.error, e, message));
        }
        self.inner.update(input, model, delta)
    }

    fn learns(&self) -> bool {
        self.inner.learns()
    }

    fn writes_estimate(&self) -> bool {
        self.inner.writes_estimate()
    }

    fn carried(&self) -> Option<serde_json::Value> {
        self.inner.carried()
    }

    fn restore(&mut self, carried: &serde_json::Value) -> Result<(), LearningError> {
        self.inner.restore(carried)
    }
}
