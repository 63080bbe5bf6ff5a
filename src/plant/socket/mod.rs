//! A plant in another process: another simulator (MuJoCo 4 in Python, Drake, a lab's own), or a
//! bridge to a real arm, driven over a UNIX or TCP stream socket by protocol 1
//! (`docs/reference/socket-protocol.md`): one JSON object per line.
//!
//! ```text
//! -> {"op":"hello","protocol":1,"joints":N,"dt":DT}   <- {"ok":true,"protocol":1,"joints":N}
//! -> {"op":"reset","q":[..],"dq":[..]}                <- {"t":0.0,"q":[..],"dq":[..]}
//! -> {"op":"step","tau":[..],"d":[..]}                <- {"t":T,"q":[..],"dq":[..]}
//! -> {"op":"bye"}
//! ```
//!
//! The tool knows of such a plant only what its nominal model says ([`SocketArm`]); each run
//! opens one connection ([`SocketPlant`]). [`serve`] is the other end, for any plant of this
//! tool.

mod address;
mod client;
mod server;
mod wire;

use std::time::Duration;

pub use address::{AddressError, SocketAddress, Stream};
pub use client::SocketPlant;
pub use server::{serve, Listener, MakeError};
pub use wire::{ErrorReply, HelloReply, Request, State, PROTOCOL};

use super::arm_check::ModelError;
use super::arm_info::{ArmInfo, DriveKind, Simulator};
use super::boundary::{Plant, PlantError, PlantFactory, PlantOptions};

/// How long a socket plant's answer is awaited by default, s.
pub const DEFAULT_TIMEOUT: f64 = 10.0;

/// A plant served at an address, known by its nominal model: the factory of [`SocketPlant`]s,
/// one connection each.
///
/// What a socket plant is (its joints, ranges, torque limits, keyframes) is what its nominal
/// model says; the plant itself is asked only for its joint count, at `hello`. It offers no
/// inverse dynamics (the d̂ check is skipped, with a warning) and no bare loop. Its motors are
/// its own: `limits.from_models` does not reach it.
#[derive(Debug)]
pub struct SocketArm {
    address: SocketAddress,
    timeout: Duration,
    info: ArmInfo,
}

impl SocketArm {
    /// The plant at `address`, answering within `timeout`, whose arm `nominal` describes (the
    /// [`ArmInfo`] of the nominal model's file). Nothing is connected yet.
    pub fn new(address: SocketAddress, timeout: Duration, nominal: ArmInfo) -> SocketArm {
        let mut info = nominal;
        info.name = address.to_string();
        info.sha256 = None;
        info.simulator = Simulator {
            name: "socket plant".into(),
            version: format!("protocol {PROTOCOL}"),
        };
        info.load_warning = None;
        for joint in &mut info.joints {
            joint.drive = DriveKind::Direct;
            joint.actuators.clear();
        }
        SocketArm {
            address,
            timeout,
            info,
        }
    }

    /// Where the plant is served.
    pub fn address(&self) -> &SocketAddress {
        &self.address
    }
}

impl PlantFactory for SocketArm {
    fn info(&self) -> &ArmInfo {
        &self.info
    }

    fn plant(&self, _: PlantOptions) -> Result<Box<dyn Plant>, PlantError> {
        let plant =
            SocketPlant::connect(&self.address, self.timeout, self.info.dof(), self.info.dt)?;
        Ok(Box::new(plant))
    }
}

/// The plant served at `address`, known by the nominal model in the file `nominal` (MJCF, URDF,
/// or a `.json` chain description): its joints `joints` (names, base to tip) or every joint,
/// stepped every `dt` s, each answer awaited at most `timeout`. Nothing is connected yet.
///
/// # Errors
/// The nominal file cannot be read, compiled or driven, as for a plant of its own.
pub fn load_socket_arm(
    address: SocketAddress,
    timeout: Duration,
    nominal: &std::path::Path,
    joints: Option<&[String]>,
    dt: f64,
) -> Result<SocketArm, ModelError> {
    let is_json = nominal
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    let info = if is_json {
        let chain = crate::dynamics::ChainDescription::from_json_file(nominal)?;
        let name = nominal.display().to_string();
        let arm = super::AnalyticArm::from_chain(chain, &name, dt).map_err(|e| {
            crate::dynamics::ChainError::File {
                path: nominal.to_path_buf(),
                problem: Box::new(e),
            }
        })?;
        arm.info().clone()
    } else {
        super::load_arm_chain(Some(nominal), joints, dt)?
            .info()
            .clone()
    };
    Ok(SocketArm::new(address, timeout, info))
}

/// `seconds` as a socket timeout, if it is one: finite, positive and at most a day.
pub fn timeout_of(seconds: f64) -> Option<Duration> {
    (seconds.is_finite() && seconds > 0.0 && seconds <= 86_400.0)
        .then(|| Duration::from_secs_f64(seconds))
}
