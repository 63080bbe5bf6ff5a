//! Analysis before running: the Theorem's conditions and the lifted system.

#[path = "../common/mod.rs"]
mod common;

mod conditions;
mod lifted;
