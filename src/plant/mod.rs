//! The simulator boundary: the plants the controller can drive, and the arms they are made from.
//!
//! Loading an arm happens once: [`load_arm`] compiles an MJCF file with MuJoCo and returns a
//! [`MujocoArm`], whose [`ArmInfo`] is the plain data every layer above needs (joints, ranges,
//! motor limits and where each came from, the chain, keyframes, the file's SHA-256) and which makes
//! [`Plant`]s as the runs need them ([`PlantFactory`]). [`AnalyticArm`] is the same for an arm
//! whose physics is a nominal model integrated by RK4, with no simulator at all. Nothing above
//! this module names `mujoco::Model`; studies, analyses and sweeps take a factory, so each runs on
//! any plant.

mod analytic;
mod arm_check;
mod arm_info;
mod boundary;
mod catalog;
mod chain_file;
mod chain_loader;
mod drive;
mod mujoco_arm;
mod mujoco_plant;
pub mod socket;
mod urdf;

pub use analytic::{AnalyticArm, AnalyticPlant};
pub use arm_check::{check_arm_model, ArmError, ModelError};
pub use arm_info::{ArmInfo, DriveKind, JointInfo, Keyframe, LimitSource, Simulator, TorqueLimit};
pub use boundary::{
    BareLoop, InverseDynamics, Plant, PlantError, PlantFactory, PlantLost, PlantOptions,
    PlantWarning, StepError,
};
pub use catalog::{PlantVariant, PLANTS};
pub use chain_file::{read_chain_file, ChainFileError};
pub use chain_loader::{chain_description, NotASerialChain};
pub use mujoco_arm::{
    load_arm, load_arm_chain, load_arm_xml, sha256_hex, MujocoArm, BUILTIN_MODEL_NAME,
    BUILTIN_MODEL_XML,
};
pub use mujoco_plant::MujocoPlant;
pub use urdf::UrdfError;
