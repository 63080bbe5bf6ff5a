//! The iteration loop: reset, step, record, learn. It takes the pieces (a [`Plant`], a
//! [`Controller`], a [`RunSetup`]) and nothing else; [`crate::scenario`] plans them from a file.

mod outcome;
mod trace;

pub use outcome::{Divergence, LearningLog, RunOutcome, Status, DIVERGING_FACTOR};
pub use trace::{IterationStats, JointCounts, JointSeries, JointValues, Trace};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use crate::control::Controller;
use crate::disturbance::Disturbance;
use crate::plant::{Plant, PlantLost, StepError};

/// Gaussian noise on the measured q and q̇, from a seeded generator (reproducible).
#[derive(Debug, Clone)]
pub struct Noise {
    rng: ChaCha8Rng,
    q: Normal<f64>,
    qd: Normal<f64>,
}

impl Noise {
    /// Noise of standard deviation `q_std` (rad) and `qd_std` (rad/s) from `seed`; `None` if a
    /// deviation is negative or non-finite.
    pub fn new(q_std: f64, qd_std: f64, seed: u64) -> Option<Noise> {
        Some(Noise {
            rng: ChaCha8Rng::seed_from_u64(seed),
            q: Normal::new(0.0, q_std).ok()?,
            qd: Normal::new(0.0, qd_std).ok()?,
        })
    }

    /// Writes the measured q, q̇ (true values plus noise; every q first, then every q̇).
    fn measure(&mut self, q: &[f64], qd: &[f64], qm: &mut [f64], qdm: &mut [f64]) {
        let r = &mut self.rng;
        for (m, x) in qm.iter_mut().zip(q) {
            *m = x + self.q.sample(r);
        }
        for (m, x) in qdm.iter_mut().zip(qd) {
            *m = x + self.qd.sample(r);
        }
    }
}

/// Why the pieces handed to [`run`] do not fit together.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SetupError {
    /// The plant's step is not the controller's control period, so the controller's time base
    /// would drift from the plant's.
    #[error("the plant steps {plant_} s but the controller samples every {controller_} s", plant_ = crate::format::number(*.plant), controller_ = crate::format::number(*.controller))]
    StepMismatch {
        /// The plant's step, s.
        plant: f64,
        /// The controller's period, s.
        controller: f64,
    },
    /// A piece has another number of joints than the plant.
    #[error("the plant has {plant} joints but {piece} has {found}")]
    JointMismatch {
        /// The plant's n.
        plant: usize,
        /// Which piece.
        piece: &'static str,
        /// Its n.
        found: usize,
    },
}

/// Why [`run`] returned no outcome: the pieces do not fit, or the plant was lost mid-run (a
/// plant in another process stopped answering). A divergence is an outcome, not an error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LoopError {
    /// The pieces do not fit together; nothing has run.
    #[error(transparent)]
    Setup(#[from] SetupError),
    /// The plant stopped answering; what ran is not a result.
    #[error("{0}")]
    Lost(#[from] PlantLost),
    /// The learning law stopped the run after iteration `k` ([`crate::control::StopRun`]); what
    /// ran is not a result.
    #[error("the learning law stopped the run after iteration {k}: {reason}")]
    Stopped {
        /// The iteration whose record the law could not learn from.
        k: usize,
        /// What the law said.
        reason: String,
    },
}

/// What the loop needs besides the plant and the controller.
#[derive(Debug, Clone)]
pub struct RunSetup {
    /// Number of iterations k = 1..=iterations.
    pub iterations: usize,
    /// Steps N per iteration (samples i = 0..=N); the plant's step is the control period.
    pub steps: usize,
    /// q(0) of every iteration, rad.
    pub q0: Vec<f64>,
    /// q̇(0) of every iteration, rad/s.
    pub qd0: Vec<f64>,
    /// d(t), N·m.
    pub disturbance: Disturbance,
    /// Measurement noise (its generator runs on across iterations), if any.
    pub noise: Option<Noise>,
}

/// Checks that the plant, the controller and the setup fit together: one step per control
/// sample, and the same n everywhere.
///
/// # Errors
/// The first mismatch.
pub fn check(
    plant: &dyn Plant,
    controller: &dyn Controller,
    setup: &RunSetup,
) -> Result<(), SetupError> {
    let (dt, period) = (plant.dt(), controller.dt());
    // The same f64 on both sides in every built-in path; the tolerance only forgives a period
    // written differently (1e-3 vs 0.001 s are the same number anyway).
    if (dt - period).abs() > 1e-12 * period.abs().max(1e-300) {
        return Err(SetupError::StepMismatch {
            plant: dt,
            controller: period,
        });
    }
    let n = plant.dof();
    let pieces = [
        ("the controller", controller.dof()),
        ("q(0)", setup.q0.len()),
        ("q̇(0)", setup.qd0.len()),
        ("the disturbance", setup.disturbance.joints.len()),
    ];
    for (piece, found) in pieces {
        if found != n {
            return Err(SetupError::JointMismatch {
                plant: n,
                piece,
                found,
            });
        }
    }
    Ok(())
}

/// Runs `setup.iterations` iterations of `controller` against `plant`. After each iteration
/// `on_iteration` sees its figures and its full trace (which is reused for the next iteration, so
/// memory stays at one trace plus the learned signal whatever the number of iterations). Nothing
/// allocates per step; per iteration, only the stored figures of more than 8 joints do.
///
/// # Errors
/// The pieces do not fit together (see [`check`]); nothing has run then. The plant was lost
/// ([`StepError::Lost`]): the run stops there, and `on_iteration` does not see that iteration.
pub fn run(
    plant: &mut dyn Plant,
    controller: &mut dyn Controller,
    setup: &RunSetup,
    on_iteration: &mut dyn FnMut(&IterationStats, &Trace),
) -> Result<RunOutcome, LoopError> {
    check(plant, controller, setup)?;
    let n = setup.steps;
    let joints = plant.dof();
    let dt = plant.dt();
    // d(t_i) is the same every iteration: computed once per run, one sample per column.
    let mut d_all = nalgebra::DMatrix::zeros(joints, n + 1);
    for (i, mut col) in d_all.column_iter_mut().enumerate() {
        setup.disturbance.at_into(i as f64 * dt, col.as_mut_slice());
    }
    let mut trace = Trace::with_capacity(joints, n + 1);
    let mut iterations = Vec::with_capacity(setup.iterations.min(100_000));
    let mut learning = LearningLog::default();
    let mut measured = Measured {
        noise: setup.noise.clone(),
        q: vec![0.0; joints],
        qd: vec![0.0; joints],
    };
    for k in 1..=setup.iterations {
        trace.clear();
        let divergence = iterate(
            k,
            plant,
            controller,
            setup,
            &d_all,
            &mut measured,
            &mut trace,
        )?;
        let stats = trace.stats(k, divergence.is_some());
        on_iteration(&stats, &trace);
        iterations.push(stats);
        if divergence.is_some() {
            return Ok(RunOutcome {
                iterations,
                divergence,
                learning,
            });
        }
        let update = controller.end_iteration();
        if let Some(stop) = update.as_ref().err().and_then(|e| e.stop()) {
            return Err(LoopError::Stopped {
                k,
                reason: stop.0.clone(),
            });
        }
        learning.record(k, update);
    }
    Ok(RunOutcome {
        iterations,
        divergence: None,
        learning,
    })
}

/// What the controller reads: the true state, or the state plus the noise.
struct Measured {
    noise: Option<Noise>,
    q: Vec<f64>,
    qd: Vec<f64>,
}

/// Iteration `k` from its reset to its end, or to the sample where it diverged (returned), into
/// `trace`. `d_all` holds d(t_i), one column per sample.
///
/// # Errors
/// The plant was lost.
fn iterate(
    k: usize,
    plant: &mut dyn Plant,
    controller: &mut dyn Controller,
    setup: &RunSetup,
    d_all: &nalgebra::DMatrix<f64>,
    measured: &mut Measured,
    trace: &mut Trace,
) -> Result<Option<Divergence>, PlantLost> {
    let (n, dt) = (setup.steps, plant.dt());
    match plant.reset(&setup.q0, &setup.qd0) {
        Ok(()) => {}
        Err(StepError::Lost(lost)) => return Err(lost),
        Err(e) => {
            return Ok(Some(Divergence {
                k,
                t: 0.0,
                reason: format!("the plant could not be reset: {e}"),
            }))
        }
    }
    for i in 0..=n {
        let t = i as f64 * dt;
        let (q, qd) = plant.state();
        let cmd = match &mut measured.noise {
            Some(noise) => {
                noise.measure(q, qd, &mut measured.q, &mut measured.qd);
                controller.command(i, &measured.q, &measured.qd)
            }
            None => controller.command(i, q, qd),
        };
        let d = d_all.column(i);
        let d = d.as_slice();
        trace.push(t, q, qd, cmd, d);
        let output = cmd.reference.as_ref().unwrap_or(&cmd.tau);
        if !output.iter().all(|x| x.is_finite()) {
            let what = if cmd.reference.is_some() {
                "reference"
            } else {
                "torque"
            };
            return Ok(Some(Divergence {
                k,
                t,
                reason: format!("the controller's {what} became non-finite"),
            }));
        }
        if i < n {
            let stepped = match &cmd.reference {
                Some(q_ref) => plant.step_reference(q_ref.as_slice(), d),
                None => plant.step(cmd.tau.as_slice(), d),
            };
            match stepped {
                Ok(()) => {}
                Err(StepError::Lost(lost)) => return Err(lost),
                Err(e) => {
                    return Ok(Some(Divergence {
                        k,
                        t: t + dt,
                        reason: e.to_string(),
                    }))
                }
            }
        }
    }
    Ok(None)
}
