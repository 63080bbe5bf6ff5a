//! The norm-optimal law's run predicted from the lifted maps of the controller's model and of the
//! plant's rigid-body chain: e_{k+1} = e_k + P_plant Δ(e_k), Δ the law's minimiser on the model's
//! P, with the law's own switch to s_robust.

use serde::Serialize;

use super::linearise::along_reference;
use super::maps::inverse_step_rates;
use super::predict::{loop_factory, rms, PredictError};
use crate::control::{high_frequency_mismatch, minimise, switch_to_robust, Cost, FeedbackForm};
use crate::dynamics::Output;
use crate::experiment::DIVERGING_FACTOR;
use crate::plant::ArmInfo;
use crate::scenario::{BuildError, Law, Nominal, ValidScenario};

/// What `mj_ilc lifted` predicts for the norm-optimal law on the scenario's plant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NewtonPrediction {
    /// Joints n.
    pub joints: usize,
    /// Steps N per iteration.
    pub steps: usize,
    /// `true` unless the controller's model is the plant's own rigid-body chain (the plant's MJCF
    /// compiled by MuJoCo, then the Rust rigid-body model of it), the chain the prediction takes
    /// as the plant; the paper's closed-form model of the built-in arm counts as different (its
    /// tip inertias are 0, the MJCF's 1e-6 kg·m²).
    pub plant_differs: bool,
    /// ρ of the exact-inverse limit map I − P_plant P_model⁻¹ (the norm-optimal law as r, s → 0),
    /// the largest over the steps ([`inverse_step_rates`]): above 1, a Newton step diverges on
    /// this plant whatever the error's content.
    pub one_step_rate: f64,
    /// t at which that largest rate is found, s.
    pub one_step_rate_time: f64,
    /// RMS error per iteration: k = 1 measured (the MuJoCo run's first iteration, from d̂ = 0),
    /// then the linear prediction e_{k+1} = e_k + P_plant Δ(e_k), Δ the law's minimiser on the
    /// model's P, both linearised along the reference, with the law's switch to s_robust where
    /// the predicted mismatch calls for it; it stops once beyond bounded.
    pub predicted_rms: Vec<f64>,
    /// The iteration k after whose (predicted) record the law switches to `s_robust`, the
    /// predicted plant's high-frequency response departing from the model's by more than
    /// `mismatch_limit`; `None` if it does not within the run.
    pub switched_after: Option<usize>,
    /// Seconds spent linearising the two loops.
    pub linearise_seconds: f64,
}

/// The first iteration as it ran on the plant (from d̂ = 0): the prediction starts from it.
#[derive(Debug, Clone, PartialEq)]
pub struct FirstIteration {
    /// e(t_i) at every sample, sample-major (n per sample), rad.
    pub e: Vec<f64>,
    /// Its RMS error, rad, as the run computed it.
    pub rms_error: f64,
}

/// Predicts the norm-optimal law's run on `arm` from the lifted maps of the controller's model and
/// of the plant's rigid-body chain (its masses, inertias and armature: joint damping and friction
/// are not in it, so on such plants the prediction is the rigid body's), starting from the
/// plant's `first` iteration.
///
/// # Errors
/// A law other than the norm-optimal one, a plant without a chain description, a loop that
/// cannot be linearised.
pub fn predict_norm_optimal(
    scenario: &ValidScenario,
    arm: &ArmInfo,
    first: &FirstIteration,
) -> Result<NewtonPrediction, PredictError> {
    let Law::NormOptimal(spec) = &scenario.learning.law else {
        return Err(PredictError::Unsupported(
            "the norm-optimal prediction is for learning.law = \"norm_optimal\"".into(),
        ));
    };
    let n = arm.dof();
    let q = spec.q.resolve("learning.norm_optimal.q", n)?;
    let r = spec.r.resolve("learning.norm_optimal.r", n)?;
    let mut s = spec.s.resolve("learning.norm_optimal.s", n)?;
    let s_robust = spec.s_robust.resolve("learning.norm_optimal.s_robust", n)?;
    // The plant's own rigid-body chain, as its simulator compiled it; the controller's model is
    // that chain only if the scenario takes it as the nominal model.
    let chain = arm.chain.as_ref().ok_or_else(|| {
        PredictError::Unsupported(format!(
            "the plant {} does not describe its rigid-body chain",
            arm.name
        ))
    })?;
    let own_chain = match Nominal::resolve(&scenario.nominal, arm).map_err(BuildError::from)? {
        Nominal::PlantChain(_) => true,
        Nominal::File { path, .. } => scenario.plant.model.as_ref() == Some(&path),
        _ => false,
    };
    let plant_differs = !own_chain;
    let started = std::time::Instant::now();
    let steps = scenario.steps();
    let form = FeedbackForm::ModelBased;
    let model_loop = loop_factory(scenario, arm, None, form)?;
    let on_model = along_reference(&|| model_loop.make(), steps)?;
    let on_plant = if plant_differs {
        let plant_loop = loop_factory(scenario, arm, Some(chain), form)?;
        along_reference(&|| plant_loop.make(), steps)?
    } else {
        on_model.clone()
    };
    let linearise_seconds = started.elapsed().as_secs_f64();
    let rates = inverse_step_rates(&on_model, &on_plant);
    let (at, one_step_rate) = rates
        .iter()
        .enumerate()
        .map(|(i, r)| (i, r.unwrap_or(f64::INFINITY)))
        .fold((0, 0.0), |best, x| if x.1 > best.1 { x } else { best });
    let (mut e, first_rms) = (first.e.clone(), first.rms_error);
    let output = Output::error(n);
    let mut switched_after = None;
    let mut predicted_rms = Vec::with_capacity(scenario.iterations);
    let mut low = f64::INFINITY;
    for k in 0..scenario.iterations {
        // k = 1 as the run computed it, to the last digit.
        let now = if k == 0 { first_rms } else { rms(&e) };
        predicted_rms.push(now);
        low = low.min(now);
        if !now.is_finite() || now > 1e3 * DIVERGING_FACTOR * low || k + 1 == scenario.iterations {
            break;
        }
        let cost = Cost {
            q: &q,
            r: &r,
            s: &s,
        };
        let Some(delta) = minimise(&on_model, &output, cost, &e) else {
            break;
        };
        let change = on_plant.apply(&output, &delta);
        for (x, y) in e.iter_mut().zip(&change) {
            *x += y;
        }
        // The law's switch to s_robust, as the law measures it: the plant's change against the
        // model's prediction of it.
        let expected = on_model.apply(&output, &delta);
        let miss: Vec<f64> = change.iter().zip(&expected).map(|(a, b)| a - b).collect();
        let ratio = high_frequency_mismatch(&miss, &expected, &q);
        if switched_after.is_none()
            && switch_to_robust(&mut s, &s_robust, spec.mismatch_limit, ratio)
        {
            switched_after = Some(k + 2);
        }
    }
    Ok(NewtonPrediction {
        joints: n,
        steps,
        plant_differs,
        one_step_rate,
        one_step_rate_time: at as f64 * scenario.dt,
        predicted_rms,
        switched_after,
        linearise_seconds,
    })
}
