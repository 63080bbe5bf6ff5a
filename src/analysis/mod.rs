//! Checks of what the controller learned, against the simulator's own physics.

pub mod conditions;
mod dhat;

pub use dhat::MissingTorque;

/// The lifted system lives with the controller (floor 2: the norm-optimal law linearises the
/// loop with it); re-exported here, where the theory checks have always named it.
pub use crate::control::lifted;
