//! One run on any plant together with its physical checks, as the command line, the studies and
//! the tests use it: the plan's pieces on a plant the factory makes, the loop of
//! [`crate::experiment`], plus, at the iterations a [`DhatCheck`] names, how far the learned d̂ is
//! from the torque the controller's model is missing ([`crate::analysis::MissingTorque`], on the
//! plant's own inverse dynamics), and what the run noticed.

use serde::Serialize;

use crate::analysis::MissingTorque;
use crate::control::{Controller, TorqueLimits};
use crate::experiment::{
    self, IterationStats, JointSeries, LoopError, RunOutcome, SetupError, Trace,
};
use crate::plant::{ArmInfo, PlantError, PlantFactory, PlantWarning};
use crate::scenario::{BuildError, Nominal, RunPlan, ValidScenario};

/// Why a run could not start.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RunError {
    /// The scenario cannot be planned on this plant.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// The plant could not be made.
    #[error("plant: {0}")]
    Plant(#[from] PlantError),
    /// The plant, controller and setup do not fit together.
    #[error(transparent)]
    Setup(#[from] SetupError),
    /// The plant stopped answering mid-run (a plant in another process): the run failed.
    #[error("{0}")]
    Lost(#[from] crate::plant::PlantLost),
    /// The learning law stopped the run ([`LoopError::Stopped`]).
    #[error("the learning law stopped the run after iteration {k}: {reason}")]
    Stopped {
        /// The iteration whose record the law could not learn from.
        k: usize,
        /// What the law said.
        reason: String,
    },
}

impl From<LoopError> for RunError {
    fn from(e: LoopError) -> Self {
        match e {
            LoopError::Setup(e) => RunError::Setup(e),
            LoopError::Lost(e) => RunError::Lost(e),
            LoopError::Stopped { k, reason } => RunError::Stopped { k, reason },
        }
    }
}

impl RunError {
    /// Whether the plant was lost or could not be reached (a fault of the plant's process or
    /// connection, not of the input): [`RunError::Lost`], [`PlantError::Lost`].
    pub fn is_plant_lost(&self) -> bool {
        matches!(
            self,
            RunError::Lost(_) | RunError::Plant(PlantError::Lost(_))
        )
    }
}

impl From<crate::scenario::InvalidValue> for RunError {
    fn from(e: crate::scenario::InvalidValue) -> Self {
        RunError::Build(e.into())
    }
}

/// The outcome of [`run`].
#[derive(Debug, Clone, Serialize)]
pub struct CheckedRun {
    /// Per-iteration figures and divergence.
    #[serde(flatten)]
    pub outcome: RunOutcome,
    /// Per iteration run, ‖d̂_k − d*_k‖ / ‖d*_k‖ (see [`MissingTorque`]); `None` at an iteration
    /// the [`DhatCheck`] skips and at a diverged one.
    pub dhat_error: Vec<Option<f64>>,
    /// The plant's warnings in the last iteration that did not stop the run.
    pub plant_warnings: Vec<PlantWarning>,
    /// The controller's torque limits [lower, upper] per joint, N·m; `None` = unlimited.
    pub torque_limits: Option<Vec<[f64; 2]>>,
    /// What the run noticed that is not an error (see [`RunWarning`]).
    pub warnings: Vec<RunWarning>,
    /// Which model the controller held (`None` for one given in code).
    #[serde(skip)]
    pub nominal: Option<Nominal>,
}

/// At which iterations [`run`] checks d̂ against the torque the controller's model is missing
/// ([`MissingTorque`]). The check calls the plant's inverse dynamics (MuJoCo's `mj_inverse`) at
/// every sample of the iteration it checks, which costs about a quarter of that iteration's own
/// simulation; it reads the recorded trace and changes nothing else of the run, and an iteration
/// it checks gets the same value, to the bit, whatever the schedule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[non_exhaustive]
pub enum DhatCheck {
    /// Every iteration.
    Every,
    /// The last iteration, and k = 10, 100, 1000, … up to a tenth of the run: in a run of 10
    /// iterations or more at most a tenth of them (of the paper's 20, k = 20 alone). Not k = 1:
    /// every learning law starts from d̂ = 0, where the error is exactly 1 by its definition.
    #[default]
    Sparse,
    /// None: every `dhat_error` entry is `None` (`null` in summary.json).
    Off,
}

impl DhatCheck {
    /// Whether iteration `k` (from 1) of a run of `iterations` is checked.
    pub fn checks(self, k: usize, iterations: usize) -> bool {
        match self {
            DhatCheck::Every => true,
            DhatCheck::Sparse => {
                k == iterations || (k >= 10 && is_power_of_ten(k) && 10 * k <= iterations)
            }
            DhatCheck::Off => false,
        }
    }
}

fn is_power_of_ten(mut k: usize) -> bool {
    while k >= 10 && k.is_multiple_of(10) {
        k /= 10;
    }
    k == 1
}

/// Law (16)'s torque demand at k = 1 beyond this factor times a joint's limit is reported: the
/// motors then deliver a fraction of what the controller asks for over much of the motion.
pub const DEMAND_WARNING_FACTOR: f64 = 2.0;

/// Something a run noticed that is not an error.
#[derive(Debug, Clone, PartialEq, Serialize, thiserror::Error)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum RunWarning {
    /// At k = 1 law (16) asked a joint for far more torque than its limit.
    #[error(
        "k = 1: law (16) asked joint {joint} for up to {demand_} N·m, {factor_} times its \
         limit of {limit_} N·m; the command is saturated at {saturated_samples} of the samples", limit_ = crate::format::number(*.limit), demand_ = crate::format::fixed(*.demand, 4), factor_ = crate::format::fixed(*.factor, 3))]
    DemandExceedsLimit {
        /// The joint, from 1.
        joint: usize,
        /// max |τ| law (16) asked for, N·m.
        demand: f64,
        /// The limit on that joint (the larger of |lower| and upper), N·m.
        limit: f64,
        /// demand / limit.
        factor: f64,
        /// Samples of k = 1 at which the joint was saturated.
        saturated_samples: u32,
    },
    /// The learning law could not make some of its updates, or changed itself (see
    /// [`crate::experiment::LearningLog`]).
    #[error("{message}")]
    Learning {
        /// What happened, in one line.
        message: String,
    },
    /// The plant's inverse dynamics stopped with an error at an iteration it was to check, so
    /// d̂ was not checked there (`dhat_error` is `null` for it).
    #[error("k = {k}: d̂ was not checked: {reason}")]
    DhatCheckFailed {
        /// The iteration.
        k: usize,
        /// Why, in one line.
        reason: String,
    },
    /// The plant offers no inverse dynamics, so d̂ was not checked.
    #[error("d̂ was not checked: {reason}")]
    NoDhatCheck {
        /// Why, in one line.
        reason: String,
    },
    /// The plant's motor clamps harder than the controller knows, so the torque applied is not
    /// always the one the controller recorded.
    #[error(
        "the plant's motor on joint {joint} clamps at [{plant_lower_}, {plant_upper_}] N·m, inside \
         the controller's limits {controller}: give the controller the plant's limits \
         (limits.tau_max, or a nominal model with them)", plant_lower_ = crate::format::number(*.plant_lower), plant_upper_ = crate::format::number(*.plant_upper))]
    PlantClampsHarder {
        /// The joint, from 1.
        joint: usize,
        /// The plant's lower limit, N·m.
        plant_lower: f64,
        /// The plant's upper limit, N·m.
        plant_upper: f64,
        /// The controller's limits on that joint, as text (`none` if unlimited).
        controller: String,
    },
}

/// The warnings about limits known before a run: the plant clamping harder than the controller.
fn limit_warnings(
    arm: &ArmInfo,
    clamps: bool,
    controller: Option<&TorqueLimits>,
) -> Vec<RunWarning> {
    let mut out = Vec::new();
    if !clamps {
        return out;
    }
    for (j, joint) in arm.joints.iter().enumerate() {
        let Some([lo, hi]) = joint.torque_limit.range else {
            continue;
        };
        let harder = match controller.map(|c| c.range(j)) {
            Some([clo, chi]) => lo > clo || hi < chi,
            None => true,
        };
        if harder {
            out.push(RunWarning::PlantClampsHarder {
                joint: j + 1,
                plant_lower: lo,
                plant_upper: hi,
                controller: controller.map_or("none".to_string(), |c| {
                    let [clo, chi] = c.range(j);
                    format!("[{clo}, {chi}]")
                }),
            });
        }
    }
    out
}

/// The warnings about the first iteration's torque demand.
fn demand_warnings(first: &IterationStats, limits: &TorqueLimits) -> Vec<RunWarning> {
    let mut out = Vec::new();
    for (j, &demand) in first.max_abs_demand.iter().enumerate() {
        let [lo, hi] = limits.range(j);
        let limit = (-lo).max(hi);
        let factor = demand / limit;
        if factor > DEMAND_WARNING_FACTOR {
            out.push(RunWarning::DemandExceedsLimit {
                joint: j + 1,
                demand,
                limit,
                factor,
                saturated_samples: first.saturated_samples[j],
            });
        }
    }
    out
}

/// Runs `scenario` on a plant `arm` makes, without the d̂ check.
///
/// # Errors
/// The scenario cannot be planned on the plant, or the plant cannot be made.
pub fn run_outcome(
    scenario: &ValidScenario,
    arm: &dyn PlantFactory,
    on_iteration: &mut dyn FnMut(&IterationStats, &Trace),
) -> Result<RunOutcome, RunError> {
    outcome_of(scenario.plan(arm.info())?, arm, on_iteration)
}

/// Runs `plan` on a plant `arm` makes, without the d̂ check.
///
/// # Errors
/// The plant cannot be made, or does not fit the plan.
pub fn outcome_of(
    mut plan: RunPlan,
    arm: &dyn PlantFactory,
    on_iteration: &mut dyn FnMut(&IterationStats, &Trace),
) -> Result<RunOutcome, RunError> {
    let mut plant = arm.plant(plan.plant)?;
    Ok(experiment::run(
        plant.as_mut(),
        &mut plan.controller,
        &plan.setup,
        on_iteration,
    )?)
}

/// Runs `scenario` on a plant `arm` makes, checking d̂ at the iterations `check` names;
/// `on_iteration` sees each iteration's figures and trace as it completes.
///
/// # Errors
/// The scenario cannot be planned on the plant, or the plant cannot be made.
pub fn run_scenario(
    scenario: &ValidScenario,
    arm: &dyn PlantFactory,
    check: DhatCheck,
    on_iteration: &mut dyn FnMut(&IterationStats, &Trace),
) -> Result<CheckedRun, RunError> {
    run(scenario.plan(arm.info())?, arm, check, on_iteration)
}

/// Runs `plan` on a plant `arm` makes, checking d̂ at the iterations `check` names;
/// `on_iteration` sees each iteration's figures and trace as it completes.
///
/// # Errors
/// The plant cannot be made, or does not fit the plan.
pub fn run(
    plan: RunPlan,
    arm: &dyn PlantFactory,
    check: DhatCheck,
    on_iteration: &mut dyn FnMut(&IterationStats, &Trace),
) -> Result<CheckedRun, RunError> {
    run_announced(plan, arm, check, &mut || {}, on_iteration)
}

/// As [`run`], calling `on_ready` once the plant is made (a plant in another process has
/// answered), before the first iteration: what a caller prints above the run's rows is then
/// never followed by a plant that could not be made.
///
/// # Errors
/// As [`run`].
pub fn run_announced(
    plan: RunPlan,
    arm: &dyn PlantFactory,
    check: DhatCheck,
    on_ready: &mut dyn FnMut(),
    on_iteration: &mut dyn FnMut(&IterationStats, &Trace),
) -> Result<CheckedRun, RunError> {
    let RunPlan {
        mut controller,
        setup,
        nominal,
        nominal_source,
        plant: options,
        ..
    } = plan;
    let mut plant = arm.plant(options)?;
    on_ready();
    let mut warnings = limit_warnings(
        arm.info(),
        options.motor_limits && !options.servos,
        controller.torque_limits(),
    );
    let mut checker = match (check, arm.inverse_dynamics()) {
        // A controller of reference output learns Δq, which is no torque to check.
        (DhatCheck::Off, _) => None,
        _ if options.servos => None,
        (_, Ok(inverse)) => Some(MissingTorque::new(inverse, nominal)),
        (_, Err(e)) => {
            warnings.push(RunWarning::NoDhatCheck {
                reason: e.to_string(),
            });
            None
        }
    };
    let (n, iterations, dt) = (plant.dof(), setup.iterations, plant.dt());
    let mut scratch = JointSeries::with_capacity(n, setup.steps + 1);
    let mut dhat_error = Vec::with_capacity(iterations.min(100_000));
    let mut check_failures = Vec::new();
    let outcome = experiment::run(
        plant.as_mut(),
        &mut controller,
        &setup,
        &mut |stats, trace| {
            let checked = !stats.diverged && check.checks(stats.k, iterations);
            let error = match (&mut checker, checked) {
                (Some(checker), true) => match checker.relative_error(trace, dt, &mut scratch) {
                    Ok(e) => Some(e),
                    Err(e) => {
                        check_failures.push(RunWarning::DhatCheckFailed {
                            k: stats.k,
                            reason: e.to_string(),
                        });
                        None
                    }
                },
                _ => None,
            };
            dhat_error.push(error);
            on_iteration(stats, trace);
        },
    )?;
    warnings.extend(check_failures);
    let limits = controller.torque_limits();
    if let (Some(limits), Some(first)) = (limits, outcome.iterations.first()) {
        warnings.extend(demand_warnings(first, limits));
    }
    if let Some(message) = outcome.learning.summary() {
        warnings.push(RunWarning::Learning { message });
    }
    Ok(CheckedRun {
        dhat_error,
        plant_warnings: plant.warnings(),
        torque_limits: limits.map(TorqueLimits::ranges),
        warnings,
        outcome,
        nominal: nominal_source,
    })
}

#[cfg(test)]
mod tests {
    use super::DhatCheck;

    fn checked(check: DhatCheck, iterations: usize) -> Vec<usize> {
        (1..=iterations)
            .filter(|&k| check.checks(k, iterations))
            .collect()
    }

    #[test]
    fn sparse_checks_the_last_and_powers_of_ten_from_ten_up_to_a_tenth() {
        assert_eq!(checked(DhatCheck::Sparse, 1), [1]);
        assert_eq!(checked(DhatCheck::Sparse, 2), [2]);
        assert_eq!(checked(DhatCheck::Sparse, 20), [20]);
        assert_eq!(checked(DhatCheck::Sparse, 99), [99]);
        assert_eq!(checked(DhatCheck::Sparse, 100), [10, 100]);
        assert_eq!(checked(DhatCheck::Sparse, 1000), [10, 100, 1000]);
        assert_eq!(checked(DhatCheck::Sparse, 1999), [10, 100, 1999]);
        assert_eq!(checked(DhatCheck::Every, 3), [1, 2, 3]);
        assert!(checked(DhatCheck::Off, 1000).is_empty());
    }

    /// The cost bound docs/guide/output.md states: from 10 iterations on, at most a tenth are checked.
    #[test]
    fn sparse_checks_at_most_a_tenth_of_a_run_of_ten_or_more() {
        for n in (10..2000).chain([10_000, 123_456, 1_000_000]) {
            let count = (1..=n).filter(|&k| DhatCheck::Sparse.checks(k, n)).count();
            assert!(10 * count <= n, "{count} of {n} checked");
        }
    }
}
