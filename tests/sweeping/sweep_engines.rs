//! One sweep, three engines (issue 13): the same dozen short cases run on one machine, as a
//! Slurm array on a single-node cluster the test starts itself (`tests/common/slurm.rs`), and
//! through GNU parallel, split three ways with `--index`/`--count`; the merged `sweep.csv` must
//! be the same bit for bit once its last column, the wall time, is removed, and hold every case
//! of the plan.
//!
//! Both engines live in this one file so that their tests may run side by side in one binary.
//! Each says `NOT RUN` and passes where its engine cannot run (see [`slurm::unavailable`]).

use crate::common;
use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use common::slurm::{self, Cluster};
use common::{bin, stderr, stdout};

/// How many pieces each engine splits the sweep into.
const TASKS: usize = 3;

/// A ceiling for one engine's whole run of the sweep, which takes seconds: only a hang reaches it.
const ENGINE_TIMEOUT: Duration = Duration::from_secs(300);

/// The plants of the sweep, copied next to the sweep file (which names them relative to itself).
const PLANTS: [&str; 3] = ["payload.xml", "mass_plus20.xml", "damping.xml"];

/// Writes `dir/sweep.json`: 2 η × 3 plants × 2 laws = 12 cases of 3 iterations of 0.5 s. With
/// `MJ_ILC_ENGINE_SWEEP` set, that sweep file instead (for a whole study through the engines,
/// e.g. `MJ_ILC_ENGINE_SWEEP=models/sweeps/gains_plants_laws.json cargo test --release --test
/// sweep_engines -- --nocapture`, as the figures of docs/developer/sweep-engines.md were obtained).
fn write_sweep(dir: &Path) -> PathBuf {
    if let Some(file) = std::env::var_os("MJ_ILC_ENGINE_SWEEP") {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
        return path
            .canonicalize()
            .unwrap_or_else(|e| panic!("MJ_ILC_ENGINE_SWEEP {}: {e}", path.display()));
    }
    let plants = dir.join("plants");
    fs::create_dir(&plants).unwrap();
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/plants");
    for p in PLANTS {
        fs::copy(models.join(p), plants.join(p)).unwrap();
    }
    let plant_axis: Vec<String> = PLANTS.iter().map(|p| format!("plants/{p}")).collect();
    let sweep = serde_json::json!({
        "base": {"iterations": 3, "trajectory": {"duration": 0.5}},
        "axes": {
            "gains.eta": [1, 3],
            "plant.model": plant_axis,
            "learning.law": ["paper", "arimoto"],
        }
    });
    let path = dir.join("sweep.json");
    fs::write(&path, serde_json::to_string_pretty(&sweep).unwrap()).unwrap();
    path
}

/// `mj_ilc` with `args`, none of the variables that pick a piece of a sweep inherited (the test
/// could itself run inside a Slurm array or an indexed job).
fn mj_ilc(args: &[&str]) -> Output {
    Command::new(bin())
        .args(args)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_COUNT")
        .env_remove("SLURM_ARRAY_TASK_MIN")
        .env_remove("JOB_COMPLETION_INDEX")
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("mj_ilc starts")
}

/// Panics with `what`, the exit status and both streams unless `o` succeeded.
fn check(o: &Output, what: &str) {
    assert!(
        o.status.success(),
        "{what}: {}\nstdout:\n{}\nstderr:\n{}",
        o.status,
        stdout(o),
        stderr(o)
    );
}

/// The case ids of `sweep plan --json`: 0..N, one per entry of its `case_values`.
fn plan_ids(sweep: &Path) -> BTreeSet<String> {
    let o = mj_ilc(&["sweep", "plan", sweep.to_str().unwrap(), "--json"]);
    check(&o, "sweep plan");
    let plan: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("the plan is JSON");
    let n = plan["cases"].as_u64().expect("the plan's number of cases");
    let values = plan["case_values"]
        .as_array()
        .expect("the plan's case values");
    assert_eq!(
        values.len() as u64,
        n,
        "plan: one entry of case_values per case"
    );
    (0..n).map(|i| i.to_string()).collect()
}

/// The one-machine reference: `sweep run` with no index into `out`, then `merge`; returns the
/// time both took.
fn one_machine(sweep: &Path, out: &Path) -> Duration {
    let start = Instant::now();
    let o = mj_ilc(&[
        "sweep",
        "run",
        sweep.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    check(&o, "sweep run on one machine");
    merge(out);
    start.elapsed()
}

/// A fresh folder with the sweep file, its plan's ids, and the one-machine reference run in
/// `one/` (with the time it took).
fn reference_run() -> (
    tempfile::TempDir,
    PathBuf,
    BTreeSet<String>,
    PathBuf,
    Duration,
) {
    let dir = tempfile::tempdir().unwrap();
    let sweep = write_sweep(dir.path());
    let ids = plan_ids(&sweep);
    let reference = dir.path().join("one");
    let t_one = one_machine(&sweep, &reference);
    (dir, sweep, ids, reference, t_one)
}

/// `sweep merge out`, which exits 0 only when no case is missing.
fn merge(out: &Path) {
    let o = mj_ilc(&["sweep", "merge", out.to_str().unwrap()]);
    check(&o, &format!("sweep merge {}", out.display()));
}

/// `out/sweep.csv` as records, each without its last field (`wall_time_s`, the only one that
/// may differ between runs of the same build).
fn csv_without_wall_time(out: &Path) -> Vec<Vec<String>> {
    let path = out.join("sweep.csv");
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_path(&path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut rows = Vec::new();
    for r in reader.records() {
        let mut fields: Vec<String> = r.unwrap().iter().map(str::to_string).collect();
        fields.pop();
        rows.push(fields);
    }
    rows
}

/// Asserts that `out`'s merged table is `reference`'s (last column removed) and names every
/// case of the plan once.
fn assert_same_table(engine: &str, reference: &Path, out: &Path, ids: &BTreeSet<String>) {
    let header = fs::read_to_string(out.join("sweep.csv")).unwrap();
    let header = header.lines().next().unwrap_or_default();
    assert!(
        header.starts_with("id,") && header.ends_with(",wall_time_s"),
        "{engine}: sweep.csv header {header:?}"
    );
    let want = csv_without_wall_time(reference);
    let got = csv_without_wall_time(out);
    // Identical tables of failed cases would prove nothing: every case of this sweep completes
    // (3 iterations of law (17) or Arimoto's law converge on all three plants).
    let status = want[0]
        .iter()
        .position(|c| c == "status")
        .expect("a status column");
    for row in &want[1..] {
        assert_eq!(row[status], "completed", "one machine: case {row:?}");
    }
    // The rows are compared whole first, so that a difference names the case it is in.
    for (w, g) in want.iter().zip(&got) {
        assert_eq!(g, w, "{engine}: a row differs from the one-machine run");
    }
    assert_eq!(
        got, want,
        "{engine}: sweep.csv differs from the one-machine run"
    );
    let listed: Vec<&String> = got[1..].iter().map(|r| &r[0]).collect();
    assert_eq!(
        listed.len(),
        ids.len(),
        "{engine}: {} rows for {} cases",
        listed.len(),
        ids.len()
    );
    let listed: BTreeSet<String> = listed.into_iter().cloned().collect();
    assert_eq!(
        &listed, ids,
        "{engine}: the cases in sweep.csv are not the plan's"
    );
}

/// The sweep as a three-task Slurm array (`sbatch --wait --array=0-2`) on a cluster the test
/// starts, each task `sweep run --index $SLURM_ARRAY_TASK_ID --count $SLURM_ARRAY_TASK_COUNT`,
/// merges to the one-machine table; the tasks really were three, with ids 0, 1, 2.
#[test]
#[ignore = "system-dependent: starts a Slurm cluster or GNU parallel; .ci/run runs it"]
fn a_slurm_array_merges_to_the_one_machine_table() {
    if let Some(reason) = slurm::unavailable() {
        eprintln!("a_slurm_array_merges_to_the_one_machine_table: NOT RUN: {reason}");
        return;
    }
    let (dir, sweep, ids, reference, t_one) = reference_run();

    let t = Instant::now();
    let mut cluster = Cluster::start();
    let t_start = t.elapsed();

    let out = dir.path().join("slurm");
    let tasks = dir.path().join("tasks");
    fs::create_dir(&tasks).unwrap();
    // Each task records who it was, so that the test can tell three tasks from one that ran
    // everything (sacct would need slurmdbd).
    let script = dir.path().join("sweep.sbatch");
    fs::write(
        &script,
        format!(
            "#!/bin/sh\n\
             set -eu\n\
             echo \"$SLURM_ARRAY_JOB_ID $SLURM_JOB_ID $SLURM_ARRAY_TASK_COUNT\" > '{tasks}'/\"$SLURM_ARRAY_TASK_ID\"\n\
             exec '{bin}' sweep run '{sweep}' --out '{out}' \
             --index \"$SLURM_ARRAY_TASK_ID\" --count \"$SLURM_ARRAY_TASK_COUNT\"\n",
            tasks = tasks.display(),
            bin = bin(),
            sweep = sweep.display(),
            out = out.display(),
        ),
    )
    .unwrap();
    let t = Instant::now();
    let o = cluster.sbatch_wait(&["--array=0-2"], &script, ENGINE_TIMEOUT);
    let t_array = t.elapsed();
    assert!(
        o.status.success(),
        "sbatch --wait: {}\n{}{}\n{}",
        o.status,
        stdout(&o),
        stderr(&o),
        cluster.diagnostics()
    );
    let t = Instant::now();
    merge(&out);
    let t_merge = t.elapsed();

    let mut job_ids = BTreeSet::new();
    let mut array_ids = BTreeSet::new();
    let mut task_ids = BTreeSet::new();
    for e in fs::read_dir(&tasks).unwrap() {
        let e = e.unwrap();
        task_ids.insert(e.file_name().to_string_lossy().into_owned());
        let line = fs::read_to_string(e.path()).unwrap();
        let f: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(f.len(), 3, "task record {line:?}");
        array_ids.insert(f[0].to_string());
        job_ids.insert(f[1].to_string());
        assert_eq!(f[2], TASKS.to_string(), "SLURM_ARRAY_TASK_COUNT");
    }
    let want: BTreeSet<String> = (0..TASKS).map(|i| i.to_string()).collect();
    assert_eq!(task_ids, want, "the array's task ids");
    assert_eq!(array_ids.len(), 1, "one array job: {array_ids:?}");
    assert_eq!(job_ids.len(), TASKS, "a job id per task: {job_ids:?}");

    let t = Instant::now();
    let problems = cluster.stop();
    let t_stop = t.elapsed();
    assert!(problems.is_empty(), "stopping the cluster: {problems:?}");

    assert_same_table("slurm", &reference, &out, &ids);
    eprintln!(
        "{} cases: one machine {:.1} s; slurm: cluster up {:.1} s, sbatch --wait --array=0-2 \
         {:.1} s, merge {:.2} s, cluster down {:.1} s",
        ids.len(),
        t_one.as_secs_f64(),
        t_start.as_secs_f64(),
        t_array.as_secs_f64(),
        t_merge.as_secs_f64(),
        t_stop.as_secs_f64()
    );
}

/// The sweep through GNU parallel (`parallel mj_ilc sweep run ... --index {} --count 3 ::: 0 1 2`)
/// merges to the one-machine table; parallel's job log shows three runs, one per index, each
/// exiting 0.
#[test]
#[ignore = "system-dependent: starts a Slurm cluster or GNU parallel; .ci/run runs it"]
fn gnu_parallel_merges_to_the_one_machine_table() {
    if !common::on_path("parallel") {
        let reason = "GNU parallel is not installed (apt-get install parallel)";
        assert!(
            std::env::var_os("CI").is_none(),
            "{reason}: .ci/run installs it"
        );
        eprintln!("gnu_parallel_merges_to_the_one_machine_table: NOT RUN: {reason}");
        return;
    }
    let (dir, sweep, ids, reference, t_one) = reference_run();

    let out = dir.path().join("parallel");
    let joblog = dir.path().join("joblog");
    let mut c = Command::new("parallel");
    c.arg("--will-cite")
        .arg("--halt")
        .arg("now,fail=1")
        .arg("--joblog")
        .arg(&joblog)
        .arg(bin())
        .args(["sweep", "run", sweep.to_str().unwrap()])
        .args(["--out", out.to_str().unwrap()])
        .args(["--index", "{}", "--count", &TASKS.to_string()])
        .arg(":::")
        .args((0..TASKS).map(|i| i.to_string()))
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_COUNT")
        .env_remove("SLURM_ARRAY_TASK_MIN")
        .env_remove("JOB_COMPLETION_INDEX");
    let t = Instant::now();
    let o = common::run_with_timeout(c, dir.path(), ENGINE_TIMEOUT)
        .unwrap_or_else(|| panic!("parallel did not return in {ENGINE_TIMEOUT:?}"));
    let t_parallel = t.elapsed();
    check(&o, "parallel");
    let t = Instant::now();
    merge(&out);
    let t_merge = t.elapsed();

    // The job log: a header, then per job Seq Host Starttime JobRuntime Send Receive Exitval
    // Signal Command, tab-separated.
    let log = fs::read_to_string(&joblog).unwrap();
    let mut indices = BTreeSet::new();
    for line in log.lines().skip(1) {
        let f: Vec<&str> = line.split('\t').collect();
        assert_eq!(f.len(), 9, "joblog line {line:?}");
        assert_eq!((f[6], f[7]), ("0", "0"), "exit value and signal: {line:?}");
        let words: Vec<&str> = f[8].split_whitespace().collect();
        let at = words.iter().position(|w| *w == "--index").unwrap();
        indices.insert(words[at + 1].to_string());
    }
    let want: BTreeSet<String> = (0..TASKS).map(|i| i.to_string()).collect();
    assert_eq!(indices, want, "the indices parallel ran:\n{log}");

    assert_same_table("parallel", &reference, &out, &ids);
    eprintln!(
        "{} cases: one machine {:.1} s; parallel --index {{}} --count 3 ::: 0 1 2 {:.1} s, \
         merge {:.2} s",
        ids.len(),
        t_one.as_secs_f64(),
        t_parallel.as_secs_f64(),
        t_merge.as_secs_f64()
    );
}
