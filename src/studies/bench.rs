//! How fast the loop runs: a bare `mj_step` loop on the plant model beside the co-simulation on
//! it, the run as the main job makes it (with its default d̂ check), the loop on the analytic
//! plant, and the loop with the d̂ check at every iteration; the median and the fastest of
//! repeated runs. Measured and reported, never asserted in tests.

use std::sync::Arc;
use std::time::Instant;

use serde::Serialize;

use crate::experiment::{self, RunError, RunOutcome, Trace};
use crate::mujoco::{Data, Model};
use crate::plant::{AnalyticPlant, MujocoPlant, Plant};
use crate::scenario::ValidScenario;
use crate::study::{self, DhatCheck};

/// Wall times of repeated whole runs of one measurement, s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Timing {
    /// The median.
    pub median: f64,
    /// The fastest. Other processes only ever add time, so on a shared machine this is the
    /// closest to the code's own cost and the most repeatable figure (the ratios use it).
    pub fastest: f64,
}

impl Timing {
    /// The median and the fastest of `times` (not empty).
    fn of(mut times: Vec<f64>) -> Timing {
        times.sort_by(f64::total_cmp);
        Timing {
            median: times[times.len() / 2],
            fastest: times[0],
        }
    }
}

/// Wall times of whole runs of the scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoopBench {
    /// Iterations per run.
    pub iterations: usize,
    /// Steps per iteration.
    pub steps: usize,
    /// The control period, s.
    pub dt: f64,
    /// Joints of the plant.
    pub joints: usize,
    /// Runs of each measurement.
    pub repeat: usize,
    /// `mj_step` alone on the plant model for as many steps (inputs set once, nothing read).
    pub bare_mj_step: Timing,
    /// The co-simulation on the MuJoCo plant.
    pub mujoco: Timing,
    /// The run as the main job makes it: [`study::run`] with the default [`DhatCheck`], keeping
    /// the latest trace (writing the files not included).
    pub default_run: Timing,
    /// The loop on the analytic RK4 plant with the nominal model's physics.
    pub analytic: Timing,
    /// The MuJoCo loop with the d̂ check at every iteration (`mj_inverse` per sample).
    pub checked: Timing,
}

impl LoopBench {
    /// Steps of a run.
    pub fn total_steps(&self) -> f64 {
        (self.steps * self.iterations) as f64
    }

    /// `t`'s time per step over the bare loop's: of the fastest runs, and of the medians.
    pub fn over_bare(&self, t: Timing) -> Timing {
        Timing {
            median: t.median / self.bare_mj_step.median,
            fastest: t.fastest / self.bare_mj_step.fastest,
        }
    }

    /// The co-simulation's time per step over the bare loop's, of the fastest runs.
    pub fn ratio(&self) -> f64 {
        self.over_bare(self.mujoco).fastest
    }
}

/// Why the benchmark could not run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BenchError {
    /// No repetition, or more than [`MAX_REPEAT`], asked for.
    #[error("repeat {repeat}: expected a whole number from 1 to {MAX_REPEAT}")]
    BadRepeat {
        /// The count asked for.
        repeat: usize,
    },
    /// A run could not start.
    #[error(transparent)]
    Run(#[from] RunError),
    /// The scenario diverges, so its runs do not measure the loop.
    #[error("the benchmark scenario diverged in iteration {k}")]
    Diverged {
        /// The iteration.
        k: usize,
    },
}

/// Most repetitions of each measurement: far more than a median needs, it only guards against
/// typos (each repetition is a whole run).
pub const MAX_REPEAT: usize = 10_000;

/// Measures `scenario` on `model`, `repeat` runs of each; the bare loop and the runs on the
/// MuJoCo plant alternate, so a change of the machine's load during the measurement falls on all
/// of them alike.
///
/// # Errors
/// `repeat` 0; the scenario does not fit the plant or diverges.
///
/// ```
/// use mj_ilc::{plant, scenario::Scenario, studies::bench};
///
/// let s = Scenario { iterations: 1, ..Default::default() }.validate()?;
/// let model = plant::load_arm_model(None, s.dt)?;
/// let speeds = bench::loop_speeds(&s, &model, 1)?;
/// assert!(speeds.ratio() > 0.0); // co-simulation time over the bare mj_step loop's
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn loop_speeds(
    scenario: &ValidScenario,
    model: &Arc<Model>,
    repeat: usize,
) -> Result<LoopBench, BenchError> {
    if repeat == 0 || repeat > MAX_REPEAT {
        return Err(BenchError::BadRepeat { repeat });
    }
    let mut times: [Vec<f64>; 4] = Default::default();
    let [bare, mujoco, default_run, checked] = &mut times;
    for _ in 0..repeat {
        bare.push(timed(|| {
            bare_mj_step_loop(model, scenario);
            Ok(())
        })?);
        mujoco.push(timed(|| {
            let mut plant = MujocoPlant::new(Arc::clone(model)).map_err(RunError::from)?;
            loop_on(&mut plant, scenario, model)
        })?);
        default_run.push(timed(|| {
            // What the main job does besides: it keeps the latest trace for its files.
            let mut last = Trace::default();
            let study = study::run(scenario, model, DhatCheck::default(), &mut |_, trace| {
                last.copy_from(trace);
            })?;
            std::hint::black_box(&last);
            completed(study.outcome)
        })?);
        checked.push(timed(|| {
            completed(study::run(scenario, model, DhatCheck::Every, &mut |_, _| {})?.outcome)
        })?);
    }
    let [bare, mujoco, default_run, checked] = times.map(Timing::of);
    let analytic = timings(repeat, || {
        let physics = scenario.nominal_model(model).map_err(RunError::from)?;
        loop_on(
            &mut AnalyticPlant::new(physics, scenario.dt),
            scenario,
            model,
        )
    })?;
    Ok(LoopBench {
        iterations: scenario.iterations,
        steps: scenario.steps(),
        dt: scenario.dt,
        joints: model.nv(),
        repeat,
        bare_mj_step: bare,
        mujoco,
        default_run,
        analytic,
        checked,
    })
}

fn timed(f: impl FnOnce() -> Result<(), BenchError>) -> Result<f64, BenchError> {
    let start = Instant::now();
    f()?;
    Ok(start.elapsed().as_secs_f64())
}

fn timings(
    repeat: usize,
    mut f: impl FnMut() -> Result<(), BenchError>,
) -> Result<Timing, BenchError> {
    let times: Result<Vec<f64>, BenchError> = (0..repeat).map(|_| timed(&mut f)).collect();
    Ok(Timing::of(times?))
}

fn loop_on(
    plant: &mut dyn Plant,
    scenario: &ValidScenario,
    model: &Model,
) -> Result<(), BenchError> {
    let nominal = scenario.nominal_model(model).map_err(RunError::from)?;
    let mut controller = scenario.controller(nominal).map_err(RunError::from)?;
    let setup = scenario.setup(plant.dof()).map_err(RunError::from)?;
    let outcome =
        experiment::run(plant, &mut controller, &setup, &mut |_, _| {}).map_err(RunError::from)?;
    completed(outcome)
}

/// A diverged run measures nothing.
fn completed(outcome: RunOutcome) -> Result<(), BenchError> {
    match outcome.divergence {
        Some(d) => Err(BenchError::Diverged { k: d.k }),
        None => Ok(()),
    }
}

/// `mj_step` on the plant model for as many steps as the co-simulation takes, with the inputs the
/// loop writes (ctrl and qfrc_applied) set once and nothing read back: what MuJoCo alone costs.
fn bare_mj_step_loop(model: &Arc<Model>, scenario: &ValidScenario) {
    let mut data = Data::new(Arc::clone(model));
    for _ in 0..scenario.iterations {
        data.reset();
        data.ctrl_mut().fill(0.0);
        data.qfrc_applied_mut().fill(0.0);
        for _ in 0..scenario.steps() {
            data.step();
        }
    }
    std::hint::black_box(data.qpos());
}
