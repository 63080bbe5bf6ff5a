//! The learning laws: how the feed-forward torque d̂ (one value per sample t_i = i·dt, i = 0..=N)
//! is updated between iterations from what the controller recorded in the last one.
//!
//! Every law shares the same sampled-data options: the update of sample i may read the record
//! `lead_samples` later (z(t_{i+lead}), clamped to the last sample), the old d̂ may be forgotten by
//! a factor (d̂ ← (1 − forgetting) d̂ + Δ), and the updated d̂ may pass a zero-phase Q-filter.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::qfilter::ZeroPhaseLowPass;
use crate::dynamics::ArmParams;

/// Which law and which feedback the controller runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LawName {
    /// Law (16) with law (17): d̂ ← d̂ + η z, z = ė + σe.
    Paper,
    /// Law (16) with d̂ ← d̂ + γ M̂(q)(ë + Kv ė + Kp e): the controller's model inverts the closed
    /// loop, so γ = 1 removes in one iteration all the error the model explains.
    InverseModel,
    /// Law (16) with d̂ = 0 and no learning (a baseline).
    FeedbackOnly,
    /// Law (16) with d̂ = Ĝ(q), the controller's exact nominal gravity, and no learning (a
    /// baseline).
    ComputedTorque,
    /// Arimoto's PD-type ILC on the feed-forward torque u of a model-free PD loop:
    /// τ = (1 kg·m²)(Kp e + Kv ė) + u, u ← u + η(ė + σe) (a baseline: law (17)'s update without
    /// the model in the feedback).
    Arimoto,
}

impl LawName {
    /// Every law, in the order `compare` shows them.
    pub const ALL: [LawName; 5] = [
        LawName::FeedbackOnly,
        LawName::ComputedTorque,
        LawName::Paper,
        LawName::InverseModel,
        LawName::Arimoto,
    ];

    /// The name as written in scenario files.
    pub fn as_str(self) -> &'static str {
        match self {
            LawName::Paper => "paper",
            LawName::InverseModel => "inverse_model",
            LawName::FeedbackOnly => "feedback_only",
            LawName::ComputedTorque => "computed_torque",
            LawName::Arimoto => "arimoto",
        }
    }

    /// `true` for the laws that update d̂ between iterations.
    pub fn learns(self) -> bool {
        !matches!(self, LawName::FeedbackOnly | LawName::ComputedTorque)
    }
}

/// The learning law and its sampled-data options (the scenario's `learning` object).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Learning {
    /// The law.
    pub law: LawName,
    /// Update d̂(t_i) from the record at t_{i+lead}; 0 is law (17) as printed. Samples.
    pub lead_samples: usize,
    /// Cutoff of the zero-phase Q-filter on the updated d̂, Hz; `None` = no filter.
    pub qfilter_hz: Option<f64>,
    /// Forgetting factor α in d̂ ← (1 − α) d̂ + Δ, in [0, 1); 0 = none.
    pub forgetting: f64,
    /// Gain γ of the inverse-model law, in (0, 1].
    pub gamma: f64,
}

impl Default for Learning {
    fn default() -> Self {
        Learning {
            law: LawName::Paper,
            lead_samples: 0,
            qfilter_hz: None,
            forgetting: 0.0,
            gamma: 1.0,
        }
    }
}

/// The constants a law's update needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LawConstants {
    /// η of law (17), N·m·s/rad.
    pub eta: f64,
    /// σ of z = ė + σe, 1/s.
    pub sigma: f64,
    /// kv of law (16), 1/s.
    pub kv: f64,
    /// kp of law (16), 1/s².
    pub kp: f64,
    /// The controller's model.
    pub model: ArmParams,
    /// Sample spacing, s.
    pub dt: f64,
}

/// The learned signal and the record of the current iteration.
#[derive(Debug, Clone)]
pub struct Learner {
    spec: Learning,
    c: LawConstants,
    filter: Option<ZeroPhaseLowPass>,
    dhat: Vec<Vector2<f64>>,
    /// q̈_d(t_i), for the inverse-model law.
    qdd_desired: Vec<Vector2<f64>>,
    q: Vec<Vector2<f64>>,
    qd: Vec<Vector2<f64>>,
    e: Vec<Vector2<f64>>,
    ed: Vec<Vector2<f64>>,
}

impl Learner {
    /// d̂ = 0 at every sample; `qdd_desired` holds q̈_d(t_i) for every sample.
    pub fn new(spec: Learning, constants: LawConstants, qdd_desired: Vec<Vector2<f64>>) -> Self {
        let n = qdd_desired.len();
        Learner {
            spec,
            c: constants,
            filter: spec
                .qfilter_hz
                .map(|f| ZeroPhaseLowPass::new(f, constants.dt)),
            dhat: vec![Vector2::zeros(); n],
            qdd_desired,
            q: vec![Vector2::zeros(); n],
            qd: vec![Vector2::zeros(); n],
            e: vec![Vector2::zeros(); n],
            ed: vec![Vector2::zeros(); n],
        }
    }

    /// The law this learner runs.
    pub fn law(&self) -> LawName {
        self.spec.law
    }

    /// d̂_k(t_i), N·m.
    pub fn estimate(&self, i: usize) -> Vector2<f64> {
        self.dhat[i]
    }

    /// d̂ at every sample, N·m.
    pub fn estimates(&self) -> &[Vector2<f64>] {
        &self.dhat
    }

    /// Records sample i of this iteration: the measured q (rad), q̇ (rad/s) and the errors.
    pub fn record(
        &mut self,
        i: usize,
        q: &Vector2<f64>,
        qd: &Vector2<f64>,
        e: &Vector2<f64>,
        ed: &Vector2<f64>,
    ) {
        self.q[i] = *q;
        self.qd[i] = *qd;
        self.e[i] = *e;
        self.ed[i] = *ed;
    }

    /// Applies the law to every sample of a completed iteration.
    pub fn update(&mut self) {
        if !self.spec.law.learns() {
            return;
        }
        let n = self.dhat.len();
        let keep = 1.0 - self.spec.forgetting;
        for i in 0..n {
            let src = (i + self.spec.lead_samples).min(n - 1);
            let delta = self.delta(src);
            self.dhat[i] = self.dhat[i] * keep + delta;
        }
        if let Some(f) = &self.filter {
            f.apply(&mut self.dhat);
        }
    }

    /// The correction computed from the record at sample `s`.
    fn delta(&self, s: usize) -> Vector2<f64> {
        let c = &self.c;
        match self.spec.law {
            LawName::Paper | LawName::Arimoto => (self.ed[s] + self.e[s] * c.sigma) * c.eta,
            LawName::InverseModel => {
                // The torque held over [t_s, t_s+1) shows as the mean acceleration over that
                // step, (q̇(t_s+1) − q̇(t_s))/dt: a forward difference. The last sample has no
                // step after it and reuses the one before.
                let n = self.qd.len();
                let (a, b) = if s + 1 < n { (s, s + 1) } else { (s - 1, s) };
                let qdd = (self.qd[b] - self.qd[a]) / c.dt;
                let edd = self.qdd_desired[s] - qdd;
                let v = edd + self.ed[s] * c.kv + self.e[s] * c.kp;
                c.model.mass_matrix(&self.q[s]) * v * self.spec.gamma
            }
            LawName::FeedbackOnly | LawName::ComputedTorque => Vector2::zeros(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn constants() -> LawConstants {
        LawConstants {
            eta: 3.0,
            sigma: 120.0,
            kv: 150.0,
            kp: 18000.0,
            model: ArmParams::PAPER,
            dt: 1e-3,
        }
    }

    fn learner(spec: Learning, n: usize) -> Learner {
        Learner::new(spec, constants(), vec![Vector2::zeros(); n])
    }

    /// One update adds exactly η(ė + σe) at the recorded sample and nothing elsewhere.
    #[test]
    fn paper_update_adds_eta_z() {
        let mut law = learner(Learning::default(), 4);
        let z = Vector2::zeros();
        law.record(
            2,
            &z,
            &z,
            &Vector2::new(1e-3, -2e-3),
            &Vector2::new(0.5, 0.25),
        );
        law.update();
        // 1e-14 relative: three roundings of numbers of order one.
        approx::assert_relative_eq!(
            law.estimate(2),
            Vector2::new(1.86, 0.03),
            max_relative = 1e-14
        );
        assert_eq!(law.estimate(1), Vector2::zeros());
    }

    /// With a lead of one sample, the update of t_1 reads the record of t_2, and the last sample
    /// reads itself (clamped).
    #[test]
    fn lead_shifts_the_update_and_clamps_at_the_end() {
        let spec = Learning {
            lead_samples: 1,
            ..Learning::default()
        };
        let mut law = learner(spec, 4);
        let z = Vector2::zeros();
        law.record(2, &z, &z, &Vector2::zeros(), &Vector2::new(1.0, 0.0));
        law.record(3, &z, &z, &Vector2::zeros(), &Vector2::new(0.0, 1.0));
        law.update();
        assert_eq!(law.estimate(1), Vector2::new(3.0, 0.0));
        assert_eq!(law.estimate(2), Vector2::new(0.0, 3.0));
        assert_eq!(law.estimate(3), Vector2::new(0.0, 3.0));
        assert_eq!(law.estimate(0), Vector2::zeros());
    }

    /// Forgetting scales the old d̂ by 1 − α before the correction is added.
    #[test]
    fn forgetting_shrinks_the_old_estimate() {
        let spec = Learning {
            forgetting: 0.25,
            ..Learning::default()
        };
        let mut law = learner(spec, 2);
        let z = Vector2::zeros();
        law.record(0, &z, &z, &z, &Vector2::new(1.0, 2.0));
        law.update();
        law.record(0, &z, &z, &z, &z);
        law.update();
        assert_eq!(law.estimate(0), Vector2::new(2.25, 4.5));
    }

    /// The inverse-model update with γ = 1 on a record of constant acceleration a is
    /// M̂(q)(q̈_d − a + Kv ė + Kp e) at every sample (forward difference, exact for constant a).
    #[test]
    fn inverse_model_update_inverts_the_closed_loop() {
        let spec = Learning {
            law: LawName::InverseModel,
            ..Learning::default()
        };
        let n = 5;
        let qdd_d = Vector2::new(0.2, -0.1);
        let mut law = Learner::new(spec, constants(), vec![qdd_d; n]);
        let a = Vector2::new(0.5, 0.3);
        let q = Vector2::new(-1.0, 0.7);
        let (e, ed) = (Vector2::new(1e-4, -2e-4), Vector2::new(0.01, 0.0));
        for i in 0..n {
            law.record(i, &q, &(a * (i as f64 * 1e-3)), &e, &ed);
        }
        law.update();
        let want = ArmParams::PAPER.mass_matrix(&q) * (qdd_d - a + ed * 150.0 + e * 18000.0);
        for i in 0..n {
            // 1e-9 relative: the difference quotient of values of order 1e-3 over 1e-3 s.
            approx::assert_relative_eq!(law.estimate(i), want, max_relative = 1e-9);
        }
    }

    /// The baselines never learn.
    #[test]
    fn baselines_do_not_learn() {
        for law in [LawName::FeedbackOnly, LawName::ComputedTorque] {
            let spec = Learning {
                law,
                ..Learning::default()
            };
            let mut l = learner(spec, 3);
            let v = Vector2::new(1.0, 1.0);
            l.record(1, &v, &v, &v, &v);
            l.update();
            assert!(l.estimates().iter().all(|d| *d == Vector2::zeros()));
        }
    }
}
