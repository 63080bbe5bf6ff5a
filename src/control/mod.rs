//! The controller: law (16) with the learned disturbance d̂ of law (17).
//!
//! It sees only the sample index (hence t), q and q̇, and its own memory; it computes everything
//! else from its nominal model, which may differ from the plant.

mod feedback;
mod learning;

pub use feedback::{FeedbackLaw, Gains};
pub use learning::PaperLaw;

use nalgebra::Vector2;

use crate::trajectory::Trajectory;

/// What the controller computed at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// Torque to apply, N·m.
    pub tau: Vector2<f64>,
    /// Position error e = q_d − q, rad.
    pub e: Vector2<f64>,
    /// Velocity error ė = q̇_d − q̇, rad/s.
    pub ed: Vector2<f64>,
    /// The learned disturbance d̂ used, N·m.
    pub dhat: Vector2<f64>,
    /// Desired position q_d, rad.
    pub q_desired: Vector2<f64>,
}

/// The disturbance-observer-based ILC: feedback law (16) plus d̂ learned by law (17) across
/// iterations, stored per sample t_i = i·dt, i = 0..=N.
#[derive(Debug, Clone)]
pub struct DobIlc {
    feedback: FeedbackLaw,
    learning: PaperLaw,
    trajectory: Trajectory,
    dt: f64,
}

impl DobIlc {
    /// A controller for `samples` = N + 1 samples spaced `dt` (s), starting with d̂ = 0.
    pub fn new(feedback: FeedbackLaw, trajectory: Trajectory, dt: f64, samples: usize) -> Self {
        let g = feedback.gains();
        DobIlc {
            learning: PaperLaw::new(g.eta, g.sigma, samples),
            feedback,
            trajectory,
            dt,
        }
    }

    /// The command at sample `i` for measured `q` (rad) and `qd` (rad/s). Remembers z_k(t_i) for
    /// the next learning update.
    pub fn command(&mut self, i: usize, q: &Vector2<f64>, qd: &Vector2<f64>) -> Command {
        let reference = self.trajectory.at(i as f64 * self.dt);
        let dhat = self.learning.estimate(i);
        let e = reference.q - q;
        let ed = reference.qd - qd;
        let tau = self.feedback.torque(&reference.qdd, q, qd, &e, &ed, &dhat);
        self.learning.record(i, &e, &ed);
        Command {
            tau,
            e,
            ed,
            dhat,
            q_desired: reference.q,
        }
    }

    /// Applies law (17) at every sample recorded in this iteration: d̂_{k+1} = d̂_k + η z_k.
    pub fn end_iteration(&mut self) {
        self.learning.update();
    }

    /// The learned d̂ for the next iteration, per sample, N·m.
    pub fn estimate(&self) -> &[Vector2<f64>] {
        self.learning.estimates()
    }
}
