//! `mj_ilc`: co-simulation of the disturbance-observer-based iterative learning controller of
//! "Trajectory tracking control of robot manipulators using disturbance observer based iterative
//! learning law" on a two-link arm stepped by MuJoCo 2.2.
//!
//! Layers, from the ground up: [`mujoco`] (the C library; all FFI lives there), [`dynamics`],
//! [`trajectory`], [`disturbance`] (pure math), [`plant`] and [`control`], [`scenario`],
//! [`experiment`] (the iteration loop), [`study`] and [`compare`] (runs with their checks),
//! [`analysis`] (theory checks), [`report`] (output).
#![deny(missing_docs, rust_2018_idioms)]

pub mod analysis;
pub mod compare;
pub mod control;
pub mod disturbance;
pub mod dynamics;
pub mod experiment;
pub mod mujoco;
pub mod plant;
pub mod report;
pub mod scenario;
pub mod study;
pub mod trajectory;
