//! What d̂ should have learned: the torque the controller's model is missing along the motion
//! actually flown, from MuJoCo's inverse dynamics.
//!
//! Law (16) supplies M̂(q) v + Ĉ(q, q̇) q̇ + d̂ (hats: the controller's nominal model). The plant needs
//! τ = qfrc_inverse(q, q̇, q̈) + d to move as it did (MuJoCo's `mj_inverse` gives the generalised force
//! that produces q̈, including gravity, passive forces and friction; the plant feels −d). With
//! perfect tracking, v = q̈, so the torque d̂ must supply is
//! d* = qfrc_inverse + d − M̂ q̈ − Ĉ q̇: d + G on the nominal plant, plus every model error elsewhere.

use nalgebra::Vector2;

use crate::dynamics::ArmParams;
use crate::experiment::Trace;
use crate::mujoco::{Data, Model};

/// Evaluates d* on recorded traces, with a `Data` of its own.
#[derive(Debug)]
pub struct MissingTorque<'m> {
    data: Data<'m>,
    nominal: ArmParams,
}

impl<'m> MissingTorque<'m> {
    /// For the plant `model` and the controller's `nominal` model.
    pub fn new(model: &'m Model, nominal: ArmParams) -> Self {
        MissingTorque {
            data: Data::new(model),
            nominal,
        }
    }

    /// d* at every sample of `trace` (step `dt`, s), N·m. q̈ is the central difference of the
    /// recorded q̇ (one-sided at the ends); it is second-order accurate where the held torque is
    /// smooth across samples.
    pub fn along(&mut self, trace: &Trace, dt: f64, out: &mut Vec<Vector2<f64>>) {
        out.clear();
        let n = trace.len();
        for i in 0..n {
            let qdd = match (i.checked_sub(1), (i + 1 < n).then_some(i + 1)) {
                (Some(a), Some(b)) => (trace.qd[b] - trace.qd[a]) / (2.0 * dt),
                (None, Some(b)) => (trace.qd[b] - trace.qd[i]) / dt,
                (Some(a), None) => (trace.qd[i] - trace.qd[a]) / dt,
                (None, None) => Vector2::zeros(),
            };
            let (q, qd) = (trace.q[i], trace.qd[i]);
            self.data.qpos_mut().copy_from_slice(q.as_slice());
            self.data.qvel_mut().copy_from_slice(qd.as_slice());
            self.data.qacc_mut().copy_from_slice(qdd.as_slice());
            self.data.inverse();
            let needed = Vector2::from_column_slice(self.data.qfrc_inverse()) + trace.d[i];
            let modelled = self.nominal.mass_matrix(&q) * qdd + self.nominal.coriolis(&q, &qd) * qd;
            out.push(needed - modelled);
        }
    }

    /// ‖d̂ − d*‖ / ‖d*‖ over the samples of `trace` (2-norms over all samples and both joints), where
    /// d̂ is the estimate the controller used in that iteration.
    pub fn relative_error(
        &mut self,
        trace: &Trace,
        dt: f64,
        scratch: &mut Vec<Vector2<f64>>,
    ) -> f64 {
        self.along(trace, dt, scratch);
        let (mut num, mut den) = (0.0, 0.0);
        for (dhat, want) in trace.dhat.iter().zip(scratch.iter()) {
            num += (dhat - want).norm_squared();
            den += want.norm_squared();
        }
        (num / den).sqrt()
    }
}
