//! The content of `summary.json`: one run's every figure, its scenario and its provenance.

use serde::Serialize;

use super::provenance::Provenance;
use crate::experiment::{Divergence, IterationStats, Status};
use crate::plant::{ArmInfo, JointInfo, PlantWarning};
use crate::scenario::Scenario;
use crate::studies::checked_run::{CheckedRun, RunWarning};

/// Version of the layout of `summary.json`: 2 added `schema_version` and `provenance`, and
/// `null` entries in `dhat_error` (iterations the d̂ check skipped); 3 added `joints` (each
/// driven joint's drive and torque limit with its source) and `torque_limits_from`; 4 added
/// `plant_simulator`.
pub const SUMMARY_SCHEMA_VERSION: u32 = 4;

/// The content of `summary.json` (schema in docs/guide/output.md).
#[derive(Debug, Clone, Serialize)]
pub struct Summary<'a> {
    /// [`SUMMARY_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// What produced it, on which machine.
    pub provenance: Provenance,
    /// The MuJoCo library's version string.
    pub mujoco_version: String,
    /// The plant's MJCF path (or `builtin:models/two_link.xml`, or a socket plant's address).
    pub model: String,
    /// What stepped the plant: `MuJoCo` and its version, the analytic RK4 arm, or a `socket
    /// plant` and its protocol (the plant's simulator is then its own, unknown to the tool).
    pub plant_simulator: crate::plant::Simulator,
    /// Every parameter of the run.
    pub scenario: &'a Scenario,
    /// `"completed"`, `"diverging"` (the RMS error grew past 10× its minimum) or `"diverged"`
    /// (the simulation blew up and the run stopped).
    pub status: Status,
    /// The iteration with the smallest RMS error (`null` if none completed).
    pub best_k: Option<usize>,
    /// Its RMS error, rad.
    pub best_rms_error: Option<f64>,
    /// The largest growth of the RMS error over its smallest earlier value (1 = never grew;
    /// `"diverging"` beyond 10). `null` if infinite (a non-finite error).
    pub max_growth: Option<f64>,
    /// Where the run diverged, or `null`.
    pub divergence: Option<&'a Divergence>,
    /// The plant's warnings in the last iteration that did not stop it, as [name, count] (the
    /// plant resets its counters with each iteration).
    pub mujoco_warnings: &'a [PlantWarning],
    /// One entry per iteration.
    pub iterations: &'a [IterationStats],
    /// Per iteration, relative error of the learned d̂ against the torque the controller's model is
    /// missing along the motion flown (see `analysis::MissingTorque`); `null` where not checked.
    pub dhat_error: &'a [Option<f64>],
    /// The controller's torque limits [lower, upper] per joint, N·m; `null` = unlimited.
    pub torque_limits: Option<&'a [[f64; 2]]>,
    /// Where the controller's limits come from: `limits.tau_max`, `nominal model` (its motor
    /// limits, each joint's source in `joints`) or `none`.
    pub torque_limits_from: &'static str,
    /// The plant's driven joints: name, kind, range, how the torque reaches each (`drive`, the
    /// model's own `actuators` on it) and its torque limit with where it comes from.
    pub joints: Vec<JointInfo>,
    /// What the run noticed that is not an error, each with its `kind` and a `message`.
    pub warnings: Vec<WarningEntry<'a>>,
}

/// A [`RunWarning`] in `summary.json`: its fields and its text.
#[derive(Debug, Clone, Serialize)]
pub struct WarningEntry<'a> {
    /// The warning's fields, with its `kind`.
    #[serde(flatten)]
    pub warning: &'a RunWarning,
    /// What it says, as printed on stderr.
    pub message: String,
}

impl<'a> Summary<'a> {
    /// The summary of `study`, a run of `scenario` on the arm `arm`.
    pub fn new(scenario: &'a Scenario, arm: &ArmInfo, study: &'a CheckedRun) -> Self {
        let outcome = &study.outcome;
        Summary {
            schema_version: SUMMARY_SCHEMA_VERSION,
            provenance: Provenance::collect(arm, study.nominal.as_ref()),
            mujoco_version: crate::mujoco::version_string(),
            model: arm.name.clone(),
            plant_simulator: arm.simulator.clone(),
            scenario,
            status: outcome.status(),
            best_k: outcome.best().map(|b| b.0),
            best_rms_error: outcome.best().map(|b| b.1),
            max_growth: Some(outcome.max_growth()).filter(|g| g.is_finite()),
            divergence: outcome.divergence.as_ref(),
            mujoco_warnings: &study.plant_warnings,
            iterations: &outcome.iterations,
            dhat_error: &study.dhat_error,
            torque_limits: study.torque_limits.as_deref(),
            torque_limits_from: match (&scenario.limits.tau_max, &study.torque_limits) {
                (Some(_), _) => "limits.tau_max",
                (None, Some(_)) => "nominal model",
                (None, None) => "none",
            },
            joints: arm.joints.clone(),
            warnings: study
                .warnings
                .iter()
                .map(|w| WarningEntry {
                    warning: w,
                    message: w.to_string(),
                })
                .collect(),
        }
    }
}
