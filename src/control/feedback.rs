//! Law (16): τ = M(q)[q̈_d + Kv ė + Kp e] + C(q, q̇) q̇ + d̂. G is deliberately absent: d̂ learns it.
//! And the model-free PD feedback of the Arimoto baseline.

use nalgebra::{DMatrix, DVector};

use crate::dynamics::NominalModel;

/// The gains of law (16), one diagonal entry per joint: Kv = diag(kv), Kp = diag(kp). The
/// paper's are the same on every joint.
#[derive(Debug, Clone, PartialEq)]
pub struct FeedbackGains {
    /// kv per joint, 1/s.
    pub kv: DVector<f64>,
    /// kp per joint, 1/s² (the paper sets kp = σ kv).
    pub kp: DVector<f64>,
}

impl FeedbackGains {
    /// Kv = 150 (1/s) and Kp = 18000 (1/s²) of section 4.
    pub const PAPER: [f64; 2] = [150.0, 18000.0];

    /// The same gains on each of `n` joints.
    pub fn uniform(n: usize, kv: f64, kp: f64) -> Self {
        FeedbackGains {
            kv: DVector::from_element(n, kv),
            kp: DVector::from_element(n, kp),
        }
    }

    /// The paper's gains on each of `n` joints.
    pub fn paper(n: usize) -> Self {
        let [kv, kp] = Self::PAPER;
        Self::uniform(n, kv, kp)
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.kv.len()
    }
}

/// What the feedback sees at one sample.
#[derive(Debug, Clone, Copy)]
pub struct FeedbackInput<'a> {
    /// q̈_d, rad/s².
    pub qdd_desired: &'a DVector<f64>,
    /// Measured q, rad.
    pub q: &'a DVector<f64>,
    /// Measured q̇, rad/s.
    pub qd: &'a DVector<f64>,
    /// e = q_d − q, rad.
    pub e: &'a DVector<f64>,
    /// ė = q̇_d − q̇, rad/s.
    pub ed: &'a DVector<f64>,
}

/// How the controller turns the errors and a feed-forward torque into τ.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum FeedbackForm {
    /// Law (16): τ = M̂(q)(q̈_d + Kv ė + Kp e) + Ĉ(q, q̇) q̇ + u.
    ModelBased,
    /// τ = (1 kg·m²)(Kp e + Kv ė) + u: a model-free PD loop (Arimoto's baseline).
    Pd,
}

/// Law (16) (or the PD baseline) with the controller's gains, and the workspace it needs, sized
/// once for n joints.
#[derive(Debug, Clone)]
pub struct FeedbackLaw {
    form: FeedbackForm,
    gains: FeedbackGains,
    v: DVector<f64>,
    mass: DMatrix<f64>,
    force: DVector<f64>,
}

impl FeedbackLaw {
    /// The feedback `form` with `gains` (n = `gains.dof()`).
    pub fn new(form: FeedbackForm, gains: FeedbackGains) -> Self {
        let n = gains.dof();
        FeedbackLaw {
            form,
            gains,
            v: DVector::zeros(n),
            mass: DMatrix::zeros(n, n),
            force: DVector::zeros(n),
        }
    }

    /// The form.
    pub fn form(&self) -> FeedbackForm {
        self.form
    }

    /// The gains.
    pub fn gains(&self) -> &FeedbackGains {
        &self.gains
    }

    /// τ, N·m, for feed-forward `u` (N·m), written into `tau`.
    pub fn torque(
        &mut self,
        x: &FeedbackInput<'_>,
        model: &mut dyn NominalModel,
        u: &DVector<f64>,
        tau: &mut DVector<f64>,
    ) {
        let g = &self.gains;
        match self.form {
            FeedbackForm::Pd => {
                for j in 0..tau.len() {
                    tau[j] = x.e[j] * g.kp[j] + x.ed[j] * g.kv[j] + u[j];
                }
            }
            FeedbackForm::ModelBased => {
                for j in 0..tau.len() {
                    self.v[j] = x.qdd_desired[j] + x.ed[j] * g.kv[j] + x.e[j] * g.kp[j];
                }
                model.inertial_force(x.q, x.qd, &self.v, &mut self.mass, &mut self.force, tau);
                for j in 0..tau.len() {
                    tau[j] += u[j];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::TwoLinkArm;
    use approx::assert_relative_eq;
    use nalgebra::Vector2;

    /// On a plant equal to the model, with u = G + d the closed loop is ë + Kv ė + Kp e = 0:
    /// feeding the law's torque through the model's own forward dynamics gives q̈ = q̈_d + Kv ė + Kp e.
    /// Tolerance: one Cholesky solve of a well-conditioned 2×2 system, ~1e-13 relative.
    #[test]
    fn exact_model_linearises_the_loop() {
        let mut p = TwoLinkArm::PAPER;
        let mut law = FeedbackLaw::new(FeedbackForm::ModelBased, FeedbackGains::paper(2));
        let v = |a: f64, b: f64| DVector::from_vec(vec![a, b]);
        let (q, qd) = (v(-1.1, 0.4), v(0.3, -0.7));
        let (e, ed, qdd_d) = (v(1e-3, -2e-3), v(0.01, 0.02), v(0.5, -0.2));
        let d = Vector2::new(12.0, -3.0);
        let q2 = Vector2::new(q[0], q[1]);
        let u = p.gravity(&q2) + d;
        let mut tau = DVector::zeros(2);
        let x = FeedbackInput {
            qdd_desired: &qdd_d,
            q: &q,
            qd: &qd,
            e: &e,
            ed: &ed,
        };
        law.torque(&x, &mut p, &v(u[0], u[1]), &mut tau);
        let qdd = p
            .forward_dynamics(
                &q2,
                &Vector2::new(qd[0], qd[1]),
                &Vector2::new(tau[0], tau[1]),
                &d,
            )
            .unwrap();
        let want = Vector2::new(qdd_d[0], qdd_d[1])
            + Vector2::new(ed[0], ed[1]) * 150.0
            + Vector2::new(e[0], e[1]) * 18000.0;
        assert_relative_eq!(qdd, want, max_relative = 1e-12);
    }
}
