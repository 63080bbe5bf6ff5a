//! `mj_ilc`: co-simulation of the disturbance-observer-based iterative learning controller of
//! "Trajectory tracking control of robot manipulators using disturbance observer based iterative
//! learning law" on an n-joint arm stepped by MuJoCo 2.2: the paper's two-link arm by default, or
//! any serial chain of hinge and slide joints given as MJCF.
//!
//! Layers, from the ground up (`docs/developers.md` draws them): [`mujoco`] (the C library; all
//! FFI lives there), [`dynamics`] (the nominal models and the numerics on them), [`trajectory`],
//! [`disturbance`], [`mod@format`], [`files`] (pure helpers); [`plant`] (the simulator boundary:
//! arms, their plain-data [`plant::ArmInfo`], and the plants they make) and [`control`] (the
//! controller and the learning laws); [`scenario`] (a file, validated, planned on an arm into a
//! [`scenario::RunPlan`]); [`experiment`] (the iteration loop); [`analysis`] (theory) and
//! [`studies`], [`sweep`] (runs and studies on any plant); [`report`] (what a person reads).
//!
//! The paper's scenario through the library, with the pieces the loop takes:
//!
//! ```
//! use mj_ilc::experiment;
//! use mj_ilc::plant::{self, PlantFactory};
//! use mj_ilc::scenario::Scenario;
//!
//! // Parse, don't validate: only a checked scenario is planned into the pieces of a run.
//! let scenario = Scenario { iterations: 3, ..Scenario::default() }.validate()?;
//! let arm = plant::load_arm(None, scenario.dt)?; // the built-in two-link arm, loaded once
//! let mut plan = scenario.plan(arm.info())?;
//! let mut plant = arm.plant(plan.plant)?;
//! let outcome = experiment::run(plant.as_mut(), &mut plan.controller, &plan.setup, &mut |_, _| {})?;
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
//! | load an arm | [`plant::load_arm`] (MJCF, MuJoCo), [`plant::AnalyticArm`] (RK4, no simulator) |
//! | plan and run | [`scenario::ValidScenario::plan`] → [`scenario::RunPlan`], [`experiment::run`] |
//! | run with the d̂ check | [`studies::checked_run::run`], [`studies::checked_run::DhatCheck`] |
//! | studies | [`studies::robustness::Robustness`], [`studies::compare::run_all`], [`studies::eta_limit::Search`], [`studies::bench::loop_speeds`], [`analysis::conditions::assess`], [`sweep::Sweep`] |
//! | predict before running: the lifted system | [`fn@analysis::lifted::predict`], [`analysis::lifted::IterationMap`], [`analysis::lifted::induced_norm`], [`studies::lifted::analyse`] |
//! | write what a person reads | [`report::RunFiles`], [`report::plots::write_figure`] |
//! | see the arm move (`render` feature) | [`report::RunFiles::with_video`], [`report::video`], `mujoco::render` |
//!
//! Without the default `cli` feature the library leaves out the command line's dependencies
//! (clap, indicatif); without `render`, MuJoCo's renderer and the video.
#![deny(missing_docs, rust_2018_idioms, unsafe_code)]
#![warn(clippy::missing_errors_doc, unreachable_pub)]

pub mod analysis;
pub mod control;
pub mod disturbance;
pub mod dynamics;
pub mod experiment;
pub mod files;
pub mod format;
// The one module allowed to call C: the compiler, not a grep, keeps the FFI in its place.
#[allow(unsafe_code)]
pub mod mujoco;
pub mod plant;
pub mod report;
pub mod scenario;
pub mod studies;
pub mod sweep;
pub mod trajectory;
