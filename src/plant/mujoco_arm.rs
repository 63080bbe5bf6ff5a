//! An arm given as MJCF, loaded once into MuJoCo: [`MujocoArm`], the factory of its plants, with
//! the plain-data [`ArmInfo`] read from the compiled model.

use std::path::Path;
use std::sync::{Arc, OnceLock};

use super::arm_check::{check_arm_model, ModelError};
use super::arm_info::{ArmInfo, JointInfo, Keyframe, LimitSource, Simulator, TorqueLimit};
use super::boundary::{BareLoop, InverseDynamics, Plant, PlantError, PlantFactory, PlantOptions};
use super::mujoco_plant::{MujocoBareLoop, MujocoInverse, MujocoPlant};
use crate::dynamics::ChainDescription;
use crate::mujoco::{self, Model, MujocoError};

/// The arm of section 4 (`models/two_link.xml`), built into the program so it runs from anywhere.
pub const BUILTIN_MODEL_XML: &str = include_str!("../../models/two_link.xml");

/// How the built-in model is named in messages and in `summary.json`.
pub const BUILTIN_MODEL_NAME: &str = "builtin:models/two_link.xml";

/// An MJCF arm loaded into MuJoCo, checked ([`check_arm_model`]) and timed to the control period:
/// the factory of its plants. Shared read-only by every plant and thread that runs on it.
#[derive(Debug)]
pub struct MujocoArm {
    model: Arc<Model>,
    /// The same arm without its motors' limits, made on first use.
    unlimited: OnceLock<Option<Arc<Model>>>,
    info: ArmInfo,
}

/// Loads the plant model (`None`: the built-in arm), checks it with [`check_arm_model`], and sets
/// its timestep to the control period `dt` (s), so that one plant step is one control sample.
///
/// # Errors
/// MuJoCo cannot read or compile the file, or it is not an arm ([`check_arm_model`]).
pub fn load_arm(path: Option<&Path>, dt: f64) -> Result<MujocoArm, ModelError> {
    match path {
        Some(p) => {
            let model = Model::from_xml_file(p)?;
            // MuJoCo read the file; its bytes are read once more for the hash (bounded, as MuJoCo
            // was: from_xml_file refuses anything larger).
            let sha = crate::files::read_bounded(p, mujoco::MAX_MODEL_BYTES, "a model file")
                .ok()
                .map(|bytes| sha256_hex(&bytes));
            MujocoArm::new(model, p.display().to_string(), sha, dt)
        }
        None => load_arm_xml("two_link.xml", BUILTIN_MODEL_XML, BUILTIN_MODEL_NAME, dt),
    }
}

/// As [`load_arm`], for an MJCF document held in memory (a built-in plant): `file_name` is its
/// name in MuJoCo's virtual file system, `display_name` how messages name it.
///
/// # Errors
/// As [`load_arm`].
pub fn load_arm_xml(
    file_name: &str,
    xml: &str,
    display_name: &str,
    dt: f64,
) -> Result<MujocoArm, ModelError> {
    MujocoArm::new(
        Model::from_xml_str(file_name, xml)?,
        display_name.to_string(),
        Some(sha256_hex(xml.as_bytes())),
        dt,
    )
}

/// SHA-256 of `bytes`, lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    use std::fmt::Write as _;
    let mut out = String::with_capacity(64);
    for b in Sha256::digest(bytes) {
        let _ = write!(out, "{b:02x}");
    }
    out
}

impl MujocoArm {
    fn new(
        mut model: Model,
        name: String,
        sha256: Option<String>,
        dt: f64,
    ) -> Result<MujocoArm, ModelError> {
        let chain = check_arm_model(&model).map_err(|reason| ModelError::NotAnArm {
            path: name.clone(),
            reason,
        })?;
        model.set_timestep(dt);
        let info = ArmInfo {
            name,
            sha256,
            simulator: Simulator {
                name: "MuJoCo".into(),
                version: mujoco::version_string(),
            },
            dt,
            joints: joints(&model, &chain),
            keyframes: keyframes(&model),
            load_warning: model.load_warning().map(str::to_string),
            chain: Some(chain),
        };
        Ok(MujocoArm {
            model: Arc::new(model),
            unlimited: OnceLock::new(),
            info,
        })
    }

    /// The compiled model.
    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }

    /// The model plants are made from: the arm's own, or its copy without motor limits.
    fn model_for(&self, options: PlantOptions) -> Result<Arc<Model>, PlantError> {
        if options.motor_limits {
            return Ok(Arc::clone(&self.model));
        }
        self.unlimited
            .get_or_init(|| self.model.without_actuator_limits().ok().map(Arc::new))
            .clone()
            .ok_or_else(|| {
                self.simulator_error(MujocoError::OutOfMemory {
                    what: "a copy of the model",
                })
            })
    }

    fn simulator_error(&self, e: MujocoError) -> PlantError {
        PlantError::Simulator {
            arm: self.info.name.clone(),
            source: Box::new(e),
        }
    }
}

/// Every joint with its name, kind, range and its motor's limits (actuator j drives joint j: the
/// arm check made sure of it).
fn joints(model: &Model, chain: &ChainDescription) -> Vec<JointInfo> {
    let names = model.joint_names();
    let ranges = model.joint_ranges();
    let actuators = model.actuators();
    chain
        .bodies
        .iter()
        .filter_map(|b| b.joint.as_ref())
        .enumerate()
        .map(|(j, joint)| {
            let torque_limit = match actuators.get(j).map(|a| (a.ctrl_range, a.force_range)) {
                Some((Some(_), Some(_))) => LimitSource::CtrlrangeAndForcerange,
                Some((Some(_), None)) => LimitSource::Ctrlrange,
                Some((None, Some(_))) => LimitSource::Forcerange,
                _ => LimitSource::None,
            };
            JointInfo {
                name: names[j].clone(),
                kind: joint.kind,
                range: ranges[j],
                torque_limit: TorqueLimit {
                    range: actuators.get(j).and_then(|a| a.torque_range()),
                    source: torque_limit,
                },
            }
        })
        .collect()
}

/// The model's keyframes as joint positions and velocities (nq = nv = n for an arm).
fn keyframes(model: &Model) -> Vec<Keyframe> {
    model
        .keyframes()
        .into_iter()
        .map(|k| Keyframe {
            name: k.name,
            q: k.qpos,
            qd: k.qvel,
        })
        .collect()
}

impl PlantFactory for MujocoArm {
    fn info(&self) -> &ArmInfo {
        &self.info
    }

    fn plant(&self, options: PlantOptions) -> Result<Box<dyn Plant>, PlantError> {
        let plant = MujocoPlant::of_checked(self.model_for(options)?)
            .map_err(|e| self.simulator_error(e))?;
        Ok(Box::new(plant))
    }

    fn inverse_dynamics(&self) -> Result<Box<dyn InverseDynamics>, PlantError> {
        let inverse =
            MujocoInverse::new(Arc::clone(&self.model)).map_err(|e| self.simulator_error(e))?;
        Ok(Box::new(inverse))
    }

    fn bare_loop(&self) -> Result<Box<dyn BareLoop>, PlantError> {
        let bare =
            MujocoBareLoop::new(Arc::clone(&self.model)).map_err(|e| self.simulator_error(e))?;
        Ok(Box::new(bare))
    }

    fn mujoco_model(&self) -> Option<&Arc<Model>> {
        Some(&self.model)
    }
}

#[cfg(test)]
mod tests {
    use super::sha256_hex;

    /// The FIPS 180-2 test vector.
    #[test]
    fn sha256_of_abc() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
