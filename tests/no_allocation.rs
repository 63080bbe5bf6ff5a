//! The simulation loop allocates nothing per step: a run's allocation count does not depend on
//! how many steps it takes. Counted with a global allocator that tallies every allocation.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use mj_ilc::dynamics::{NominalModel, RigidBodyModel, TwoLinkArm};
use mj_ilc::experiment;
use mj_ilc::plant::{
    load_arm, load_arm_xml, AnalyticArm, AnalyticPlant, ArmInfo, MujocoPlant, Plant, PlantFactory,
};
use mj_ilc::scenario::{DisturbanceSpec, FourierSpec, Scenario, TrajectorySpec};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator unchanged; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// A seven-joint spatial chain (axes alternating z, y, z, y, ..., link offsets, off-diagonal
/// inertia), driven by seven motors.
fn seven_joint_xml() -> String {
    let mut bodies = String::new();
    let mut close = String::new();
    for j in 0..7 {
        let axis = if j % 2 == 0 { "0 0 1" } else { "0 1 0" };
        bodies.push_str(&format!(
            r#"<body name="l{j}" pos="0.02 0 0.15"><joint name="q{j}" type="hinge" axis="{axis}"/>
            <inertial pos="0.01 0.005 0.07" mass="{m}" fullinertia="0.02 0.018 0.01 0.001 0.0005 0.0002"/>"#,
            m = 2.0 - 0.2 * j as f64
        ));
        close.push_str("</body>");
    }
    let motors: String = (0..7)
        .map(|j| format!(r#"<motor joint="q{j}" gear="1"/>"#))
        .collect();
    format!(
        r#"<mujoco><option timestep="0.001" integrator="RK4"><flag contact="disable"/></option>
        <worldbody>{bodies}{close}</worldbody><actuator>{motors}</actuator></mujoco>"#
    )
}

fn allocations_for(
    arm: &ArmInfo,
    plant: &mut dyn Plant,
    duration: f64,
    iterations: usize,
) -> usize {
    let s = Scenario {
        trajectory: TrajectorySpec {
            duration,
            ..TrajectorySpec::default()
        },
        iterations,
        ..Scenario::default()
    };
    allocations_of(&s, arm, plant, Box::new(s.nominal.params()))
}

fn allocations_of(
    s: &Scenario,
    arm: &ArmInfo,
    plant: &mut dyn Plant,
    nominal: Box<dyn NominalModel>,
) -> usize {
    let s = s.clone().validate().unwrap();
    // The pieces are built before counting: what is counted is the loop.
    let mut plan = s.plan_with_model(arm, nominal).unwrap();
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    let out = experiment::run(plant, &mut plan.controller, &plan.setup, &mut |_, _| {}).unwrap();
    let after = ALLOCATIONS.load(Ordering::Relaxed);
    assert!(out.divergence.is_none());
    after - before
}

/// 1 s and 4 s runs (1000 vs 4000 steps per iteration), and 2 vs 5 iterations, allocate exactly the
/// same number of times: the buffers are sized once per run, nothing per step or per iteration.
/// (Tests in this binary run on separate threads, so only one test lives here.)
#[test]
fn loop_does_not_allocate_per_step_or_per_iteration() {
    let arm = load_arm(None, 0.001).unwrap();
    let mut mj = MujocoPlant::new(arm.model().clone()).unwrap();
    let short = allocations_for(arm.info(), &mut mj, 1.0, 2);
    let long = allocations_for(arm.info(), &mut mj, 4.0, 5);
    assert_eq!(
        short, long,
        "allocations: {short} for 2×1000 steps, {long} for 5×4000 steps"
    );
    let analytic = AnalyticArm::two_link(TwoLinkArm::PAPER, 0.001);
    let mut an = AnalyticPlant::new(Box::new(TwoLinkArm::PAPER), 0.001);
    assert_eq!(
        allocations_for(analytic.info(), &mut an, 1.0, 2),
        allocations_for(analytic.info(), &mut an, 4.0, 5)
    );

    // Seven joints, MuJoCo plant and rigid-body nominal model: the loop itself allocates once
    // per run whatever its length (its trace and workspace), and the per-joint figures of up
    // to 8 joints are held inline.
    let arm7 = load_arm_xml("seven.xml", &seven_joint_xml(), "seven", 0.001).unwrap();
    let mut seven = MujocoPlant::new(arm7.model().clone()).unwrap();
    let run = |duration: f64, iterations: usize, plant: &mut dyn Plant| {
        let s = Scenario {
            trajectory: TrajectorySpec {
                duration,
                start: Some(vec![0.1; 7]),
                travel: Some(vec![0.2; 7]),
                fourier: None,
            },
            iterations,
            disturbance: DisturbanceSpec {
                scale: 0.01,
                sines: None,
            },
            ..Scenario::default()
        };
        let chain = arm7.info().chain.clone().unwrap();
        let nominal: Box<dyn NominalModel> = Box::new(RigidBodyModel::new(&chain).unwrap());
        assert_eq!(nominal.dof(), 7);
        allocations_of(&s, arm7.info(), plant, nominal)
    };
    let short = run(1.0, 2, &mut seven);
    let long = run(4.0, 5, &mut seven);
    assert_eq!(short, long, "7 joints: {short} vs {long} allocations");
    let chain = arm7.info().chain.clone().unwrap();
    let mut an7 = AnalyticPlant::new(Box::new(RigidBodyModel::new(&chain).unwrap()), 0.001);
    assert_eq!(run(1.0, 2, &mut an7), run(4.0, 5, &mut an7));

    // A Fourier-series q_d (three harmonics) is evaluated without allocating, as the
    // rest-to-rest one is.
    let fourier = |duration: f64, iterations: usize, plant: &mut dyn Plant| {
        let s = Scenario {
            trajectory: TrajectorySpec {
                duration,
                fourier: Some(FourierSpec {
                    base_frequency: 0.25,
                    offset: vec![-1.5, 0.5],
                    sine: vec![vec![0.4, -0.2, -0.2], vec![0.3, 0.1, -0.4]],
                    cosine: vec![vec![0.2, 0.0, 0.1], vec![-0.1, 0.2, 0.0]],
                }),
                ..TrajectorySpec::default()
            },
            iterations,
            ..Scenario::default()
        };
        allocations_of(&s, analytic.info(), plant, Box::new(s.nominal.params()))
    };
    assert_eq!(fourier(1.0, 2, &mut an), fourier(4.0, 5, &mut an));
}
