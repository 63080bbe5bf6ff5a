//! The inverse-model law: Δ = γ M̂(q)(ë + Kv ė + Kp e), the controller's model inverting the
//! closed loop of law (16).

use nalgebra::{DMatrix, DVector};

use crate::control::learning::{Learned, LearningError, LearningLaw, Record, UpdateInput};
use crate::dynamics::NominalModel;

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
    /// Workspace: M̂, v, q at the sample, the sample's correction.
    mass: DMatrix<f64>,
    v: DVector<f64>,
    q: DVector<f64>,
    out: DVector<f64>,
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
            out: DVector::zeros(n),
        }
    }

    /// The correction at sample `s` into `self.out`.
    fn at(&mut self, r: &Record, s: usize, model: &mut dyn NominalModel) {
        // The torque held over [t_s, t_s+1) shows as the mean acceleration over that step,
        // (q̇(t_s+1) − q̇(t_s))/dt: a forward difference. The last sample has no step after it and
        // reuses the one before.
        let n = r.samples();
        let (a, b) = if s + 1 < n { (s, s + 1) } else { (s - 1, s) };
        for j in 0..self.out.len() {
            let qdd = (r.qd[(j, b)] - r.qd[(j, a)]) / r.dt;
            let edd = r.qdd_desired[(j, s)] - qdd;
            self.v[j] = edd + r.ed[(j, s)] * self.kv[j] + r.e[(j, s)] * self.kp[j];
            self.q[j] = r.q[(j, s)];
        }
        model.mass_matrix(&self.q, &mut self.mass);
        self.out.gemv(1.0, &self.mass, &self.v, 0.0);
        for o in self.out.iter_mut() {
            *o *= self.gamma;
        }
    }
}

impl LearningLaw for InverseModelLaw {
    fn update(
        &mut self,
        input: &UpdateInput<'_>,
        model: &mut dyn NominalModel,
        delta: &mut DMatrix<f64>,
    ) -> Result<Learned, LearningError> {
        let r = input.record;
        if r.samples() < 2 {
            // One sample has no step after it to difference: nothing to learn from.
            delta.fill(0.0);
            return Ok(Learned::default());
        }
        for s in 0..delta.ncols() {
            self.at(r, s, model);
            delta.set_column(s, &self.out);
        }
        Ok(Learned::default())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::learning::{Learner, LearningOptions};
    use crate::dynamics::TwoLinkArm;
    use nalgebra::Vector2;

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
            None,
        )
    }

    fn set(m: &mut DMatrix<f64>, i: usize, v: [f64; 2]) {
        m[(0, i)] = v[0];
        m[(1, i)] = v[1];
    }

    fn col(l: &Learner, i: usize) -> [f64; 2] {
        [l.estimates()[(0, i)], l.estimates()[(1, i)]]
    }

    /// The update with γ = 1 on a record of constant acceleration a is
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
        l.update(&mut TwoLinkArm::PAPER.clone()).unwrap();
        let v = |x: [f64; 2]| Vector2::new(x[0], x[1]);
        let want = TwoLinkArm::PAPER.mass_matrix(&v(q))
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
        l.update(&mut TwoLinkArm::PAPER.clone()).unwrap();
        assert_eq!(col(&l, 0), [0.0, 0.0]);
    }
}
