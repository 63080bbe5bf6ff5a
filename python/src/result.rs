//! `mj_ilc.Result`: what a run gave, as numpy arrays and as the files the command line writes.

use std::path::PathBuf;

use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::{PyKeyError, PyOSError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use ::mj_ilc::experiment::Trace;
use ::mj_ilc::plant::ArmInfo;
use ::mj_ilc::report::{OutputOptions, ResultSet, RunFiles, Summary};
use ::mj_ilc::scenario::ValidScenario;
use ::mj_ilc::studies::checked_run::CheckedRun;

use crate::convert::{self, matrix};

/// The result of `mj_ilc.run`: per-iteration figures as numpy arrays, the recorded traces, and
/// the summary and files the command line writes for the same run.
#[pyclass(module = "mj_ilc", name = "Result", frozen)]
pub struct RunResult {
    /// The scenario run, with its arm's defaults and absolute model paths.
    pub(crate) scenario: ValidScenario,
    /// The plant's arm.
    pub(crate) info: ArmInfo,
    /// The run and its checks.
    pub(crate) run: CheckedRun,
    /// The recorded iterations' traces, in order.
    pub(crate) traces: Vec<(usize, Trace)>,
    /// How figures name the run.
    pub(crate) label: String,
    /// `trace_every` as given.
    pub(crate) trace_every: Option<usize>,
    /// The keys decided for the arm, with where each value came from.
    pub(crate) defaults: Vec<(String, String)>,
}

impl RunResult {
    /// What the run noticed that is not an error, one line each (the command line's stderr).
    pub(crate) fn warnings(&self) -> Vec<String> {
        self.run.warnings.iter().map(ToString::to_string).collect()
    }

    fn summary_value(&self) -> Summary<'_> {
        Summary::new(&self.scenario, &self.info, &self.run)
    }
}

#[pymethods]
impl RunResult {
    /// RMS tracking error of each iteration run, rad: shape (K,).
    #[getter]
    fn rms_error<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let it = &self.run.outcome.iterations;
        it.iter()
            .map(|s| s.rms_error)
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }

    /// max |e| of each iteration and joint, rad: shape (K, n).
    #[getter]
    fn max_abs_error<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let it = &self.run.outcome.iterations;
        let flat: Vec<f64> = it
            .iter()
            .flat_map(|s| s.max_abs_error.iter().copied())
            .collect();
        matrix(py, &flat, self.info.dof())
    }

    /// "completed", "diverging" (the RMS error grew past 10× its smallest earlier value) or
    /// "diverged" (the simulation blew up and the run stopped).
    #[getter]
    fn status(&self) -> PyResult<String> {
        let status = serde_json::to_value(self.run.outcome.status())
            .map_err(|e| PyOSError::new_err(e.to_string()))?;
        Ok(status.as_str().unwrap_or_default().to_string())
    }

    /// The iterations whose traces were kept: k = 1, the last, and every multiple of
    /// `trace_every`.
    #[getter]
    fn recorded(&self) -> Vec<usize> {
        self.traces.iter().map(|(k, _)| *k).collect()
    }

    /// What the run noticed that is not an error, one line each (also issued as warnings).
    #[getter(warnings)]
    fn py_warnings(&self) -> Vec<String> {
        self.warnings()
    }

    /// The values decided for the arm because the scenario left them unsaid (an arm of other
    /// than two joints): key → where the value came from.
    #[getter]
    fn defaults<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, from) in &self.defaults {
            d.set_item(k, from)?;
        }
        Ok(d)
    }

    /// The summary.json the command line writes for this run, as a dict.
    fn summary(&self, py: Python<'_>) -> PyResult<PyObject> {
        convert::to_py(py, &self.summary_value())
    }

    /// The text of that summary.json, byte for byte.
    fn summary_json(&self) -> PyResult<String> {
        serde_json::to_string_pretty(&self.summary_value())
            .map(|t| t + "\n")
            .map_err(|e| PyOSError::new_err(e.to_string()))
    }

    /// The trace of recorded iteration `k` (see `recorded`), one row per sample t_i: `t`
    /// (N+1,), and (N+1, n) arrays `q`, `q_d`, `qd`, `e`, `de`, `tau` (applied), `demand`
    /// (before the limits), `dhat` (the d̂ it ran with), `d` (the disturbance). A diverged
    /// iteration's trace ends where it diverged. Raises `KeyError` for an iteration not kept.
    fn trace<'py>(&self, py: Python<'py>, k: usize) -> PyResult<Bound<'py, PyDict>> {
        let Some((_, t)) = self.traces.iter().find(|(kk, _)| *kk == k) else {
            return Err(PyKeyError::new_err(format!(
                "k = {k}: not a recorded iteration; the recorded ones are {:?} (run(..., \
                 trace_every=K) keeps every K-th too)",
                self.recorded()
            )));
        };
        let n = self.info.dof();
        let d = PyDict::new(py);
        d.set_item("t", PyArray1::from_slice(py, &t.t))?;
        for (name, series) in [
            ("q", &t.q),
            ("q_d", &t.q_desired),
            ("qd", &t.qd),
            ("e", &t.e),
            ("de", &t.ed),
            ("tau", &t.tau),
            ("demand", &t.demand),
            ("dhat", &t.dhat),
            ("d", &t.d),
        ] {
            d.set_item(name, matrix(py, series.as_slice(), n)?)?;
        }
        Ok(d)
    }

    /// Writes the result set the command line writes for this run into the folder `out`
    /// (summary.json, trace_k1.csv, trace_kN.csv, the `trace_every` traces, the figures unless
    /// `plots=False`, index.html, manifest.json), replacing what the folder held only once all
    /// is written. Returns the folder. Raises `OSError` if it cannot be written.
    #[pyo3(signature = (out, plots = true))]
    fn write(&self, py: Python<'_>, out: PathBuf, plots: bool) -> PyResult<PathBuf> {
        py.allow_threads(|| {
            let set = ResultSet::create(&out)?;
            let options = OutputOptions {
                plots,
                trace_every: self.trace_every,
            };
            let mut files = RunFiles::new(set.dir(), options);
            for (k, trace) in &self.traces {
                files.observe(&self.run.outcome.iterations[k - 1], trace);
            }
            files.finish(
                &self.summary_value(),
                &self.label,
                self.run.nominal.as_ref(),
            )?;
            set.commit()?;
            Ok::<_, ::mj_ilc::report::OutputError>(())
        })
        .map_err(|e| PyOSError::new_err(e.to_string()))?;
        Ok(out)
    }

    fn __repr__(&self) -> String {
        let it = &self.run.outcome.iterations;
        let last = it.last().map_or(f64::NAN, |s| s.rms_error);
        format!(
            "Result({}: {} iterations, RMS error {:.4e} rad at k = 1, {:.4e} at k = {}, {})",
            self.label,
            it.len(),
            it.first().map_or(f64::NAN, |s| s.rms_error),
            last,
            it.len(),
            self.status().unwrap_or_default()
        )
    }
}
