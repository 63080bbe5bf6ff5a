//! `mj_ilc.run`: a scenario run on its plant, as the command line's main job runs it.

use std::path::PathBuf;
use std::sync::Arc;

use pyo3::exceptions::{PyUserWarning, PyValueError};
use pyo3::prelude::*;

use ::mj_ilc::analysis::arm_defaults;
use ::mj_ilc::control::Feedforward;
use ::mj_ilc::experiment::Trace;
use ::mj_ilc::plant::PlantFactory;
use ::mj_ilc::scenario::{AntiWindup, ValidScenario};
use ::mj_ilc::studies::checked_run::{self, DhatCheck};

use crate::failure::Failure;
use crate::law::{ErrorSlot, Interruptible, PyLaw};
use crate::result::RunResult;
use crate::scenario::Scenario;

/// Runs `scenario` on its plant, as `mj_ilc --config FILE` does: what the scenario leaves
/// unsaid decided for the arm, the d̂ check at the iterations `dhat_check` names ("sparse",
/// "every" or "off"), the traces of k = 1, the last iteration and every multiple of
/// `trace_every` kept. With `law`, an object with `update(k, e, de, dhat)`, that law learns in
/// place of the scenario's (docs/guide/python.md). The GIL is released while the loop runs.
///
/// Raises `ValueError` for a scenario its plant cannot run (the command line's message), the
/// law's own exception if its `update` raised, `ConnectionError` if a plant in another process
/// stopped answering. A run that diverged is a result (its `status` says so), not an error.
#[pyfunction]
#[pyo3(signature = (scenario, law = None, *, trace_every = None, dhat_check = "sparse"))]
pub(crate) fn run(
    py: Python<'_>,
    scenario: &Scenario,
    law: Option<&Bound<'_, PyAny>>,
    trace_every: Option<usize>,
    dhat_check: &str,
) -> PyResult<RunResult> {
    let check = match dhat_check {
        "sparse" => DhatCheck::Sparse,
        "every" => DhatCheck::Every,
        "off" => DhatCheck::Off,
        other => {
            return Err(PyValueError::new_err(format!(
                "dhat_check = {other:?}: expected \"sparse\", \"every\" or \"off\""
            )))
        }
    };
    if trace_every == Some(0) {
        return Err(PyValueError::new_err(
            "trace_every = 0: expected a whole number ≥ 1",
        ));
    }
    let slot = ErrorSlot::default();
    let law = law.map(|l| PyLaw::new(l, Arc::clone(&slot))).transpose()?;
    let (s, config) = (scenario.inner.clone(), scenario.config.clone());
    let raised = Arc::clone(&slot);
    let outcome =
        py.allow_threads(move || run_scenario(s, config, law, raised, trace_every, check));
    let result = match outcome {
        Ok(result) => result,
        Err(Failure::Law(m)) => {
            let raised = slot.lock().ok().and_then(|mut e| e.take());
            return Err(raised.unwrap_or_else(|| Failure::Law(m).into()));
        }
        Err(f) => return Err(f.into()),
    };
    for w in result.warnings() {
        PyErr::warn(
            py,
            &py.get_type::<PyUserWarning>(),
            &std::ffi::CString::new(w).unwrap_or_default(),
            1,
        )?;
    }
    Ok(result)
}

/// The run itself, without the GIL.
fn run_scenario(
    scenario: ValidScenario,
    config: Option<PathBuf>,
    law: Option<PyLaw>,
    raised: ErrorSlot,
    trace_every: Option<usize>,
    check: DhatCheck,
) -> Result<RunResult, Failure> {
    let (scenario, arm, decided) = prepare(&scenario)?;
    let mut plan = scenario.plan(arm.info()).map_err(Failure::input)?;
    plan.controller = match law {
        Some(law) => {
            law_fits(&scenario, plan.controller.feedforward())?;
            plan.controller.with_law(Box::new(law))
        }
        None => plan
            .controller
            .map_law(|own| Box::new(Interruptible::new(own, raised))),
    };
    let label = scenario.run_label(config.as_deref());
    let scenario = scenario
        .with_absolute_model_paths()
        .map_err(Failure::input)?;
    let n = scenario.iterations;
    let mut traces: Vec<(usize, Trace)> = Vec::new();
    let keep = |k: usize, diverged: bool| {
        k == 1 || k == n || diverged || trace_every.is_some_and(|e| k.is_multiple_of(e))
    };
    let run = checked_run::run(plan, arm.as_ref(), check, &mut |stats, trace| {
        if keep(stats.k, stats.diverged) {
            traces.push((stats.k, trace.clone()));
        }
    })
    .map_err(|e| match e {
        checked_run::RunError::Stopped { .. } => Failure::Law(e.to_string()),
        e if e.is_plant_lost() => Failure::Lost(e.to_string()),
        e => Failure::input(e),
    })?;
    Ok(RunResult {
        scenario,
        info: arm.info().clone(),
        run,
        traces,
        label,
        trace_every,
        defaults: decided,
    })
}

/// A scenario with its arm's defaults, its plant, and the keys decided with where from.
pub(crate) type Prepared = (ValidScenario, Arc<dyn PlantFactory>, Vec<(String, String)>);

/// `scenario`'s plant loaded, and the scenario with what it leaves unsaid decided for that arm
/// (as the command line decides it), with the keys decided and where each value came from.
///
/// # Errors
/// The plant cannot be loaded, or the defaults cannot be decided for it (the message).
pub(crate) fn prepare(scenario: &ValidScenario) -> Result<Prepared, Failure> {
    let arm = scenario.load_plant().map_err(Failure::input)?;
    let (filled, decided) =
        arm_defaults::fill(scenario, arm.info(), false).map_err(Failure::input)?;
    let scenario = filled.validate().map_err(Failure::input)?;
    Ok((scenario, arm, decided.keys))
}

/// Refuses the options a law given as `law=` does not take: the lead, the forgetting and the
/// conditional integration are the law's own; computed torque applies no d̂.
fn law_fits(scenario: &ValidScenario, feedforward: Feedforward) -> Result<(), Failure> {
    let l = &scenario.learning;
    let refuse = |key: &str, value: String, why: &str| {
        Err(Failure::Input(format!(
            "{key} = {value}: a law given as law= makes its own update ({why}); set {key} to \
             its default, or write it into the law (the Q-filter and the clip of \
             learning.anti_windup \"clip\" are applied to what the law returns)"
        )))
    };
    if l.lead_samples != 0 {
        return refuse(
            "learning.lead_samples",
            l.lead_samples.to_string(),
            "its lead too",
        );
    }
    if l.forgetting != 0.0 {
        return refuse(
            "learning.forgetting",
            l.forgetting.to_string(),
            "its forgetting too",
        );
    }
    if l.anti_windup == AntiWindup::Freeze {
        return refuse(
            "learning.anti_windup",
            "\"freeze\"".into(),
            "a frozen update is the law's to make",
        );
    }
    if feedforward != Feedforward::Learned {
        return Err(Failure::Input(format!(
            "learning.law = \"{}\": it applies no learned d̂ (its feed-forward is the nominal \
             gravity), so a law given as law= would learn nothing; use \"paper\"",
            l.law.name().as_str()
        )));
    }
    Ok(())
}
