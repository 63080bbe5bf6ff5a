//! A run on the MuJoCo plant together with its physical checks, as the command line and the tests
//! use it: the scenario's pieces built for the plant, the loop of [`crate::experiment`], plus, at
//! the iterations a [`DhatCheck`] names, how far the learned d̂ is from the torque the controller's
//! model is missing ([`crate::analysis::MissingTorque`]).

use std::sync::Arc;

use serde::Serialize;

use crate::analysis::MissingTorque;
use crate::control::{Controller, TorqueLimits};
pub use crate::experiment::RunError;
use crate::experiment::{self, IterationStats, JointSeries, RunOutcome, RunSetup, Trace};
use crate::mujoco::Model;
use crate::plant::{MujocoPlant, Plant};
use crate::scenario::ValidScenario;

/// The outcome of [`run`].
#[derive(Debug, Clone, Serialize)]
pub struct Study {
    /// Per-iteration figures and divergence.
    #[serde(flatten)]
    pub outcome: RunOutcome,
    /// Per iteration run, ‖d̂_k − d*_k‖ / ‖d*_k‖ (see [`MissingTorque`]); `None` at an iteration
    /// the [`DhatCheck`] skips and at a diverged one.
    pub dhat_error: Vec<Option<f64>>,
    /// MuJoCo warnings of the last iteration that did not stop the run, as (name, count).
    pub mujoco_warnings: Vec<(&'static str, u32)>,
    /// The controller's torque limits [lower, upper] per joint, N·m; `None` = unlimited.
    pub torque_limits: Option<Vec<[f64; 2]>>,
    /// What the run noticed that is not an error (see [`RunWarning`]).
    pub warnings: Vec<RunWarning>,
}

/// At which iterations [`run`] checks d̂ against the torque the controller's model is missing
/// ([`MissingTorque`]). The check calls `mj_inverse` at every sample of the iteration it checks,
/// which costs about a quarter of that iteration's own simulation; it reads the recorded trace
/// and changes nothing else of the run, and an iteration it checks gets the same value, to the
/// bit, whatever the schedule.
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
        "k = 1: law (16) asked joint {joint} for up to {demand:.4} N·m, {factor:.3} times its \
         limit of {limit} N·m; the command is saturated at {saturated_samples} of the samples"
    )]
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
    /// The learning law could not make some of its updates (see
    /// [`crate::control::LearningLaw::trouble`]).
    #[error("{message}")]
    Learning {
        /// What failed, in one line.
        message: String,
    },
    /// The plant's motor clamps harder than the controller knows, so the torque applied is not
    /// always the one the controller recorded.
    #[error(
        "the plant's motor on joint {joint} clamps at [{plant_lower}, {plant_upper}] N·m, inside \
         the controller's limits {controller}: give the controller the plant's limits \
         (limits.tau_max, or a nominal model with them)"
    )]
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

/// The model the plant is built from: `model` itself, or without its motors' limits when the
/// scenario ignores them (`limits.from_models` false).
pub fn plant_model(scenario: &ValidScenario, model: &Arc<Model>) -> Arc<Model> {
    if scenario.limits.from_models {
        Arc::clone(model)
    } else {
        Arc::new(model.without_actuator_limits())
    }
}

/// The warnings about limits known before a run: the plant clamping harder than the controller.
fn limit_warnings(model: &Model, controller: Option<&TorqueLimits>) -> Vec<RunWarning> {
    let mut out = Vec::new();
    for (j, a) in model.actuators().iter().enumerate() {
        let Some([lo, hi]) = a.torque_range() else {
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

/// The plant, controller and setup of `scenario` on `model`, ready for [`experiment::run`]. The
/// plant's model is [`plant_model`]'s.
///
/// # Errors
/// The plant is not an arm, the nominal model cannot be built for it, a per-joint value does
/// not fit its n, or the trajectory leaves a joint's range.
pub fn pieces(
    scenario: &ValidScenario,
    model: &Arc<Model>,
) -> Result<(MujocoPlant, Box<dyn Controller>, RunSetup), RunError> {
    let plant = MujocoPlant::new(plant_model(scenario, model))?;
    let controller = scenario.controller(scenario.nominal_model(model)?)?;
    let setup = scenario.setup(plant.dof())?;
    check_joint_ranges(scenario, model)?;
    Ok((plant, Box::new(controller), setup))
}

/// The desired trajectory must stay inside every limited joint's range (MJCF `range`), sampled
/// at the control period.
fn check_joint_ranges(scenario: &ValidScenario, model: &Model) -> Result<(), RunError> {
    let ranges = model.joint_ranges();
    if ranges.iter().all(Option::is_none) {
        return Ok(());
    }
    let trajectory = scenario.trajectory(ranges.len())?;
    for i in 0..=scenario.steps() {
        let t = i as f64 * scenario.dt;
        let q = trajectory.at(t).q;
        for (j, range) in ranges.iter().enumerate() {
            if let Some([lo, hi]) = *range {
                if !(lo..=hi).contains(&q[j]) {
                    return Err(RunError::Scenario(crate::scenario::InvalidValue {
                        key: "trajectory".into(),
                        value: format!("q_d{} = {:.6} rad at t = {t} s", j + 1, q[j]),
                        expected: format!(
                            "a motion inside joint {}'s range [{lo}, {hi}] of the plant model",
                            j + 1
                        ),
                    }));
                }
            }
        }
    }
    Ok(())
}

/// Runs `scenario` on `model` (which must pass [`crate::plant::check_arm_model`]) without the d̂
/// check.
///
/// # Errors
/// As [`pieces`].
pub fn run_outcome(
    scenario: &ValidScenario,
    model: &Arc<Model>,
    on_iteration: &mut dyn FnMut(&IterationStats, &Trace),
) -> Result<RunOutcome, RunError> {
    let (mut plant, mut controller, setup) = pieces(scenario, model)?;
    Ok(experiment::run(
        &mut plant,
        controller.as_mut(),
        &setup,
        on_iteration,
    )?)
}

/// Runs `scenario` on `model` (which must pass [`crate::plant::check_arm_model`]), checking d̂ at
/// the iterations `check` names; `on_iteration` sees each iteration's figures and trace as it
/// completes.
///
/// # Errors
/// As [`pieces`].
pub fn run(
    scenario: &ValidScenario,
    model: &Arc<Model>,
    check: DhatCheck,
    on_iteration: &mut dyn FnMut(&IterationStats, &Trace),
) -> Result<Study, RunError> {
    let (mut plant, mut controller, setup) = pieces(scenario, model)?;
    let plant_model = plant_model(scenario, model);
    let mut warnings = limit_warnings(&plant_model, controller.torque_limits());
    let mut checker = MissingTorque::new(plant_model, scenario.nominal_model(model)?);
    let mut scratch = JointSeries::with_capacity(plant.dof(), scenario.steps() + 1);
    let mut dhat_error = Vec::with_capacity(scenario.iterations.min(100_000));
    let outcome = experiment::run(
        &mut plant,
        controller.as_mut(),
        &setup,
        &mut |stats, trace| {
            let checked = !stats.diverged && check.checks(stats.k, scenario.iterations);
            dhat_error
                .push(checked.then(|| checker.relative_error(trace, scenario.dt, &mut scratch)));
            on_iteration(stats, trace);
        },
    )?;
    let limits = controller.torque_limits();
    if let (Some(limits), Some(first)) = (limits, outcome.iterations.first()) {
        warnings.extend(demand_warnings(first, limits));
    }
    if let Some(message) = controller.learning_trouble() {
        warnings.push(RunWarning::Learning { message });
    }
    Ok(Study {
        outcome,
        dhat_error,
        mujoco_warnings: plant.warnings(),
        torque_limits: limits.map(TorqueLimits::ranges),
        warnings,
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

    /// The cost bound the README states: from 10 iterations on, at most a tenth are checked.
    #[test]
    fn sparse_checks_at_most_a_tenth_of_a_run_of_ten_or_more() {
        for n in (10..2000).chain([10_000, 123_456, 1_000_000]) {
            let count = (1..=n).filter(|&k| DhatCheck::Sparse.checks(k, n)).count();
            assert!(10 * count <= n, "{count} of {n} checked");
        }
    }
}
