//! A result set is written whole or not at all (regression tests for the defects found by a
//! hostile user: an interrupted or failed run left a mix of the old and the new run's files, a
//! truncated figure of the previous run, or a stray `*.tmp`; two writers spliced one trace; a
//! `--no-plots` re-run left the old figures; the write probe deleted a user's file).
//!
//! Every check reads the folder back with `report::result_set::verify`: its `manifest.json` and
//! exactly the files it lists, each with its size and SHA-256.

use crate::common;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{bin, mj_ilc, shell, stderr, QUICK_ETA_LIMIT};
use mj_ilc::report::result_set::{verify, Manifest};

/// A complete run into `dir/out`; returns its manifest.
fn complete_run(dir: &Path, args: &[&str]) -> Manifest {
    let out = dir.join("out");
    let mut all = args.to_vec();
    all.extend(["--out", out.to_str().unwrap()]);
    let o = mj_ilc(dir, &all);
    assert!(o.status.success(), "{}", stderr(&o));
    verify(&out).unwrap_or_else(|e| panic!("{e}"))
}

/// SIGKILL at 30 points spread over a run's whole life (its measured length, write phase
/// included): after each, `out` holds exactly one complete result set, the old one or the new
/// one, never a mix, and nothing but the set's own files.
#[test]
fn sigkill_anywhere_leaves_one_complete_set() {
    let dir = tempfile::tempdir().unwrap();
    let old = complete_run(dir.path(), &["--iterations", "1"]);
    let out = dir.path().join("out");
    let start = Instant::now();
    let new = complete_run(dir.path(), &["--iterations", "2"]);
    let length = start.elapsed();
    assert_ne!(old, new);
    let (mut saw_old, mut saw_new) = (0, 0);
    for i in 0..30u32 {
        let iterations = if i % 2 == 0 { "1" } else { "2" };
        let mut child = Command::new(bin())
            .args(["--iterations", iterations, "--out", out.to_str().unwrap()])
            .current_dir(dir.path())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // Spread the kills over 0..1.2 × the run's length, a different point each time.
        std::thread::sleep(length.mul_f64(1.2 * f64::from((i * 7) % 30) / 30.0));
        let _ = child.kill();
        child.wait().unwrap();
        let m = verify(&out).unwrap_or_else(|e| panic!("kill {i}: {e}"));
        if m == old {
            saw_old += 1;
        } else if m == new {
            saw_new += 1;
        } else {
            panic!("kill {i}: a set that is neither run's");
        }
    }
    // Kills early in a run find the old set, kills after its end the new one: both happen.
    eprintln!("old set kept {saw_old} times, new set found {saw_new} times");
    assert!(saw_old > 0 && saw_new > 0, "old {saw_old}, new {saw_new}");
}

/// A write that fails part-way (a 200 kB file-size limit: a trace alone is about 1 MB) leaves the
/// previous set as it was, to the byte, and no staging folder or temporary file in it.
#[test]
fn a_failed_write_leaves_the_previous_set() {
    let dir = tempfile::tempdir().unwrap();
    let before = complete_run(dir.path(), &["--iterations", "1"]);
    let out = dir.path().join("out");
    let script = format!(
        "ulimit -f 200; exec '{}' --iterations 2 --out '{}'",
        bin(),
        out.display()
    );
    let o = shell("sh", dir.path(), &script);
    assert!(!o.status.success(), "the write should fail");
    assert_eq!(verify(&out).unwrap(), before);
}

/// A full disk: a 6 MB tmpfs holds one complete run (3.9 MB with its figures) but not a second
/// beside it; the second run fails with exit 1 and the first set is intact. Needs root (to mount);
/// without it the case is reported as not run.
#[test]
fn a_full_disk_leaves_the_previous_set() {
    let dir = tempfile::tempdir().unwrap();
    let ran = common::on_small_tmpfs(dir.path(), "6m", |mnt| {
        let before = complete_run(mnt, &["--iterations", "1"]);
        let out = mnt.join("out");
        let o = mj_ilc(mnt, &["--iterations", "2", "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(stderr(&o).contains("No space left"), "{}", stderr(&o));
        assert_eq!(verify(&out).unwrap(), before);
    });
    if !ran {
        eprintln!("a_full_disk_leaves_the_previous_set: NOT RUN (mounting a tmpfs needs root)");
    }
}

/// Two writers to one folder: the second is refused at once with a message naming the folder
/// (exit 2) while the first runs, and the first's set is complete.
#[test]
fn a_second_writer_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mut first = Command::new(bin())
        .args(["--iterations", "30", "--out", out.to_str().unwrap()])
        .current_dir(dir.path())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // The first holds the lock once its staging folder exists.
    let deadline = Instant::now() + Duration::from_secs(20);
    while !std::fs::read_dir(dir.path())
        .unwrap()
        .flatten()
        .any(|e| e.file_name().to_string_lossy().starts_with(".out.staging."))
    {
        assert!(Instant::now() < deadline, "the first writer never started");
        std::thread::sleep(Duration::from_millis(5));
    }
    let second = mj_ilc(
        dir.path(),
        &["--iterations", "1", "--out", out.to_str().unwrap()],
    );
    assert!(first.wait().unwrap().success());
    assert_eq!(second.status.code(), Some(2), "{}", stderr(&second));
    assert!(
        stderr(&second).contains("another mj_ilc is writing"),
        "{}",
        stderr(&second)
    );
    let m = verify(&out).unwrap();
    assert!(m.files.iter().any(|f| f.name == "fig1_q1_k1.png"));
}

/// A `--no-plots` re-run replaces the whole set: no figure of the old run is left beside the new
/// summary.
#[test]
fn a_rerun_without_plots_leaves_no_old_figure() {
    let dir = tempfile::tempdir().unwrap();
    let with = complete_run(dir.path(), &["--iterations", "1"]);
    assert!(with.files.iter().any(|f| f.name.ends_with(".png")));
    let without = complete_run(dir.path(), &["--iterations", "1", "--no-plots"]);
    assert!(without.files.iter().all(|f| !f.name.ends_with(".png")));
    let names: Vec<String> = std::fs::read_dir(dir.path().join("out"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names
        .iter()
        .all(|n| !n.ends_with(".png") && !n.ends_with(".svg")));
}

/// A folder with files that are not a result set's is never replaced (exit 2, its files kept),
/// and neither is a result set holding a file of the user's, even one named like the old write
/// probe `.mj_ilc_write_test`.
#[test]
fn other_files_are_never_removed() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("thesis.tex"), "mine").unwrap();
    let o = mj_ilc(
        dir.path(),
        &["--iterations", "1", "--out", out.to_str().unwrap()],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("choose a new or empty folder"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read_to_string(out.join("thesis.tex")).unwrap(),
        "mine"
    );

    std::fs::remove_file(out.join("thesis.tex")).unwrap();
    complete_run(dir.path(), &["--iterations", "1", "--no-plots"]);
    std::fs::write(out.join(".mj_ilc_write_test"), "mine too").unwrap();
    let o = mj_ilc(
        dir.path(),
        &["--iterations", "1", "--out", out.to_str().unwrap()],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains(".mj_ilc_write_test"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(out.join(".mj_ilc_write_test")).unwrap(),
        "mine too"
    );
}

/// Every writing subcommand goes through a result set: each leaves a verified one.
#[test]
fn every_subcommand_writes_a_result_set() {
    let dir = tempfile::tempdir().unwrap();
    for (name, args) in [
        (
            "rob",
            vec!["robustness", "--iterations", "1", "--disturbance", "on"],
        ),
        ("cmp", vec!["compare", "--iterations", "1"]),
        ("eta", QUICK_ETA_LIMIT.to_vec()),
        ("bench", vec!["bench", "--iterations", "1", "--repeat", "1"]),
    ] {
        let out = dir.path().join(name);
        let mut a = args.clone();
        if matches!(name, "rob" | "cmp") {
            a.push("--no-plots");
        }
        a.extend(["--out", out.to_str().unwrap()]);
        let o = mj_ilc(dir.path(), &a);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        verify(&out).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}
