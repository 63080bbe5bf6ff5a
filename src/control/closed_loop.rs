//! One step of the nominal closed loop, as the controller believes it runs: law (16) with a
//! feed-forward u, then the RK4 step of the controller's model with the torque held, no
//! disturbance. Its linearisation ([`crate::dynamics::LtvSystem`]) is the lifted system the
//! norm-optimal law solves on and the analysis predicts with.

use nalgebra::DVector;

use super::{FeedbackInput, FeedbackLaw};
use crate::dynamics::{NominalModel, Rk4, StepMap};
use crate::trajectory::{Reference, Trajectory};

/// One step of the nominal closed loop at sample i: law (16) with feed-forward u, then the RK4
/// step of a plant model with the torque held, no disturbance (it enters as τ − d, so the
/// Jacobians do not depend on it once u is taken as the converged feed-forward).
pub struct ClosedLoopStep {
    feedback: FeedbackLaw,
    model: Box<dyn NominalModel>,
    plant: Box<dyn NominalModel>,
    rk4: Rk4,
    trajectory: Trajectory,
    dt: f64,
    reference: Reference,
    q: DVector<f64>,
    qd: DVector<f64>,
    e: DVector<f64>,
    ed: DVector<f64>,
    u: DVector<f64>,
    tau: DVector<f64>,
    plant_q: DVector<f64>,
    plant_qd: DVector<f64>,
    zero: Vec<f64>,
}

impl std::fmt::Debug for ClosedLoopStep {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ClosedLoopStep")
            .field("dof", &self.q.len())
            .field("dt", &self.dt)
            .finish_non_exhaustive()
    }
}

impl ClosedLoopStep {
    /// The step of `feedback` (law (16)'s form and gains) with the nominal `model` as the
    /// controller's model and `plant` (a second instance of it, or another model) as the
    /// plant's, along `trajectory`, every `dt` s.
    pub fn new(
        feedback: FeedbackLaw,
        model: Box<dyn NominalModel>,
        plant: Box<dyn NominalModel>,
        trajectory: Trajectory,
        dt: f64,
    ) -> Self {
        let n = model.dof();
        let z = || DVector::zeros(n);
        ClosedLoopStep {
            feedback,
            model,
            plant,
            rk4: Rk4::new(n),
            trajectory,
            dt,
            reference: Reference::zeros(n),
            q: z(),
            qd: z(),
            e: z(),
            ed: z(),
            u: z(),
            tau: z(),
            plant_q: z(),
            plant_qd: z(),
            zero: vec![0.0; n],
        }
    }

    /// x_d(t_i) = (q_d, q̇_d) and the converged feed-forward Ĝ(q_d(t_i)) of the nominal arm.
    pub fn reference_point(&mut self, i: usize) -> (Vec<f64>, Vec<f64>) {
        self.trajectory
            .at_into(i as f64 * self.dt, &mut self.reference);
        let mut x = self.reference.q.as_slice().to_vec();
        x.extend_from_slice(self.reference.qd.as_slice());
        let mut g = DVector::zeros(self.q.len());
        self.model.gravity(&self.reference.q, &mut g);
        (x, g.as_slice().to_vec())
    }
}

impl ClosedLoopStep {
    /// Law (16)'s torque at sample i in state x = (q, q̇) with feed-forward `u`, before any
    /// saturation, into `out` (n values, N·m): what [`StepMap::step`] holds over the step.
    pub fn torque_at(&mut self, i: usize, x: &[f64], u: &[f64], out: &mut [f64]) {
        self.torque(i, x, u);
        out.copy_from_slice(self.tau.as_slice());
    }

    /// Law (16)'s torque at sample i in state x with feed-forward `u`, into `self.tau`.
    fn torque(&mut self, i: usize, x: &[f64], u: &[f64]) {
        let n = self.q.len();
        self.trajectory
            .at_into(i as f64 * self.dt, &mut self.reference);
        self.q.copy_from_slice(&x[..n]);
        self.qd.copy_from_slice(&x[n..]);
        self.u.copy_from_slice(u);
        for j in 0..n {
            self.e[j] = self.reference.q[j] - self.q[j];
            self.ed[j] = self.reference.qd[j] - self.qd[j];
        }
        let input = FeedbackInput {
            qdd_desired: &self.reference.qdd,
            q: &self.q,
            qd: &self.qd,
            e: &self.e,
            ed: &self.ed,
        };
        self.feedback
            .torque(&input, self.model.as_mut(), &self.u, &mut self.tau);
    }
}

impl StepMap for ClosedLoopStep {
    fn dof(&self) -> usize {
        self.q.len()
    }

    fn step(&mut self, i: usize, x: &[f64], u: &[f64], out: &mut [f64]) -> bool {
        let n = self.q.len();
        self.torque(i, x, u);
        self.plant_q.copy_from_slice(&x[..n]);
        self.plant_qd.copy_from_slice(&x[n..]);
        if !self.rk4.step(
            self.plant.as_mut(),
            &mut self.plant_q,
            &mut self.plant_qd,
            self.tau.as_slice(),
            &self.zero,
            self.dt,
        ) {
            return false;
        }
        out[..n].copy_from_slice(self.plant_q.as_slice());
        out[n..].copy_from_slice(self.plant_qd.as_slice());
        true
    }
}
