//! Parameter sweeps: plans, runs, merges, and the cluster engines (Slurm, GNU parallel).

#[path = "../common/mod.rs"]
mod common;

mod sweep_engines;
mod sweeps;
