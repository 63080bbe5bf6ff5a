//! The controller: law (16) with a feed-forward torque learned across iterations by a
//! [`LearningLaw`] (law (17), the inverse-model law, a user's own), or a baseline.
//!
//! It sees only the sample index (hence t), the measured q and q̇, and its own memory; it computes
//! everything else from its [`NominalModel`], which may differ from the plant.

pub mod arnoldi;
mod feedback;
mod learning;
pub mod lifted;
mod limits;
mod norm_optimal;
mod qfilter;

pub use feedback::{FeedbackForm, FeedbackInput, FeedbackLaw, Gains};
pub use learning::{
    InverseModelLaw, Learner, LearningLaw, LearningOptions, NoLearning, PaperLaw, Record,
};
pub use limits::{AntiWindup, LimitsError, Saturation, TorqueLimits};
pub use norm_optimal::{
    high_frequency_mismatch, minimise, switch_to_robust, Cost, NormOptimalError, NormOptimalLaw,
    NormOptimalWeights, SolveReport,
};
pub use qfilter::ZeroPhaseLowPass;

use nalgebra::{DMatrix, DVector};

use crate::dynamics::NominalModel;
use crate::trajectory::{Reference, Trajectory};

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

    /// Called once an iteration has run (all of it, or up to where it stopped): learn from it.
    fn end_iteration(&mut self);

    /// The limits the controller saturates its torque at, if any.
    fn torque_limits(&self) -> Option<&TorqueLimits> {
        None
    }

    /// Updates its learning law could not make, in one line (see [`LearningLaw::trouble`]).
    fn learning_trouble(&self) -> Option<String> {
        None
    }
}

/// Where the feed-forward torque of law (16) comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Feedforward {
    /// The learned d̂_k(t_i).
    Learned,
    /// Ĝ(q), the nominal model's gravity at the measured q (computed torque; nothing learned).
    NominalGravity,
}

/// The iterative learning controller: a feedback law plus a feed-forward torque learned across
/// iterations, stored per sample. Buffers are sized once: commanding allocates nothing.
#[derive(Debug)]
pub struct DobIlc {
    model: Box<dyn NominalModel>,
    feedback: FeedbackLaw,
    feedforward: Feedforward,
    learner: Learner,
    trajectory: Trajectory,
    dt: f64,
    reference: Reference,
    q: DVector<f64>,
    qd: DVector<f64>,
    command: Command,
    limits: Option<TorqueLimits>,
}

impl DobIlc {
    /// A controller over the N + 1 samples spaced `dt` (s) of `trajectory` (N = T/dt, rounded;
    /// T must be a whole multiple of dt, which the scenario checks), with the nominal `model`, the `feedback` law, the feed-forward source and the learning `law` with its
    /// options (which must be valid, see the scenario), starting with d̂ = 0. Every piece must have
    /// the model's n joints.
    pub fn new(
        model: Box<dyn NominalModel>,
        feedback: FeedbackLaw,
        feedforward: Feedforward,
        law: Box<dyn LearningLaw>,
        options: LearningOptions,
        trajectory: Trajectory,
        dt: f64,
    ) -> Self {
        let n = model.dof();
        let samples = (trajectory.duration() / dt).round() as usize + 1;
        assert_eq!(feedback.gains().dof(), n, "gains for every joint");
        assert_eq!(trajectory.dof(), n, "trajectory for every joint");
        let mut qdd = DMatrix::zeros(n, samples);
        let mut r = Reference::zeros(n);
        for i in 0..samples {
            trajectory.at_into(i as f64 * dt, &mut r);
            qdd.set_column(i, &r.qdd);
        }
        DobIlc {
            model,
            feedback,
            feedforward,
            learner: Learner::new(law, options, Record::new(dt, qdd)),
            trajectory,
            dt,
            reference: r,
            q: DVector::zeros(n),
            qd: DVector::zeros(n),
            command: Command::zeros(n),
            limits: None,
        }
    }

    /// The same controller saturating its torque at `limits` (n joints), its learning law treating
    /// the saturated samples as `anti_windup` says.
    pub fn with_limits(mut self, limits: TorqueLimits, anti_windup: AntiWindup) -> Self {
        let n = self.q.len();
        assert_eq!(limits.dof(), n, "limits for every joint");
        // What law (16) adds to d̂ on the reference itself (e = 0): M̂(q_d) q̈_d + Ĉ(q_d, q̇_d) q̇_d
        // for the model-based form, nothing for the PD loop. d̂ is projected so that this plus d̂
        // stays within the limits (AntiWindup::Clip).
        let samples = self.learner.estimates().ncols();
        let mut nominal = DMatrix::zeros(n, samples);
        if self.feedback.form() == FeedbackForm::ModelBased {
            let (mut mass, mut force, mut out) =
                (DMatrix::zeros(n, n), DVector::zeros(n), DVector::zeros(n));
            let mut r = Reference::zeros(n);
            for i in 0..samples {
                self.trajectory.at_into(i as f64 * self.dt, &mut r);
                self.model
                    .inertial_force(&r.q, &r.qd, &r.qdd, &mut mass, &mut force, &mut out);
                nominal.set_column(i, &out);
            }
        }
        self.learner
            .set_limits(limits.clone(), anti_windup, nominal);
        self.limits = Some(limits);
        self
    }

    /// The learned d̂ for the next iteration, one column per sample, N·m.
    pub fn estimate(&self) -> &DMatrix<f64> {
        self.learner.estimates()
    }

    /// The nominal model.
    pub fn model_mut(&mut self) -> &mut dyn NominalModel {
        self.model.as_mut()
    }
}

impl Controller for DobIlc {
    fn dof(&self) -> usize {
        self.q.len()
    }

    fn dt(&self) -> f64 {
        self.dt
    }

    fn command(&mut self, i: usize, q: &[f64], qd: &[f64]) -> &Command {
        self.trajectory
            .at_into(i as f64 * self.dt, &mut self.reference);
        self.q.copy_from_slice(q);
        self.qd.copy_from_slice(qd);
        let c = &mut self.command;
        let r = &self.reference;
        for j in 0..self.q.len() {
            c.e[j] = r.q[j] - self.q[j];
            c.ed[j] = r.qd[j] - self.qd[j];
        }
        match self.feedforward {
            Feedforward::Learned => c.dhat.copy_from(&self.learner.estimates().column(i)),
            Feedforward::NominalGravity => self.model.gravity(&self.q, &mut c.dhat),
        }
        let input = FeedbackInput {
            qdd_desired: &r.qdd,
            q: &self.q,
            qd: &self.qd,
            e: &c.e,
            ed: &c.ed,
        };
        self.feedback
            .torque(&input, self.model.as_mut(), &c.dhat, &mut c.tau);
        c.demand.copy_from(&c.tau);
        if let Some(limits) = &self.limits {
            limits.saturate(&mut c.tau, &mut c.saturation);
        }
        let record = self.learner.record_mut();
        for (j, s) in c.saturation.iter().enumerate() {
            record.saturation[(j, i)] = *s;
        }
        record.q.set_column(i, &self.q);
        record.qd.set_column(i, &self.qd);
        record.e.set_column(i, &c.e);
        record.ed.set_column(i, &c.ed);
        c.q_desired.copy_from(&r.q);
        c.qd_desired.copy_from(&r.qd);
        &self.command
    }

    fn end_iteration(&mut self) {
        self.learner.update(self.model.as_mut());
    }

    fn torque_limits(&self) -> Option<&TorqueLimits> {
        self.limits.as_ref()
    }

    fn learning_trouble(&self) -> Option<String> {
        self.learner.trouble()
    }
}
