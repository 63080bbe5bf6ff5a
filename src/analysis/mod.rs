//! Checks of what the controller learned, against the simulator's own physics.

mod dhat;

pub use dhat::MissingTorque;
