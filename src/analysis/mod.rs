//! Checks of what the controller learned, against the simulator's own physics.

pub mod conditions;
mod dhat;

pub use dhat::MissingTorque;
