//! Predict before you run, and check the prediction: the lifted system's prediction of a
//! scenario ([`crate::analysis::lifted`]) beside what the tool measures on a plant (the
//! `eta-limit` bisection over nonlinear runs, and the scenario's own run).

use serde::Serialize;

use super::checked_run::{self, RunError};
use super::eta_limit::{self, Search};
use crate::analysis::lifted::{self, FirstIteration, LeadPrediction, PredictError};
use crate::plant::PlantFactory;
use crate::scenario::ValidScenario;

/// What to compute.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Options {
    /// What to predict.
    #[serde(flatten)]
    pub predict: lifted::Options,
    /// Also measure: the `eta-limit` bisection on the scenario's plant, and the scenario's run.
    pub measure: bool,
}

/// Why the analysis cannot be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LiftedStudyError {
    /// The prediction cannot be made.
    #[error(transparent)]
    Predict(#[from] PredictError),
    /// A measuring run could not start.
    #[error(transparent)]
    Run(#[from] RunError),
    /// The measuring bisection failed.
    #[error(transparent)]
    EtaLimit(#[from] eta_limit::EtaLimitError),
}

impl From<crate::scenario::InvalidValue> for LiftedStudyError {
    fn from(e: crate::scenario::InvalidValue) -> Self {
        LiftedStudyError::Run(e.into())
    }
}

/// One lead: what the lifted system predicts, and what was measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Lead {
    /// The prediction.
    #[serde(flatten)]
    pub prediction: LeadPrediction,
    /// What the `eta-limit` bisection measured (when measured).
    pub measured: Option<eta_limit::Limit>,
}

/// Everything `mj_ilc lifted` reports for law (17).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Lifted {
    /// Joints n.
    pub joints: usize,
    /// Steps N per iteration (inputs N·n).
    pub steps: usize,
    /// What was asked.
    pub options: Options,
    /// One entry per lead.
    pub leads: Vec<Lead>,
    /// The scenario's own run, measured (its lead and η): RMS error per iteration.
    pub measured_rms: Option<Vec<f64>>,
    /// Seconds spent linearising.
    pub linearise_seconds: f64,
}

/// The prediction of `scenario` on `arm`'s joints, and with `options.measure` the measurements
/// on plants of `arm`.
///
/// # Errors
/// A law other than law (17) or Arimoto's, a loop that cannot be linearised, a measuring run
/// that cannot start.
pub fn analyse(
    scenario: &ValidScenario,
    arm: &dyn PlantFactory,
    options: &Options,
) -> Result<Lifted, LiftedStudyError> {
    let prediction = lifted::predict(scenario, arm.info(), &options.predict)?;
    let mut leads: Vec<Lead> = prediction
        .leads
        .into_iter()
        .map(|prediction| Lead {
            prediction,
            measured: None,
        })
        .collect();
    let mut measured_rms = None;
    if options.measure {
        let p = &options.predict;
        let base = scenario.with(|s| s.iterations = p.horizon)?;
        let search = Search {
            leads: p.leads.clone(),
            low: p.low,
            high: p.high,
            tolerance: p.tolerance,
        };
        let limits = search.run(&base, arm, &|_, _| {})?;
        for (lead, limit) in leads.iter_mut().zip(limits) {
            lead.measured = Some(limit);
        }
        let run = checked_run::run_outcome(scenario, arm, &mut |_, _| {})?;
        measured_rms = Some(run.iterations.iter().map(|s| s.rms_error).collect());
    }
    Ok(Lifted {
        joints: prediction.joints,
        steps: prediction.steps,
        options: options.clone(),
        leads,
        measured_rms,
        linearise_seconds: prediction.linearise_seconds,
    })
}

/// What `mj_ilc lifted` reports for the norm-optimal law: the prediction, and the measured run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NormOptimalRun {
    /// The prediction.
    #[serde(flatten)]
    pub prediction: lifted::NewtonPrediction,
    /// The run's RMS error per iteration (when measured).
    pub measured_rms: Option<Vec<f64>>,
}

/// Predicts the norm-optimal law's run of `scenario` on plants of `arm`, starting from the first
/// iteration the plant runs; beside it, if `measure`, the run.
///
/// # Errors
/// A law other than the norm-optimal one, a plant without a chain description, a loop that
/// cannot be linearised, a run that cannot start.
pub fn predict_norm_optimal(
    scenario: &ValidScenario,
    arm: &dyn PlantFactory,
    measure: bool,
) -> Result<NormOptimalRun, LiftedStudyError> {
    let one = scenario.with(|c| c.iterations = 1)?;
    let mut first = FirstIteration {
        e: Vec::new(),
        rms_error: f64::NAN,
    };
    checked_run::run_outcome(&one, arm, &mut |stats, trace| {
        first.e = trace.e.iter().flatten().copied().collect();
        first.rms_error = stats.rms_error;
    })?;
    let prediction = lifted::predict_norm_optimal(scenario, arm.info(), &first)?;
    let measured_rms = if measure {
        let run = checked_run::run_outcome(scenario, arm, &mut |_, _| {})?;
        Some(run.iterations.iter().map(|s| s.rms_error).collect())
    } else {
        None
    };
    Ok(NormOptimalRun {
        prediction,
        measured_rms,
    })
}
