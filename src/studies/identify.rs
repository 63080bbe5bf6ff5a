//! `mj_ilc identify` as a study: the nominal model file and the logs in, the identified
//! parameters, the fits and the identified model's MJCF out (written by the report layer).

use std::path::Path;

use nalgebra::{DMatrix, DVector};

use crate::dynamics::RigidBodyModel;
use crate::identification::{
    self, mjcf, Fit, Identification, IdentifyError, LogData, Samples, PER_JOINT,
};
use crate::plant::{load_arm, ArmInfo, ModelError, PlantFactory};

/// Why an identification cannot be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IdentifyStudyError {
    /// The nominal model cannot be loaded.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The nominal model does not describe its chain (a socket plant).
    #[error("{0}: the model does not describe its rigid-body chain")]
    NoChain(String),
    /// The logs' sampling periods differ.
    #[error(
        "{log}: dt = {dt} s, but {first} has dt = {first_dt} s; give logs of one sampling period"
    )]
    Period {
        /// The log.
        log: String,
        /// Its period.
        dt: f64,
        /// The first log.
        first: String,
        /// Its period.
        first_dt: f64,
    },
    /// A log is too short for the filter.
    #[error(transparent)]
    Identify(#[from] IdentifyError),
    /// The logs together cannot identify the model.
    #[error("{logs}: {source}")]
    Logs {
        /// The logs, comma-separated.
        logs: String,
        /// Why.
        #[source]
        source: IdentifyError,
    },
    /// The identified model is not one MuJoCo accepts (a defect: the parameters are consistent
    /// by construction).
    #[error("the identified model does not load: {0}")]
    Written(String),
}

/// The fits on one log.
#[derive(Debug, Clone, PartialEq)]
pub struct LogFits {
    /// The log's path.
    pub log: String,
    /// Whether it was held out (`--validate`).
    pub validation: bool,
    /// The identified (physically consistent) model's fit.
    pub identified: Fit,
    /// The least-squares base parameters' fit.
    pub least_squares: Fit,
    /// The nominal file's fit.
    pub nominal: Fit,
    /// Its equations' data.
    pub samples: Samples,
    /// The identified model's torque at each instant.
    pub predicted: DMatrix<f64>,
    /// The nominal file's torque at each instant.
    pub nominal_predicted: DMatrix<f64>,
}

/// What an identification gives.
#[derive(Debug, Clone)]
pub struct Identified {
    /// The nominal model.
    pub nominal: ArmInfo,
    /// The identification.
    pub result: Identification,
    /// Per log: the fits.
    pub fits: Vec<LogFits>,
    /// The identified model, MJCF.
    pub mjcf: String,
    /// The logs' sampling period, s.
    pub dt: f64,
    /// The filter's window, s.
    pub window: f64,
    /// The joints' names.
    pub joints: Vec<String>,
    /// The links' names.
    pub links: Vec<String>,
}

/// The nominal model `nominal` (MJCF or URDF) as identification needs it: its joints and its
/// chain.
///
/// # Errors
/// It cannot be loaded, or does not describe its chain.
pub fn nominal_model(nominal: &Path) -> Result<(ArmInfo, RigidBodyModel), IdentifyStudyError> {
    let info = load_arm(Some(nominal), 0.001)?.info().clone();
    let chain = info
        .chain
        .clone()
        .ok_or_else(|| IdentifyStudyError::NoChain(nominal.display().to_string()))?;
    let model = RigidBodyModel::new(&chain)
        .map_err(|e| IdentifyStudyError::NoChain(format!("{}: {e}", nominal.display())))?;
    Ok((info, model))
}

/// Identifies the model of `nominal` (MJCF or URDF) from the logs `data` (at least one),
/// holding out `held`, with a differentiating filter of `window` s.
///
/// # Errors
/// [`IdentifyStudyError`].
pub fn identify(
    nominal: &Path,
    data: &[LogData],
    held: Option<LogData>,
    window: f64,
) -> Result<Identified, IdentifyStudyError> {
    let (info, mut model) = nominal_model(nominal)?;
    let chain = model.description().clone();
    let n = info.dof();
    let joints: Vec<String> = info.joints.iter().map(|j| j.name.clone()).collect();
    let Some(first) = data.first() else {
        return Err(IdentifyError::TooFewEquations {
            equations: 0,
            parameters: 0,
        }
        .into());
    };
    for d in data.iter().chain(&held) {
        if (d.dt - first.dt).abs() > 1e-9 * first.dt {
            return Err(IdentifyStudyError::Period {
                log: d.name.clone(),
                dt: d.dt,
                first: first.name.clone(),
                first_dt: first.dt,
            });
        }
    }
    let samples = identification::equations(data, window)?;
    let held_samples = identification::equations(held.as_slice(), window)?;
    let result = identification::identify(&mut model, &samples, &joints).map_err(|source| {
        IdentifyStudyError::Logs {
            logs: data
                .iter()
                .map(|d| d.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
            source,
        }
    })?;
    let mut least = DVector::zeros(PER_JOINT * n);
    for (i, &c) in result.base.kept.iter().enumerate() {
        least[c] = result.estimate[i];
    }
    let mut fits = Vec::new();
    let all = samples.iter().map(|s| (s, false));
    for ((s, validation), name) in all
        .chain(held_samples.iter().map(|s| (s, true)))
        .zip(data.iter().chain(&held).map(|d| d.name.clone()))
    {
        let predicted = identification::predict(&mut model, &result.consistent.parameters, s);
        let nominal_predicted = identification::predict(&mut model, &result.nominal, s);
        let least_predicted = identification::predict(&mut model, &least, s);
        fits.push(LogFits {
            log: name,
            validation,
            identified: identification::fit(&s.tau, &predicted),
            least_squares: identification::fit(&s.tau, &least_predicted),
            nominal: identification::fit(&s.tau, &nominal_predicted),
            samples: s.clone(),
            predicted,
            nominal_predicted,
        });
    }
    let limits: Vec<mjcf::JointLimits> = info
        .joints
        .iter()
        .map(|j| mjcf::JointLimits {
            name: j.name.clone(),
            range: j.range,
            torque: j.torque_limit.range,
        })
        .collect();
    let frames = model.link_frames();
    let text = mjcf::identified_mjcf(
        &frames,
        &result.consistent.parameters,
        &limits,
        chain.gravity,
        first.dt,
        &nominal.display().to_string(),
    )
    .ok_or_else(|| IdentifyStudyError::Written("a link's mass is not positive".into()))?;
    crate::plant::load_arm_xml("identified.xml", &text, "identified.xml", first.dt)
        .map_err(|e| IdentifyStudyError::Written(e.to_string()))?;
    Ok(Identified {
        nominal: info,
        result,
        fits,
        mjcf: text,
        dt: first.dt,
        window,
        joints,
        links: frames.into_iter().map(|f| f.name).collect(),
    })
}
