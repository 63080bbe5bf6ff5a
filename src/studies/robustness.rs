//! The robustness study: one scenario on several plants the controller does not know, with its
//! disturbance and without it; the controller keeps the scenario's nominal model on every plant.

use std::path::PathBuf;
use std::sync::Arc;

use rayon::prelude::*;
use serde::Serialize;

use crate::experiment::Status;
use crate::mujoco::Model;
use crate::plant::{load_arm_model, ModelError, PlantVariant, PLANTS};
use crate::scenario::ValidScenario;
use crate::studies::compare::CHECKPOINTS;
use crate::study::{self, DhatCheck, RunError, Study};

/// A plant of the study: built in (`models/plants/`), or an MJCF file.
#[derive(Debug, Clone)]
pub enum PlantCase {
    /// One of [`PLANTS`].
    Builtin(&'static PlantVariant),
    /// A file.
    File(PathBuf),
}

impl PlantCase {
    /// Its name in the table: the built-in name, or the file's stem.
    pub fn name(&self) -> String {
        match self {
            PlantCase::Builtin(v) => v.name.to_string(),
            PlantCase::File(p) => p
                .file_stem()
                .map_or_else(|| p.display().to_string(), |s| s.to_string_lossy().into()),
        }
    }

    /// What it is: the built-in description, or the file's path.
    pub fn description(&self) -> String {
        match self {
            PlantCase::Builtin(v) => v.description.to_string(),
            PlantCase::File(p) => p.display().to_string(),
        }
    }

    /// The compiled and checked model with timestep `dt` (s).
    ///
    /// # Errors
    /// The file cannot be read or is not an arm.
    pub fn load(&self, dt: f64) -> Result<Arc<Model>, ModelError> {
        match self {
            PlantCase::Builtin(v) => v.load(dt),
            PlantCase::File(p) => load_arm_model(Some(p), dt),
        }
    }
}

/// Why the study could not start or a run could not.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RobustnessError {
    /// A plant could not be loaded.
    #[error(transparent)]
    Load(#[from] ModelError),
    /// The built-in plants are two-link arms and the scenario's plant is not.
    #[error(
        "the built-in plants are two-link arms and this scenario's plant has {joints} joints: \
         give its plants (e.g. mj_ilc robustness --plants FILE...)"
    )]
    NoPlantsFor {
        /// The scenario's plant's joints.
        joints: usize,
    },
    /// The scenario with the nominal model fixed to its plant is not valid.
    #[error(transparent)]
    Scenario(#[from] crate::scenario::InvalidValue),
    /// The scenario does not fit a plant.
    #[error("plant {plant}: {source}")]
    Run {
        /// The plant's description.
        plant: String,
        /// Why.
        source: RunError,
    },
}

/// One line of the study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobustnessRow {
    /// The plant's name.
    pub plant: String,
    /// What it is.
    pub description: String,
    /// `"on"` (the scenario's d(t)) or `"off"`.
    pub disturbance: &'static str,
    /// `"completed"`, `"diverging"` or `"diverged"`.
    pub status: Status,
    /// (k, RMS error at k) at the checkpoints k = 1, 5, 10, 20, 100, 1000 that were run, rad.
    pub rms_at: Vec<(usize, f64)>,
    /// The last iteration's RMS error, rad.
    pub rms_error_last: f64,
    /// Last over first RMS error.
    pub ratio: f64,
    /// The iteration with the smallest RMS error.
    pub best_k: Option<usize>,
    /// Its RMS error, rad.
    pub best_rms_error: Option<f64>,
    /// The largest growth of the RMS error over its smallest earlier value.
    pub max_growth: f64,
    /// max |e_j| of the last iteration, per joint, rad.
    pub max_abs_error_last: Option<Vec<f64>>,
    /// The last iteration's `dhat_error` (checked with [`DhatCheck::Sparse`], which always
    /// checks the last iteration); `None` if that iteration diverged.
    pub dhat_error_last: Option<f64>,
    /// Samples of the last iteration at which the controller saturated a joint's torque, summed
    /// over the joints (0 without limits).
    pub saturated_last: u32,
    /// The RMS error of every iteration, rad.
    pub rms_error: Vec<f64>,
}

/// The study, checked: every plant loads and fits the scenario, and the nominal model is fixed.
#[derive(Debug, Clone)]
pub struct Robustness {
    base: ValidScenario,
    plants: Vec<(PlantCase, Arc<Model>)>,
}

impl Robustness {
    /// The study of `base` on `plants` (empty: the built-in plants, for a two-link scenario). For
    /// a plant of n ≠ 2 joints without `nominal.model`, the scenario's own plant becomes the
    /// nominal model, so the controller's model stays the same on every plant.
    ///
    /// # Errors
    /// A plant that cannot be loaded or does not fit the scenario; no plants for an n-joint arm.
    ///
    /// ```
    /// use mj_ilc::experiment::Status;
    /// use mj_ilc::plant::PlantVariant;
    /// use mj_ilc::scenario::Scenario;
    /// use mj_ilc::studies::robustness::{PlantCase, Robustness};
    ///
    /// let base = Scenario { iterations: 2, ..Default::default() }.validate()?;
    /// let plants = ["nominal", "payload"]
    ///     .map(|name| PlantCase::Builtin(PlantVariant::find(name).unwrap()))
    ///     .to_vec();
    /// let study = Robustness::new(base, plants)?;
    /// let rows = study.run(&[true], &|| {})?; // with the disturbance on
    /// assert_eq!(rows.len(), 2);
    /// assert!(rows.iter().all(|r| r.status == Status::Completed));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(base: ValidScenario, plants: Vec<PlantCase>) -> Result<Self, RobustnessError> {
        let own = load_arm_model(base.plant.model.as_deref(), base.dt)?;
        let plants = if plants.is_empty() {
            if own.nv() != 2 {
                return Err(RobustnessError::NoPlantsFor { joints: own.nv() });
            }
            PLANTS.iter().map(PlantCase::Builtin).collect()
        } else {
            plants
        };
        let base = if base.nominal.model.is_none() && own.nv() != 2 {
            let mut s = base.into_inner();
            s.nominal.model = s.plant.model.clone();
            s.validate()?
        } else {
            base
        };
        let mut loaded = Vec::with_capacity(plants.len());
        for p in plants {
            let model = p.load(base.dt)?;
            study::pieces(&base, &model).map_err(|source| RobustnessError::Run {
                plant: p.description(),
                source,
            })?;
            loaded.push((p, model));
        }
        Ok(Robustness {
            base,
            plants: loaded,
        })
    }

    /// The number of plants.
    pub fn plant_count(&self) -> usize {
        self.plants.len()
    }

    /// The scenario every plant runs (with the nominal model fixed).
    pub fn scenario(&self) -> &ValidScenario {
        &self.base
    }

    /// Runs every plant with the disturbance on and/or off (`cases`), in parallel; `on_run` is
    /// called as each run ends. Rows in plant order, then case order.
    ///
    /// # Errors
    /// A run that could not start (not expected after [`Robustness::new`]).
    pub fn run(
        &self,
        cases: &[bool],
        on_run: &(dyn Fn() + Sync),
    ) -> Result<Vec<RobustnessRow>, RobustnessError> {
        let jobs: Vec<(&PlantCase, &Arc<Model>, bool)> = self
            .plants
            .iter()
            .flat_map(|(p, m)| cases.iter().map(move |&on| (p, m, on)))
            .collect();
        jobs.par_iter()
            .map(|&(plant, model, on)| {
                let fail = |source| RobustnessError::Run {
                    plant: plant.description(),
                    source,
                };
                let scenario = self
                    .base
                    .with(|s| {
                        s.plant.model = None;
                        if !on {
                            s.disturbance.scale = 0.0;
                        }
                    })
                    .map_err(|e| fail(e.into()))?;
                let result = study::run(&scenario, model, DhatCheck::Sparse, &mut |_, _| {})
                    .map_err(fail)?;
                on_run();
                Ok(row(plant, on, &result))
            })
            .collect()
    }
}

fn row(plant: &PlantCase, disturbance_on: bool, study: &Study) -> RobustnessRow {
    let its = &study.outcome.iterations;
    let rms: Vec<f64> = its.iter().map(|s| s.rms_error).collect();
    let first = rms.first().copied().unwrap_or(f64::NAN);
    let last = rms.last().copied().unwrap_or(f64::NAN);
    let best = study.outcome.best();
    RobustnessRow {
        plant: plant.name(),
        description: plant.description(),
        disturbance: if disturbance_on { "on" } else { "off" },
        status: study.outcome.status(),
        rms_at: CHECKPOINTS
            .iter()
            .filter(|&&k| k <= rms.len())
            .map(|&k| (k, rms[k - 1]))
            .collect(),
        rms_error_last: last,
        ratio: last / first,
        best_k: best.map(|b| b.0),
        best_rms_error: best.map(|b| b.1),
        max_growth: study.outcome.max_growth(),
        max_abs_error_last: its.last().map(|s| s.max_abs_error.to_vec()),
        dhat_error_last: study.dhat_error.last().copied().flatten(),
        saturated_last: its.last().map_or(0, |s| s.saturated_samples.iter().sum()),
        rms_error: rms,
    }
}
