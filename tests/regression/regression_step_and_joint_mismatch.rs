//! Regression: the loop ran a plant whose step differed from the controller's control period in
//! a release build (it was only a `debug_assert`), so the controller's time base drifted from the
//! plant's without a word; and a controller of another n than the plant was a panic. Both are
//! now typed errors from `experiment::run`, before anything runs.

use mj_ilc::dynamics::TwoLinkArm;
use mj_ilc::experiment::{self, LoopError, SetupError};
use mj_ilc::plant::{AnalyticArm, AnalyticPlant, PlantFactory};
use mj_ilc::scenario::ValidScenario;

#[test]
fn plant_step_other_than_the_control_period_is_refused() {
    let scenario = ValidScenario::default();
    let mut plant = AnalyticPlant::new(Box::new(TwoLinkArm::PAPER), 2.0 * scenario.dt);
    let arm = AnalyticArm::two_link(TwoLinkArm::PAPER, scenario.dt);
    let mut plan = scenario.plan(arm.info()).unwrap();
    let mut ran = false;
    let e = experiment::run(
        &mut plant,
        &mut plan.controller,
        &plan.setup,
        &mut |_, _| ran = true,
    )
    .unwrap_err();
    assert_eq!(
        e,
        LoopError::Setup(SetupError::StepMismatch {
            plant: 0.002,
            controller: 0.001
        })
    );
    assert!(!ran, "nothing may run");
}

#[test]
fn controller_of_other_joints_is_refused() {
    let scenario = ValidScenario::default();
    let mut plant = AnalyticPlant::new(Box::new(TwoLinkArm::PAPER), scenario.dt);
    let three = scenario
        .with(|s| {
            s.trajectory.start = Some(vec![0.0; 3]);
            s.trajectory.travel = Some(vec![1.0; 3]);
        })
        .unwrap();
    let planar3 = mj_ilc::plant::load_arm(
        Some(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models/arms/planar3.xml")),
        scenario.dt,
    )
    .unwrap();
    let mut three_joints = three.plan(planar3.info()).unwrap();
    let two = scenario
        .plan(AnalyticArm::two_link(TwoLinkArm::PAPER, scenario.dt).info())
        .unwrap();
    let e = experiment::run(
        &mut plant,
        &mut three_joints.controller,
        &two.setup,
        &mut |_, _| {},
    )
    .unwrap_err();
    assert_eq!(
        e,
        LoopError::Setup(SetupError::JointMismatch {
            plant: 2,
            piece: "the controller",
            found: 3
        })
    );
}
