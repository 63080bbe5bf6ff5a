//! The nominal model from data: `excite` designs a motion, the main run logs it on a plant that
//! differs from the nominal file, and `identify`, given the nominal file only, recovers a model
//! whose inverse dynamics match the plant's on a held-out log.

use crate::common;

use std::path::{Path, PathBuf};

use common::{mj_ilc, stderr, stdout};
use mj_ilc::dynamics::RigidBodyModel;
use mj_ilc::identification::{self, LogData, Samples};
use mj_ilc::plant::read_chain_file;
use mj_ilc::report::trial_log::read_measured_log;
use nalgebra::{DMatrix, DVector};
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

fn models() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("models")
}

fn nominal() -> PathBuf {
    models().join("two_link.xml")
}

fn plant() -> PathBuf {
    models().join("plants/heavier.xml")
}

/// The log of excitation `seed` (5 harmonics at 0.2 Hz, one 5 s period) on the heavier plant,
/// controlled with the nominal model.
fn excitation_log(dir: &Path, seed: u64) -> PathBuf {
    let scenario = format!("excite_{seed}.json");
    let o = mj_ilc(
        dir,
        &[
            "excite",
            "--model",
            nominal().to_str().unwrap(),
            "--out",
            &scenario,
            "--seed",
            &seed.to_string(),
            "--base-frequency",
            "0.2",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let logs = format!("logs_{seed}");
    let o = mj_ilc(
        dir,
        &[
            "--config",
            &scenario,
            "--model",
            plant().to_str().unwrap(),
            "--nominal",
            nominal().to_str().unwrap(),
            "--log-dir",
            &logs,
            "--out",
            &format!("run_{seed}"),
            "--no-plots",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    dir.join(logs).join("trial_k1.csv")
}

fn identify(dir: &Path, log: &Path, held: &Path, out: &str) -> std::process::Output {
    mj_ilc(
        dir,
        &[
            "identify",
            "--model",
            nominal().to_str().unwrap(),
            "--log",
            log.to_str().unwrap(),
            "--validate",
            held.to_str().unwrap(),
            "--out",
            out,
        ],
    )
}

/// The held-out log's equations (the filter `identify` uses by default).
fn held_out(log: &Path) -> Samples {
    let m = read_measured_log(log, 2).unwrap();
    let data = LogData {
        name: "held".into(),
        dt: m.dt,
        q: m.log.q,
        qd: m.log.qd,
        tau: m.log.tau,
    };
    identification::equations(&[data], 0.05).unwrap().remove(0)
}

/// The inverse dynamics (armature and damping included) of the model file at every instant.
fn inverse_dynamics(model: &Path, s: &Samples) -> DMatrix<f64> {
    let mut m = RigidBodyModel::new(&read_chain_file(model, None).unwrap()).unwrap();
    let n = s.q.nrows();
    let mut out = DMatrix::zeros(n, s.len());
    let mut tau = DVector::zeros(n);
    for i in 0..s.len() {
        m.inverse_dynamics(
            &s.q.column(i).into_owned(),
            &s.qd.column(i).into_owned(),
            &s.qdd.column(i).into_owned(),
            &mut tau,
        );
        out.set_column(i, &tau);
    }
    out
}

/// A copy of `log` with Gaussian noise of `std` on every q and q̇ (seeded).
fn noisy(log: &Path, out: &Path, std: f64) {
    let text = std::fs::read_to_string(log).unwrap();
    let normal = Normal::new(0.0, std).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut lines = Vec::new();
    for line in text.lines() {
        if line.starts_with('#') || line.starts_with('t') {
            lines.push(line.to_string());
            continue;
        }
        let mut v: Vec<f64> = line.split(',').map(|f| f.parse().unwrap()).collect();
        for x in &mut v[1..5] {
            *x += normal.sample(&mut rng);
        }
        lines.push(
            v.iter()
                .map(|x| format!("{x:e}"))
                .collect::<Vec<_>>()
                .join(","),
        );
    }
    std::fs::write(out, lines.join("\n") + "\n").unwrap();
}

/// RMS of `a − b` per joint in % of `b`'s, and over all in % of `b`'s.
fn percent(a: &DMatrix<f64>, b: &DMatrix<f64>) -> (Vec<f64>, f64) {
    let per = (0..b.nrows())
        .map(|j| 100.0 * (a.row(j) - b.row(j)).norm() / b.row(j).norm())
        .collect();
    (per, 100.0 * (a - b).norm() / b.norm())
}

/// Noise-free logs: ≤ 1 % overall and ≤ 3 % on every joint (the bounds), where the
/// nominal file is more than 10 % off (so the test is not passed by the nominal file itself);
/// with 1e-4 rad and rad/s of noise on q and q̇, ≤ 5 % overall. The identified model then
/// serves as a run's nominal model and starts closer to the plant than the nominal file.
#[test]
fn identifies_the_heavier_arm_from_the_nominal_file() {
    let dir = tempfile::tempdir().unwrap();
    let (log, held) = (excitation_log(dir.path(), 1), excitation_log(dir.path(), 2));
    let o = identify(dir.path(), &log, &held, "id");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("(held out)"), "{}", stdout(&o));
    let s = held_out(&held);
    let truth = inverse_dynamics(&plant(), &s);
    let identified = dir.path().join("id/identified.xml");
    let (per, overall) = percent(&inverse_dynamics(&identified, &s), &truth);
    assert!(
        overall <= 1.0 && per.iter().all(|p| *p <= 3.0),
        "{per:?}, {overall}"
    );
    let (_, nominal_off) = percent(&inverse_dynamics(&nominal(), &s), &truth);
    assert!(
        nominal_off > 10.0,
        "the nominal file is only {nominal_off} % off"
    );

    let noisy_log = dir.path().join("noisy.csv");
    noisy(&log, &noisy_log, 1e-4);
    let o = identify(dir.path(), &noisy_log, &held, "id_noisy");
    assert!(o.status.success(), "{}", stderr(&o));
    let noisy_model = dir.path().join("id_noisy/identified.xml");
    let (_, overall) = percent(&inverse_dynamics(&noisy_model, &s), &truth);
    assert!(overall <= 5.0, "with noise: {overall} %");

    // identified.xml as nominal.model: law (16)'s first trial, before any learning, tracks as
    // well with it as with the plant's own file (to 5 %: what is left is the 1 ms sampling,
    // not the model), and better than with the datasheet file.
    let first_error = |nominal: &Path, out: &str| {
        let o = mj_ilc(
            dir.path(),
            &[
                "--config",
                "excite_2.json",
                "--model",
                plant().to_str().unwrap(),
                "--nominal",
                nominal.to_str().unwrap(),
                "--out",
                out,
                "--no-plots",
            ],
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let summary: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.path().join(out).join("summary.json")).unwrap(),
        )
        .unwrap();
        summary["iterations"][0]["rms_error"].as_f64().unwrap()
    };
    let with_identified = first_error(&identified, "with_identified");
    let with_datasheet = first_error(&nominal(), "with_datasheet");
    let with_truth = first_error(&plant(), "with_truth");
    assert!(
        (with_identified - with_truth).abs() <= 0.05 * with_truth
            && with_identified < with_datasheet,
        "identified {with_identified}, plant's file {with_truth}, datasheet {with_datasheet}"
    );
}

/// Bad logs: exit 2, the file and the problem named, nothing written.
#[test]
fn bad_logs_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let header = "# mj_ilc trial log, format 1\nt,q1,q2,dq1,dq2,tau1,tau2\n";
    let still: String = (0..400)
        .map(|i| format!("{},-1.5,0.2,0,0,10,3\n", i as f64 * 0.001))
        .collect();
    let cases: [(&str, String, &str); 5] = [
        ("joints.csv", "t,q1,dq1,tau1\n0,0,0,0\n".into(), "expected"),
        (
            "order.csv",
            format!("{header}0,0,0,0,0,1,1\n0.001,0,0,0,0,1,1\n0.0005,0,0,0,0,1,1\n"),
            "does not increase",
        ),
        (
            "nan.csv",
            format!("{header}0,0,0,0,0,1,1\n0.001,NaN,0,0,0,1,1\n0.002,0,0,0,0,1,1\n"),
            "not a finite number",
        ),
        (
            "short.csv",
            format!("{header}0,0,0,0,0,1,1\n0.001,0,0,0,0,1,1\n0.002,0,0,0,0,1,1\n"),
            "window",
        ),
        // Standing still at one pose, the two torques see two combinations (gravity's), so 9
        // of the 11 base parameters are unseen, and the message lists them.
        (
            "still.csv",
            format!("{header}{still}"),
            "cannot see 9 of the 11 base parameters",
        ),
    ];
    for (name, text, what) in cases {
        std::fs::write(dir.path().join(name), text).unwrap();
        let o = mj_ilc(
            dir.path(),
            &[
                "identify",
                "--model",
                nominal().to_str().unwrap(),
                "--log",
                name,
                "--out",
                "out",
            ],
        );
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(what), "{name}: {err}");
        assert!(err.contains(name), "{name}: {err}");
        assert!(!dir.path().join("out").exists(), "{name}: out written");
    }
}
