//! `mj_ilc sweep`: the cases of a sweep file, their order, one task's share, resuming after a
//! kill, failed cases, the merged table, and bad input.
//!
//! The central property: a case's figures do not depend on how the sweep was run. Every case is
//! a deterministic single-threaded run, so the merged table must be the same, to the last bit of
//! every number (written in the shortest form that reads back to the same f64), on one thread,
//! on two, as three array tasks, and after a kill and a resume; only the wall time may differ.

use crate::common;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::{bin, stderr, stdout};

fn models() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("models")
}

/// 12 short cases: η × plant × law (each case 8 iterations of 2 s: about 0.1 s).
fn sweep_file(dir: &Path) -> PathBuf {
    let plants = models().join("plants");
    let text = serde_json::json!({
        "base": {"iterations": 8, "trajectory": {"duration": 2.0}},
        "axes": {
            "gains.eta": [1, 3, 10],
            "plant.model": [
                plants.join("payload.xml"),
                plants.join("friction.xml"),
            ],
            "learning.law": ["paper", "arimoto"],
        },
    });
    let path = dir.join("sweep.json");
    std::fs::write(&path, serde_json::to_string_pretty(&text).unwrap()).unwrap();
    path
}

fn sweep(dir: &Path, args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut cmd = Command::new(bin());
    cmd.arg("sweep").args(args).current_dir(dir);
    for var in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_COUNT",
        "JOB_COMPLETION_INDEX",
        "RAYON_NUM_THREADS",
    ] {
        cmd.env_remove(var);
    }
    cmd.envs(env.iter().copied());
    cmd.output().expect("mj_ilc starts")
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "stdout:\n{}\nstderr:\n{}",
        stdout(o),
        stderr(o)
    );
}

/// `sweep.csv` of `out` without its last column (the wall time).
fn table_without_time(out: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let rows: Vec<String> = text
        .lines()
        .map(|l| l.rsplit_once(',').unwrap().0.to_string())
        .collect();
    assert!(
        text.lines().next().unwrap().ends_with(",wall_time_s"),
        "the wall time is the last column"
    );
    rows
}

/// The per-iteration figures of every case's summary.json.
fn case_iterations(out: &Path, cases: usize) -> Vec<serde_json::Value> {
    (0..cases)
        .map(|id| {
            let text =
                std::fs::read_to_string(out.join(format!("cases/{id}/summary.json"))).unwrap();
            let v: serde_json::Value = serde_json::from_str(&text).unwrap();
            v["iterations"].clone()
        })
        .collect()
}

fn finished_cases(out: &Path) -> usize {
    std::fs::read_dir(out.join("cases")).map_or(0, |d| {
        d.flatten()
            .filter(|e| !e.file_name().to_string_lossy().starts_with('.'))
            .count()
    })
}

#[test]
fn the_table_does_not_depend_on_how_the_sweep_ran() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let s = sweep_file(d);
    let s = s.to_str().unwrap();

    // One thread, and two.
    ok(&sweep(
        d,
        &["run", s, "--out", "one"],
        &[("RAYON_NUM_THREADS", "1")],
    ));
    ok(&sweep(
        d,
        &["run", s, "--out", "two"],
        &[("RAYON_NUM_THREADS", "2")],
    ));
    // Three array tasks, one after another: explicit flags, Slurm's environment, and again.
    ok(&sweep(
        d,
        &["run", s, "--out", "tasks", "--index", "0", "--count", "3"],
        &[],
    ));
    let o = sweep(
        d,
        &["run", s, "--out", "tasks"],
        &[
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ],
    );
    ok(&o);
    assert!(
        stdout(&o).contains("has 4, 0 already done, 4 to run"),
        "{}",
        stdout(&o)
    );
    // Between the tasks the merge names what is missing (exit 5) and still writes the table.
    let o = sweep(d, &["merge", "tasks", "--no-plots"], &[]);
    assert_eq!(o.status.code(), Some(5), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("4 of 12 cases are missing"),
        "{}",
        stderr(&o)
    );
    assert!(stderr(&o).contains("2, 5, 8, 11"), "{}", stderr(&o));
    ok(&sweep(
        d,
        &["run", s, "--out", "tasks", "--index", "2", "--count", "3"],
        &[],
    ));

    // Killed after a few cases on one thread, then resumed.
    let started = Instant::now();
    let mut child = Command::new(bin())
        .args(["sweep", "run", s, "--out", "resumed"])
        .env("RAYON_NUM_THREADS", "1")
        .current_dir(d)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    while finished_cases(&d.join("resumed")) < 3 && started.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let before = finished_cases(&d.join("resumed"));
    assert!(
        (3..12).contains(&before),
        "the kill came after {before} of 12 cases: expected mid-sweep"
    );
    let o = sweep(d, &["run", s, "--out", "resumed"], &[]);
    ok(&o);
    assert!(
        stdout(&o).contains(&format!("{before} already done, {} to run", 12 - before)),
        "{}",
        stdout(&o)
    );
    let leftovers: Vec<String> = std::fs::read_dir(d.join("resumed/cases"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "staging folders left: {leftovers:?}");

    let outs = ["one", "two", "tasks", "resumed"];
    for out in outs {
        ok(&sweep(d, &["merge", out], &[]));
    }
    let reference = table_without_time(&d.join("one"));
    assert_eq!(reference.len(), 13, "a header and 12 rows");
    let figures = case_iterations(&d.join("one"), 12);
    for out in &outs[1..] {
        assert_eq!(table_without_time(&d.join(out)), reference, "{out}");
        assert_eq!(case_iterations(&d.join(out), 12), figures, "{out}");
    }
    // The figures are real runs: every case learned (final error below its first).
    for f in &figures {
        let rms: Vec<f64> = f
            .as_array()
            .unwrap()
            .iter()
            .map(|i| i["rms_error"].as_f64().unwrap())
            .collect();
        assert_eq!(rms.len(), 8);
        assert!(rms[7] < rms[0], "{rms:?}");
    }
    assert!(d.join("one/sweep.png").is_file() && d.join("one/sweep.svg").is_file());
}

/// Ids run like nested loops in the order the axes are written, the last fastest; explicit
/// cases follow.
#[test]
fn plan_numbers_cases_in_the_documented_order() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.json");
    std::fs::write(
        &path,
        r#"{"axes": {"learning.law": ["paper", "arimoto"], "gains.eta": [1, 2, 3]},
            "cases": [{"iterations": 2}]}"#,
    )
    .unwrap();
    let o = sweep(dir.path(), &["plan", "s.json", "--json"], &[]);
    ok(&o);
    let plan: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(plan["cases"], 7);
    let values = plan["case_values"].as_array().unwrap();
    let mut id = 0;
    for law in ["paper", "arimoto"] {
        for eta in [1, 2, 3] {
            assert_eq!(values[id]["learning.law"], law, "id {id}");
            assert_eq!(values[id]["gains.eta"], eta, "id {id}");
            id += 1;
        }
    }
    assert_eq!(values[6], serde_json::json!({"iterations": 2}));
    assert_eq!(
        plan["columns"],
        serde_json::json!(["learning.law", "gains.eta", "iterations"])
    );
}

/// A case whose plant file is missing fails alone, and one whose η diverges is recorded as such:
/// each with its error and exit status, the other cases run, the sweep exits 0, the merge lists
/// them.
#[test]
fn a_failed_case_does_not_stop_the_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.json");
    // η = 1000 blows the paper's run up in its fourth iteration (docs/findings.md).
    std::fs::write(
        &path,
        r#"{"base": {"iterations": 2, "trajectory": {"duration": 0.5}},
            "axes": {"plant.model": ["missing.xml", null]},
            "cases": [{"gains.eta": 1000, "iterations": 6}]}"#,
    )
    .unwrap();
    let o = sweep(dir.path(), &["run", "s.json", "--out", "out"], &[]);
    ok(&o);
    let o = sweep(dir.path(), &["merge", "out"], &[]);
    ok(&o);
    assert!(stdout(&o).contains("failed (1): 0"), "{}", stdout(&o));
    let case: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/cases/0/case.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(case["status"], "failed");
    assert_eq!(case["exit_status"], 2);
    assert!(
        case["error"].as_str().unwrap().contains("missing.xml"),
        "{case}"
    );
    let ran: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/cases/1/case.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(ran["status"], "completed");
    assert!(ran["final_rms_error"].as_f64().unwrap() > 0.0);
    let blown: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/cases/2/case.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(blown["status"], "diverged", "{blown}");
    assert_eq!(blown["exit_status"], 3);
    assert!(
        blown["final_rms_error"].is_null(),
        "a diverged run has no final error"
    );
    assert!(
        blown["error"]
            .as_str()
            .unwrap()
            .contains("diverged in iteration"),
        "{blown}"
    );
    assert!(
        stdout(&o).contains("diverged or diverging (1): 2"),
        "{}",
        stdout(&o)
    );
}

/// Every summary.json says what produced it: the program, MuJoCo, the model file's SHA-256 and
/// the machine.
#[test]
fn a_case_summary_records_its_provenance() {
    use sha2::{Digest, Sha256};
    let dir = tempfile::tempdir().unwrap();
    let plant = models().join("plants/payload.xml");
    let path = dir.path().join("s.json");
    std::fs::write(
        &path,
        serde_json::json!({
            "base": {"iterations": 1, "trajectory": {"duration": 0.2}},
            "axes": {"plant.model": [plant]},
        })
        .to_string(),
    )
    .unwrap();
    ok(&sweep(dir.path(), &["run", "s.json", "--out", "out"], &[]));
    let summary = common::summary(&dir.path().join("out/cases/0"));
    assert_eq!(summary["schema_version"], 4);
    let p = &summary["provenance"];
    let want: String = Sha256::digest(std::fs::read(&plant).unwrap())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    assert_eq!(p["plant_model_sha256"], want);
    assert_eq!(p["mj_ilc_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(
        p["mujoco_version"],
        mj_ilc::mujoco::version_string().as_str()
    );
    assert!(p["nominal_model_sha256"].is_null());
    assert!(p["cpu_vector_extensions"].is_array());
}

fn bad(dir: &Path, args: &[&str], env: &[(&str, &str)], names: &[&str]) {
    let o = sweep(dir, args, env);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    let err = stderr(&o);
    for n in names {
        assert!(err.contains(n), "{args:?}: `{n}` not in: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn bad_sweeps_are_refused_naming_the_input() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let write = |name: &str, text: &str| std::fs::write(d.join(name), text).unwrap();
    write("unknown.json", r#"{"axes": {"gains.etta": [1, 2]}}"#);
    bad(
        d,
        &["plan", "unknown.json"],
        &[],
        &["unknown.json", "gains.etta", "no key"],
    );
    write("empty.json", r#"{"axes": {"gains.eta": []}}"#);
    bad(
        d,
        &["plan", "empty.json"],
        &[],
        &["empty.json", "axes.gains.eta", "empty"],
    );
    write("value.json", r#"{"axes": {"gains.eta": [1, -2]}}"#);
    bad(
        d,
        &["run", "value.json"],
        &[],
        &["value.json", "case 1", "gains.eta = -2", "> 0"],
    );
    write(
        "type.json",
        r#"{"axes": {"learning.law": ["paper", "newton"]}}"#,
    );
    bad(
        d,
        &["plan", "type.json"],
        &[],
        &["case 1", "learning", "newton"],
    );
    write("none.json", r#"{"base": {}}"#);
    bad(d, &["plan", "none.json"], &[], &["none.json", "no cases"]);
    write("notjson.json", "{\"axes\": ");
    bad(d, &["plan", "notjson.json"], &[], &["notjson.json"]);
    bad(
        d,
        &["plan", "absent.json"],
        &[],
        &["absent.json", "cannot read"],
    );
    write("seeds.json", r#"{"axes": {"seeds": [1, 2]}}"#);
    bad(
        d,
        &["plan", "seeds.json"],
        &[],
        &["case 0", "no noise to seed"],
    );

    write(
        "ok.json",
        r#"{"base": {"iterations": 1, "trajectory": {"duration": 0.1}}, "axes": {"gains.eta": [1, 2]}}"#,
    );
    bad(
        d,
        &["run", "ok.json", "--index", "3", "--count", "3"],
        &[],
        &["--index = 3, --count = 3", "from 0 to count"],
    );
    bad(
        d,
        &["run", "ok.json", "--index", "0", "--count", "0"],
        &[],
        &["--count = 0"],
    );
    bad(
        d,
        &["run", "ok.json", "--index", "1"],
        &[],
        &["--index without --count"],
    );
    bad(
        d,
        &["run", "ok.json"],
        &[
            ("SLURM_ARRAY_TASK_ID", "x"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ],
        &["SLURM_ARRAY_TASK_ID", "whole number"],
    );
    bad(d, &["merge", "nowhere"], &[], &["nowhere", "plan.json"]);
    // A folder holding anything else (a single run's result set, say) is not taken over.
    std::fs::create_dir(d.join("run")).unwrap();
    std::fs::write(d.join("run/summary.json"), "{}").unwrap();
    bad(
        d,
        &["run", "ok.json", "--out", "run"],
        &[],
        &["run", "summary.json", "not a sweep"],
    );

    // Two sweep files into one folder, and one's case copied into the other's folder.
    write(
        "other.json",
        r#"{"base": {"iterations": 1, "trajectory": {"duration": 0.1}}, "axes": {"gains.eta": [5, 6]}}"#,
    );
    ok(&sweep(d, &["run", "ok.json", "--out", "a"], &[]));
    ok(&sweep(d, &["run", "other.json", "--out", "b"], &[]));
    bad(
        d,
        &["run", "other.json", "--out", "a"],
        &[],
        &["another sweep file", "ok.json"],
    );
    std::fs::remove_dir_all(d.join("a/cases/1")).unwrap();
    std::fs::rename(d.join("b/cases/1"), d.join("a/cases/1")).unwrap();
    bad(
        d,
        &["merge", "a"],
        &[],
        &["a/cases/1/case.json", "another sweep file"],
    );
}

/// A disk that fills in the middle of a sweep: exit 1 naming the cause, and every case folder
/// left is complete (a case is renamed into place whole), with no staging folder behind. Needs
/// root (to mount a small tmpfs); without it the case is reported as not run.
#[test]
fn a_full_disk_leaves_only_complete_cases() {
    let dir = tempfile::tempdir().unwrap();
    let s = sweep_file(dir.path());
    let ran = common::on_small_tmpfs(dir.path(), "8m", |mnt| {
        let o = sweep(
            dir.path(),
            &[
                "run",
                s.to_str().unwrap(),
                "--out",
                mnt.join("out").to_str().unwrap(),
                "--plots",
            ],
            &[("RAYON_NUM_THREADS", "1")],
        );
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(stderr(&o).contains("No space left"), "{}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
        let mut complete = 0;
        for e in std::fs::read_dir(mnt.join("out/cases")).unwrap().flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            assert!(!name.starts_with('.'), "staging folder left: {name}");
            let case: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(e.path().join("case.json")).unwrap())
                    .unwrap();
            assert_eq!(case["id"].to_string(), name);
            common::summary(&e.path());
            complete += 1;
        }
        assert!(
            (1..12).contains(&complete),
            "expected the disk to fill after some cases, not {complete}"
        );
        eprintln!("{complete} complete cases before the disk was full");
    });
    if !ran {
        eprintln!("a_full_disk_leaves_only_complete_cases: NOT RUN (mounting a tmpfs needs root)");
    }
}
