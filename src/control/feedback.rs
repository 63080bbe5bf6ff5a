//! Law (16): τ = M(q)[q̈_d + Kv ė + Kp e] + C(q, q̇) q̇ + d̂. G is deliberately absent: d̂ learns it.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::dynamics::ArmParams;

/// The gains of law (16) and (17); each is a scalar times the identity, as in the paper.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Gains {
    /// Kv = kv·I, 1/s.
    pub kv: f64,
    /// Kp = kp·I, 1/s² (the paper sets kp = σ kv).
    pub kp: f64,
    /// σ of z = ė + σ e, 1/s.
    pub sigma: f64,
    /// η of law (17), N·m·s/rad (d̂ gains η z per iteration).
    pub eta: f64,
}

impl Gains {
    /// Kv = 150, Kp = 18000, σ = 120, η = 3 (section 4).
    pub const PAPER: Gains = Gains {
        kv: 150.0,
        kp: 18000.0,
        sigma: 120.0,
        eta: 3.0,
    };
}

/// The feedback part of the controller, from the nominal model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeedbackLaw {
    model: ArmParams,
    gains: Gains,
}

impl FeedbackLaw {
    /// Law (16) with the controller's nominal `model` and `gains`.
    pub fn new(model: ArmParams, gains: Gains) -> Self {
        FeedbackLaw { model, gains }
    }

    /// The gains.
    pub fn gains(&self) -> Gains {
        self.gains
    }

    /// The nominal model.
    pub fn model(&self) -> &ArmParams {
        &self.model
    }

    /// The model-free PD torque (1 kg·m²)(Kp e + Kv ė), N·m: the feedback of the Arimoto
    /// baseline, with the gains of law (16) applied to a unit inertia.
    pub fn pd_torque(&self, e: &Vector2<f64>, ed: &Vector2<f64>) -> Vector2<f64> {
        e * self.gains.kp + ed * self.gains.kv
    }

    /// τ of law (16), N·m.
    pub fn torque(
        &self,
        qdd_desired: &Vector2<f64>,
        q: &Vector2<f64>,
        qd: &Vector2<f64>,
        e: &Vector2<f64>,
        ed: &Vector2<f64>,
        dhat: &Vector2<f64>,
    ) -> Vector2<f64> {
        let v = qdd_desired + ed * self.gains.kv + e * self.gains.kp;
        self.model.mass_matrix(q) * v + self.model.coriolis(q, qd) * qd + dhat
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// On a plant equal to the model, with d̂ = G + d the closed loop is ë + Kv ė + Kp e = 0:
    /// feeding the law's torque through the model's own forward dynamics gives q̈ = q̈_d + Kv ė + Kp e.
    /// Tolerance: one Cholesky solve of a well-conditioned 2×2 system, ~1e-13 relative.
    #[test]
    fn exact_model_linearises_the_loop() {
        let p = ArmParams::PAPER;
        let law = FeedbackLaw::new(p, Gains::PAPER);
        let q = Vector2::new(-1.1, 0.4);
        let qd = Vector2::new(0.3, -0.7);
        let (e, ed, qdd_d) = (
            Vector2::new(1e-3, -2e-3),
            Vector2::new(0.01, 0.02),
            Vector2::new(0.5, -0.2),
        );
        let d = Vector2::new(12.0, -3.0);
        let dhat = p.gravity(&q) + d;
        let tau = law.torque(&qdd_d, &q, &qd, &e, &ed, &dhat);
        let qdd = p.forward_dynamics(&q, &qd, &tau, &d).unwrap();
        let want = qdd_d + ed * 150.0 + e * 18000.0;
        assert_relative_eq!(qdd, want, max_relative = 1e-12);
    }
}
