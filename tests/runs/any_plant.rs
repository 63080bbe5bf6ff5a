//! The studies run on any plant: robustness, the comparison of laws, the η-limit bisection and the
//! lifted analysis, each on analytic RK4 arms ([`AnalyticArm`]) with no MuJoCo model involved
//! (nothing here loads an MJCF; `mujoco_model()` is `None` on every plant used).
//!
//! The plants are the paper's closed-form arm (the controller's own model, so the nominal case is
//! exact) and variants of its masses; the bounds are set from measured figures, margins stated.

use mj_ilc::dynamics::TwoLinkArm;
use mj_ilc::experiment::Status;
use mj_ilc::plant::{AnalyticArm, PlantFactory};
use mj_ilc::scenario::{Scenario, ValidScenario};
use mj_ilc::studies::robustness::{Robustness, StudyPlant};
use mj_ilc::studies::{compare, eta_limit, lifted};
use std::sync::Arc;

const DT: f64 = 1e-3;

/// The paper's scenario over `iterations` iterations of `duration` s.
fn paper(iterations: usize, duration: f64) -> ValidScenario {
    let mut s = Scenario {
        iterations,
        ..Scenario::default()
    };
    s.trajectory.duration = duration;
    s.validate().unwrap()
}

/// The paper's arm with both tip masses scaled by `scale`, as an analytic plant.
fn arm(scale: f64) -> AnalyticArm {
    let p = TwoLinkArm::PAPER;
    AnalyticArm::two_link(
        TwoLinkArm::point_masses(p.m1 * scale, p.m2 * scale, p.l1, p.l2, p.g),
        DT,
    )
}

fn no_mujoco(arm: &dyn PlantFactory) {
    assert!(
        arm.mujoco_model().is_none(),
        "{} is MuJoCo's",
        arm.info().name
    );
}

/// The robustness study on the exact analytic arm and on arms 20 % lighter and heavier, with the
/// disturbance on and off: every run completes and learns, and the d̂ check runs on the analytic
/// plant's own inverse dynamics. Measured over 5 iterations of 1 s: last/first RMS error 0.52
/// with the disturbance and 0.77–0.81 without; d̂'s relative error at k = 5, 0.95–0.97 (it is
/// exactly 1 at k = 1, from d̂ = 0). Bounds: a ratio below 0.9 (a law that stopped learning keeps
/// 1) and a d̂ error strictly between 0 and 1.
#[test]
fn robustness_runs_on_analytic_plants() {
    let base = paper(5, 1.0);
    let own = arm(1.0);
    no_mujoco(&own);
    let plants: Vec<StudyPlant> = [("exact", 1.0), ("lighter", 0.8), ("heavier", 1.2)]
        .into_iter()
        .map(|(name, scale)| StudyPlant {
            name: name.into(),
            description: format!("masses × {scale}"),
            arm: Arc::new(arm(scale)),
        })
        .collect();
    for p in &plants {
        no_mujoco(p.arm.as_ref());
    }
    let study = Robustness::new(base, own.info(), plants).unwrap();
    let rows = study.run(&[true, false], &|| {}).unwrap();
    assert_eq!(rows.len(), 6);
    for r in &rows {
        assert_eq!(
            r.status,
            Status::Completed,
            "{} d {}",
            r.plant,
            r.disturbance
        );
        assert!(
            r.ratio < 0.9,
            "{} d {}: {}",
            r.plant,
            r.disturbance,
            r.ratio
        );
        let e = r
            .dhat_error_last
            .expect("the analytic plant offers inverse dynamics");
        assert!(e > 0.0 && e < 1.0, "{}: d̂ error {e}", r.plant);
    }
}

/// Every law of the comparison on the exact analytic arm: the baselines repeat their first
/// iteration to the bit (nothing learned, and the plant is deterministic), and the inverse-model
/// law with γ = 1, whose model is the plant here, removes most of the error in one iteration
/// (measured k = 2 / k = 1: 1.3e-3; bound 1e-2).
#[test]
fn the_comparison_runs_on_an_analytic_plant() {
    let base = paper(2, 1.0);
    let exact = arm(1.0);
    no_mujoco(&exact);
    let c = compare::run_all(&base, "exact (analytic)", &exact, &|| {}).unwrap();
    assert_eq!(c.laws.len(), compare::variants().len());
    for row in &c.laws {
        assert_eq!(row.rms_error.len(), 2, "{}", row.variant.name);
    }
    for name in ["feedback_only", "computed_torque"] {
        let row = c.laws.iter().find(|r| r.variant.name == name).unwrap();
        assert_eq!(
            row.rms_error[0].to_bits(),
            row.rms_error[1].to_bits(),
            "{name}"
        );
    }
    let inverse = c
        .laws
        .iter()
        .find(|r| r.variant.name == "inverse_model")
        .unwrap();
    assert!(
        inverse.rms_error[1] < 1e-2 * inverse.rms_error[0],
        "{:?}",
        inverse.rms_error
    );
}

/// The η-limit bisection on the exact analytic arm: the bracket closes to its tolerance, its low
/// end stays bounded and its high end does not, and every probe below the limit found is
/// bounded, every probe above it not (the search is a bisection on a monotone verdict).
#[test]
fn the_eta_limit_runs_on_an_analytic_plant() {
    let base = paper(20, 1.0);
    let exact = arm(1.0);
    no_mujoco(&exact);
    let search = eta_limit::Search {
        leads: vec![1],
        low: 1.0,
        high: 1e4,
        tolerance: 0.1,
    };
    let limits = search.run(&base, &exact, &|_, _| {}).unwrap();
    let l = &limits[0];
    assert!(l.bounded < l.unbounded && l.unbounded <= l.bounded * 1.1);
    for p in &l.probes {
        let bounded = p.status == Status::Completed;
        assert_eq!(bounded, p.eta <= l.bounded, "η = {}: {:?}", p.eta, p.status);
    }
}

/// The lifted analysis of law (17) on the exact analytic arm, measured on the same arm: the
/// plant is the nominal model itself, so the linear map predicts the run up to the loop's
/// nonlinearity (measured 1.0 % off at k = 1, where the error is largest, and within 0.6 % from
/// k = 2; bound 2 %), and the η limit it predicts is the one the runs show (the bisections probe
/// the same η: measured the same bracket; bound one tolerance, 10 %).
#[test]
fn the_lifted_analysis_runs_on_an_analytic_plant() {
    let base = paper(10, 1.0)
        .with(|s| s.learning.lead_samples = 1)
        .unwrap();
    let exact = arm(1.0);
    no_mujoco(&exact);
    let options = lifted::Options {
        predict: mj_ilc::analysis::lifted::Options {
            leads: vec![1],
            horizon: 10,
            low: 1.0,
            high: 1e4,
            tolerance: 0.1,
            points: 3,
        },
        measure: true,
    };
    let result = lifted::analyse(&base, &exact, &options).unwrap();
    let lead = &result.leads[0];
    let predicted = &lead.prediction.at_scenario_eta.predicted_rms;
    let measured = result.measured_rms.as_ref().unwrap();
    assert_eq!(predicted.len(), measured.len());
    for (k, (p, m)) in predicted.iter().zip(measured).enumerate() {
        assert!((p / m - 1.0).abs() < 0.02, "k = {}: {p:e} vs {m:e}", k + 1);
    }
    let predicted = lead.prediction.eta_max_predicted.unwrap();
    let measured = lead.measured.as_ref().unwrap().bounded;
    assert!(
        (predicted / measured - 1.0).abs() <= 0.1 + 1e-12,
        "{predicted} vs {measured}"
    );
}
