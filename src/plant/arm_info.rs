//! What a loaded arm is, as plain data: everything the layers above the simulator need to know
//! about it, read once when it is loaded.

use serde::Serialize;

use crate::dynamics::{ChainDescription, JointKind};

/// A loaded arm, as plain data.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ArmInfo {
    /// How messages and `summary.json` name it: the file's path, or `builtin:…`.
    pub name: String,
    /// SHA-256 of its file's bytes (of the built-in text for a built-in arm), lower-case hex;
    /// files it includes are not hashed. `None` for an arm that is not read from a file.
    pub sha256: Option<String>,
    /// What steps it.
    pub simulator: Simulator,
    /// The plant's step, which is the control period, s.
    pub dt: f64,
    /// Its joints, in chain order.
    pub joints: Vec<JointInfo>,
    /// Its rigid-body chain as the simulator compiled it: the controller's exact model when the
    /// scenario names no other. `None` for a plant that does not describe its chain.
    pub chain: Option<ChainDescription>,
    /// The configurations its file names (MJCF `<keyframe>`).
    pub keyframes: Vec<Keyframe>,
    /// A warning the simulator gave while loading it, if any.
    pub load_warning: Option<String>,
}

impl ArmInfo {
    /// The number of joints n.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Each joint's kind, in order.
    pub fn joint_kinds(&self) -> Vec<JointKind> {
        self.joints.iter().map(|j| j.kind).collect()
    }

    /// Each joint's motor limits [lower, upper] (N·m, N on a slide joint), if any joint has
    /// limits (±∞ on a joint without).
    pub fn torque_limits(&self) -> Option<Vec<[f64; 2]>> {
        self.joints
            .iter()
            .any(|j| j.torque_limit.range.is_some())
            .then(|| {
                self.joints
                    .iter()
                    .map(|j| {
                        j.torque_limit
                            .range
                            .unwrap_or([f64::NEG_INFINITY, f64::INFINITY])
                    })
                    .collect()
            })
    }
}

/// The simulator that steps an arm.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Simulator {
    /// Its name, e.g. `MuJoCo`.
    pub name: String,
    /// Its version, e.g. `2.2.2`.
    pub version: String,
}

/// One joint of an arm.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointInfo {
    /// Its name in the file (`joint N` if unnamed).
    pub name: String,
    /// Hinge or slide.
    pub kind: JointKind,
    /// Its range [lower, upper], rad (m on a slide joint), if it is limited.
    pub range: Option<[f64; 2]>,
    /// The torque its motor can apply.
    pub torque_limit: TorqueLimit,
}

/// The torque a joint's motor can apply, and where that limit comes from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TorqueLimit {
    /// [lower, upper], N·m (N on a slide joint); `None` if the motor is not limited.
    pub range: Option<[f64; 2]>,
    /// Where it comes from.
    pub source: LimitSource,
}

/// Where a motor's torque limit comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum LimitSource {
    /// The motor is not limited.
    None,
    /// The actuator's `ctrlrange` (a torque motor of gain 1 applies its control).
    Ctrlrange,
    /// The actuator's `forcerange`.
    Forcerange,
    /// Both: the intersection of `ctrlrange` and `forcerange`.
    CtrlrangeAndForcerange,
    /// A chain description's `torque_range`.
    Description,
}

/// A named configuration of an arm (an MJCF keyframe).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Keyframe {
    /// Its name (`key N` if unnamed).
    pub name: String,
    /// Joint positions, rad (m on a slide joint).
    pub q: Vec<f64>,
    /// Joint velocities, rad/s (m/s).
    pub qd: Vec<f64>,
}
