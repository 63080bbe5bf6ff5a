//! The lifted system: one iteration of the sampled-data closed loop (law (16) with the
//! controller's nominal model, the torque held over each step, the model's RK4 step), linearised
//! as a map from the feed-forward d̂(t_i) to the errors over the whole iteration; the
//! iteration-domain maps of the laws built on it; their spectral radius and induced norm; and the
//! runs they predict.
//!
//! - [`linearise`]: the nominal loop of a scenario and its linearisation along the reference;
//! - [`maps`]: law (17)'s iteration map T, and the one-step rate of any law that inverts the model;
//! - [`spectral`] and [`norm`]: ρ(T) by Arnoldi with an error bound, ‖T‖ by Lanczos;
//! - [`mod@predict`] and [`newton`]: the run of law (17), and of the norm-optimal law, predicted;
//! - [`next_trial`]: the next trial of any learning step, predicted along the last trial.
//!
//! The state is x_i = (q(t_i), q̇(t_i)), 2n values; sample i's input u_i = d̂(t_i) is held with
//! the rest of law (16)'s torque over [t_i, t_{i+1}). Outputs are signals of the errors (e, or
//! law (17)'s z = ė + σe; [`crate::dynamics::Output`]). The input at the last sample, t_N, is
//! never applied within the iteration (its step lies beyond it), so the lifted maps act on the
//! inputs u_0 … u_{N−1}.

pub mod linearise;
pub mod maps;
pub mod newton;
pub mod next_trial;
pub mod norm;
pub mod predict;
pub mod spectral;

pub use linearise::{along_reference, simulate_outputs, LoopFactory};
pub use maps::{inverse_step_rates, IterationMap};
pub use newton::{predict_norm_optimal, FirstIteration, NewtonPrediction};
pub use next_trial::{predict_next_trial, NextTrial};
pub use norm::induced_norm;
pub use predict::{
    loop_factory, nominal_loop, predict, AtEta, LeadPrediction, Options, Point, PredictError,
    Prediction, RhoMethod, ARNOLDI_STEPS, MAX_LEADS, MAX_POINTS,
};
pub use spectral::{spectral_radius, RadiusEstimate};
