//! Law (17): Δ = η z with z = ė + σe (also Arimoto's PD-type update, on a PD loop).

use nalgebra::{DMatrix, DVector};

use crate::control::learning::{Learned, LearningError, LearningLaw, UpdateInput};
use crate::dynamics::NominalModel;

/// Law (17): Δ(t_s) = η (ė(t_s) + σ e(t_s)), per joint.
#[derive(Debug, Clone)]
pub struct PaperLaw {
    /// η per joint, N·m·s/rad.
    pub eta: DVector<f64>,
    /// σ per joint, 1/s.
    pub sigma: DVector<f64>,
}

impl LearningLaw for PaperLaw {
    fn update(
        &mut self,
        input: &UpdateInput<'_>,
        _: &mut dyn NominalModel,
        delta: &mut DMatrix<f64>,
    ) -> Result<Learned, LearningError> {
        let r = input.record;
        for s in 0..delta.ncols() {
            for j in 0..delta.nrows() {
                delta[(j, s)] = (r.ed[(j, s)] + r.e[(j, s)] * self.sigma[j]) * self.eta[j];
            }
        }
        Ok(Learned::default())
    }
}
