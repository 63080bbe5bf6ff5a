//! A trial played by an independent law (16): `examples/trial_mujoco.py`, a page of Python on
//! pip's MuJoCo, alternating with `mj_ilc learn`, gives the in-process run's per-trial errors.

use std::process::Command;

use super::common::{mj_ilc, stderr, stdout};
use super::servers::{python_for, repo};

#[test]
fn eight_python_trials_alternating_with_learn_give_the_in_process_errors_to_1e_6() {
    let Some(python) = python_for("the Python trials") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let model = repo("models/two_link.xml");
    let model = model.to_str().unwrap();
    let ok = |o: std::process::Output| {
        assert!(o.status.success(), "{}\n{}", stdout(&o), stderr(&o));
        stdout(&o)
    };
    // Every value explicit, for the Python to read; the nominal model is the arm's own file.
    ok(mj_ilc(d, &["init", model, "--out", "s.json"]));
    let text = std::fs::read_to_string(d.join("s.json")).unwrap();
    let mut s: serde_json::Value = serde_json::from_str(&text).unwrap();
    s["nominal"]["model"] = model.into();
    // Eight trials of 2 s: long enough to learn, short enough for the fast tier.
    s["iterations"] = 8.into();
    s["trajectory"]["duration"] = 2.0.into();
    std::fs::write(d.join("s.json"), s.to_string()).unwrap();
    let mut errors = Vec::new();
    for k in 1..=8 {
        let (log, dhat, next) = (
            format!("t{k}.csv"),
            format!("d{k}.csv"),
            format!("d{}.csv", k + 1),
        );
        let mut play = Command::new(&python);
        play.current_dir(d)
            .arg(repo("examples/trial_mujoco.py"))
            .args(["s.json", model, "--log-out", &log]);
        if k > 1 {
            play.args(["--dhat", &dhat]);
        }
        let said = ok(play.output().unwrap());
        let rms: f64 = said.split_whitespace().nth(3).unwrap().parse().unwrap();
        errors.push(rms);
        let mut learn = vec!["learn", "--config", "s.json", "--log", &log, "--out", &next];
        if k > 1 {
            learn.extend_from_slice(&["--previous", &dhat]);
        }
        ok(mj_ilc(d, &learn));
    }
    ok(mj_ilc(
        d,
        &["--config", "s.json", "--no-plots", "--out", "run"],
    ));
    let summary = super::common::summary(&d.join("run"));
    // Another MuJoCo (4.x against this build's) and another law-(16) code (MuJoCo's M and C
    // against the crate's rigid-body model): rounding only, seen ~1e-16; a wrong term of law
    // (16) (a gravity term, a sign) differs at 1e-3 and more.
    for (k, e) in errors.iter().enumerate() {
        let run = summary["iterations"][k]["rms_error"].as_f64().unwrap();
        let rel = (e / run - 1.0).abs();
        assert!(rel < 1e-6, "trial {}: {e} against {run} ({rel:e})", k + 1);
    }
    assert!(errors[7] < 0.5 * errors[0], "the trials learn: {errors:?}");
}
