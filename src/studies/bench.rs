//! How fast the loop runs: a bare `mj_step` loop on the plant model beside the co-simulation on
//! it, the run as the main job makes it (with its default d̂ check), the loop on the analytic
//! plant, and the loop with the d̂ check at every iteration; the median and the fastest of
//! repeated runs. Measured and reported, never asserted in tests.

use std::time::Instant;

use serde::Serialize;

use super::checked_run::{self, DhatCheck, RunError};
use crate::experiment::{self, RunOutcome, Trace};
use crate::plant::{AnalyticPlant, PlantError, PlantFactory};
use crate::scenario::ValidScenario;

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
    /// The simulator stepping alone on the plant model for as many steps (`mj_step` for MuJoCo;
    /// inputs set once, nothing read).
    pub bare_mj_step: Timing,
    /// The co-simulation on the plant.
    pub mujoco: Timing,
    /// The run as the main job makes it: [`checked_run::run`] with the default [`DhatCheck`],
    /// keeping the latest trace (writing the files not included).
    pub default_run: Timing,
    /// The loop on the analytic RK4 plant with the nominal model's physics.
    pub analytic: Timing,
    /// The loop with the d̂ check at every iteration (`mj_inverse` per sample).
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
    /// The plant has no bare stepping loop to measure the co-simulation against.
    #[error(transparent)]
    Plant(#[from] PlantError),
    /// The socket of [`socket_speeds`] could not be made.
    #[error("the benchmark's socket: {0}")]
    Socket(#[from] std::io::Error),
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

/// Measures `scenario` on plants of `arm`, `repeat` runs of each; the bare loop and the runs on
/// the plant alternate, so a change of the machine's load during the measurement falls on all of
/// them alike.
///
/// # Errors
/// `repeat` 0; the scenario does not fit the plant or diverges; the plant has no bare loop.
///
/// ```
/// use mj_ilc::{plant, scenario::Scenario, studies::bench};
///
/// let s = Scenario { iterations: 1, ..Default::default() }.validate()?;
/// let arm = plant::load_arm(None, s.dt)?;
/// let speeds = bench::loop_speeds(&s, &arm, 1)?;
/// assert!(speeds.ratio() > 0.0); // co-simulation time over the bare mj_step loop's
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn loop_speeds(
    scenario: &ValidScenario,
    arm: &dyn PlantFactory,
    repeat: usize,
) -> Result<LoopBench, BenchError> {
    if repeat == 0 || repeat > MAX_REPEAT {
        return Err(BenchError::BadRepeat { repeat });
    }
    let mut bare_loop = arm.bare_loop()?;
    let mut times: [Vec<f64>; 4] = Default::default();
    let [bare, coupled, default_run, checked] = &mut times;
    for _ in 0..repeat {
        bare.push(timed(|| {
            bare_loop.run(scenario.iterations, scenario.steps());
            Ok(())
        })?);
        coupled.push(timed(|| {
            completed(checked_run::run_outcome(scenario, arm, &mut |_, _| {})?)
        })?);
        default_run.push(timed(|| {
            // What the main job does besides: it keeps the latest trace for its files.
            let mut last = Trace::default();
            let run =
                checked_run::run_scenario(scenario, arm, DhatCheck::default(), &mut |_, trace| {
                    last.copy_from(trace);
                })?;
            std::hint::black_box(&last);
            completed(run.outcome)
        })?);
        checked.push(timed(|| {
            let run = checked_run::run_scenario(scenario, arm, DhatCheck::Every, &mut |_, _| {})?;
            completed(run.outcome)
        })?);
    }
    let [bare, coupled, default_run, checked] = times.map(Timing::of);
    let analytic = timings(repeat, || {
        let mut plan = scenario.plan(arm.info()).map_err(RunError::from)?;
        let physics = plan.nominal.try_clone_box().ok_or_else(|| {
            RunError::Plant(PlantError::Unsupported {
                arm: "the nominal model".into(),
                capability: "copies of itself",
            })
        })?;
        let mut plant = AnalyticPlant::new(physics, scenario.dt);
        let outcome = experiment::run(
            &mut plant,
            &mut plan.controller,
            &plan.setup,
            &mut |_, _| {},
        )
        .map_err(RunError::from)?;
        completed(outcome)
    })?;
    Ok(LoopBench {
        iterations: scenario.iterations,
        steps: scenario.steps(),
        dt: scenario.dt,
        joints: arm.info().dof(),
        repeat,
        bare_mj_step: bare,
        mujoco: coupled,
        default_run,
        analytic,
        checked,
    })
}

/// Wall times of whole runs of a scenario on a plant in-process and on the same plant over a
/// UNIX socket.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SocketBench {
    /// Iterations per run.
    pub iterations: usize,
    /// Steps per iteration.
    pub steps: usize,
    /// Joints of the plant.
    pub joints: usize,
    /// Runs of each measurement.
    pub repeat: usize,
    /// The co-simulation on the plant in this process.
    pub in_process: Timing,
    /// The same co-simulation with the plant served over a UNIX socket by
    /// [`crate::plant::socket::serve`] on another thread of this process (one connection per run).
    pub socket: Timing,
}

impl SocketBench {
    /// What the socket adds per step, s: of the fastest runs, and of the medians.
    pub fn added_per_step(&self) -> Timing {
        let steps = (self.steps * self.iterations) as f64;
        Timing {
            median: (self.socket.median - self.in_process.median) / steps,
            fastest: (self.socket.fastest - self.in_process.fastest) / steps,
        }
    }
}

/// Measures `scenario` on plants of `arm` in this process and over a socket, `repeat` runs of
/// each, alternating: over `remote` if given (a plant another process serves, which should be
/// `arm`'s), else over a temporary UNIX socket served by [`crate::plant::socket::serve`] on
/// another thread (one connection per run). With the reference server the two runs are the same
/// to the bit; only the time differs.
///
/// # Errors
/// `repeat` 0; the socket cannot be made; the scenario does not fit the plant or diverges; the
/// remote plant is lost.
pub fn socket_speeds(
    scenario: &ValidScenario,
    arm: &std::sync::Arc<dyn PlantFactory>,
    remote: Option<&dyn PlantFactory>,
    repeat: usize,
) -> Result<SocketBench, BenchError> {
    use crate::plant::socket::{self, Listener, SocketAddress, SocketArm};
    if repeat == 0 || repeat > MAX_REPEAT {
        return Err(BenchError::BadRepeat { repeat });
    }
    let dir = tempfile::tempdir()?;
    let mut server = None;
    let served;
    let over_socket: &dyn PlantFactory = match remote {
        Some(remote) => remote,
        None => {
            let address = SocketAddress::Unix(dir.path().join("bench.sock"));
            let listener = Listener::bind(&address)?;
            let options = scenario.plan(arm.info()).map_err(RunError::from)?.plant;
            let local = std::sync::Arc::clone(arm);
            // One connection per run: the server ends after the last.
            server = Some(std::thread::spawn(move || -> std::io::Result<()> {
                for _ in 0..repeat {
                    let stream = listener.accept()?;
                    // A failed connection fails its run, which reports it.
                    let _ = socket::serve(stream, |_| Ok(local.plant(options)?));
                }
                Ok(())
            }));
            let timeout = socket::timeout_of(socket::DEFAULT_TIMEOUT).unwrap_or_default();
            served = SocketArm::new(address, timeout, arm.info().clone());
            &served
        }
    };
    let (mut local, mut over) = (Vec::new(), Vec::new());
    for _ in 0..repeat {
        local.push(timed(|| {
            completed(checked_run::run_outcome(
                scenario,
                arm.as_ref(),
                &mut |_, _| {},
            )?)
        })?);
        over.push(timed(|| {
            completed(checked_run::run_outcome(
                scenario,
                over_socket,
                &mut |_, _| {},
            )?)
        })?);
    }
    if let Some(server) = server {
        server.join().unwrap_or(Ok(()))?;
    }
    Ok(SocketBench {
        iterations: scenario.iterations,
        steps: scenario.steps(),
        joints: arm.info().dof(),
        repeat,
        in_process: Timing::of(local),
        socket: Timing::of(over),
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

/// A diverged run measures nothing.
fn completed(outcome: RunOutcome) -> Result<(), BenchError> {
    match outcome.divergence {
        Some(d) => Err(BenchError::Diverged { k: d.k }),
        None => Ok(()),
    }
}
