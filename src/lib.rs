#![doc = include_str!("../README.md")]
#![deny(missing_docs, rust_2018_idioms, unsafe_code)]
#![warn(clippy::missing_errors_doc, unreachable_pub)]

pub mod analysis;
pub mod control;
pub mod disturbance;
pub mod dynamics;
pub mod experiment;
pub mod files;
pub mod format;
pub mod identification;
// The one module allowed to call C: the compiler, not a grep, keeps the FFI in its place.
#[allow(unsafe_code)]
pub mod mujoco;
pub mod plant;
pub mod report;
pub mod scenario;
pub mod studies;
pub mod sweep;
pub mod trajectory;
