//! A plant over a socket (protocol 1): runs against the reference servers equal the in-process
//! runs, every fault has its exit code and leaves no result, and the studies run over a socket;
//! and trials played by an independent law (16) in Python learn as in-process.

#[path = "../common/mod.rs"]
mod common;

mod equality;
mod faults;
mod no_allocation;
mod python_trials;
mod servers;
mod studies;
