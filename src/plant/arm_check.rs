//! Whether a compiled MuJoCo model is an arm the controller can drive.

use crate::dynamics::ChainDescription;
use crate::mujoco::{JointKind, Model, MujocoError};

/// Why a compiled model is not an arm the controller can drive; each says what it has instead.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ArmError {
    /// Not n ≥ 1 hinge or slide joints of one degree of freedom each.
    #[error(
        "expected a serial arm of hinge and slide joints only (n >= 1, nq = nv = n), found \
         {found} joint(s) {kinds:?} with nq = {nq}, nv = {nv}"
    )]
    Joints {
        /// Number of joints.
        found: usize,
        /// Their kinds.
        kinds: Vec<JointKind>,
        /// Generalised positions.
        nq: usize,
        /// Degrees of freedom.
        nv: usize,
    },
    /// The joints do not form one fixed-base chain.
    #[error(transparent)]
    NotASerialChain(#[from] super::chain_loader::NotASerialChain),
    /// Not one actuator per joint.
    #[error("expected {expected} actuators (one torque motor per joint), found {found}")]
    ActuatorCount {
        /// n.
        expected: usize,
        /// Actuators in the model.
        found: usize,
    },
    /// An actuator with another transmission than a joint.
    #[error("actuator '{actuator}' does not act on a joint")]
    NotOnAJoint {
        /// Its name.
        actuator: String,
    },
    /// Actuator j does not drive joint j.
    #[error(
        "actuator {expected} '{actuator}' drives joint {joint} but must drive joint {expected}: \
         actuator k drives joint k (MuJoCo's ids, from 0)"
    )]
    WrongJoint {
        /// Its name.
        actuator: String,
        /// The joint it drives.
        joint: i32,
        /// The joint it must drive (its own index).
        expected: usize,
    },
    /// Activation dynamics, a bias or a gain other than 1.
    #[error("actuator '{actuator}' is not a torque motor (<motor>: no dynamics, gain 1, no bias)")]
    NotAMotor {
        /// Its name.
        actuator: String,
    },
    /// A gear other than 1.
    #[error("actuator '{actuator}' has gear {gear_} (expected 1)", gear_ = crate::format::number(*.gear))]
    Gear {
        /// Its name.
        actuator: String,
        /// Its gear.
        gear: f64,
    },
    /// Torque limits (`ctrlrange`, `forcerange`) that do not hold zero torque inside.
    #[error(
        "actuator '{actuator}' limits its torque to [{lower_}, {upper_}] N·m: expected finite \
         limits with lower < 0 < upper (a motor that can also apply no torque)", lower_ = crate::format::number(*.lower), upper_ = crate::format::number(*.upper))]
    BadLimits {
        /// Its name.
        actuator: String,
        /// The lower limit, N·m.
        lower: f64,
        /// The upper limit, N·m.
        upper: f64,
    },
}

/// Checks that `model` is an arm the controller can drive: n ≥ 1 hinge or slide joints, one degree
/// of freedom each (nq = nv = n), in one fixed-base serial chain, and n actuators that are plain
/// torque motors (joint transmission, no activation dynamics, fixed gain 1, no bias, gear 1; torque
/// limits, if any, below and above zero), actuator j driving joint j. MuJoCo clamps the torque at
/// a motor's limits ([`crate::mujoco::ActuatorInfo::torque_range`]).
///
/// Returns the model's chain ([`super::chain_description`]).
///
/// # Errors
/// The first thing that is not so, with what the model has instead.
pub fn check_arm_model(model: &Model) -> Result<ChainDescription, ArmError> {
    let kinds = model.joint_kinds();
    let n = kinds.len();
    if n == 0
        || kinds
            .iter()
            .any(|k| !matches!(k, JointKind::Hinge | JointKind::Slide))
        || model.nq() != n
        || model.nv() != n
    {
        return Err(ArmError::Joints {
            found: n,
            kinds,
            nq: model.nq(),
            nv: model.nv(),
        });
    }
    // The chain first: a branched arm is refused for its branch, not for the order of the
    // actuators a branch puts out of step.
    let chain = super::chain_loader::chain_description(model);
    if let Err(branch @ super::chain_loader::NotASerialChain::Branch { .. }) = chain {
        return Err(branch.into());
    }
    let acts = model.actuators();
    if acts.len() != n {
        return Err(ArmError::ActuatorCount {
            expected: n,
            found: acts.len(),
        });
    }
    let dofs = model.joint_dof_addresses();
    for (j, a) in acts.into_iter().enumerate() {
        let range = a.torque_range();
        let actuator = a.name;
        if !a.joint_transmission {
            return Err(ArmError::NotOnAJoint { actuator });
        } else if a.joint as usize != j || dofs[j] != j {
            return Err(ArmError::WrongJoint {
                actuator,
                joint: a.joint,
                expected: j,
            });
        } else if !a.no_dynamics || !a.no_bias || a.fixed_gain != Some(1.0) {
            return Err(ArmError::NotAMotor { actuator });
        } else if a.gear != 1.0 {
            return Err(ArmError::Gear {
                actuator,
                gear: a.gear,
            });
        } else if let Some([lower, upper]) = range {
            if !(lower.is_finite() && upper.is_finite() && lower < 0.0 && 0.0 < upper) {
                return Err(ArmError::BadLimits {
                    actuator,
                    lower,
                    upper,
                });
            }
        }
    }
    Ok(chain?)
}

/// Why a plant model could not be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// MuJoCo could not read or compile it.
    #[error(transparent)]
    Mujoco(#[from] MujocoError),
    /// It compiled, but it is not a serial torque-driven arm.
    #[error("{path}: not an arm this controller can drive: {reason}")]
    NotAnArm {
        /// The file.
        path: String,
        /// What it has instead.
        #[source]
        reason: ArmError,
    },
}
