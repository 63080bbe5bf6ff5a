//! The paper's run (section 4) on the MuJoCo arm: does the learning law converge as claimed?

use mj_ilc::plant::load_arm;
use mj_ilc::scenario::ValidScenario;
use mj_ilc::studies::checked_run::run_outcome;

/// Over the paper's 20 iterations the RMS tracking error must fall at every iteration (the
/// theorem's ΔV_k ≤ 0 makes the error energy non-increasing) and end below a third of where it
/// started (the paper's figures show the k = 20 error far below k = 1). Measured: 7.85e-3 rad at
/// k = 1, 1.37e-3 rad at k = 20 (a ratio of 0.17), each step smaller than the one before.
#[test]
fn paper_run_converges() {
    let scenario = ValidScenario::default();
    let arm = load_arm(None, scenario.dt).unwrap();
    let out = run_outcome(&scenario, &arm, &mut |_, _| {}).unwrap();
    assert!(out.divergence.is_none(), "{:?}", out.divergence);
    let rms: Vec<f64> = out.iterations.iter().map(|s| s.rms_error).collect();
    assert_eq!(rms.len(), 20);
    for (k, w) in rms.windows(2).enumerate() {
        assert!(
            w[1] < w[0],
            "RMS error grew from k = {} ({:e}) to k = {} ({:e})",
            k + 1,
            w[0],
            k + 2,
            w[1]
        );
    }
    assert!(
        rms[19] < rms[0] / 3.0,
        "k = 20: {:e}, k = 1: {:e}",
        rms[19],
        rms[0]
    );
}

/// Without the disturbance and with d̂ = 0, law (16) still leaves G unmodelled, so the first
/// iteration's error is not zero; with the disturbance it is larger. This guards against a loop
/// that ignores d: the paper's d (up to 150 N·m) dwarfs G (at most 12 N·m), so the k = 1 RMS
/// error must be several times larger with it (measured ratio ~10).
#[test]
fn disturbance_dominates_the_first_iteration() {
    let arm = load_arm(None, 0.001).unwrap();
    let one = ValidScenario::default().with(|s| s.iterations = 1).unwrap();
    let quiet = one.with(|s| s.disturbance.scale = 0.0).unwrap();
    let with_d = run_outcome(&one, &arm, &mut |_, _| {}).unwrap().iterations[0].rms_error;
    let without = run_outcome(&quiet, &arm, &mut |_, _| {})
        .unwrap()
        .iterations[0]
        .rms_error;
    assert!(without > 0.0);
    assert!(
        with_d > 3.0 * without,
        "with d: {with_d:e}, without: {without:e}"
    );
}
