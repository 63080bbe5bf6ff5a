//! The nominal closed loop of a run, linearised: the factory of its steps (law (16) with the
//! scenario's form, gains, trajectory and nominal model), its linearisation along the reference,
//! and the nonlinear loop's response to a change of the feed-forward (for checks).

use std::sync::Mutex;

use crate::control::{ClosedLoopStep, FeedbackLaw};
use crate::dynamics::{LinearisationError, LtvSystem, NominalModel, Output, StepMap};
use crate::trajectory::Trajectory;

/// Makes copies of one closed loop's step, one per worker thread that linearises it.
#[derive(Debug)]
pub struct LoopFactory {
    feedback: FeedbackLaw,
    /// The controller's model, and the model the loop's plant steps (the same one for the
    /// nominal loop); copied for each step made.
    models: Mutex<(Box<dyn NominalModel>, Box<dyn NominalModel>)>,
    trajectory: Trajectory,
    dt: f64,
}

impl LoopFactory {
    /// The loop of `feedback` with the controller's `model`, stepping `plant` (another instance
    /// of it for the nominal loop), along `trajectory` every `dt` s.
    pub fn new(
        feedback: FeedbackLaw,
        model: Box<dyn NominalModel>,
        plant: Box<dyn NominalModel>,
        trajectory: Trajectory,
        dt: f64,
    ) -> LoopFactory {
        LoopFactory {
            feedback,
            models: Mutex::new((model, plant)),
            trajectory,
            dt,
        }
    }

    /// A step of the loop, with its own copies of the models.
    ///
    /// # Errors
    /// A model cannot be copied ([`NominalModel::try_clone_box`]).
    pub fn make(&self) -> Result<ClosedLoopStep, LinearisationError> {
        let models = self
            .models
            .lock()
            .map_err(|_| LinearisationError::Model("a worker panicked while copying".into()))?;
        let copy = |m: &dyn NominalModel| {
            m.try_clone_box()
                .ok_or_else(|| LinearisationError::Model("the model cannot be copied".into()))
        };
        Ok(ClosedLoopStep::new(
            self.feedback.clone(),
            copy(models.0.as_ref())?,
            copy(models.1.as_ref())?,
            self.trajectory.clone(),
            self.dt,
        ))
    }
}

/// Linearises the steps of `make()` (one per worker thread) at samples 0..`steps` along the
/// reference: the loop is flown once from x_d(0) with the converged feed-forward
/// u_i = Ĝ(q_d(t_i)) (it follows the reference up to RK4's error with the torque held), and each
/// step's Jacobians are taken at the state it reached, in parallel. So P is the derivative of
/// exactly the loop that is simulated.
///
/// # Errors
/// The loop is not finite, or a model cannot be copied.
pub fn along_reference(
    make: &(dyn Fn() -> Result<ClosedLoopStep, LinearisationError> + Sync),
    steps: usize,
) -> Result<LtvSystem, LinearisationError> {
    let mut first = make()?;
    let n = first.dof();
    let (mut x, _) = first.reference_point(0);
    let mut points = Vec::with_capacity(steps);
    let mut next = vec![0.0; 2 * n];
    for i in 0..steps {
        let (_, u) = first.reference_point(i);
        if !first.step(i, &x, &u, &mut next) {
            return Err(LinearisationError::NonFinite { sample: i });
        }
        points.push((std::mem::replace(&mut x, next.clone()), u));
    }
    LtvSystem::linearise(make, steps, &|_, i| points[i].clone())
}

/// The output over the whole iteration of a nonlinear run with feed-forward `du` added to the
/// converged one, minus that of the run without: a column of P by finite differences when `du`
/// is a small impulse. For tests and checks: it runs the loop twice. `None` if the loop is not
/// finite near the reference.
pub fn simulate_outputs(
    step: &mut ClosedLoopStep,
    output: &Output,
    steps: usize,
    du: &[f64],
) -> Option<Vec<f64>> {
    let n = step.dof();
    let run = |step: &mut ClosedLoopStep, extra: Option<&[f64]>| -> Option<Vec<f64>> {
        let (mut x, _) = step.reference_point(0);
        let mut y = vec![0.0; (steps + 1) * n];
        let mut next = vec![0.0; 2 * n];
        let (xd0, _) = step.reference_point(0);
        let record = |y: &mut [f64], i: usize, x: &[f64], xd: &[f64]| {
            for j in 0..n {
                y[i * n + j] =
                    output.wq[j] * (xd[j] - x[j]) + output.wv[j] * (xd[n + j] - x[n + j]);
            }
        };
        record(&mut y, 0, &x, &xd0);
        for i in 0..steps {
            let (_, mut u) = step.reference_point(i);
            if let Some(extra) = extra {
                for j in 0..n {
                    u[j] += extra[i * n + j];
                }
            }
            if !step.step(i, &x, &u, &mut next) {
                return None;
            }
            x.copy_from_slice(&next);
            let (xd, _) = step.reference_point(i + 1);
            record(&mut y, i + 1, &x, &xd);
        }
        Some(y)
    };
    let base = run(step, None)?;
    let moved = run(step, Some(du))?;
    Some(moved.iter().zip(&base).map(|(a, b)| a - b).collect())
}
