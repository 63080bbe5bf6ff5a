//! `mj_ilc --config FILE`: scenario files, their errors, and re-running a result from its own
//! summary.json.

use crate::common;
use common::{arm_xml, mj_ilc, stderr, summary, write, TWO_MOTORS};
use mj_ilc::scenario::Scenario;
use mj_ilc::studies::checked_run::{self, DhatCheck};
use std::path::Path;

/// A bad scenario file: exit 2, one line on stderr naming the file and `needles`, nothing written.
fn assert_config_error(json: &str, needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "s.json", json);
    let o = mj_ilc(dir.path(), &["--config", &path, "--out", "out"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{json}: {err}");
    assert!(
        err.contains(&path),
        "{json}: stderr should name the file: {err}"
    );
    for n in needles {
        assert!(
            err.contains(n),
            "{json}: stderr should contain '{n}': {err}"
        );
    }
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(!err.contains("panicked"));
    assert!(!dir.path().join("out").exists());
}

#[test]
fn unknown_keys_are_rejected_with_their_path() {
    assert_config_error(
        r#"{"gains": {"etaa": 3}}"#,
        &["gains", "unknown field `etaa`"],
    );
    assert_config_error(r#"{"iteration": 3}"#, &["unknown field `iteration`"]);
    assert_config_error(
        r#"{"learning": {"law": "magic"}}"#,
        &["learning.law", "unknown variant `magic`"],
    );
}

#[test]
fn wrong_types_name_the_key_path() {
    assert_config_error(
        r#"{"gains": {"eta": "three"}}"#,
        &["gains.eta", "invalid type"],
    );
    assert_config_error(r#"{"iterations": 2.5}"#, &["iterations"]);
    assert_config_error(r#"{"initial_offset": [0.1]}"#, &["initial_offset"]);
    assert_config_error(r#"{"plant": {"model": 3}}"#, &["plant.model"]);
}

#[test]
fn out_of_range_values_name_the_key_path_and_the_range() {
    assert_config_error(r#"{"gains": {"eta": -1}}"#, &["gains.eta", "> 0"]);
    assert_config_error(r#"{"gains": {"kv": 0}}"#, &["gains.kv"]);
    assert_config_error(r#"{"nominal": {"m2": 0}}"#, &["nominal.m2"]);
    assert_config_error(r#"{"nominal": {"g": -9.81}}"#, &["nominal.g"]);
    assert_config_error(r#"{"iterations": 0}"#, &["iterations"]);
    assert_config_error(
        r#"{"trajectory": {"duration": 0.0005}}"#,
        &["trajectory.duration"],
    );
    assert_config_error(r#"{"initial_offset": [4.0, 0]}"#, &["initial_offset[0]"]);
    assert_config_error(
        r#"{"disturbance": {"sines": [[{"amplitude": 1, "frequency_hz": -2}], []]}}"#,
        &["disturbance.sines[0][0].frequency_hz"],
    );
    // JSON has no NaN or infinity; a number too large for f64 is the closest a file can get.
    assert_config_error(r#"{"gains": {"sigma": 1e999}}"#, &["gains.sigma"]);
}

#[test]
fn unreadable_and_malformed_files() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("none.json");
    let o = mj_ilc(dir.path(), &["--config", missing.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains(missing.to_str().unwrap()));
    assert_config_error("{ not json", &["not valid JSON"]);
}

/// A plant whose joints the controller cannot drive fails before any step runs.
#[test]
fn mismatched_plant_in_a_scenario_is_rejected_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "ball.xml", &arm_xml("ball", TWO_MOTORS));
    let path = write(dir.path(), "s.json", r#"{"plant": {"model": "ball.xml"}}"#);
    let o = mj_ilc(dir.path(), &["--config", &path]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("only hinge and slide joints are driven"));
    assert!(
        o.stdout.is_empty(),
        "nothing runs: {}",
        String::from_utf8_lossy(&o.stdout)
    );
}

/// A result re-runs from its own summary.json and gives the same figures bit for bit; a flag
/// overrides the file; a relative plant path is resolved against the scenario file's folder.
#[test]
fn summary_json_reruns_and_flags_override() {
    let dir = tempfile::tempdir().unwrap();
    let sub = dir.path().join("scen");
    std::fs::create_dir(&sub).unwrap();
    std::fs::copy(
        concat!(env!("CARGO_MANIFEST_DIR"), "/models/plants/payload.xml"),
        sub.join("p.xml"),
    )
    .unwrap();
    let cfg = write(
        &sub,
        "s.json",
        r#"{"plant": {"model": "p.xml"}, "iterations": 3, "gains": {"eta": 4}, "disturbance": {"scale": 0.5}, "nominal": {"m2": 0.6}}"#,
    );
    let o = mj_ilc(dir.path(), &["--config", &cfg, "--out", "a"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let a = summary(&dir.path().join("a"));
    assert_eq!(a["scenario"]["gains"]["eta"], 4.0);
    assert_eq!(a["scenario"]["nominal"]["m2"], 0.6);
    assert!(a["scenario"]["plant"]["model"]
        .as_str()
        .unwrap()
        .ends_with("scen/p.xml"));

    // Re-run from another folder, so the plant path must be absolute in the summary.
    let elsewhere = tempfile::tempdir().unwrap();
    let a_json = dir.path().join("a/summary.json");
    let o = mj_ilc(
        elsewhere.path(),
        &["--config", a_json.to_str().unwrap(), "--out", "b"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let b = summary(&elsewhere.path().join("b"));
    assert_eq!(a["iterations"], b["iterations"]);
    assert_eq!(a["scenario"], b["scenario"]);

    let o = mj_ilc(
        elsewhere.path(),
        &[
            "--config",
            a_json.to_str().unwrap(),
            "--iterations",
            "2",
            "--eta",
            "5",
            "--out",
            "c",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let c = summary(&elsewhere.path().join("c"));
    assert_eq!(c["scenario"]["gains"]["eta"], 5.0);
    assert_eq!(c["iterations"].as_array().unwrap().len(), 2);
    assert_eq!(
        c["scenario"]["nominal"]["m2"], 0.6,
        "values not overridden stay from the file"
    );
}

/// Every example scenario under models/scenarios/ loads, validates, finds its plant, and runs.
#[test]
fn example_scenarios_run() {
    let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/models/scenarios"));
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.extension().is_none_or(|x| x != "json") {
            continue;
        }
        let s = Scenario::from_json_file(&p)
            .unwrap_or_else(|e| panic!("{e}"))
            .with(|s| s.iterations = 2)
            .unwrap();
        let model = s
            .load_plant()
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        // What a file leaves unsaid is decided for its arm, as the command line does.
        let (s, _) = mj_ilc::analysis::arm_defaults::fill(&s, model.info(), false)
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        let s = s.validate().unwrap();
        let r = checked_run::run_scenario(&s, model.as_ref(), DhatCheck::Sparse, &mut |_, _| {})
            .unwrap();
        assert!(r.outcome.divergence.is_none(), "{}", p.display());
        n += 1;
    }
    assert!(
        n >= 12,
        "one scenario per plant, and the paper's: found {n}"
    );
}

/// models/scenarios/paper.json spells out every key with the paper's values: it is the default.
#[test]
fn paper_json_is_the_default_scenario() {
    let p = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/models/scenarios/paper.json"
    ));
    let mut s = Scenario::from_json_file(p).unwrap().into_inner();
    s.plant.model = None;
    // The paper's η, which a two-joint arm takes where a scenario gives none.
    assert_eq!(
        s.gains.eta.take(),
        Some(Scenario::default().gains.eta().clone())
    );
    assert_eq!(
        s.disturbance.sines.take(),
        Some(mj_ilc::disturbance::Disturbance::paper(2).joints)
    );
    // The file spells out what the defaults leave implicit for two joints.
    assert_eq!(s.initial_offset.take(), Some(vec![0.0, 0.0]));
    let start = s.trajectory.start.take().unwrap();
    let travel = s.trajectory.travel.take().unwrap();
    let paper = mj_ilc::trajectory::Trajectory::paper();
    assert_eq!(
        mj_ilc::trajectory::Trajectory::new(4.0, &start, &travel),
        paper
    );
    assert_eq!(s, Scenario::default());
}

/// The learning-law options and the noise: every bad value names its key and what is allowed.
#[test]
fn bad_learning_options_and_noise_name_the_key() {
    let cases: [(&str, &[&str]); 14] = [
        (
            r#"{"learning": {"law": "fastest"}}"#,
            &["learning.law", "unknown variant `fastest`"],
        ),
        (
            r#"{"learning": {"lead_samples": -1}}"#,
            &["learning.lead_samples"],
        ),
        (
            r#"{"learning": {"lead_samples": 1.5}}"#,
            &["learning.lead_samples"],
        ),
        (
            r#"{"learning": {"lead_samples": 4001}}"#,
            &["learning.lead_samples", "0 to N = 4000"],
        ),
        (
            r#"{"learning": {"qfilter_hz": 0}}"#,
            &["learning.qfilter_hz", "cutoff in (0, 500)"],
        ),
        (
            r#"{"learning": {"qfilter_hz": -5}}"#,
            &["learning.qfilter_hz"],
        ),
        (
            r#"{"learning": {"qfilter_hz": 500}}"#,
            &["learning.qfilter_hz", "Nyquist"],
        ),
        (
            r#"{"learning": {"forgetting": 1}}"#,
            &["learning.forgetting", "[0, 1)"],
        ),
        (
            r#"{"learning": {"forgetting": -0.1}}"#,
            &["learning.forgetting"],
        ),
        (
            r#"{"learning": {"law": "inverse_model", "gamma": 0}}"#,
            &["learning.gamma", "(0, 1]"],
        ),
        (
            r#"{"learning": {"law": "inverse_model", "gamma": 1.5}}"#,
            &["learning.gamma", "(0, 1]"],
        ),
        (
            r#"{"learning": {"gamma": 0.5}}"#,
            &["learning: \"gamma\"", "inverse_model"],
        ),
        (
            r#"{"noise": {"q_std": 1e-5}}"#,
            &["noise.seed", "reproducible"],
        ),
        (
            r#"{"noise": {"q_std": -1, "seed": 1}}"#,
            &["noise.q_std", ">= 0"],
        ),
    ];
    for (json, needles) in cases {
        assert_config_error(json, needles);
    }
}

/// The same checks reach the command-line flags, under the flag's name.
#[test]
fn bad_learning_flags_name_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    for (args, needle) in [
        (&["--law", "magic"][..], "invalid value 'magic' for '--law"),
        (&["--law", "inverse_model", "--gamma", "2"][..], "--gamma 2"),
        (&["--forgetting", "1"][..], "--forgetting 1"),
        (&["--lead-samples", "-1"][..], "--lead-samples"),
        (&["--qfilter-hz", "nan"][..], "--qfilter-hz"),
    ] {
        let mut all = args.to_vec();
        all.extend(["--out", "out"]);
        let o = mj_ilc(dir.path(), &all);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked"));
        assert!(!dir.path().join("out").exists());
    }
}
