//! Runs and studies of many runs, each a library function that returns a serde type and runs on
//! any plant ([`crate::plant::PlantFactory`]): one run with its checks ([`checked_run`]), the
//! robustness study over plants the controller does not know, the comparison of learning laws,
//! the bisection for the largest stable η, the lifted system's prediction beside the measured
//! runs, and the loop's speed. The command line parses flags, calls them and hands the result to
//! [`crate::report`].

pub mod bench;
pub mod checked_run;
pub mod compare;
pub mod eta_limit;
pub mod identify;
pub mod lifted;
pub mod robustness;
pub mod trial;
