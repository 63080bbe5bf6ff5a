//! `mj_ilc`: co-simulation of the disturbance-observer-based iterative learning controller of
//! "Trajectory tracking control of robot manipulators using disturbance observer based iterative
//! learning law" on an n-joint arm stepped by MuJoCo 2.2: the paper's two-link arm by default, or
//! any serial chain of hinge and slide joints given as MJCF.
//!
//! Layers, from the ground up: [`mujoco`] (the C library; all FFI lives there), [`dynamics`]
//! (the nominal models: the paper's closed form, and a rigid-body model of any chain),
//! [`trajectory`], [`disturbance`] (pure math), [`plant`] and [`control`], [`scenario`],
//! [`experiment`] (the iteration loop), [`study`] (a run with its checks) and [`studies`]
//! (robustness, the comparison of learning laws, the η limit, the loop's speed),
//! [`analysis`] (theory checks), [`report`] (output).
//!
//! The paper's scenario through the library, with the pieces the loop takes:
//!
//! ```
//! use mj_ilc::{experiment, plant, scenario::Scenario};
//!
//! // Parse, don't validate: only a checked scenario builds the pieces of a run.
//! let scenario = Scenario { iterations: 3, ..Scenario::default() }.validate()?;
//! let model = plant::load_arm_model(None, scenario.dt)?; // the built-in two-link arm
//! let mut arm = plant::MujocoPlant::new(model.clone())?;
//! let mut controller = scenario.controller(scenario.nominal_model(&model)?)?;
//! let setup = scenario.setup(2)?;
//! let outcome = experiment::run(&mut arm, &mut controller, &setup, &mut |_, _| {})?;
//! let rms: Vec<f64> = outcome.iterations.iter().map(|s| s.rms_error).collect();
//! assert!(rms[2] < rms[0]); // it learns
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! A learning law of one's own implements [`control::LearningLaw`] and goes to
//! [`control::DobIlc::new`] in place of the scenario's (see `examples/custom_law.rs`).
//!
//! Entry points:
//!
//! | to | use |
//! |---|---|
//! | read a scenario file, or check one built in code | [`scenario::Scenario::from_json_file`], [`scenario::Scenario::validate`] → [`scenario::ValidScenario`] |
//! | load and check a plant | [`plant::load_arm_model`], [`plant::MujocoPlant::new`], [`plant::AnalyticPlant::new`] |
//! | build the controller's model | [`scenario::Scenario::nominal_model`], [`dynamics::RigidBodyModel::new`], [`dynamics::ChainDescription::from_json_file`] |
//! | build the pieces and run | [`scenario::ValidScenario::controller`], [`scenario::ValidScenario::setup`], [`experiment::run`] (or [`scenario::ValidScenario::run_on`]) |
//! | run with the d̂ check | [`study::run`], [`study::DhatCheck`] |
//! | studies | [`studies::robustness::Robustness`], [`studies::compare::run_all`], [`studies::eta_limit::Search`], [`studies::bench::loop_speeds`], [`analysis::conditions::assess`], [`studies::sweep::Sweep`] |
//! | predict before running: the lifted system | [`studies::lifted::analyse`], [`control::lifted::LinearLoop`], [`control::lifted::IterationMap`], [`control::lifted::induced_norm`] |
//! | write what a person reads | [`report::RunFiles`], [`report::tables`], [`report::plots::write_figure`] |
//! | see the arm move | [`report::RunFiles::with_video`], [`report::motion::write_video`], [`report::motion::write_still`], [`mujoco::Renderer`] |
//!
//! Without the default `cli` feature the library leaves out the command line's dependencies
//! (clap, indicatif).
#![deny(missing_docs, rust_2018_idioms, unsafe_code)]
#![warn(clippy::missing_errors_doc, unreachable_pub)]

pub mod analysis;
pub mod control;
pub mod disturbance;
pub mod dynamics;
pub mod experiment;
// The one module allowed to call C: the compiler, not a grep, keeps the FFI in its place.
#[allow(unsafe_code)]
pub mod mujoco;
pub mod plant;
pub mod report;
pub mod scenario;
pub mod studies;
pub mod study;
pub mod text;
pub mod trajectory;
