//! An arm given as MJCF, loaded once into MuJoCo: [`MujocoArm`], the factory of its plants, with
//! the plain-data [`ArmInfo`] read from the compiled model.

use std::collections::HashMap;
use std::path::Path;
use std::sync::{Arc, OnceLock};

use super::arm_check::{drive_and_describe, ModelError};
use super::arm_info::{ArmInfo, JointInfo, Keyframe, Simulator};
use super::boundary::{BareLoop, InverseDynamics, Plant, PlantError, PlantFactory, PlantOptions};
use super::drive::DrivenChain;
use super::mujoco_plant::{MujocoBareLoop, MujocoInverse, MujocoPlant};
use crate::mujoco::{self, Model, MujocoError};

/// The arm of section 4 (`models/two_link.xml`), built into the program so it runs from anywhere.
pub const BUILTIN_MODEL_XML: &str = include_str!("../../models/two_link.xml");

/// How the built-in model is named in messages and in `summary.json`.
pub const BUILTIN_MODEL_NAME: &str = "builtin:models/two_link.xml";

/// An MJCF arm loaded into MuJoCo, checked ([`super::check_arm_model`]) and timed to the control period:
/// the factory of its plants. Shared read-only by every plant and thread that runs on it.
#[derive(Debug)]
pub struct MujocoArm {
    model: Arc<Model>,
    /// The same arm without its motors' limits, made on first use.
    unlimited: OnceLock<Option<Arc<Model>>>,
    /// The arm as published, its actuators as the file has them (timed to the control period),
    /// for plants that track references with its own servos.
    published: Arc<Model>,
    driven: Arc<DrivenChain>,
    info: ArmInfo,
}

/// Loads the plant model (`None`: the built-in arm), an MJCF or URDF file, with every joint
/// driven ([`load_arm_chain`]).
///
/// # Errors
/// As [`load_arm_chain`].
pub fn load_arm(path: Option<&Path>, dt: f64) -> Result<MujocoArm, ModelError> {
    load_arm_chain(path, None, dt)
}

/// Loads the plant model (`None`: the built-in arm), an MJCF or URDF file; hands the joints
/// `joints` (names, base to tip; `None`: every joint) to the controller
/// ([`super::check_arm_model`]: their own actuators made torque motors or switched off, the
/// torque limits read from the model, a URDF's efforts from its file); and sets the timestep to
/// the control period `dt` (s), so that one plant step is one control sample.
///
/// # Errors
/// MuJoCo cannot read or compile the file, a URDF's limits cannot be read, or the chain cannot
/// be driven (every reason at once).
pub fn load_arm_chain(
    path: Option<&Path>,
    joints: Option<&[String]>,
    dt: f64,
) -> Result<MujocoArm, ModelError> {
    let Some(p) = path else {
        return MujocoArm::new(
            Model::from_xml_str("two_link.xml", BUILTIN_MODEL_XML)?,
            Source {
                name: BUILTIN_MODEL_NAME.into(),
                sha256: Some(sha256_hex(BUILTIN_MODEL_XML.as_bytes())),
                joints,
                efforts: HashMap::new(),
            },
            dt,
        );
    };
    let model = Model::from_xml_file(p)?;
    let efforts = if super::urdf::is_urdf(p) {
        super::urdf::efforts(p).map_err(|e| ModelError::Urdf {
            path: p.display().to_string(),
            what: e.to_string(),
        })?
    } else {
        HashMap::new()
    };
    // MuJoCo read the file; its bytes are read once more for the hash (bounded, as MuJoCo
    // was: from_xml_file refuses anything larger).
    let sha256 = crate::files::read_bounded(p, mujoco::MAX_MODEL_BYTES, "a model file")
        .ok()
        .map(|bytes| sha256_hex(&bytes));
    let source = Source {
        name: p.display().to_string(),
        sha256,
        joints,
        efforts,
    };
    MujocoArm::new(model, source, dt)
}

/// Where a model came from, and which of its joints are driven.
struct Source<'a> {
    name: String,
    sha256: Option<String>,
    joints: Option<&'a [String]>,
    efforts: HashMap<String, f64>,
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
        Source {
            name: display_name.to_string(),
            sha256: Some(sha256_hex(xml.as_bytes())),
            joints: None,
            efforts: HashMap::new(),
        },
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
    fn new(mut model: Model, source: Source<'_>, dt: f64) -> Result<MujocoArm, ModelError> {
        let (chain, driven) =
            drive_and_describe(&model, source.joints, &source.efforts).map_err(|reason| {
                ModelError::NotAnArm {
                    path: source.name.clone(),
                    reason,
                }
            })?;
        model.set_timestep(dt);
        let published = Arc::new(model.try_clone()?);
        driven.apply(&mut model);
        let info = ArmInfo {
            name: source.name,
            sha256: source.sha256,
            selection: source.joints.map(<[String]>::to_vec),
            simulator: Simulator {
                name: "MuJoCo".into(),
                version: mujoco::version_string(),
            },
            dt,
            joints: joints(&model, &driven),
            keyframes: keyframes(&model, &driven),
            load_warning: model.load_warning().map(str::to_string),
            chain: Some(chain),
        };
        Ok(MujocoArm {
            model: Arc::new(model),
            unlimited: OnceLock::new(),
            published,
            driven: Arc::new(driven),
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

    /// A plant of the arm as published, tracking references with the position servo of every
    /// chain joint.
    fn servo_plant(&self) -> Result<Box<dyn Plant>, PlantError> {
        let joints = &self.driven.joints;
        let servos: Vec<(usize, f64)> = joints.iter().filter_map(|j| j.servo).collect();
        if servos.len() != joints.len() {
            let without: Vec<&str> = joints
                .iter()
                .filter(|j| j.servo.is_none())
                .map(|j| j.name.as_str())
                .collect();
            return Err(PlantError::Mismatch {
                arm: self.info.name.clone(),
                what: format!(
                    "learning.output \"reference\" needs one position servo (MJCF <position>, \
                     no activation dynamics) on every joint the controller drives; none on {}",
                    without.join(", ")
                ),
            });
        }
        let plant = MujocoPlant::with_servos(
            Arc::clone(&self.published),
            Arc::clone(&self.driven),
            servos,
        )
        .map_err(|e| self.simulator_error(e))?;
        Ok(Box::new(plant))
    }

    fn simulator_error(&self, e: MujocoError) -> PlantError {
        PlantError::Simulator {
            arm: self.info.name.clone(),
            source: Box::new(e),
        }
    }
}

/// Every joint of the chain with its name, kind, range, drive and limits.
fn joints(model: &Model, driven: &DrivenChain) -> Vec<JointInfo> {
    let ranges = model.joint_ranges();
    let kinds = model.joint_kinds();
    driven
        .joints
        .iter()
        .map(|j| JointInfo {
            name: j.name.clone(),
            kind: if kinds[j.id] == mujoco::JointKind::Slide {
                crate::dynamics::JointKind::Slide
            } else {
                crate::dynamics::JointKind::Hinge
            },
            range: ranges[j.id],
            torque_limit: j.limit,
            drive: j.kind,
            actuators: j.actuators.clone(),
        })
        .collect()
}

/// The model's keyframes as the chain's joint positions and velocities.
fn keyframes(model: &Model, driven: &DrivenChain) -> Vec<Keyframe> {
    model
        .keyframes()
        .into_iter()
        .map(|k| Keyframe {
            name: k.name,
            q: driven.joints.iter().map(|j| k.qpos[j.qpos]).collect(),
            qd: driven.joints.iter().map(|j| k.qvel[j.dof]).collect(),
        })
        .collect()
}

impl PlantFactory for MujocoArm {
    fn info(&self) -> &ArmInfo {
        &self.info
    }

    fn plant(&self, options: PlantOptions) -> Result<Box<dyn Plant>, PlantError> {
        if options.servos {
            return self.servo_plant();
        }
        let plant = MujocoPlant::of_checked(
            self.model_for(options)?,
            Arc::clone(&self.driven),
            options.motor_limits,
        )
        .map_err(|e| self.simulator_error(e))?;
        Ok(Box::new(plant))
    }

    fn inverse_dynamics(&self) -> Result<Box<dyn InverseDynamics>, PlantError> {
        let inverse = MujocoInverse::new(Arc::clone(&self.model), Arc::clone(&self.driven))
            .map_err(|e| self.simulator_error(e))?;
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

    fn whole_configuration(&self, q: &[f64]) -> Option<Vec<f64>> {
        let joints = &self.driven.joints;
        let whole =
            self.model.nq() == joints.len() && joints.iter().enumerate().all(|(k, j)| j.qpos == k);
        if whole {
            return None;
        }
        let mut out = self.model.qpos0();
        for (j, &v) in joints.iter().zip(q) {
            out[j.qpos] = v;
        }
        Some(out)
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
