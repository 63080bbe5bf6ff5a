//! The main job and what it writes: flags, bad input, the report, scenario files, result sets, torque limits, the d-hat check, any plant, Fourier trajectories, trial logs.

#[path = "../common/mod.rs"]
mod common;

mod any_plant;
mod bad_input;
mod cli;
mod dhat;
mod fourier;
mod fuzz_inputs;
mod identification;
mod paper_reproduction;
mod report;
mod result_sets;
mod scenario_files;
mod schema;
mod torque_limits;
mod trial_logs;
