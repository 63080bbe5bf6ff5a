//! The next trial predicted from the last one: the nominal closed loop linearised along the
//! recorded trial (its states, with the feed-forward it ran with), so that a change Δd̂ of the
//! feed-forward moves the errors by P Δd̂: E_{k+1} ≈ E_k + P Δd̂ (P maps the feed-forward to the
//! error e = q_d − q). Law (16)'s torque is then evaluated at the predicted states with d̂_{k+1}.
//! It is a first-order prediction in the nominal model: what a learning step is checked with
//! before a robot flies it.

use nalgebra::DMatrix;
use serde::Serialize;

use super::predict::{loop_factory, PredictError};
use crate::control::FeedbackForm;
use crate::dynamics::{LtvSystem, Output};
use crate::plant::ArmInfo;
use crate::scenario::{Law, ValidScenario};

/// The next trial as predicted.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NextTrial {
    /// RMS of the predicted e over every joint and sample, rad.
    pub rms_error: f64,
    /// Per joint, the largest |τ| of law (16) along the predicted motion (before any
    /// saturation), N·m.
    pub max_abs_torque: Vec<f64>,
    /// Per joint, the predicted τ's smallest and largest value, N·m.
    pub torque_range: Vec<[f64; 2]>,
}

/// Predicts the trial that `next` (d̂_{k+1}) gives after the trial with states `q`, `qd` (n ×
/// (N + 1), as logged) flown with `previous` (d̂_k).
///
/// # Errors
/// The scenario's loop cannot be built or linearised along the trial (a model that cannot be
/// copied, a state that is not finite).
pub fn predict_next_trial(
    scenario: &ValidScenario,
    arm: &ArmInfo,
    q: &DMatrix<f64>,
    qd: &DMatrix<f64>,
    previous: &DMatrix<f64>,
    next: &DMatrix<f64>,
) -> Result<NextTrial, PredictError> {
    let form = match scenario.learning.law {
        Law::Arimoto => FeedbackForm::Pd,
        _ => FeedbackForm::ModelBased,
    };
    let factory = loop_factory(scenario, arm, None, form)?;
    let system = LtvSystem::along_states(&|| factory.make(), q, qd, previous)?;
    let (n, samples) = q.shape();
    let steps = samples - 1;
    let mut du = vec![0.0; steps * n];
    for i in 0..steps {
        for j in 0..n {
            du[i * n + j] = next[(j, i)] - previous[(j, i)];
        }
    }
    let de = system.apply(&Output::error(n), &du);
    let velocity = Output {
        wq: vec![0.0; n],
        wv: vec![1.0; n],
    };
    let ded = system.apply(&velocity, &du);
    let mut step = factory.make()?;
    let (mut sum_sq, mut peaks) = (0.0, vec![[f64::INFINITY, f64::NEG_INFINITY]; n]);
    let (mut x, mut tau) = (vec![0.0; 2 * n], vec![0.0; n]);
    for i in 0..samples {
        let (xd, _) = step.reference_point(i);
        for j in 0..n {
            // δe = −δq: the predicted state is the logged one moved by −δe.
            x[j] = q[(j, i)] - de[i * n + j];
            x[n + j] = qd[(j, i)] - ded[i * n + j];
            let e = xd[j] - x[j];
            sum_sq += e * e;
        }
        let u: Vec<f64> = next.column(i).iter().copied().collect();
        step.torque_at(i, &x, &u, &mut tau);
        for j in 0..n {
            peaks[j] = [peaks[j][0].min(tau[j]), peaks[j][1].max(tau[j])];
        }
    }
    Ok(NextTrial {
        rms_error: (sum_sq / (n * samples) as f64).sqrt(),
        max_abs_torque: peaks
            .iter()
            .map(|[lo, hi]| lo.abs().max(hi.abs()))
            .collect(),
        torque_range: peaks,
    })
}
