//! The scenario's plant loaded, and what the scenario leaves unsaid decided for that arm.

use mj_ilc::scenario::ValidScenario;

use crate::{in_config, validated, Failure, ScenarioArgs};

/// The scenario's plant loaded (its chain handed to the controller), and the scenario with what
/// it leaves unsaid decided for that arm (`mj_ilc::analysis::arm_defaults`); each value decided
/// for an arm of other than two joints is said on stderr.
pub fn plant_and_defaults(
    args: &ScenarioArgs,
    scenario: ValidScenario,
) -> Result<
    (
        ValidScenario,
        std::sync::Arc<dyn mj_ilc::plant::PlantFactory>,
    ),
    Failure,
> {
    let arm = scenario.load_plant().map_err(Failure::input)?;
    let scenario = with_defaults(args, scenario, arm.info(), false)?;
    Ok((scenario, arm))
}

/// `scenario` with what it leaves unsaid decided for `arm`; `explicit`: the paper's values too.
pub fn with_defaults(
    args: &ScenarioArgs,
    scenario: ValidScenario,
    arm: &mj_ilc::plant::ArmInfo,
    explicit: bool,
) -> Result<ValidScenario, Failure> {
    let (filled, decided) = mj_ilc::analysis::arm_defaults::fill(&scenario, arm, explicit)
        .map_err(|e| in_config(args, e))?;
    if arm.dof() != 2 && !explicit {
        let json = serde_json::to_value(&filled).unwrap_or_default();
        for (key, from) in &decided.keys {
            let value = json
                .pointer(&format!("/{}", key.replace('.', "/")))
                .map_or_else(String::new, |v| v.to_string());
            errln!("default {key} = {value}: {from}");
        }
    }
    validated(args, filled)
}

/// Refuses a scenario whose controller sends a position reference to `mj_ilc command`, a study
/// of law (16)'s torque loop (its theory, its lifted system, its torque laws or torque plants).
pub fn torque_loop_only(scenario: &ValidScenario, command: &str) -> Result<(), Failure> {
    if scenario.learning.output == mj_ilc::scenario::LearningOutput::Torque {
        return Ok(());
    }
    Err(Failure::input(format!(
        "mj_ilc {command} studies the torque loop of law (16); learning.output \"reference\" \
         runs in the main job, a sweep, `trial` and `learn`"
    )))
}
