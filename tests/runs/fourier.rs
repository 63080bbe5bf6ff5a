//! A scenario whose q_d is a Fourier series (`trajectory.fourier`, `models/scenarios/fourier.json`
//! on the built-in two-link arm) runs from the command line: the run follows the series, and the
//! arm stays close to it.

use crate::common;

use std::path::Path;

use common::{mj_ilc, stderr, summary};
use mj_ilc::report::trace_csv::read_trace_csv;
use mj_ilc::report::trial_log::read_trial_log;
use mj_ilc::scenario::{LearningOutput, Scenario};

/// Largest |e| accepted at k = 1, rad. With law (16) on the exact model and d̂ = 0, the error
/// obeys ë + kv ė + kp e = M(q)⁻¹ d(t): |d| ≤ 150 N·m (the paper's d(t)), M's smallest
/// eigenvalue on this arm is about 0.115 kg·m² (at q2 = 0, its least), so |M⁻¹d| ≤ 1300 rad/s²,
/// and d's 0.5 and 1 Hz pass 1/(s² + 150 s + 18000) with gain ≈ 1/kp: |e| ≲ 1300/18000 ≈
/// 0.072 rad. 0.1 rad is that with margin; the run measures about 0.02.
const MAX_ERROR: f64 = 0.1;

#[test]
fn a_fourier_scenario_runs_along_its_series() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/scenarios/fourier.json");
    let dir = tempfile::tempdir().unwrap();
    let args = ["--iterations", "2", "--duration", "0.5", "--no-plots"];
    let o = mj_ilc(
        dir.path(),
        &[
            &args[..],
            &[
                "--config",
                file.to_str().unwrap(),
                "--out",
                "out",
                "--log-dir",
                "logs",
            ],
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", stderr(&o));

    // q_d is the series the file names, evaluated by the library (written in shortest
    // round-trip digits, so equal to the bit).
    let s = Scenario::from_json_file(&file).unwrap();
    let q_d = s
        .with(|s| s.trajectory.duration = 0.5)
        .unwrap()
        .trajectory(2)
        .unwrap();
    assert!(q_d.fourier_series().is_some());
    let trace = read_trace_csv(&dir.path().join("out/trace_k1.csv")).unwrap();
    assert_eq!(trace.t.len(), 501);
    for (i, t) in trace.t.iter().enumerate() {
        let want = q_d.at(*t).q;
        assert_eq!(trace.q_desired.get(i), want.as_slice(), "t = {t}");
    }

    // The logged q stays within MAX_ERROR of q_d, and starts on it (assumption A3).
    let log = read_trial_log(
        &dir.path().join("logs/trial_k1.csv"),
        2,
        0.001,
        501,
        LearningOutput::Torque,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let mut worst = 0.0_f64;
    for (i, t) in trace.t.iter().enumerate() {
        let want = q_d.at(*t).q;
        for j in 0..2 {
            worst = worst.max((log.q[(j, i)] - want[j]).abs());
        }
    }
    assert_eq!(log.q.column(0).as_slice(), q_d.at(0.0).q.as_slice());
    assert!(worst < MAX_ERROR, "max |q − q_d| = {worst} rad");
    let summary = summary(&dir.path().join("out"));
    let reported = summary["iterations"][0]["max_abs_error"]
        .as_array()
        .unwrap();
    for e in reported {
        assert!(
            e.as_f64().unwrap() <= worst * (1.0 + 1e-12),
            "{e} vs {worst}"
        );
    }
}
