//! The plants of a sweep's cases, each loaded once and shared, and running one case on its plant.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

use rayon::prelude::*;

use super::spec::Case;
use crate::experiment::{IterationStats, Trace};
use crate::plant::socket::SocketAddress;
use crate::plant::{ModelError, PlantFactory};
use crate::scenario::{Scenario, ValidScenario};
use crate::studies::checked_run::{self, CheckedRun, DhatCheck, RunError};

/// What makes a case's plant: its file (`None`: the built-in arm), its chain's joints, a socket
/// with its timeout's bits and the nominal file that describes it, and a control period's bits.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
struct ArmKey {
    model: Option<PathBuf>,
    joints: Option<Vec<String>>,
    socket: Option<(SocketAddress, Option<u64>, Option<PathBuf>)>,
    dt: u64,
}

impl ArmKey {
    fn of(scenario: &Scenario) -> ArmKey {
        let p = &scenario.plant;
        ArmKey {
            model: p.model.clone(),
            joints: p.joints.clone(),
            socket: p.socket.clone().map(|address| {
                (
                    address,
                    p.timeout.map(f64::to_bits),
                    scenario.nominal.model.clone(),
                )
            }),
            dt: scenario.dt.to_bits(),
        }
    }
}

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
        let mut keys: Vec<(ArmKey, &Scenario)> = cases
            .into_iter()
            .map(|c| (ArmKey::of(&c.scenario), &*c.scenario))
            .collect();
        keys.sort_by(|a, b| a.0.cmp(&b.0));
        keys.dedup_by(|a, b| a.0 == b.0);
        let loaded = keys
            .into_par_iter()
            .map(|(key, scenario)| (key, scenario.load_plant().map_err(Arc::new)))
            .collect();
        Models { loaded }
    }

    /// The plant arm of `scenario`.
    ///
    /// # Errors
    /// Its file could not be loaded (the message names it), or it was not among the cases loaded.
    pub fn get(&self, scenario: &ValidScenario) -> Result<&Arc<dyn PlantFactory>, CaseError> {
        match self.loaded.get(&ArmKey::of(scenario)) {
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
    /// What the case leaves unsaid could not be decided for its arm.
    #[error(transparent)]
    Defaults(#[from] crate::analysis::arm_defaults::DefaultsError),
    /// The case with its arm's defaults is not a valid scenario.
    #[error(transparent)]
    Invalid(#[from] crate::scenario::InvalidValue),
    /// The run panicked: a bug of `mj_ilc`, kept to this case.
    #[error("mj_ilc panicked in this case's run (a bug; please report it): {message}")]
    Panicked {
        /// The panic's message.
        message: String,
    },
}

/// Runs `case` on its plant from `models`, with the d̂ check of [`checked_run::run`] at the
/// iterations the main job checks ([`DhatCheck::default`]); `on_iteration` sees each iteration as
/// it ends; what the case leaves unsaid is decided for its arm first
/// ([`crate::analysis::arm_defaults`]). Returns the plant's arm, the case's scenario as it ran and
/// the run.
///
/// A panic in the run is caught and returned as this case's error, so that it fails this case
/// alone (the plants are shared read-only, so no other case sees a half-done change).
///
/// # Errors
/// The case's plant could not be loaded, or the case does not fit it; the run panicked.
pub fn run_case(
    case: &Case,
    models: &Models,
    on_iteration: &mut dyn FnMut(&IterationStats, &Trace),
) -> Result<(Arc<dyn PlantFactory>, ValidScenario, CheckedRun), CaseError> {
    let arm = models.get(&case.scenario)?;
    let run = caught(|| {
        let (scenario, _) = crate::analysis::arm_defaults::fill(&case.scenario, arm.info(), false)?;
        let scenario = scenario.validate()?;
        let run =
            checked_run::run_scenario(&scenario, arm.as_ref(), DhatCheck::default(), on_iteration)?;
        Ok((scenario, run))
    })?;
    Ok((Arc::clone(arm), run.0, run.1))
}

/// `f()`, with a panic in it returned as [`CaseError::Panicked`].
fn caught<T>(f: impl FnOnce() -> Result<T, CaseError>) -> Result<T, CaseError> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).unwrap_or_else(|payload| {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "(no message)".into());
        Err(CaseError::Panicked { message })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_in_a_run_is_that_cases_error() {
        let e = caught::<()>(|| panic!("index out of bounds")).unwrap_err();
        assert!(
            matches!(&e, CaseError::Panicked { message } if message == "index out of bounds"),
            "{e}"
        );
        let e = caught::<()>(|| panic!("{}", 3)).unwrap_err();
        assert!(e.to_string().ends_with(": 3"), "{e}");
        assert_eq!(caught(|| Ok(5)).unwrap(), 5);
    }
}
