//! What d̂ should have learned: the torque the controller's model is missing along the motion
//! actually flown, from the plant's own inverse dynamics.
//!
//! Law (16) supplies M̂(q) v + Ĉ(q, q̇) q̇ + d̂ (hats: the controller's nominal model). The plant needs
//! τ = F(q, q̇, q̈) + d to move as it did, F its inverse dynamics (for MuJoCo, `mj_inverse`'s
//! generalised force that produces q̈, including gravity, passive forces and friction; the plant
//! feels −d). With perfect tracking, v = q̈, so the torque d̂ must supply is
//! d* = F + d − M̂ q̈ − Ĉ q̇: d + G on the nominal plant, plus every model error elsewhere.

use nalgebra::{DMatrix, DVector};

use crate::dynamics::NominalModel;
use crate::experiment::{JointSeries, Trace};
use crate::plant::{InverseDynamics, StepError};

/// Evaluates d* on recorded traces, with the plant's inverse dynamics. Buffers are sized once.
pub struct MissingTorque {
    inverse: Box<dyn InverseDynamics>,
    plant_force: Vec<f64>,
    nominal: Box<dyn NominalModel>,
    q: DVector<f64>,
    qd: DVector<f64>,
    qdd: DVector<f64>,
    mass: DMatrix<f64>,
    force: DVector<f64>,
    modelled: DVector<f64>,
    needed: DVector<f64>,
}

impl MissingTorque {
    /// For the plant's `inverse` dynamics and the controller's `nominal` model (of the same n).
    pub fn new(inverse: Box<dyn InverseDynamics>, nominal: Box<dyn NominalModel>) -> Self {
        let n = nominal.dof();
        MissingTorque {
            inverse,
            plant_force: vec![0.0; n],
            nominal,
            q: DVector::zeros(n),
            qd: DVector::zeros(n),
            qdd: DVector::zeros(n),
            mass: DMatrix::zeros(n, n),
            force: DVector::zeros(n),
            modelled: DVector::zeros(n),
            needed: DVector::zeros(n),
        }
    }

    /// d* at every sample of `trace` (step `dt`, s), N·m, into `out` (cleared first). q̈ is the
    /// central difference of the recorded q̇ (one-sided at the ends); it is second-order accurate
    /// where the held torque is smooth across samples.
    ///
    /// # Errors
    /// The plant's inverse dynamics stopped with an error of the simulator's.
    pub fn along(
        &mut self,
        trace: &Trace,
        dt: f64,
        out: &mut JointSeries,
    ) -> Result<(), StepError> {
        out.reset(trace.joints());
        let n = trace.len();
        let needed = &mut self.needed;
        for i in 0..n {
            let qd_at = |k: usize| trace.qd.get(k);
            for j in 0..self.q.len() {
                self.qdd[j] = match (i.checked_sub(1), (i + 1 < n).then_some(i + 1)) {
                    (Some(a), Some(b)) => (qd_at(b)[j] - qd_at(a)[j]) / (2.0 * dt),
                    (None, Some(b)) => (qd_at(b)[j] - qd_at(i)[j]) / dt,
                    (Some(a), None) => (qd_at(i)[j] - qd_at(a)[j]) / dt,
                    (None, None) => 0.0,
                };
            }
            self.q.copy_from_slice(trace.q.get(i));
            self.qd.copy_from_slice(trace.qd.get(i));
            self.inverse.force(
                self.q.as_slice(),
                self.qd.as_slice(),
                self.qdd.as_slice(),
                &mut self.plant_force,
            )?;
            for (j, need) in needed.iter_mut().enumerate() {
                *need = self.plant_force[j] + trace.d.get(i)[j];
            }
            self.nominal.inertial_force(
                &self.q,
                &self.qd,
                &self.qdd,
                &mut self.mass,
                &mut self.force,
                &mut self.modelled,
            );
            for (j, need) in needed.iter_mut().enumerate() {
                *need -= self.modelled[j];
            }
            out.push(needed.as_slice());
        }
        Ok(())
    }

    /// ‖d̂ − d*‖ / ‖d*‖ over the samples of `trace` (2-norms over all samples and joints), where
    /// d̂ is the estimate the controller used in that iteration.
    pub(crate) fn relative_error(
        &mut self,
        trace: &Trace,
        dt: f64,
        scratch: &mut JointSeries,
    ) -> Result<f64, StepError> {
        self.along(trace, dt, scratch)?;
        let (mut num, mut den) = (0.0, 0.0);
        for (dhat, want) in trace.dhat.iter().zip(scratch.iter()) {
            let (mut a, mut b) = (0.0, 0.0);
            for (x, w) in dhat.iter().zip(want) {
                a += (x - w) * (x - w);
                b += w * w;
            }
            num += a;
            den += b;
        }
        Ok((num / den).sqrt())
    }
}

impl std::fmt::Debug for MissingTorque {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MissingTorque")
            .field("dof", &self.q.len())
            .finish_non_exhaustive()
    }
}
