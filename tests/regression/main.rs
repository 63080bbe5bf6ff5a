//! Regression tests: each defect found by an adversarial review, named after it.

#[path = "../common/mod.rs"]
mod common;

mod regression_bounded_input;
mod regression_conditions_size;
mod regression_file_modes;
mod regression_fuzz_all_inputs;
mod regression_lifted_bounds;
mod regression_message_length;
mod regression_messages;
mod regression_mjcf_limits;
mod regression_mujoco_errors;
mod regression_nominal_inputs;
mod regression_output_faults;
mod regression_render_encoder;
mod regression_render_inputs;
mod regression_result_set_ownership;
mod regression_single_file_outputs;
mod regression_step_and_joint_mismatch;
mod regression_study_exit_codes;
mod regression_sweep_cases;
mod regression_sweep_files;
mod regression_sweep_fuzz;
mod regression_sweep_plan;
