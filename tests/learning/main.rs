//! Learning laws and the robustness study: what each law does on the paper's arm and on the mismatched plants.

#[path = "../common/mod.rs"]
mod common;

mod learning_laws;
mod norm_optimal;
mod robustness;
mod trial_loop;
