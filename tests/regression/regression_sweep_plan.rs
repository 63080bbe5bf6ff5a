//! Regression (issue 23): a sweep folder's `plan.json` and the task's environment.
//!
//! - N1: `sweep merge` sized a table by `plan.json`'s `cases` before reading a case: 10⁹ asked for
//!   224 GB and aborted (exit 134), 2⁶⁴−1 overflowed the capacity and panicked (exit 101).
//! - N19: a dangling link as `plan.json` was reported as "it holds plan.json, and no plan.json";
//!   a `SLURM_ARRAY_TASK_ID` that is not UTF-8 was taken for unset ("--count without --index").

use crate::common;
use std::ffi::OsStr;
use std::os::unix::ffi::OsStrExt as _;

use common::sweep_dir::{finished_sweep, out, refused, sweep, sweep_in};

/// Rewrites `plan.json` of the sweep folder `out` with `key` set to `value` (JSON text).
fn set_plan_key(out: &std::path::Path, key: &str, value: &str) {
    let path = out.join("plan.json");
    let mut plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    plan[key] = serde_json::from_str(value).unwrap();
    std::fs::write(&path, serde_json::to_string_pretty(&plan).unwrap()).unwrap();
}

/// Every number of cases but the plan's own is refused, naming `plan.json` and the key, before a
/// case is read or a table sized; `sweep run` refuses the same plan (its cases are not the sweep
/// file's). The bound is MAX_CASES (100 000), and a `case_values` longer than that is refused
/// while it is read.
#[test]
fn n1_plan_counts_out_of_range_are_refused_before_anything_is_sized_by_them() {
    for cases in ["1000000000", "18446744073709551615", "0", "3", "100001"] {
        let dir = finished_sweep();
        set_plan_key(&out(&dir), "cases", cases);
        let what = format!("cases = {cases}");
        let o = sweep(dir.path(), &["merge", "out", "--no-plots"]);
        refused(
            &o,
            &format!("merge, {what}"),
            &["out/plan.json", "cases = ", "100000"],
        );
        assert!(
            !out(&dir).join("sweep.csv").exists(),
            "{what}: a table was written"
        );
        let o = sweep(dir.path(), &["run", "s.json", "--out", "out"]);
        refused(&o, &format!("run, {what}"), &["out/plan.json"]);
    }
    let dir = finished_sweep();
    let many = format!("[{}]", vec!["{}"; 100_001].join(","));
    set_plan_key(&out(&dir), "case_values", &many);
    set_plan_key(&out(&dir), "cases", "100001");
    let o = sweep(dir.path(), &["merge", "out"]);
    refused(
        &o,
        "100 001 case_values",
        &["out/plan.json", "at most 100000"],
    );
}

/// A dangling link in the place of `plan.json` is named as a link, by `run` and by `merge`.
#[test]
fn n19_a_dangling_link_as_plan_json_is_named_as_a_link() {
    let dir = finished_sweep();
    let plan = out(&dir).join("plan.json");
    std::fs::remove_file(&plan).unwrap();
    std::os::unix::fs::symlink("nowhere.json", &plan).unwrap();
    for args in [
        &["run", "s.json", "--out", "out"][..],
        &["merge", "out", "--no-plots"][..],
    ] {
        let o = sweep(dir.path(), args);
        refused(
            &o,
            &format!("{args:?}"),
            &["out/plan.json", "symbolic link"],
        );
        let err = common::stderr(&o);
        assert!(!err.contains("no plan.json"), "{args:?}: {err}");
    }
}

/// A task id that is set but not UTF-8 is named as such, not taken for an unset one.
#[test]
fn n19_a_task_id_that_is_not_utf8_is_named_not_taken_for_unset() {
    let dir = finished_sweep();
    let o = sweep_in(
        dir.path(),
        &["run", "s.json", "--out", "out"],
        &[
            ("SLURM_ARRAY_TASK_ID", OsStr::from_bytes(b"\xff1")),
            ("SLURM_ARRAY_TASK_COUNT", OsStr::new("2")),
        ],
    );
    refused(&o, "task id \\xff1", &["SLURM_ARRAY_TASK_ID", "not UTF-8"]);
    assert!(
        !common::stderr(&o).contains("without"),
        "{}",
        common::stderr(&o)
    );
}
