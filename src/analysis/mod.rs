//! Checks of what the controller learned, against the simulator's own physics.

pub mod conditions;
mod dhat;
pub mod lifted;

pub use dhat::MissingTorque;
