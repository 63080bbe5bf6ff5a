//! The learning laws: how the feed-forward torque d̂ (one value per joint and sample
//! t_i = i·dt, i = 0..=N) is updated between iterations from what the controller recorded in the
//! last one.
//!
//! A law is a [`LearningLaw`]: the correction Δ computed from the record at one sample. Every law
//! shares the same sampled-data options, applied around it by the [`Learner`]: the update of
//! sample i may read the record `lead_samples` later (clamped to the last sample), the old d̂ may
//! be forgotten by a factor (d̂ ← (1 − forgetting) d̂ + Δ), and the updated d̂ may pass a zero-phase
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

/// A learning law: the correction Δ(t_i) of d̂ computed from one iteration's record.
pub trait LearningLaw: Send + std::fmt::Debug {
    /// Writes into `out` (n entries, N·m) the correction computed from the record at sample `s`.
    /// `model` is the controller's nominal model, for laws that need M̂.
    fn correction(
        &mut self,
        record: &Record,
        s: usize,
        model: &mut dyn NominalModel,
        out: &mut DVector<f64>,
    );

    /// Called once per update, before the corrections, with the whole record and the d̂ the
    /// iteration ran with (n × (N + 1), N·m): for a law that computes Δ from all of it at once
    /// (the norm-optimal law) and then hands it out sample by sample. The default does nothing.
    fn prepare(&mut self, record: &Record, dhat: &DMatrix<f64>, model: &mut dyn NominalModel) {
        let _ = (record, dhat, model);
    }

    /// `false` for a law that never changes d̂ (the baselines); the learner then skips the update.
    fn learns(&self) -> bool {
        true
    }

    /// Updates the law could not make, in one line, or `None`: a law whose update can fail
    /// (the norm-optimal law's linearisation or solve) says so here rather than learning nothing
    /// in silence; the run reports it as a warning.
    fn trouble(&self) -> Option<String> {
        None
    }
}

/// Law (17): Δ = η z with z = ė + σe (also Arimoto's PD-type update).
#[derive(Debug, Clone)]
pub struct PaperLaw {
    /// η per joint, N·m·s/rad.
    pub eta: DVector<f64>,
    /// σ per joint, 1/s.
    pub sigma: DVector<f64>,
}

impl LearningLaw for PaperLaw {
    fn correction(
        &mut self,
        r: &Record,
        s: usize,
        _: &mut dyn NominalModel,
        out: &mut DVector<f64>,
    ) {
        for j in 0..out.len() {
            out[j] = (r.ed[(j, s)] + r.e[(j, s)] * self.sigma[j]) * self.eta[j];
        }
    }
}

/// Δ = γ M̂(q)(ë + Kv ė + Kp e): the controller's model inverts the closed loop of law (16), so
/// γ = 1 removes in one iteration all the error the model explains.
#[derive(Debug, Clone)]
pub struct InverseModelLaw {
    /// γ, in (0, 1].
    pub gamma: f64,
    /// kv per joint of law (16), 1/s.
    pub kv: DVector<f64>,
    /// kp per joint of law (16), 1/s².
    pub kp: DVector<f64>,
    /// Workspace: M̂, v, q at the sample.
    mass: DMatrix<f64>,
    v: DVector<f64>,
    q: DVector<f64>,
}

impl InverseModelLaw {
    /// The law with gain `gamma` and the gains of law (16).
    pub fn new(gamma: f64, kv: DVector<f64>, kp: DVector<f64>) -> Self {
        let n = kv.len();
        InverseModelLaw {
            gamma,
            kv,
            kp,
            mass: DMatrix::zeros(n, n),
            v: DVector::zeros(n),
            q: DVector::zeros(n),
        }
    }
}

impl LearningLaw for InverseModelLaw {
    fn correction(
        &mut self,
        r: &Record,
        s: usize,
        model: &mut dyn NominalModel,
        out: &mut DVector<f64>,
    ) {
        // The torque held over [t_s, t_s+1) shows as the mean acceleration over that step,
        // (q̇(t_s+1) − q̇(t_s))/dt: a forward difference. The last sample has no step after it and
        // reuses the one before.
        let n = r.samples();
        if n < 2 {
            // One sample has no step after it to difference: nothing to learn from.
            out.fill(0.0);
            return;
        }
        let (a, b) = if s + 1 < n { (s, s + 1) } else { (s - 1, s) };
        for j in 0..out.len() {
            let qdd = (r.qd[(j, b)] - r.qd[(j, a)]) / r.dt;
            let edd = r.qdd_desired[(j, s)] - qdd;
            self.v[j] = edd + r.ed[(j, s)] * self.kv[j] + r.e[(j, s)] * self.kp[j];
            self.q[j] = r.q[(j, s)];
        }
        model.mass_matrix(&self.q, &mut self.mass);
        out.gemv(1.0, &self.mass, &self.v, 0.0);
        for o in out.iter_mut() {
            *o *= self.gamma;
        }
    }
}

/// A law that never learns: d̂ stays 0 (the baselines).
#[derive(Debug, Clone, Copy, Default)]
pub struct NoLearning;

impl LearningLaw for NoLearning {
    fn correction(
        &mut self,
        _: &Record,
        _: usize,
        _: &mut dyn NominalModel,
        out: &mut DVector<f64>,
    ) {
        out.fill(0.0);
    }

    fn learns(&self) -> bool {
        false
    }
}

/// The sampled-data options applied around any law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LearningOptions {
    /// Update d̂(t_i) from the record at t_{i+lead}; 0 is law (17) as printed. Samples.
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

/// The learned signal d̂, the record of the current iteration, and the law with its options.
#[derive(Debug)]
pub struct Learner {
    law: Box<dyn LearningLaw>,
    options: LearningOptions,
    filter: Option<ZeroPhaseLowPass>,
    dhat: DMatrix<f64>,
    record: Record,
    delta: DVector<f64>,
    limits: Option<Limits>,
}

/// The controller's limits as the learner uses them.
#[derive(Debug)]
struct Limits {
    torque: TorqueLimits,
    anti_windup: AntiWindup,
    /// The torque law (16) adds to d̂ along the reference, per joint and sample.
    nominal: DMatrix<f64>,
}

impl Learner {
    /// What the law could not do (see [`LearningLaw::trouble`]).
    pub fn trouble(&self) -> Option<String> {
        self.law.trouble()
    }

    /// d̂ = 0 at every sample; `record` holds q̈_d(t_i) and sets n and the number of samples.
    /// The options must be valid (0 < qfilter_hz < 1/(2 dt), 0 ≤ forgetting < 1, lead ≤ N).
    pub fn new(law: Box<dyn LearningLaw>, options: LearningOptions, record: Record) -> Self {
        let (n, samples) = (record.q.nrows(), record.samples());
        Learner {
            law,
            filter: options
                .qfilter_hz
                .map(|f| ZeroPhaseLowPass::new(f, record.dt)),
            options,
            dhat: DMatrix::zeros(n, samples),
            record,
            delta: DVector::zeros(n),
            limits: None,
        }
    }

    /// The controller's torque limits, what the update does where they clipped the command, and
    /// the torque law (16) adds to d̂ along the reference (`nominal`, n × samples: for
    /// [`AntiWindup::Clip`], which keeps d̂_j(t_i) + nominal_j(t_i) within joint j's limits).
    pub fn set_limits(
        &mut self,
        limits: TorqueLimits,
        anti_windup: AntiWindup,
        nominal: DMatrix<f64>,
    ) {
        assert_eq!(
            nominal.shape(),
            self.dhat.shape(),
            "one nominal torque per sample"
        );
        self.limits = Some(Limits {
            torque: limits,
            anti_windup,
            nominal,
        });
    }

    /// d̂_k(t_i) per joint (column i), N·m.
    pub fn estimates(&self) -> &DMatrix<f64> {
        &self.dhat
    }

    /// The record being filled.
    pub(crate) fn record_mut(&mut self) -> &mut Record {
        &mut self.record
    }

    /// Applies the law to every sample of a completed iteration.
    pub fn update(&mut self, model: &mut dyn NominalModel) {
        if !self.law.learns() {
            return;
        }
        self.law.prepare(&self.record, &self.dhat, model);
        let samples = self.dhat.ncols();
        let keep = 1.0 - self.options.forgetting;
        for i in 0..samples {
            let src = (i + self.options.lead_samples).min(samples - 1);
            self.law
                .correction(&self.record, src, model, &mut self.delta);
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
    use crate::dynamics::ArmParams;
    use nalgebra::Vector2;

    fn paper_law() -> Box<dyn LearningLaw> {
        Box::new(PaperLaw {
            eta: DVector::from_element(2, 3.0),
            sigma: DVector::from_element(2, 120.0),
        })
    }

    fn learner(law: Box<dyn LearningLaw>, options: LearningOptions, n: usize) -> Learner {
        Learner::new(law, options, Record::new(1e-3, DMatrix::zeros(2, n)))
    }

    /// The inverse-model law with γ = 1 and the paper's kv, kp, over the samples of `qdd_desired`.
    fn inverse_model_learner(qdd_desired: DMatrix<f64>) -> Learner {
        let law = InverseModelLaw::new(
            1.0,
            DVector::from_element(2, 150.0),
            DVector::from_element(2, 18000.0),
        );
        Learner::new(
            Box::new(law),
            LearningOptions::default(),
            Record::new(1e-3, qdd_desired),
        )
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
        law.update(&mut ArmParams::PAPER.clone());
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
        law.update(&mut ArmParams::PAPER.clone());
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
        law.update(&mut ArmParams::PAPER.clone());
        set(&mut law.record_mut().ed, 0, [0.0, 0.0]);
        law.update(&mut ArmParams::PAPER.clone());
        assert_eq!(col(&law, 0), [2.25, 4.5]);
    }

    /// The inverse-model update with γ = 1 on a record of constant acceleration a is
    /// M̂(q)(q̈_d − a + Kv ė + Kp e) at every sample (forward difference, exact for constant a).
    #[test]
    fn inverse_model_update_inverts_the_closed_loop() {
        let n = 5;
        let qdd_d = [0.2, -0.1];
        let mut qdd = DMatrix::zeros(2, n);
        for i in 0..n {
            set(&mut qdd, i, qdd_d);
        }
        let mut l = inverse_model_learner(qdd);
        let a = [0.5, 0.3];
        let q = [-1.0, 0.7];
        let (e, ed) = ([1e-4, -2e-4], [0.01, 0.0]);
        let r = l.record_mut();
        for i in 0..n {
            let t = i as f64 * 1e-3;
            set(&mut r.q, i, q);
            set(&mut r.qd, i, [a[0] * t, a[1] * t]);
            set(&mut r.e, i, e);
            set(&mut r.ed, i, ed);
        }
        l.update(&mut ArmParams::PAPER.clone());
        let v = |x: [f64; 2]| Vector2::new(x[0], x[1]);
        let want = ArmParams::PAPER.mass_matrix(&v(q))
            * (v(qdd_d) - v(a) + v(ed) * 150.0 + v(e) * 18000.0);
        for i in 0..n {
            // 1e-9 relative: the difference quotient of values of order 1e-3 over 1e-3 s.
            approx::assert_relative_eq!(v(col(&l, i)), want, max_relative = 1e-9);
        }
    }

    /// A record of one sample (a horizon shorter than one step, possible through the library)
    /// gives no correction instead of an index underflow.
    #[test]
    fn inverse_model_on_one_sample_learns_nothing() {
        let mut l = inverse_model_learner(DMatrix::zeros(2, 1));
        set(&mut l.record_mut().e, 0, [1.0, 1.0]);
        l.update(&mut ArmParams::PAPER.clone());
        assert_eq!(col(&l, 0), [0.0, 0.0]);
    }

    /// The baselines never learn.
    #[test]
    fn baselines_do_not_learn() {
        let mut l = learner(Box::new(NoLearning), LearningOptions::default(), 3);
        set(&mut l.record_mut().e, 1, [1.0, 1.0]);
        l.update(&mut ArmParams::PAPER.clone());
        assert!(l.estimates().iter().all(|d| *d == 0.0));
    }
}
