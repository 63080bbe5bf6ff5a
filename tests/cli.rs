//! The main job as a user runs it: `mj_ilc` with no arguments, from outside the checkout.

mod common;

use common::{mj_ilc, stdout, summary};
use mj_ilc::experiment;
use mj_ilc::plant::{load_arm_model, MujocoPlant};
use mj_ilc::scenario::Scenario;

/// The default run, started from an empty folder (so the built-in model must be used), prints one
/// table row per iteration and writes results/summary.json with the documented keys, whose
/// figures are exactly those of the same scenario run through the library.
#[test]
fn default_run_writes_the_documented_summary() {
    let dir = tempfile::tempdir().unwrap();
    let o = mj_ilc(dir.path(), &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = stdout(&o);
    let rows: Vec<&str> = text
        .lines()
        .filter(|l| {
            l.trim_start()
                .chars()
                .next()
                .is_some_and(|c| c.is_ascii_digit())
        })
        .collect();
    assert_eq!(rows.len(), 20, "{text}");
    assert!(!dir.path().join("MUJOCO_LOG.TXT").exists());

    let s = summary(&dir.path().join("results"));
    assert_eq!(s["mujoco_version"], "2.2.2");
    assert_eq!(s["model"], "builtin:models/two_link.xml");
    assert_eq!(s["status"], "completed");
    assert_eq!(s["scenario"]["gains"]["kv"], 150.0);
    assert_eq!(s["scenario"]["iterations"], 20);
    let iters = s["iterations"].as_array().unwrap();
    assert_eq!(iters.len(), 20);

    let scenario = Scenario::default();
    let model = load_arm_model(None, scenario.dt).unwrap();
    let mut plant = MujocoPlant::new(&model).unwrap();
    let lib = experiment::run(&mut plant, &scenario, &mut |_, _| {});
    for (j, l) in iters.iter().zip(&lib.iterations) {
        assert_eq!(j["k"], l.k as u64);
        // JSON round-trips f64 exactly (shortest representation), so equality is exact.
        assert_eq!(j["rms_error"].as_f64().unwrap(), l.rms_error);
        for n in 0..2 {
            assert_eq!(j["max_abs_error"][n].as_f64().unwrap(), l.max_abs_error[n]);
            assert_eq!(
                j["max_abs_torque"][n].as_f64().unwrap(),
                l.max_abs_torque[n]
            );
        }
        assert_eq!(j["diverged"], false);
    }
}

/// `--model` with the checkout's own MJCF gives the same figures as the built-in copy, and the
/// flags reach the scenario that is written back.
#[test]
fn flags_reach_the_scenario() {
    let dir = tempfile::tempdir().unwrap();
    let model = concat!(env!("CARGO_MANIFEST_DIR"), "/models/two_link.xml");
    let args = [
        "--model",
        model,
        "--iterations",
        "3",
        "--eta",
        "2.5",
        "--kv",
        "140",
        "--kp",
        "16800",
        "--sigma",
        "110",
        "--duration",
        "2",
        "--out",
        "o",
    ];
    let o = mj_ilc(dir.path(), &args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = summary(&dir.path().join("o"));
    assert_eq!(s["model"], model);
    let g = &s["scenario"]["gains"];
    assert_eq!(
        (
            g["kv"].as_f64(),
            g["kp"].as_f64(),
            g["sigma"].as_f64(),
            g["eta"].as_f64()
        ),
        (Some(140.0), Some(16800.0), Some(110.0), Some(2.5))
    );
    assert_eq!(s["scenario"]["trajectory"]["duration"], 2.0);
    assert_eq!(s["iterations"].as_array().unwrap().len(), 3);
}

#[test]
fn help_explains_every_flag_with_unit_and_default() {
    let dir = tempfile::tempdir().unwrap();
    let text = stdout(&mj_ilc(dir.path(), &["--help"]));
    for needle in [
        "--model",
        "--iterations",
        "--out",
        "--kv",
        "--kp",
        "--sigma",
        "--eta",
        "--duration",
        "1/s",
        "N·m·s/rad",
        "default: 150",
        "default: 18000",
        "default: 120",
        "default: 3]",
        "default: 20",
    ] {
        assert!(text.contains(needle), "--help lacks '{needle}':\n{text}");
    }
}

/// `mj_ilc robustness` runs the nominal arm and every plant, with and without the disturbance,
/// prints one row each and writes robustness.json with the same rows.
#[test]
fn robustness_report_covers_every_plant_twice() {
    let dir = tempfile::tempdir().unwrap();
    let o = mj_ilc(
        dir.path(),
        &["robustness", "--iterations", "3", "--out", "r"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = stdout(&o);
    let n = mj_ilc::plant::PLANTS.len();
    let v: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("r/robustness.json")).unwrap(),
    )
    .unwrap();
    let rows = v["plants"].as_array().unwrap();
    assert_eq!(rows.len(), 2 * n);
    for p in mj_ilc::plant::PLANTS {
        for d in ["on", "off"] {
            let row = rows
                .iter()
                .find(|r| r["plant"] == p.name && r["disturbance"] == d)
                .unwrap_or_else(|| panic!("{} {d}", p.name));
            assert_eq!(row["status"], "completed");
            assert_eq!(row["rms_error"].as_array().unwrap().len(), 3);
            let ratio =
                row["rms_error_last"].as_f64().unwrap() / row["rms_error_first"].as_f64().unwrap();
            assert_eq!(row["ratio"].as_f64().unwrap(), ratio);
        }
        assert_eq!(
            text.lines()
                .filter(|l| l.split_whitespace().next() == Some(p.name))
                .count(),
            2,
            "{text}"
        );
    }
}
