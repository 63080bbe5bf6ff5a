//! The iterative learning controller: law (16) with a feed-forward torque learned across
//! iterations, stored per sample, built from named parts.

use nalgebra::{DMatrix, DVector};

use super::learning::{
    Learned, Learner, LearningError, LearningLaw, LearningOptions, Limits, Record,
};
use super::limits::{AntiWindup, TorqueLimits};
use super::{Command, Controller, FeedbackForm, FeedbackInput, FeedbackLaw};
use crate::dynamics::NominalModel;
use crate::trajectory::{Reference, Trajectory};

/// Where the feed-forward torque of law (16) comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Feedforward {
    /// The learned d̂_k(t_i).
    Learned,
    /// Ĝ(q), the nominal model's gravity at the measured q (computed torque; nothing learned).
    NominalGravity,
}

/// Everything a [`DobIlc`] is made of.
#[derive(Debug)]
pub struct DobIlcParts {
    /// The controller's nominal model (its n sets every other piece's).
    pub model: Box<dyn NominalModel>,
    /// Law (16), or the PD loop, with its gains.
    pub feedback: FeedbackLaw,
    /// Where the feed-forward comes from.
    pub feedforward: Feedforward,
    /// The learning law.
    pub law: Box<dyn LearningLaw>,
    /// The sampled-data options around it.
    pub options: LearningOptions,
    /// q_d(t) over the horizon T, which must be a whole number of periods.
    pub trajectory: Trajectory,
    /// The control period, s.
    pub dt: f64,
    /// The limits the torque is saturated at, and what the learning does where it was; `None`
    /// for an unlimited controller.
    pub limits: Option<(TorqueLimits, AntiWindup)>,
}

/// Why the parts do not make a controller.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ControllerError {
    /// A part has another number of joints than the model.
    #[error("the nominal model has {model} joints but {part} has {found}")]
    JointMismatch {
        /// Which part.
        part: &'static str,
        /// The model's n.
        model: usize,
        /// The part's n.
        found: usize,
    },
    /// The period is not a finite number > 0, or the horizon is not a whole number of periods.
    #[error(
        "a horizon of {duration_} s sampled every {dt_} s: expected a period > 0 that divides the \
         horizon", duration_ = crate::format::number(*.duration), dt_ = crate::format::number(*.dt))]
    Period {
        /// The trajectory's horizon T, s.
        duration: f64,
        /// The period, s.
        dt: f64,
    },
    /// A learning option out of range.
    #[error("learning option {option} = {value_}: expected {expected}", value_ = crate::format::number(*.value))]
    Option {
        /// `lead_samples`, `qfilter_hz` or `forgetting`.
        option: &'static str,
        /// Its value.
        value: f64,
        /// The range.
        expected: String,
    },
}

/// The iterative learning controller: a feedback law plus a feed-forward torque learned across
/// iterations, stored per sample. Buffers are sized once: commanding allocates nothing.
#[derive(Debug)]
pub struct DobIlc {
    model: Box<dyn NominalModel>,
    feedback: FeedbackLaw,
    feedforward: Feedforward,
    learner: Learner,
    dt: f64,
    /// q_d(t_i) and q̇_d(t_i), one column per sample (q̈_d is in the learner's record): the same
    /// every iteration, so evaluated once.
    desired: [DMatrix<f64>; 2],
    reference: Reference,
    q: DVector<f64>,
    qd: DVector<f64>,
    command: Command,
    limits: Option<TorqueLimits>,
}

impl DobIlc {
    /// The controller over the N + 1 samples t_i = i·dt of `parts.trajectory` (N = T/dt),
    /// starting with d̂ = 0.
    ///
    /// # Errors
    /// A part with another n than the model; a period that does not divide the horizon; a lead
    /// beyond N, a Q-filter cutoff outside (0, 1/(2 dt)) or a forgetting outside [0, 1).
    pub fn new(parts: DobIlcParts) -> Result<DobIlc, ControllerError> {
        let DobIlcParts {
            mut model,
            feedback,
            feedforward,
            law,
            options,
            trajectory,
            dt,
            limits,
        } = parts;
        let n = model.dof();
        let steps = check(n, &feedback, &options, &trajectory, dt, limits.as_ref())?;
        let samples = steps + 1;
        let (mut q, mut qd, mut qdd) = (
            DMatrix::zeros(n, samples),
            DMatrix::zeros(n, samples),
            DMatrix::zeros(n, samples),
        );
        let mut r = Reference::zeros(n);
        for i in 0..samples {
            trajectory.at_into(i as f64 * dt, &mut r);
            q.set_column(i, &r.q);
            qd.set_column(i, &r.qd);
            qdd.set_column(i, &r.qdd);
        }
        let learner_limits = limits.as_ref().map(|(torque, anti_windup)| Limits {
            torque: torque.clone(),
            anti_windup: *anti_windup,
            nominal: reference_torque(model.as_mut(), &feedback, &trajectory, dt, samples),
        });
        Ok(DobIlc {
            learner: Learner::new(law, options, Record::new(dt, qdd), learner_limits),
            model,
            feedback,
            feedforward,
            dt,
            desired: [q, qd],
            reference: r,
            q: DVector::zeros(n),
            qd: DVector::zeros(n),
            command: Command::zeros(n),
            limits: limits.map(|(torque, _)| torque),
        })
    }

    /// The learned d̂ for the next iteration, one column per sample, N·m.
    pub fn estimate(&self) -> &DMatrix<f64> {
        self.learner.estimates()
    }

    /// Starts from the learned d̂ `dhat` (one column per sample, N·m) instead of zero: a trial
    /// played, or learned from, after earlier ones.
    ///
    /// # Errors
    /// `dhat` is not n × (N + 1); nothing is changed.
    pub fn set_estimate(&mut self, dhat: &DMatrix<f64>) -> Result<(), EstimateShape> {
        let expected = self.learner.estimates().shape();
        if self.learner.set_estimates(dhat) {
            Ok(())
        } else {
            Err(EstimateShape {
                expected,
                found: dhat.shape(),
            })
        }
    }

    /// The same controller with a position reference for its output instead of a torque: at
    /// each sample it sends q_ref = q_d + Δq for the plant's own servos to track, Δq learned by
    /// its law from the errors as d̂ is (the learner's signal is then Δq, rad). Its torque
    /// limits, if any, no longer apply: the servos' forces are the plant's.
    pub fn with_reference_output(mut self) -> Self {
        self.command.reference = Some(DVector::zeros(self.q.len()));
        self.limits = None;
        self.learner.drop_limits();
        self
    }

    /// The same controller with `law` in place of its learning law (a law given in code, or
    /// written in another language); the learner's options and d̂ are kept.
    pub fn with_law(self, law: Box<dyn LearningLaw>) -> Self {
        self.map_law(|_| law)
    }

    /// The same controller with `wrap(law)` in place of its learning law: the law wrapped in
    /// one that adds to each update (a check, a log) and passes the rest on.
    pub fn map_law(
        mut self,
        wrap: impl FnOnce(Box<dyn LearningLaw>) -> Box<dyn LearningLaw>,
    ) -> Self {
        self.learner.map_law(wrap);
        self
    }

    /// Where the feed-forward comes from.
    pub fn feedforward(&self) -> Feedforward {
        self.feedforward
    }

    /// Whether the output is a position reference ([`DobIlc::with_reference_output`]).
    pub fn outputs_reference(&self) -> bool {
        self.command.reference.is_some()
    }

    /// The learner: d̂, and what its law carries between updates.
    pub fn learner(&self) -> &Learner {
        &self.learner
    }

    /// The learner, to restore what its law carried after an earlier trial.
    pub fn learner_mut(&mut self) -> &mut Learner {
        &mut self.learner
    }

    /// Law (16)'s torque for the state, errors and feed-forward in the command, saturated at
    /// the limits.
    fn torque_now(&mut self) {
        let c = &mut self.command;
        let input = FeedbackInput {
            qdd_desired: &self.reference.qdd,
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
    }

    /// The nominal model.
    pub fn model_mut(&mut self) -> &mut dyn NominalModel {
        self.model.as_mut()
    }
}

/// A learned d̂ of another size than the controller's.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "a learned d̂ of {} joints × {} samples; this controller has {} × {}",
    found.0, found.1, expected.0, expected.1
)]
pub struct EstimateShape {
    /// (joints, samples) the controller has.
    pub expected: (usize, usize),
    /// (joints, samples) given.
    pub found: (usize, usize),
}

/// Checks the parts against the model's `n` joints and one another; returns N.
fn check(
    n: usize,
    feedback: &FeedbackLaw,
    options: &LearningOptions,
    trajectory: &Trajectory,
    dt: f64,
    limits: Option<&(TorqueLimits, AntiWindup)>,
) -> Result<usize, ControllerError> {
    let parts = [
        ("the feedback gains", feedback.gains().dof()),
        ("the trajectory", trajectory.dof()),
        ("the torque limits", limits.map_or(n, |(l, _)| l.dof())),
    ];
    for (part, found) in parts {
        if found != n {
            return Err(ControllerError::JointMismatch {
                part,
                model: n,
                found,
            });
        }
    }
    let duration = trajectory.duration();
    let steps = duration / dt;
    if !(dt.is_finite() && dt > 0.0 && steps.is_finite() && (steps - steps.round()).abs() < 1e-6) {
        return Err(ControllerError::Period { duration, dt });
    }
    let steps = steps.round() as usize;
    let bad = |option, value, expected: String| ControllerError::Option {
        option,
        value,
        expected,
    };
    if options.lead_samples > steps {
        let expected = format!("a whole number of samples from 0 to N = {steps}");
        return Err(bad("lead_samples", options.lead_samples as f64, expected));
    }
    if let Some(f) = options.qfilter_hz {
        if !(f.is_finite() && f > 0.0 && f < 0.5 / dt) {
            let expected = format!("a cutoff in (0, {}) Hz", 0.5 / dt);
            return Err(bad("qfilter_hz", f, expected));
        }
    }
    let forgetting = options.forgetting;
    if !(forgetting.is_finite() && (0.0..1.0).contains(&forgetting)) {
        return Err(bad("forgetting", forgetting, "a factor in [0, 1)".into()));
    }
    Ok(steps)
}

/// What law (16) adds to d̂ on the reference itself (e = 0), per joint and sample:
/// M̂(q_d) q̈_d + Ĉ(q_d, q̇_d) q̇_d for the model-based form, nothing for the PD loop. d̂ is
/// projected so that this plus d̂ stays within the limits ([`AntiWindup::Clip`]).
fn reference_torque(
    model: &mut dyn NominalModel,
    feedback: &FeedbackLaw,
    trajectory: &Trajectory,
    dt: f64,
    samples: usize,
) -> DMatrix<f64> {
    let n = model.dof();
    let mut nominal = DMatrix::zeros(n, samples);
    if feedback.form() == FeedbackForm::ModelBased {
        let (mut mass, mut force, mut out) =
            (DMatrix::zeros(n, n), DVector::zeros(n), DVector::zeros(n));
        let mut r = Reference::zeros(n);
        for i in 0..samples {
            trajectory.at_into(i as f64 * dt, &mut r);
            model.inertial_force(&r.q, &r.qd, &r.qdd, &mut mass, &mut force, &mut out);
            nominal.set_column(i, &out);
        }
    }
    nominal
}

impl Controller for DobIlc {
    fn dof(&self) -> usize {
        self.q.len()
    }

    fn dt(&self) -> f64 {
        self.dt
    }

    fn command(&mut self, i: usize, q: &[f64], qd: &[f64]) -> &Command {
        self.reference.q.copy_from(&self.desired[0].column(i));
        self.reference.qd.copy_from(&self.desired[1].column(i));
        self.reference
            .qdd
            .copy_from(&self.learner.record_mut().qdd_desired.column(i));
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
        if let Some(q_ref) = &mut c.reference {
            for j in 0..q_ref.len() {
                q_ref[j] = r.q[j] + c.dhat[j];
            }
            c.tau.fill(0.0);
            c.demand.fill(0.0);
        } else {
            self.torque_now();
        }
        let (c, r) = (&mut self.command, &self.reference);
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

    fn end_iteration(&mut self) -> Result<Learned, LearningError> {
        self.learner.update(self.model.as_mut())
    }

    fn torque_limits(&self) -> Option<&TorqueLimits> {
        self.limits.as_ref()
    }
}
