//! Studies of many runs, each a library function that returns a serde type: the robustness study
//! over plants the controller does not know, the comparison of learning laws, the bisection for
//! the largest stable η, and the loop's speed. The command line only parses flags, calls them
//! and hands the result to [`crate::report`].

pub mod bench;
pub mod compare;
pub mod eta_limit;
pub mod lifted;
pub mod robustness;
pub mod sweep;
