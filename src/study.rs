//! A run on the MuJoCo plant together with its physical checks, as the command line and the tests
//! use it: the loop of [`crate::experiment`] plus, per iteration, how far the learned d̂ is from the
//! torque the controller's model is missing ([`crate::analysis::MissingTorque`]).

use serde::Serialize;

use crate::analysis::MissingTorque;
use crate::experiment::{self, IterationStats, RunOutcome, Trace};
use crate::mujoco::Model;
use crate::plant::{MujocoPlant, Plant};
use crate::scenario::Scenario;

/// The outcome of [`run`].
#[derive(Debug, Clone, Serialize)]
pub struct Study {
    /// Per-iteration figures and divergence.
    #[serde(flatten)]
    pub outcome: RunOutcome,
    /// Per iteration, ‖d̂_k − d*_k‖ / ‖d*_k‖ (see [`MissingTorque`]).
    pub dhat_error: Vec<f64>,
    /// MuJoCo warnings of the last iteration that did not stop the run, as (name, count).
    pub mujoco_warnings: Vec<(&'static str, u32)>,
}

/// Runs `scenario` on `model` (which must pass [`crate::plant::check_arm_model`]); `on_iteration`
/// sees each iteration's figures and trace as it completes.
pub fn run(
    scenario: &Scenario,
    model: &Model,
    on_iteration: &mut dyn FnMut(&IterationStats, &Trace),
) -> Result<Study, String> {
    let mut plant = MujocoPlant::new(model)?;
    let mut checker = MissingTorque::new(model, scenario.nominal.params());
    let mut scratch = Vec::with_capacity(scenario.steps() + 1);
    let mut dhat_error = Vec::new();
    let outcome = experiment::run(&mut plant, scenario, &mut |stats, trace| {
        if !stats.diverged {
            dhat_error.push(checker.relative_error(trace, scenario.dt, &mut scratch));
        }
        on_iteration(stats, trace);
    });
    Ok(Study {
        outcome,
        dhat_error,
        mujoco_warnings: plant.warnings(),
    })
}
