//! The learning-law protocol: how the feed-forward torque d̂ (one value per joint and sample
//! t_i = i·dt, i = 0..=N) is updated between iterations from what the controller recorded in the
//! last one.
//!
//! A law is a [`LearningLaw`]: from one iteration's [`Record`] (and the d̂ it ran with) it computes
//! the correction Δ(t_s) at every sample, or says why it cannot. Every law shares the same
//! sampled-data options, applied around it by the [`Learner`]: the update of sample i takes the
//! correction of the sample `lead_samples` later (clamped to the last sample), the old d̂ may be
//! forgotten by a factor (d̂ ← (1 − forgetting) d̂ + Δ), and the updated d̂ may pass a zero-phase
//! Q-filter. A user adds a law by implementing the trait; nothing else changes.

use nalgebra::{DMatrix, DVector};

use super::limits::{AntiWindup, Saturation, TorqueLimits};
use super::qfilter::ZeroPhaseLowPass;
use crate::dynamics::NominalModel;

/// What the controller recorded over one iteration, one column per sample t_i, i = 0..=N (n rows).
#[derive(Debug, Clone)]
pub struct Record {
    /// Sample spacing, s.
    pub dt: f64,
    /// q̈_d(t_i), rad/s² (the same every iteration).
    pub qdd_desired: DMatrix<f64>,
    /// Measured q(t_i), rad.
    pub q: DMatrix<f64>,
    /// Measured q̇(t_i), rad/s.
    pub qd: DMatrix<f64>,
    /// e(t_i) = q_d − q of the measured q, rad.
    pub e: DMatrix<f64>,
    /// ė(t_i), rad/s.
    pub ed: DMatrix<f64>,
    /// Where each joint's command stood against the controller's limits at t_i.
    pub saturation: DMatrix<Saturation>,
}

impl Record {
    /// Zeros for `n` joints and `samples` samples, with q̈_d given.
    pub fn new(dt: f64, qdd_desired: DMatrix<f64>) -> Self {
        let z = || DMatrix::zeros(qdd_desired.nrows(), qdd_desired.ncols());
        Record {
            dt,
            q: z(),
            qd: z(),
            e: z(),
            ed: z(),
            saturation: DMatrix::from_element(
                qdd_desired.nrows(),
                qdd_desired.ncols(),
                Saturation::Inside,
            ),
            qdd_desired,
        }
    }

    /// The number of samples N + 1.
    pub fn samples(&self) -> usize {
        self.q.ncols()
    }
}

/// What a law learns from: one iteration's record and the d̂ that iteration ran with.
#[derive(Debug, Clone, Copy)]
pub struct UpdateInput<'a> {
    /// The record.
    pub record: &'a Record,
    /// d̂_k per joint (row) and sample (column), N·m.
    pub dhat: &'a DMatrix<f64>,
}

/// What an update did that a run reports.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Learned {
    /// A change the law made to itself with this update, in one line (the norm-optimal law
    /// switching to its robust weight, say); `None` for an update like the others.
    pub notice: Option<String>,
}

/// Why a law could not make an update; the learner then leaves d̂ as it was.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct LearningError(#[source] pub Box<dyn std::error::Error + Send + Sync>);

impl LearningError {
    /// The error `e` of a law's update.
    pub fn new(e: impl std::error::Error + Send + Sync + 'static) -> Self {
        LearningError(Box::new(e))
    }
}

/// A learning law: the correction Δ of d̂ computed from one iteration.
pub trait LearningLaw: Send + std::fmt::Debug {
    /// Writes into `delta` (n × (N + 1), N·m) the correction computed from the record at each
    /// sample s (column s). `model` is the controller's nominal model, for laws that need M̂.
    ///
    /// # Errors
    /// The law could not make this update (a linearisation or a solve that failed); d̂ is left
    /// unchanged and the run reports it.
    fn update(
        &mut self,
        input: &UpdateInput<'_>,
        model: &mut dyn NominalModel,
        delta: &mut DMatrix<f64>,
    ) -> Result<Learned, LearningError>;

    /// `false` for a law that never changes d̂ (the baselines); the learner then skips the update.
    fn learns(&self) -> bool {
        true
    }

    /// `true` for a law whose [`update`](LearningLaw::update) writes the next d̂ itself into
    /// `delta` rather than a correction: the learner then takes it as it is (no lead, no
    /// forgetting, no conditional integration: the law makes its own) and only the Q-filter and
    /// the clip to the limits ([`AntiWindup::Clip`]) are applied to it. `false`, the default, for
    /// a law of corrections.
    fn writes_estimate(&self) -> bool {
        false
    }

    /// What the law carries from one update to the next besides d̂ (which the learner holds),
    /// as plain data; `None`, the default, for a law whose update depends on nothing but the
    /// record and d̂. A learning step made from files keeps it beside its output, and the next
    /// step [restores](LearningLaw::restore) it, so that a run through files equals one in
    /// memory.
    fn carried(&self) -> Option<serde_json::Value> {
        None
    }

    /// Takes up what a copy of this law [carried](LearningLaw::carried) after its last update.
    ///
    /// # Errors
    /// `carried` is not what this law carries (another law's, or another arm's or horizon's);
    /// the law is unchanged. The default, for a law that carries nothing, refuses everything.
    fn restore(&mut self, carried: &serde_json::Value) -> Result<(), LearningError> {
        let _ = carried;
        Err(LearningError::new(NothingCarried))
    }
}

/// The error a law returns (in a [`LearningError`]) to stop the run rather than skip the update:
/// the loop then ends with [`crate::experiment::LoopError::Stopped`] (a law written in another
/// language whose code raised an error, say).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct StopRun(pub String);

impl LearningError {
    /// The [`StopRun`] this error carries, if the law asked the run to stop.
    pub fn stop(&self) -> Option<&StopRun> {
        self.0.downcast_ref::<StopRun>()
    }
}

/// A law that carries nothing between updates was given something to restore.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("this learning law carries nothing from one update to the next")]
pub struct NothingCarried;

/// What holds a learner's place while [`Learner::map_law`] wraps its law: never updated.
#[derive(Debug)]
struct Taken;

impl LearningLaw for Taken {
    fn update(
        &mut self,
        _: &UpdateInput<'_>,
        _: &mut dyn NominalModel,
        _: &mut DMatrix<f64>,
    ) -> Result<Learned, LearningError> {
        Err(LearningError::new(StopRun(
            "the learning law was taken away".into(),
        )))
    }
}

/// The sampled-data options applied around any law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LearningOptions {
    /// Update d̂(t_i) from the correction at t_{i+lead}; 0 is law (17) as printed. Samples.
    pub lead_samples: usize,
    /// Cutoff of the zero-phase Q-filter on the updated d̂, Hz; `None` = no filter.
    pub qfilter_hz: Option<f64>,
    /// Forgetting factor α in d̂ ← (1 − α) d̂ + Δ, in [0, 1); 0 = none.
    pub forgetting: f64,
}

impl Default for LearningOptions {
    fn default() -> Self {
        LearningOptions {
            lead_samples: 0,
            qfilter_hz: None,
            forgetting: 0.0,
        }
    }
}

/// The controller's limits as the learner uses them.
#[derive(Debug)]
pub(super) struct Limits {
    pub(super) torque: TorqueLimits,
    pub(super) anti_windup: AntiWindup,
    /// The torque law (16) adds to d̂ along the reference, per joint and sample.
    pub(super) nominal: DMatrix<f64>,
}

/// The learned signal d̂, the record of the current iteration, and the law with its options.
#[derive(Debug)]
pub struct Learner {
    law: Box<dyn LearningLaw>,
    options: LearningOptions,
    filter: Option<ZeroPhaseLowPass>,
    dhat: DMatrix<f64>,
    record: Record,
    /// The law's corrections, one column per sample.
    corrections: DMatrix<f64>,
    delta: DVector<f64>,
    limits: Option<Limits>,
}

impl Learner {
    /// d̂ = 0 at every sample; `record` holds q̈_d(t_i) and sets n and the number of samples.
    /// The options must be valid (0 < qfilter_hz < 1/(2 dt), 0 ≤ forgetting < 1, lead ≤ N:
    /// [`super::DobIlc::new`] checks them).
    pub(super) fn new(
        law: Box<dyn LearningLaw>,
        options: LearningOptions,
        record: Record,
        limits: Option<Limits>,
    ) -> Self {
        let (n, samples) = (record.q.nrows(), record.samples());
        Learner {
            law,
            filter: options
                .qfilter_hz
                .map(|f| ZeroPhaseLowPass::new(f, record.dt)),
            options,
            dhat: DMatrix::zeros(n, samples),
            corrections: DMatrix::zeros(n, samples),
            record,
            delta: DVector::zeros(n),
            limits,
        }
    }

    /// d̂_k(t_i) per joint (column i), N·m.
    pub fn estimates(&self) -> &DMatrix<f64> {
        &self.dhat
    }

    /// Sets d̂ (a learned signal from an earlier trial); `false`, and nothing changed, if it is
    /// not n × (N + 1).
    pub(crate) fn set_estimates(&mut self, dhat: &DMatrix<f64>) -> bool {
        if dhat.shape() != self.dhat.shape() {
            return false;
        }
        self.dhat.copy_from(dhat);
        true
    }

    /// Puts `wrap(law)` in place of the law (the law itself, wrapped, or another).
    pub(super) fn map_law(
        &mut self,
        wrap: impl FnOnce(Box<dyn LearningLaw>) -> Box<dyn LearningLaw>,
    ) {
        let law = std::mem::replace(&mut self.law, Box::new(Taken));
        self.law = wrap(law);
    }

    /// Learns without regard to torque limits (a controller whose output is a reference).
    pub(super) fn drop_limits(&mut self) {
        self.limits = None;
    }

    /// What the law carries to its next update besides d̂ ([`LearningLaw::carried`]).
    pub fn carried(&self) -> Option<serde_json::Value> {
        self.law.carried()
    }

    /// Takes up what the law carried after an earlier update ([`LearningLaw::restore`]).
    ///
    /// # Errors
    /// It is not what this law carries; nothing is changed.
    pub fn restore(&mut self, carried: &serde_json::Value) -> Result<(), LearningError> {
        self.law.restore(carried)
    }

    /// The record being filled.
    pub(crate) fn record_mut(&mut self) -> &mut Record {
        &mut self.record
    }

    /// Applies the law to every sample of a completed iteration.
    ///
    /// # Errors
    /// The law could not make the update: d̂ is left as it was.
    pub fn update(&mut self, model: &mut dyn NominalModel) -> Result<Learned, LearningError> {
        if !self.law.learns() {
            return Ok(Learned::default());
        }
        let input = UpdateInput {
            record: &self.record,
            dhat: &self.dhat,
        };
        let learned = self.law.update(&input, model, &mut self.corrections)?;
        if self.law.writes_estimate() {
            self.dhat.copy_from(&self.corrections);
        } else {
            self.add_corrections();
        }
        self.filter_and_clip();
        Ok(learned)
    }

    /// d̂ ← (1 − forgetting) d̂ + Δ(shifted by the lead), Δ frozen into a limit if asked.
    fn add_corrections(&mut self) {
        let samples = self.dhat.ncols();
        let keep = 1.0 - self.options.forgetting;
        for i in 0..samples {
            let src = (i + self.options.lead_samples).min(samples - 1);
            self.delta.copy_from(&self.corrections.column(src));
            if let Some(Limits {
                anti_windup: AntiWindup::Freeze,
                ..
            }) = &self.limits
            {
                // Conditional integration: no step further into the limit the command was
                // clipped to at t_i (d̂(t_i) is applied at t_i).
                for j in 0..self.delta.len() {
                    let d = self.delta[j];
                    match self.record.saturation[(j, i)] {
                        Saturation::Upper if d > 0.0 => self.delta[j] = 0.0,
                        Saturation::Lower if d < 0.0 => self.delta[j] = 0.0,
                        _ => {}
                    }
                }
            }
            for j in 0..self.delta.len() {
                self.dhat[(j, i)] = self.dhat[(j, i)] * keep + self.delta[j];
            }
        }
    }

    /// The Q-filter on the updated d̂, then the clip to the limits if asked.
    fn filter_and_clip(&mut self) {
        if let Some(f) = &self.filter {
            f.apply(&mut self.dhat);
        }
        if let Some(Limits {
            torque,
            anti_windup: AntiWindup::Clip,
            nominal,
        }) = &self.limits
        {
            for (i, mut col) in self.dhat.column_iter_mut().enumerate() {
                for (j, v) in col.iter_mut().enumerate() {
                    let u = nominal[(j, i)];
                    *v = torque.clamp(j, *v + u) - u;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::laws::{NoLearning, PaperLaw};
    use crate::dynamics::TwoLinkArm;

    fn paper_law() -> Box<dyn LearningLaw> {
        Box::new(PaperLaw {
            eta: DVector::from_element(2, 3.0),
            sigma: DVector::from_element(2, 120.0),
        })
    }

    fn learner(law: Box<dyn LearningLaw>, options: LearningOptions, n: usize) -> Learner {
        Learner::new(law, options, Record::new(1e-3, DMatrix::zeros(2, n)), None)
    }

    fn col(l: &Learner, i: usize) -> [f64; 2] {
        [l.estimates()[(0, i)], l.estimates()[(1, i)]]
    }

    fn set(m: &mut DMatrix<f64>, i: usize, v: [f64; 2]) {
        m[(0, i)] = v[0];
        m[(1, i)] = v[1];
    }

    /// One update adds exactly η(ė + σe) at the recorded sample and nothing elsewhere.
    #[test]
    fn paper_update_adds_eta_z() {
        let mut law = learner(paper_law(), LearningOptions::default(), 4);
        let r = law.record_mut();
        set(&mut r.e, 2, [1e-3, -2e-3]);
        set(&mut r.ed, 2, [0.5, 0.25]);
        law.update(&mut TwoLinkArm::PAPER.clone()).unwrap();
        // 1e-14 relative: three roundings of numbers of order one.
        let got = col(&law, 2);
        approx::assert_relative_eq!(got[0], 1.86, max_relative = 1e-14);
        approx::assert_relative_eq!(got[1], 0.03, max_relative = 1e-14);
        assert_eq!(col(&law, 1), [0.0, 0.0]);
    }

    /// With a lead of one sample, the update of t_1 reads the record of t_2, and the last sample
    /// reads itself (clamped).
    #[test]
    fn lead_shifts_the_update_and_clamps_at_the_end() {
        let options = LearningOptions {
            lead_samples: 1,
            ..LearningOptions::default()
        };
        let mut law = learner(paper_law(), options, 4);
        set(&mut law.record_mut().ed, 2, [1.0, 0.0]);
        set(&mut law.record_mut().ed, 3, [0.0, 1.0]);
        law.update(&mut TwoLinkArm::PAPER.clone()).unwrap();
        assert_eq!(col(&law, 1), [3.0, 0.0]);
        assert_eq!(col(&law, 2), [0.0, 3.0]);
        assert_eq!(col(&law, 3), [0.0, 3.0]);
        assert_eq!(col(&law, 0), [0.0, 0.0]);
    }

    /// Forgetting scales the old d̂ by 1 − α before the correction is added.
    #[test]
    fn forgetting_shrinks_the_old_estimate() {
        let options = LearningOptions {
            forgetting: 0.25,
            ..LearningOptions::default()
        };
        let mut law = learner(paper_law(), options, 2);
        set(&mut law.record_mut().ed, 0, [1.0, 2.0]);
        law.update(&mut TwoLinkArm::PAPER.clone()).unwrap();
        set(&mut law.record_mut().ed, 0, [0.0, 0.0]);
        law.update(&mut TwoLinkArm::PAPER.clone()).unwrap();
        assert_eq!(col(&law, 0), [2.25, 4.5]);
    }

    /// A law that writes the next d̂ itself: it is taken as written, neither shifted by the
    /// lead nor scaled by the forgetting.
    #[derive(Debug)]
    struct Writes([f64; 2]);

    impl LearningLaw for Writes {
        fn update(
            &mut self,
            _: &UpdateInput<'_>,
            _: &mut dyn NominalModel,
            next: &mut DMatrix<f64>,
        ) -> Result<Learned, LearningError> {
            for i in 0..next.ncols() {
                set(next, i, [self.0[0] * i as f64, self.0[1]]);
            }
            Ok(Learned::default())
        }

        fn writes_estimate(&self) -> bool {
            true
        }
    }

    #[test]
    fn a_law_that_writes_the_estimate_is_taken_as_written() {
        let options = LearningOptions {
            lead_samples: 1,
            forgetting: 0.5,
            ..LearningOptions::default()
        };
        let mut l = learner(Box::new(Writes([1.0, -2.0])), options, 3);
        l.update(&mut TwoLinkArm::PAPER.clone()).unwrap();
        l.update(&mut TwoLinkArm::PAPER.clone()).unwrap();
        assert_eq!(
            [col(&l, 0), col(&l, 1), col(&l, 2)],
            [[0.0, -2.0], [1.0, -2.0], [2.0, -2.0]]
        );
    }

    /// A law's [`StopRun`] is told apart from an update that failed.
    #[test]
    fn stop_run_is_recognised() {
        assert_eq!(
            LearningError::new(StopRun("raised".into())).stop(),
            Some(&StopRun("raised".into()))
        );
        assert_eq!(LearningError::new(NothingCarried).stop(), None);
    }

    /// The baselines never learn.
    #[test]
    fn baselines_do_not_learn() {
        let mut l = learner(Box::new(NoLearning), LearningOptions::default(), 3);
        set(&mut l.record_mut().e, 1, [1.0, 1.0]);
        l.update(&mut TwoLinkArm::PAPER.clone()).unwrap();
        assert!(l.estimates().iter().all(|d| *d == 0.0));
    }
}
