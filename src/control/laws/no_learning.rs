//! A law that never learns: d̂ stays 0 (the baselines).

use nalgebra::DMatrix;

use crate::control::learning::{Learned, LearningError, LearningLaw, UpdateInput};
use crate::dynamics::NominalModel;

/// A law that never learns.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoLearning;

impl LearningLaw for NoLearning {
    fn update(
        &mut self,
        _: &UpdateInput<'_>,
        _: &mut dyn NominalModel,
        delta: &mut DMatrix<f64>,
    ) -> Result<Learned, LearningError> {
        delta.fill(0.0);
        Ok(Learned::default())
    }

    fn learns(&self) -> bool {
        false
    }
}
