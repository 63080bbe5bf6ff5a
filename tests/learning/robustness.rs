//! The learning law held to account on plants that differ from the controller's model: every
//! plant of models/plants/ (and the nominal arm), with the paper's disturbance and without it.
//!
//! Bounds, the issue's: no divergence over the 20 iterations; RMS error at k = 20 at most half of
//! k = 1; RMS error strictly decreasing over the last five iterations. None is loosened per plant.
//! Measured (see docs/findings.md): k = 20 / k = 1 ratios 0.17–0.18 with d, 0.34–0.46 without.

use mj_ilc::plant::PlantVariant;
use mj_ilc::scenario::Scenario;
use mj_ilc::studies::checked_run::{self, DhatCheck};

fn check(plant: &str, disturbance: bool) {
    let variant = PlantVariant::find(plant).expect("plant is in the catalogue");
    let mut scenario = Scenario::default();
    let model = variant.load(scenario.dt).unwrap_or_else(|e| panic!("{e}"));
    if !disturbance {
        scenario.disturbance.scale = 0.0;
    }
    let scenario = scenario.validate().unwrap();
    let result =
        checked_run::run_scenario(&scenario, &model, DhatCheck::Sparse, &mut |_, _| {}).unwrap();
    assert!(
        result.outcome.divergence.is_none(),
        "{plant}: {:?}",
        result.outcome.divergence
    );
    let rms: Vec<f64> = result
        .outcome
        .iterations
        .iter()
        .map(|s| s.rms_error)
        .collect();
    assert_eq!(rms.len(), 20);
    assert!(
        rms[19] <= 0.5 * rms[0],
        "{plant} (d {disturbance}): RMS k=20 {:e} vs k=1 {:e}",
        rms[19],
        rms[0]
    );
    for k in 15..19 {
        assert!(
            rms[k + 1] < rms[k],
            "{plant} (d {disturbance}): RMS grew from k={} ({:e}) to k={} ({:e})",
            k + 1,
            rms[k],
            k + 2,
            rms[k + 1]
        );
    }
}

macro_rules! plant_tests {
    ($($name:ident),* $(,)?) => {
        mod with_disturbance {
            $( #[test] fn $name() { super::check(stringify!($name), true); } )*
        }
        mod without_disturbance {
            $( #[test] fn $name() { super::check(stringify!($name), false); } )*
        }
        /// The plants the macro made tests for.
        const TESTED: &[&str] = &[$(stringify!($name)),*];
    };
}

plant_tests!(
    nominal,
    mass_plus20,
    mass_minus20,
    mass_double,
    payload,
    damping,
    damping_strong,
    friction,
    friction_strong,
    armature,
    distributed,
    combined,
);

/// Every plant of the catalogue is covered above (the macro list must name them all), and the
/// list names no plant the catalogue lacks.
#[test]
fn every_catalogued_plant_is_tested() {
    let names: Vec<&str> = mj_ilc::plant::PLANTS.iter().map(|p| p.name).collect();
    for p in &names {
        assert!(TESTED.contains(p), "{p} has no robustness test");
    }
    assert_eq!(
        TESTED.len(),
        names.len(),
        "tested {TESTED:?}, catalogue {names:?}"
    );
}
