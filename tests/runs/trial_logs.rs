//! `--log-dir DIR` on the main run: every iteration's trial log (format 1, as `mj_ilc trial
//! --log-out` writes it), read back by the reader `mj_ilc learn` uses, holding the run's own q to
//! the bit; a log that cannot be written fails the run as an output error, leaving no partial file.

use crate::common;

use common::{mj_ilc, stderr};
use mj_ilc::report::trace_csv::read_trace_csv;
use mj_ilc::report::trial_log::read_trial_log;
use mj_ilc::scenario::LearningOutput;

/// Two iterations of 0.2 s at dt = 1 ms: 201 samples each.
const ARGS: [&str; 7] = [
    "--iterations",
    "2",
    "--duration",
    "0.2",
    "--no-plots",
    "--trace-every",
    "1",
];

/// Each iteration's log has the scenario's 201 samples, and its q is the q of that iteration's
/// trace_k<k>.csv bit for bit (both are the same f64s written in their shortest round-trip
/// digits, so any difference is a different number, not rounding).
#[test]
fn every_iteration_logs_its_own_q() {
    let dir = tempfile::tempdir().unwrap();
    let o = mj_ilc(
        dir.path(),
        &[&ARGS[..], &["--out", "out", "--log-dir", "logs/run1"]].concat(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let logs = dir.path().join("logs/run1");
    let mut names: Vec<_> = std::fs::read_dir(&logs)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names, ["trial_k1.csv", "trial_k2.csv"]);
    for k in 1..=2 {
        let log = read_trial_log(
            &logs.join(format!("trial_k{k}.csv")),
            2,
            0.001,
            201,
            LearningOutput::Torque,
        )
        .unwrap_or_else(|e| panic!("{e}"));
        assert!(!log.qd_derived, "the log has its dq columns");
        assert_eq!(log.q.ncols(), 201);
        let trace = read_trace_csv(&dir.path().join(format!("out/trace_k{k}.csv"))).unwrap();
        assert_eq!(trace.t.len(), 201);
        for i in 0..201 {
            let logged = [log.q[(0, i)], log.q[(1, i)]];
            assert_eq!(
                logged.map(f64::to_bits),
                [trace.q.get(i)[0], trace.q.get(i)[1]].map(f64::to_bits),
                "k = {k}, sample {i}"
            );
        }
    }
    // The two iterations differ (the second learned): each log is its own iteration's.
    let read = |k: usize| std::fs::read_to_string(logs.join(format!("trial_k{k}.csv"))).unwrap();
    assert_ne!(read(1), read(2));
}

/// A log that cannot be written (its name is taken by a folder) is an output failure, exit 1,
/// naming the file; nothing partial is left beside it, and the result set is not committed.
#[test]
fn a_log_that_cannot_be_written_fails_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let logs = dir.path().join("logs");
    std::fs::create_dir_all(logs.join("trial_k1.csv/taken")).unwrap();
    let o = mj_ilc(
        dir.path(),
        &[&ARGS[..], &["--out", "out", "--log-dir", "logs"]].concat(),
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("trial_k1.csv"), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    let left: Vec<_> = std::fs::read_dir(&logs)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, ["trial_k1.csv"], "only the folder that was there");
    assert!(!dir.path().join("out").exists());
}

/// A folder that cannot be made is refused before the run, exit 1, naming the flag.
#[test]
fn a_log_folder_that_cannot_be_made_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("file"), "").unwrap();
    let o = mj_ilc(
        dir.path(),
        &[&ARGS[..], &["--out", "out", "--log-dir", "file/logs"]].concat(),
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("--log-dir"), "{}", stderr(&o));
    assert!(!dir.path().join("out").exists());
}
