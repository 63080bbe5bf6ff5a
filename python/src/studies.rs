//! The studies beside a run: the lifted prediction, one learning step from a trial's q and q̇,
//! and the nominal model identified from logs; each as the command line computes it.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyDict;

use ::mj_ilc::analysis::lifted as prediction;
use ::mj_ilc::report::identification::{identification_document, write_identification};
use ::mj_ilc::report::trial_log::read_identification_log;
use ::mj_ilc::report::ResultSet;
use ::mj_ilc::scenario::{Law, LearningOutput};
use ::mj_ilc::studies::eta_limit::MIN_TOLERANCE;
use ::mj_ilc::studies::identify::{self as identification, IdentifyStudyError};
use ::mj_ilc::studies::lifted::{analyse, predict_norm_optimal, Options};
use ::mj_ilc::studies::trial::{self, Previous};

use crate::convert::{self, columns, matrix};
use crate::failure::Failure;
use crate::run::prepare;
use crate::scenario::Scenario;

fn value_error(e: impl std::fmt::Display) -> PyErr {
    Failure::input(e).into()
}

/// Predicts before running, as `mj_ilc lifted` does: law (17)'s iteration map from the lifted
/// system (the closed loop linearised along the reference in the nominal model), its spectral
/// radius and induced 2-norm against η for each lead, and the largest η for which each is
/// below 1 and for which the linear map's run stays bounded over `horizon` iterations; for the
/// norm-optimal law, its run predicted from the first iteration. `measure=True` also measures
/// (the eta-limit bisection over MuJoCo runs, about a minute on the paper's arm, and the
/// scenario's run), which the command line does unless told not to. Returns lifted.json's
/// content without its `mujoco_version` and `scenario`.
#[pyfunction]
#[pyo3(signature = (scenario, *, leads = vec![0, 1], horizon = 1000, low = 0.1, high = 1000.0,
    tolerance = 0.01, points = 17, measure = false))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn lifted(
    py: Python<'_>,
    scenario: &Scenario,
    leads: Vec<usize>,
    horizon: usize,
    low: f64,
    high: f64,
    tolerance: f64,
    points: usize,
    measure: bool,
) -> PyResult<PyObject> {
    if !(tolerance.is_finite() && tolerance >= MIN_TOLERANCE) {
        return Err(value_error(format!(
            "tolerance = {tolerance}: expected a finite number of at least {MIN_TOLERANCE}"
        )));
    }
    if scenario.inner.learning.output != LearningOutput::Torque {
        return Err(value_error(
            "learning.output = \"reference\": the lifted system is law (16)'s torque loop",
        ));
    }
    let s = scenario.inner.clone();
    let json = py.allow_threads(move || {
        let (s, arm, _) = prepare(&s)?;
        let options = Options {
            predict: prediction::Options {
                leads,
                horizon,
                low,
                high,
                tolerance,
                points: points.max(2),
            },
            measure,
        };
        options.predict.check(s.steps()).map_err(Failure::input)?;
        let json = if matches!(s.learning.law, Law::NormOptimal(_)) {
            let r = predict_norm_optimal(&s, arm.as_ref(), measure).map_err(Failure::input)?;
            serde_json::to_value(r)
        } else {
            let r = analyse(&s, arm.as_ref(), &options).map_err(Failure::input)?;
            serde_json::to_value(r)
        };
        json.map_err(Failure::output)
    })?;
    convert::to_py(py, &json)
}

/// One learning step, as `mj_ilc learn` makes it from a trial's log: the trial's q and q̇
/// ((N+1, n) arrays, one row per sample) replayed through the scenario's controller that ran
/// with the feed-forward `dhat` (None: zero, the first trial) and the law's update. Returns a
/// dict: `dhat` (the next feed-forward, (N+1, n)), `trial_rms_error`, `predicted` (the next
/// trial predicted along this one, or why not), `gate` (`passed`, `refusals`: the safety
/// gate's verdict, which the caller is to heed), `limits`, `carried` (what the law carries to
/// the next step: pass it back as `carried`), `notice`.
#[pyfunction]
#[pyo3(signature = (scenario, q, qd, dhat = None, carried = None))]
pub(crate) fn learn<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    dhat: Option<&Bound<'py, PyAny>>,
    carried: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (q, qd) = (columns(q, "q")?, columns(qd, "qd")?);
    let dhat = dhat.map(|d| columns(d, "dhat")).transpose()?;
    let carried = carried
        .map(|c| convert::from_py(c, "carried"))
        .transpose()?;
    let s = scenario.inner.clone();
    let step = py.allow_threads(|| {
        let (s, arm, _) = prepare(&s)?;
        let previous = dhat.as_ref().map(|dhat| Previous {
            dhat,
            label: "dhat",
            carried: carried.as_ref(),
        });
        trial::learn(&s, arm.info(), &q, &qd, previous).map_err(Failure::input)
    })?;
    let out = PyDict::new(py);
    let n = step.dhat.nrows();
    out.set_item("dhat", matrix(py, step.dhat.as_slice(), n)?)?;
    out.set_item("trial_rms_error", step.trial.rms_error)?;
    out.set_item("predicted", convert::to_py(py, &step.predicted)?)?;
    let gate = PyDict::new(py);
    gate.set_item("passed", step.gate.passes())?;
    gate.set_item("refusals", step.gate.refusals.clone())?;
    out.set_item("gate", gate)?;
    out.set_item("limits", step.limits.clone())?;
    out.set_item("carried", convert::to_py(py, &step.carried)?)?;
    out.set_item("notice", step.notice.clone())?;
    Ok(out)
}

/// Identifies the nominal model from trial logs, as `mj_ilc identify` does: `model` (MJCF or
/// URDF) gives the chain's structure, `logs` the trial logs (t, q, [q̇,] τ) to fit, `validate`
/// a log held out; `window` is the Savitzky–Golay width, s. Returns identification.json's
/// content; with `out`, also writes the folder the command line writes (identified.xml,
/// identification.json, the torque figure), whole or not at all.
#[pyfunction]
#[pyo3(signature = (model, logs, *, validate = None, window = 0.05, out = None))]
pub(crate) fn identify(
    py: Python<'_>,
    model: PathBuf,
    logs: Vec<PathBuf>,
    validate: Option<PathBuf>,
    window: f64,
    out: Option<PathBuf>,
) -> PyResult<PyObject> {
    if !(window.is_finite() && window > 0.0) {
        return Err(value_error(format!(
            "window = {window}: expected a finite width > 0, s"
        )));
    }
    let json = py.allow_threads(|| {
        let (info, _) = identification::nominal_model(&model).map_err(Failure::input)?;
        let n = info.dof();
        let read = |p: &PathBuf| read_identification_log(p, n).map_err(Failure::input);
        let logs = logs.iter().map(read).collect::<Result<Vec<_>, _>>()?;
        let held = validate.as_ref().map(read).transpose()?;
        let id = identification::identify(&model, &logs, held, window).map_err(|e| match e {
            IdentifyStudyError::Written(_) => Failure::output(e),
            e => Failure::input(e),
        })?;
        if let Some(out) = &out {
            let written = ResultSet::create(out).and_then(|set| {
                write_identification(set.dir(), &id)?;
                set.commit()
            });
            written.map_err(Failure::output)?;
        }
        serde_json::to_value(identification_document(&id)).map_err(Failure::output)
    })?;
    convert::to_py(py, &json)
}
