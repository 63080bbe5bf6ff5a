//! The learning laws, one file each. A law implements [`crate::control::LearningLaw`]; the
//! scenario names it in one place (`scenario::learning`, [`crate::scenario::Law`]).

mod inverse_model;
mod lq;
mod no_learning;
mod norm_optimal;
mod paper;

pub use inverse_model::InverseModelLaw;
pub use lq::{minimise, Cost};
pub use no_learning::NoLearning;
pub use norm_optimal::{
    high_frequency_mismatch, switch_to_robust, CarryMismatch, LastRun, NormOptimalCarry,
    NormOptimalError, NormOptimalLaw, NormOptimalWeights, SolveReport, Switched,
};
pub use paper::PaperLaw;
