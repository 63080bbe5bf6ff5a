//! Everything a run needs, as a file spells it and as the loop takes it.
//!
//! - [`spec`]: the serde types ([`Scenario`]), every key with the paper's value as its default,
//!   so `{}` is the paper's scenario;
//! - [`mod@file`]: reading a scenario (or a `summary.json`) with a bound, strictly;
//! - [`validate`]: [`Scenario::validate`], the only way to a [`ValidScenario`], naming the key
//!   path of the first bad value;
//! - [`build`]: [`ValidScenario::plan`], which turns a valid scenario and the plant's
//!   [`crate::plant::ArmInfo`] into one [`RunPlan`]: the controller, the loop's setup and a
//!   second instance of the nominal model, each built once;
//! - [`nominal`]: which model the controller holds ([`Nominal::resolve`], the one rule);
//! - [`learning`] and `laws`: the `learning` object, and where each law becomes a controller's
//!   parts;
//! - [`schema()`]: the JSON Schema of a scenario file, generated from the serde types.

pub mod build;
mod error;
pub mod file;
mod fourier;
pub(crate) mod laws;
pub mod learning;
pub mod nominal;
mod per_joint;
mod schema;
pub mod spec;
pub mod validate;
mod values;

pub use crate::control::AntiWindup;
pub use build::{BuildError, RunPlan};
pub use error::InvalidValue;
pub use file::{ScenarioError, MAX_SCENARIO_BYTES, SUMMARY_KEYS};
pub use learning::{Law, LawName, Learning, LearningOutput, NormOptimalSpec};
pub use nominal::{Nominal, NominalError};
pub use per_joint::PerJoint;
pub use schema::schema;
pub use spec::{
    DisturbanceSpec, FourierSpec, GainsSpec, LimitsSpec, NoiseSpec, NominalSpec, PlantSpec,
    Scenario, TrajectorySpec, MAX_ITERATIONS, MAX_SAMPLES, PAPER_GAINS,
};
pub use validate::ValidScenario;
pub use values::ValuesError;

pub(crate) use file::{from_value, has_key, resolve_model_paths, scenario_value};
pub(crate) use values::{set_path, validated};
