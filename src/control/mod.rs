//! The controller: law (16) with the learned disturbance d̂ of law (17), or one of the other
//! learning laws and baselines of [`LawName`].
//!
//! It sees only the sample index (hence t), the measured q and q̇, and its own memory; it computes
//! everything else from its nominal model, which may differ from the plant.

mod feedback;
mod learning;
mod qfilter;

pub use feedback::{FeedbackLaw, Gains};
pub use learning::{LawConstants, LawName, Learner, Learning};
pub use qfilter::ZeroPhaseLowPass;

use nalgebra::Vector2;

use crate::trajectory::Trajectory;

/// What the controller computed at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// Torque to apply, N·m.
    pub tau: Vector2<f64>,
    /// Position error e = q_d − q of the measured q, rad.
    pub e: Vector2<f64>,
    /// Velocity error ė = q̇_d − q̇ of the measured q̇, rad/s.
    pub ed: Vector2<f64>,
    /// The feed-forward torque used (the learned d̂, or Ĝ(q) for the computed-torque baseline),
    /// N·m.
    pub dhat: Vector2<f64>,
    /// Desired position q_d, rad.
    pub q_desired: Vector2<f64>,
    /// Desired velocity q̇_d, rad/s.
    pub qd_desired: Vector2<f64>,
}

/// The iterative learning controller: a feedback law plus a feed-forward torque learned across
/// iterations, stored per sample t_i = i·dt, i = 0..=N.
#[derive(Debug, Clone)]
pub struct DobIlc {
    feedback: FeedbackLaw,
    learner: Learner,
    trajectory: Trajectory,
    dt: f64,
}

impl DobIlc {
    /// A controller for `samples` = N + 1 samples spaced `dt` (s), running `learning`, starting
    /// with d̂ = 0. `learning` must have been validated (see the scenario).
    pub fn new(
        feedback: FeedbackLaw,
        learning: Learning,
        trajectory: Trajectory,
        dt: f64,
        samples: usize,
    ) -> Self {
        let g = feedback.gains();
        let constants = LawConstants {
            eta: g.eta,
            sigma: g.sigma,
            kv: g.kv,
            kp: g.kp,
            model: *feedback.model(),
            dt,
        };
        let qdd_desired = (0..samples)
            .map(|i| trajectory.at(i as f64 * dt).qdd)
            .collect();
        DobIlc {
            learner: Learner::new(learning, constants, qdd_desired),
            feedback,
            trajectory,
            dt,
        }
    }

    /// The command at sample `i` for measured `q` (rad) and `qd` (rad/s). Records the sample for
    /// the next learning update.
    pub fn command(&mut self, i: usize, q: &Vector2<f64>, qd: &Vector2<f64>) -> Command {
        let reference = self.trajectory.at(i as f64 * self.dt);
        let e = reference.q - q;
        let ed = reference.qd - qd;
        let (tau, dhat) = match self.learner.law() {
            LawName::ComputedTorque => {
                let g = self.feedback.model().gravity(q);
                (self.feedback.torque(&reference.qdd, q, qd, &e, &ed, &g), g)
            }
            LawName::Arimoto => {
                let u = self.learner.estimate(i);
                (self.feedback.pd_torque(&e, &ed) + u, u)
            }
            _ => {
                let dhat = self.learner.estimate(i);
                let tau = self.feedback.torque(&reference.qdd, q, qd, &e, &ed, &dhat);
                (tau, dhat)
            }
        };
        self.learner.record(i, q, qd, &e, &ed);
        Command {
            tau,
            e,
            ed,
            dhat,
            q_desired: reference.q,
            qd_desired: reference.qd,
        }
    }

    /// Applies the learning law to every sample recorded in this iteration.
    pub fn end_iteration(&mut self) {
        self.learner.update();
    }

    /// The learned d̂ for the next iteration, per sample, N·m.
    pub fn estimate(&self) -> &[Vector2<f64>] {
        self.learner.estimates()
    }
}
