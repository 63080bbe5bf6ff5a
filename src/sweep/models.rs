//! The plants of a sweep's cases, each loaded once and shared, and running one case on its plant.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

use rayon::prelude::*;

use super::spec::Case;
use crate::experiment::{IterationStats, Trace};
use crate::plant::{load_arm, ModelError, PlantFactory};
use crate::scenario::ValidScenario;
use crate::studies::checked_run::{self, CheckedRun, DhatCheck, RunError};

/// A plant file (`None`: the built-in arm) and a control period's bits.
type ArmKey = (Option<PathBuf>, u64);

/// An arm, or why its file could not be loaded.
type Loaded = Result<Arc<dyn PlantFactory>, Arc<ModelError>>;

/// The plant arms of a set of cases, each file loaded and checked once (per control period) and
/// shared read-only by every case and worker that runs on it.
#[derive(Debug, Default)]
pub struct Models {
    loaded: HashMap<ArmKey, Loaded>,
}

impl Models {
    /// Loads the plant of every case in `cases`, in parallel; a file that cannot be loaded is
    /// kept as its error, for the cases that use it to report.
    pub fn load<'a>(cases: impl IntoIterator<Item = &'a Case>) -> Models {
        let mut keys: Vec<ArmKey> = cases
            .into_iter()
            .map(|c| (c.scenario.plant.model.clone(), c.scenario.dt.to_bits()))
            .collect();
        keys.sort();
        keys.dedup();
        let loaded = keys
            .into_par_iter()
            .map(|key| {
                let arm = load_arm(key.0.as_deref(), f64::from_bits(key.1))
                    .map(|a| Arc::new(a) as Arc<dyn PlantFactory>)
                    .map_err(Arc::new);
                (key, arm)
            })
            .collect();
        Models { loaded }
    }

    /// The plant arm of `scenario`.
    ///
    /// # Errors
    /// Its file could not be loaded (the message names it), or it was not among the cases loaded.
    pub fn get(&self, scenario: &ValidScenario) -> Result<&Arc<dyn PlantFactory>, CaseError> {
        let key = (scenario.plant.model.clone(), scenario.dt.to_bits());
        match self.loaded.get(&key) {
            Some(Ok(arm)) => Ok(arm),
            Some(Err(e)) => Err(CaseError::Model(Arc::clone(e))),
            None => Err(CaseError::NotLoaded),
        }
    }
}

/// Why a case could not run: its plant, or a scenario value that does not fit its plant.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CaseError {
    /// The plant file could not be loaded or is not an arm.
    #[error(transparent)]
    Model(Arc<ModelError>),
    /// The case's plant was not among those loaded.
    #[error("the plant of this case was not loaded")]
    NotLoaded,
    /// The run could not start on that plant.
    #[error(transparent)]
    Run(#[from] RunError),
}

/// Runs `case` on its plant from `models`, with the d̂ check of [`checked_run::run`] at the
/// iterations the main job checks ([`DhatCheck::default`]); `on_iteration` sees each iteration as
/// it ends. Returns the plant's arm and the run.
///
/// # Errors
/// The case's plant could not be loaded, or the case does not fit it.
pub fn run_case(
    case: &Case,
    models: &Models,
    on_iteration: &mut dyn FnMut(&IterationStats, &Trace),
) -> Result<(Arc<dyn PlantFactory>, CheckedRun), CaseError> {
    let arm = models.get(&case.scenario)?;
    let run = checked_run::run_scenario(
        &case.scenario,
        arm.as_ref(),
        DhatCheck::default(),
        on_iteration,
    )?;
    Ok((Arc::clone(arm), run))
}
