//! `mj_ilc.Scenario`: a valid scenario, as a file spells it.

use std::path::PathBuf;

use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use ::mj_ilc::scenario::{self, ScenarioError, ValidScenario};

use crate::convert;

/// A valid scenario: every parameter of a run (docs/guide/scenarios.md). `Scenario()` is the
/// paper's (section 4: the two-link arm, 20 iterations of 4 s at 1 ms).
#[pyclass(module = "mj_ilc", name = "Scenario", frozen)]
#[derive(Debug, Clone)]
pub struct Scenario {
    pub(crate) inner: ValidScenario,
    /// The file it was read from: the run's figures are titled by it, as the command line's.
    pub(crate) config: Option<PathBuf>,
}

#[pymethods]
impl Scenario {
    /// The paper's scenario.
    #[new]
    fn new() -> PyResult<Self> {
        let inner = scenario::Scenario::default()
            .validate()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(Scenario {
            inner,
            config: None,
        })
    }

    /// Reads a scenario file (or a summary.json, which re-runs that result); model paths in it
    /// are relative to its folder. Raises `OSError` if it cannot be read, `ValueError` with the
    /// command line's message if it is not a valid scenario.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        let inner = scenario::Scenario::from_json_file(&path).map_err(|e| match e {
            ScenarioError::Read { .. } => PyOSError::new_err(e.to_string()),
            _ => PyValueError::new_err(e.to_string()),
        })?;
        Ok(Scenario {
            inner,
            config: Some(path),
        })
    }

    /// A copy with each dotted key set to its value, as a sweep's axes set them
    /// (`{"gains.eta": 5.0, "learning.qfilter_hz": None}`): `None` clears an optional key,
    /// numpy arrays and numbers are taken as lists and numbers. Raises `ValueError` naming the
    /// key for a key no scenario has or a value it cannot take.
    fn with_values(&self, values: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut pairs = Vec::with_capacity(values.len());
        for (key, value) in values.iter() {
            let key: String = key.extract().map_err(|_| {
                PyValueError::new_err(format!("{key}: a key is a dotted path string"))
            })?;
            let value = convert::from_py(&value, &key)?;
            pairs.push((key, value));
        }
        let inner = self
            .inner
            .with_values(pairs.iter().map(|(k, v)| (k.as_str(), v.clone())))
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(Scenario {
            inner,
            config: self.config.clone(),
        })
    }

    /// The scenario as the dict a scenario file holds (every key, the defaults included).
    fn to_dict(&self, py: Python<'_>) -> PyResult<PyObject> {
        convert::to_py(py, &*self.inner)
    }

    /// Writes the scenario as a scenario file at `path` (`mj_ilc --config PATH` runs it).
    fn save(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        py.allow_threads(|| ::mj_ilc::report::write_json(&path, &*self.inner))
            .map_err(|e| PyOSError::new_err(e.to_string()))
    }

    fn __repr__(&self) -> String {
        let s = &*self.inner;
        let file = self
            .config
            .as_ref()
            .map_or_else(|| "the paper's".to_string(), |p| p.display().to_string());
        let plant = s.plant.model.as_ref().map_or_else(
            || "models/two_link.xml".to_string(),
            |p| p.display().to_string(),
        );
        format!(
            "Scenario({file}: plant {plant}, law {}, {} iterations of {} s)",
            s.learning.law.name().as_str(),
            s.iterations,
            s.trajectory.duration
        )
    }

    fn __eq__(&self, other: &Self) -> bool {
        serde_json::to_value(&*self.inner).ok() == serde_json::to_value(&*other.inner).ok()
    }
}
