//! Regression: faults outside the run made `mj_ilc` panic (exit 101), die by a signal before its
//! files were written, hang, or exit with a code that depended on the subcommand. Each case now
//! ends with the documented exit code and a complete result set (or none, when nothing ran).

use crate::common;
use std::fs::File;
use std::path::Path;
use std::process::{Command, Stdio};

use common::{bin, shell, stderr, QUICK_ETA_LIMIT};
use mj_ilc::report::result_set::verify;

fn dev_full() -> File {
    File::options().write(true).open("/dev/full").unwrap()
}

/// stdout on a full device (`> /dev/full`) panicked in `println!` (exit 101) in the run and in
/// `conditions --json`, `robustness`, `compare`, `eta-limit`: now the files are written, and the
/// command exits 1 saying stdout could not be written (`sweep plan` and `sweep run` likewise).
#[test]
fn stdout_on_a_full_device_is_an_error_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    common::write_tiny_sweep(dir.path());
    let cases: [&[&str]; 7] = [
        &["--iterations", "1"],
        &[
            "robustness",
            "--iterations",
            "1",
            "--disturbance",
            "on",
            "--no-plots",
        ],
        &["compare", "--iterations", "1", "--no-plots"],
        &QUICK_ETA_LIMIT[..],
        &["conditions", "--json"],
        &["sweep", "plan", "s.json"],
        &["sweep", "run", "s.json", "--out", "sweep"],
    ];
    for (i, args) in cases.iter().enumerate() {
        let out = dir.path().join(format!("out{i}"));
        let mut a = args.to_vec();
        let writes = !matches!(args[0], "conditions" | "sweep");
        if writes {
            a.extend(["--out", out.to_str().unwrap()]);
        }
        let o = Command::new(bin())
            .args(&a)
            .current_dir(dir.path())
            .stdout(dev_full())
            .output()
            .unwrap();
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains("cannot write to stdout"), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        if writes {
            verify(&out).unwrap_or_else(|e| panic!("{args:?}: {e}"));
        }
    }
    // The sweep's cases were written all the same.
    for id in ["0", "1"] {
        assert!(dir
            .path()
            .join("sweep/cases")
            .join(id)
            .join("case.json")
            .is_file());
    }
}

/// stderr on a full device: nothing can be said, but nothing panics either; the run's exit code
/// is its own (0) and its files are written.
#[test]
fn stderr_on_a_full_device_does_not_panic() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = Command::new(bin())
        .args(["--iterations", "1", "--out", out.to_str().unwrap()])
        .current_dir(dir.path())
        .stdout(Stdio::null())
        .stderr(dev_full())
        .status()
        .unwrap();
    assert_eq!(o.code(), Some(0));
    verify(&out).unwrap();
}

/// A reader that closes the pipe early (`| head -1`) killed the run by SIGPIPE before its files
/// were written: now the run writes them all and ends quietly with exit 0.
#[test]
fn a_closed_pipe_ends_the_output_not_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let script = format!(
        "'{}' --iterations 3 --out '{}' | head -c 10 > /dev/null; echo ${{PIPESTATUS[0]}}",
        bin(),
        out.display()
    );
    let o = shell("bash", dir.path(), &script);
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).trim(),
        "0",
        "{}",
        stderr(&o)
    );
    assert!(stderr(&o).is_empty(), "{}", stderr(&o));
    let m = verify(&out).unwrap();
    assert!(m.files.iter().any(|f| f.name == "index.html"));
}

/// `RAYON_NUM_THREADS=100000` made the studies hang starting threads: the count is capped at 4 per
/// core and the command finishes as usual.
#[test]
fn an_absurd_thread_count_is_capped() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = Command::new(bin())
        .args(["compare", "--iterations", "1", "--no-plots"])
        .args(["--out", out.to_str().unwrap()])
        .env("RAYON_NUM_THREADS", "100000")
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    verify(&out).unwrap();
}

/// Threads that cannot be started (`ulimit -u 1`) made rayon panic after part of the files were
/// written: the command now runs on the main thread alone. Needs root (to run as `nobody`, whose
/// process limit applies); without it the case is reported as not run.
#[test]
fn no_threads_means_the_main_thread_does_the_work() {
    let root = Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0");
    if !root {
        eprintln!("no_threads_means_the_main_thread_does_the_work: NOT RUN (needs root)");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let exe = dir.path().join("mj_ilc");
    std::fs::copy(bin(), &exe).unwrap();
    let work = dir.path().join("w");
    std::fs::create_dir(&work).unwrap();
    let chmod = |p: &Path, mode: &str| {
        Command::new("chmod")
            .args([mode, p.to_str().unwrap()])
            .status()
            .unwrap();
    };
    chmod(dir.path(), "755");
    chmod(&exe, "755");
    chmod(&work, "777");
    let script = format!(
        "cd '{}' && ulimit -u 1 && exec '{}' compare --iterations 1 --no-plots --out out",
        work.display(),
        exe.display()
    );
    let o = Command::new("su")
        .args(["nobody", "-s", "/bin/bash", "-c", &script])
        .output();
    let Ok(o) = o.map_err(|_| ()).and_then(|o| {
        if String::from_utf8_lossy(&o.stderr).contains("Authentication failure")
            || o.status.code() == Some(126)
        {
            Err(())
        } else {
            Ok(o)
        }
    }) else {
        eprintln!("no_threads_means_the_main_thread_does_the_work: NOT RUN (needs root and su)");
        return;
    };
    assert!(o.status.success(), "{}", stderr(&o));
    verify(&work.join("out")).unwrap();
}

/// One rule for divergence: every command exits 3 when a run it reports diverged or is diverging
/// (after writing its files); `bench` exited 2 and `compare` 0 for the same gain.
#[test]
fn divergence_is_exit_3_everywhere() {
    let dir = tempfile::tempdir().unwrap();
    for (i, args) in [
        &["--kv", "3000", "--iterations", "1"][..],
        &["compare", "--kv", "3000", "--iterations", "1", "--no-plots"][..],
        &[
            "robustness",
            "--kv",
            "3000",
            "--iterations",
            "1",
            "--no-plots",
        ][..],
        &[
            "bench",
            "--kv",
            "3000",
            "--iterations",
            "1",
            "--repeat",
            "1",
        ][..],
    ]
    .iter()
    .enumerate()
    {
        let out = dir.path().join(format!("out{i}"));
        let mut a = args.to_vec();
        a.extend(["--out", out.to_str().unwrap()]);
        let o = Command::new(bin())
            .args(&a)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(3), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"));
    }
}
