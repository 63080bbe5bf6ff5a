//! Whether a compiled MuJoCo model holds an arm the controller can drive, and every reason it
//! does not.

use std::collections::HashMap;

use super::drive::{drive_chain, DrivenChain};
use crate::dynamics::ChainDescription;
use crate::mujoco::{Model, MujocoError};

/// Why a compiled model is not an arm the controller can drive: every problem found, each naming
/// the body, joint, tendon, equality or actuator by name with MuJoCo's id beside it, and the way
/// out.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ArmError {
    /// The problems, in the order they were found.
    pub problems: Vec<String>,
}

/// Most problems a message lists (a model of thousands of tendons lists the first ones).
const MAX_LISTED: usize = 10;

impl std::fmt::Display for ArmError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.problems.as_slice() {
            [one] => f.write_str(one),
            all => {
                write!(f, "{} problems:", all.len())?;
                for (i, p) in all.iter().take(MAX_LISTED).enumerate() {
                    let sep = if i == 0 { "" } else { ";" };
                    write!(f, "{sep} ({}) {p}", i + 1)?;
                }
                match all.len().saturating_sub(MAX_LISTED) {
                    0 => Ok(()),
                    more => write!(f, "; and {more} more of these kinds"),
                }
            }
        }
    }
}

impl std::error::Error for ArmError {}

/// Checks that `model`'s joints make an arm the controller can drive: hinge and slide joints in
/// one fixed-base chain, no tendon or equality constraint on them, no actuator acting on them
/// other than through a joint, and torque limits (if any) below and above zero. The joints'
/// own actuators, whatever their kind, are switched off for a run or made the torque motor
/// ([`crate::plant::DriveKind`]).
///
/// Returns the model's chain ([`super::chain_description`]).
///
/// # Errors
/// Every reason it is not so, at once.
pub fn check_arm_model(model: &Model) -> Result<ChainDescription, ArmError> {
    drive_and_describe(model, None, &HashMap::new()).map(|(chain, _)| chain)
}

/// The chain of `model` the controller drives (`selection`, or every joint), as a description
/// and as the drive of each joint; `efforts` are a URDF's effort limits by joint name.
pub(crate) fn drive_and_describe(
    model: &Model,
    selection: Option<&[String]>,
    efforts: &HashMap<String, f64>,
) -> Result<(ChainDescription, DrivenChain), ArmError> {
    let driven =
        drive_chain(model, selection, efforts).map_err(|problems| ArmError { problems })?;
    let chain = super::chain_loader::chain_of(model, &driven).map_err(|e| ArmError {
        problems: vec![e.to_string()],
    })?;
    Ok((chain, driven))
}

/// Why a plant model could not be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// MuJoCo could not read or compile it.
    #[error(transparent)]
    Mujoco(#[from] MujocoError),
    /// It compiled, but it is not an arm the controller can drive.
    #[error("{path}: not an arm this controller can drive: {reason}")]
    NotAnArm {
        /// The file.
        path: String,
        /// Every reason.
        #[source]
        reason: ArmError,
    },
    /// A socket plant was asked for without the nominal model that describes it.
    #[error(
        "plant.socket needs nominal.model: the tool knows a plant in another process only by \
         its nominal model (an MJCF, URDF or .json chain file of the plant's joints)"
    )]
    SocketWithoutNominal,
    /// A JSON chain description could not be read or is not valid (the message names the file).
    #[error(transparent)]
    Chain(#[from] crate::dynamics::ChainError),
    /// A URDF file's joint limits could not be read.
    #[error("{path}: {what}")]
    Urdf {
        /// The file.
        path: String,
        /// What was wrong.
        what: String,
    },
}
