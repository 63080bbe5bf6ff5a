//! Why a call gave no result, and the Python exception each reason becomes.

use pyo3::exceptions::{PyConnectionError, PyOSError, PyRuntimeError, PyValueError};
use pyo3::PyErr;

/// Why a call gave no result; the message is the command line's.
#[derive(Debug)]
pub(crate) enum Failure {
    /// What was asked does not fit: a scenario, a model, an option (`ValueError`; the command
    /// line's exit 2).
    Input(String),
    /// A file could not be written (`OSError`; exit 1).
    Output(String),
    /// A plant in another process could not be reached or stopped answering
    /// (`ConnectionError`; exit 1).
    Lost(String),
    /// The Python law raised; its exception waits in the law's slot, and this message stands
    /// in for it only if the slot is empty (`RuntimeError`).
    Law(String),
}

impl Failure {
    /// [`Failure::Input`] with `e`'s message.
    pub(crate) fn input(e: impl std::fmt::Display) -> Self {
        Failure::Input(e.to_string())
    }

    /// [`Failure::Output`] with `e`'s message.
    pub(crate) fn output(e: impl std::fmt::Display) -> Self {
        Failure::Output(e.to_string())
    }
}

impl From<Failure> for PyErr {
    fn from(f: Failure) -> PyErr {
        match f {
            Failure::Input(m) => PyValueError::new_err(m),
            Failure::Output(m) => PyOSError::new_err(m),
            Failure::Lost(m) => PyConnectionError::new_err(m),
            Failure::Law(m) => PyRuntimeError::new_err(m),
        }
    }
}
