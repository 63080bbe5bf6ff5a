//! The controller: law (16) with a feed-forward torque learned across iterations by a
//! [`LearningLaw`] (law (17), the inverse-model law, the norm-optimal law, a user's own: each
//! one file of [`laws`]), or a baseline.
//!
//! It sees only the sample index (hence t), the measured q and q̇, and its own memory; it computes
//! everything else from its [`crate::dynamics::NominalModel`], which may differ from the plant.

mod closed_loop;
mod feedback;
mod ilc;
pub mod laws;
mod learning;
mod limits;
mod qfilter;

pub use closed_loop::ClosedLoopStep;
pub use feedback::{FeedbackForm, FeedbackGains, FeedbackInput, FeedbackLaw};
pub use ilc::{ControllerError, DobIlc, DobIlcParts, EstimateShape, Feedforward};
pub use laws::{
    high_frequency_mismatch, minimise, switch_to_robust, Cost, InverseModelLaw, NoLearning,
    NormOptimalCarry, NormOptimalError, NormOptimalLaw, NormOptimalWeights, PaperLaw, SolveReport,
};
pub use learning::{
    Learned, Learner, LearningError, LearningLaw, LearningOptions, NothingCarried, Record, StopRun,
    UpdateInput,
};
pub use limits::{AntiWindup, LimitsError, Saturation, TorqueLimits};
pub use qfilter::ZeroPhaseLowPass;

use nalgebra::DVector;

/// What the controller computed at one sample (n entries each).
#[derive(Debug, Clone, PartialEq)]
pub struct Command {
    /// Torque to apply, N·m: law (16)'s, saturated at the controller's limits if it has any.
    pub tau: DVector<f64>,
    /// The torque law (16) asked for before saturation, N·m (= `tau` without limits).
    pub demand: DVector<f64>,
    /// Where each joint's torque stood against its limits.
    pub saturation: Vec<Saturation>,
    /// Position error e = q_d − q of the measured q, rad.
    pub e: DVector<f64>,
    /// Velocity error ė = q̇_d − q̇ of the measured q̇, rad/s.
    pub ed: DVector<f64>,
    /// The feed-forward torque used (the learned d̂, or Ĝ(q) for the computed-torque baseline),
    /// N·m.
    pub dhat: DVector<f64>,
    /// Desired position q_d, rad.
    pub q_desired: DVector<f64>,
    /// Desired velocity q̇_d, rad/s.
    pub qd_desired: DVector<f64>,
    /// The position reference the plant's own servos are to track, q_d + Δq with the learned
    /// correction Δq (`dhat` then holds Δq, rad), for a controller whose output is a reference
    /// ([`DobIlc::with_reference_output`]); `tau` and `demand` are then zero. `None`: the
    /// output is `tau`.
    pub reference: Option<DVector<f64>>,
}

impl Command {
    /// A command of `n` zeros.
    pub fn zeros(n: usize) -> Self {
        let z = || DVector::zeros(n);
        Command {
            tau: z(),
            demand: z(),
            saturation: vec![Saturation::Inside; n],
            e: z(),
            ed: z(),
            dhat: z(),
            q_desired: z(),
            qd_desired: z(),
            reference: None,
        }
    }
}

/// What the iteration loop drives: a controller for one fixed horizon of samples t_i = i·dt,
/// i = 0..=N, that may learn between iterations.
pub trait Controller: Send {
    /// The number of joints n.
    fn dof(&self) -> usize;

    /// The control period, s: sample i is at t_i = i·dt.
    fn dt(&self) -> f64;

    /// The command at sample `i` for the measured `q` (rad) and `qd` (rad/s), n entries each.
    fn command(&mut self, i: usize, q: &[f64], qd: &[f64]) -> &Command;

    /// Called once an iteration has run to its end: learn from it.
    ///
    /// # Errors
    /// The learning law could not make its update; the controller runs the next iteration with
    /// the feed-forward it had, and the run reports the failure.
    fn end_iteration(&mut self) -> Result<Learned, LearningError>;

    /// The limits the controller saturates its torque at, if any.
    fn torque_limits(&self) -> Option<&TorqueLimits> {
        None
    }
}
