//! Regression (issue 23, "done when"): every count-like flag and every file input of every
//! subcommand, at the values and kinds that aborted, panicked or hung before (N1–N4, N8, N21).
//!
//! Each case runs the real binary with at most 6 GB of address space (`prlimit`, where it is
//! installed: an allocation sized by an unchecked count then fails at once instead of taking the
//! machine) and a 30 s limit (hangs: a FIFO opened for reading blocks for ever). The properties,
//! for every case:
//! - the process exits by itself within the limit, with 0 (a value that is valid, e.g.
//!   `--trace-every 2^64−1`) or 2 (refused) — never 101 (panic), 134 (abort) or a signal;
//! - a refusal is one short `error:` message (under 1000 bytes) naming the flag or the file;
//! - nothing panics (no "panicked", no backtrace hint) and nothing is written to stdout on a
//!   refusal.

use crate::common;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;
use std::time::Duration;

use common::{on_path, run_with_timeout};

/// Short runs, so that a value that is valid costs little: one iteration of 0.05 s.
const SHORT: [&str; 4] = ["--iterations", "1", "--duration", "0.05"];

/// The values a count-like flag is tried at: zero, one above every bound the tool sets (the
/// largest is `--samples`' 2²⁰), 2⁶⁴ − 1, 2⁶⁴, negative, and not a number.
const COUNTS: [&str; 6] = [
    "0",
    "1000000001",
    "18446744073709551615",
    "18446744073709551616",
    "-1",
    "1e3",
];

struct Case {
    what: String,
    args: Vec<String>,
    /// What a refusal must name (the flag, or the path).
    names: String,
    /// Whether exit 0 is also right (a value that is valid).
    may_run: bool,
}

fn case(what: String, args: Vec<String>, names: &str, may_run: bool) -> Case {
    Case {
        what,
        args,
        names: names.to_string(),
        may_run,
    }
}

/// Runs every case and fails with the list of those that did not pass.
fn assert_all_pass(cases: Vec<Case>) {
    let n = cases.len();
    let failures = run_all(cases);
    assert!(
        failures.is_empty(),
        "{} of {n} cases failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// Runs every case on two threads in a fresh folder each; returns the failures, one line each.
fn run_all(cases: Vec<Case>) -> Vec<String> {
    let failures = Mutex::new(Vec::new());
    let queue = Mutex::new(cases.into_iter());
    let limit = on_path("prlimit");
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let Some(c) = queue.lock().unwrap().next() else {
                    break;
                };
                if let Some(why) = check(&c, limit) {
                    failures.lock().unwrap().push(format!("{}: {why}", c.what));
                }
            });
        }
    });
    failures.into_inner().unwrap()
}

fn check(c: &Case, limit: bool) -> Option<String> {
    let dir = tempfile::tempdir().unwrap();
    let mut cmd = if limit {
        let mut cmd = Command::new("prlimit");
        cmd.args(["--as=6000000000", "--", common::bin()]);
        cmd
    } else {
        Command::new(common::bin())
    };
    cmd.args(&c.args)
        .current_dir(dir.path())
        .env_remove("RUST_BACKTRACE")
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_COUNT");
    let Some(o) = run_with_timeout(cmd, dir.path(), Duration::from_secs(30)) else {
        return Some("did not exit within 30 s".into());
    };
    let err = String::from_utf8_lossy(&o.stderr);
    if err.contains("panicked") || err.contains("RUST_BACKTRACE") {
        return Some(format!("panicked: {err}"));
    }
    match o.status.code() {
        Some(0) if c.may_run => None,
        Some(2) => {
            if !err.starts_with("error: ") || err.len() >= 1000 {
                Some(format!("refusal is not one short error: {err}"))
            } else if !err.contains(&c.names) {
                Some(format!("refusal does not name {:?}: {err}", c.names))
            } else if !o.stdout.is_empty() {
                Some("refused, yet wrote to stdout".into())
            } else {
                None
            }
        }
        code => Some(format!("exit {code:?} (signal if None): {err}")),
    }
}

/// Runs one short iteration into `dir/run` and returns the path of its first trace.
fn short_run_trace(dir: &Path) -> String {
    let o = common::mj_ilc(
        dir,
        &["--iterations", "1", "--duration", "0.05", "--out", "run"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    dir.join("run/trace_k1.csv").display().to_string()
}

fn strings(args: &[&str]) -> Vec<String> {
    args.iter().map(|a| a.to_string()).collect()
}

#[test]
fn every_count_like_flag_is_bounded_in_every_subcommand() {
    let dir = tempfile::tempdir().unwrap();
    common::write_tiny_sweep(dir.path());
    let sweep = dir.path().join("s.json").display().to_string();
    let trace = short_run_trace(dir.path());

    // (subcommand and fixed arguments, the flag, whether a value in range is worth running).
    let short = |sub: &[&str]| -> Vec<String> {
        let mut v = strings(sub);
        v.extend(strings(&SHORT));
        v.extend(strings(&["--out", "out"]));
        v
    };
    let mut flags: Vec<(Vec<String>, &str)> = Vec::new();
    for flag in ["--trace-every", "--print-every", "--lead-samples"] {
        flags.push((short(&[]), flag));
    }
    for sub in [
        &[][..],
        &["robustness"][..],
        &["compare"][..],
        &["eta-limit", "--low", "1", "--high", "1e4"][..],
        &["lifted", "--no-measure"][..],
        &["conditions"][..],
        &["bench", "--repeat", "1"][..],
    ] {
        let mut args = strings(sub);
        args.extend(strings(&["--duration", "0.05"]));
        if sub != ["conditions"] {
            args.extend(strings(&["--out", "out"]));
        }
        flags.push((args, "--iterations"));
    }
    // A bracket that holds with two iterations of 0.05 s (a leads value in range then runs).
    flags.push((
        strings(&[
            "eta-limit",
            "--low",
            "1",
            "--high",
            "1e4",
            "--iterations",
            "2",
            "--duration",
            "0.05",
            "--out",
            "out",
        ]),
        "--leads",
    ));
    for flag in ["--leads", "--horizon", "--points"] {
        flags.push((short(&["lifted", "--no-measure"]), flag));
    }
    for flag in ["--grid", "--samples", "--seed"] {
        flags.push((strings(&["conditions"]), flag));
    }
    flags.push((short(&["bench"]), "--repeat"));
    flags.push((
        strings(&["sweep", "run", &sweep, "--out", "out", "--count", "2"]),
        "--index",
    ));
    flags.push((
        strings(&["sweep", "run", &sweep, "--out", "out", "--index", "0"]),
        "--count",
    ));
    for (flag, out) in [
        ("--width", "o.png"),
        ("--height", "o.png"),
        ("--fps", "o.webm"),
    ] {
        flags.push((strings(&["render", &trace, "--out", out]), flag));
    }

    let mut cases = Vec::new();
    for (args, flag) in &flags {
        for value in COUNTS {
            let mut a = args.clone();
            // `--flag=-1`: as a separate word, clap would take -1 for a flag.
            a.push(format!("{flag}={value}"));
            cases.push(case(
                format!("{} {flag}={value}", args.join(" ")),
                a,
                flag,
                true,
            ));
        }
    }
    assert_all_pass(cases);
}

/// The kinds of path every file input is tried with, made in `dir`: (name, what it is).
fn bad_paths(dir: &Path) -> Vec<PathBuf> {
    let p = |name: &str| dir.join(name);
    rustix::fs::mkfifoat(rustix::fs::CWD, p("fifo"), rustix::fs::Mode::RUSR).unwrap();
    std::os::unix::fs::symlink("/dev/zero", p("zero")).unwrap();
    std::os::unix::fs::symlink(p("nowhere"), p("dangling")).unwrap();
    std::fs::create_dir(p("folder")).unwrap();
    // 3 GiB, sparse: larger than every bound (1 GiB for a scenario), yet takes no disk.
    std::fs::File::create(p("huge"))
        .unwrap()
        .set_len(3 << 30)
        .unwrap();
    std::fs::write(p("empty"), "").unwrap();
    [
        "missing", "fifo", "zero", "dangling", "folder", "huge", "empty",
    ]
    .iter()
    .map(|n| p(n))
    .collect()
}

#[test]
fn every_file_input_is_a_bounded_regular_file_in_every_subcommand() {
    let dir = tempfile::tempdir().unwrap();
    let kinds = dir.path().join("kinds");
    std::fs::create_dir(&kinds).unwrap();
    let paths = bad_paths(&kinds);
    let trace = short_run_trace(dir.path());

    let mut cases = Vec::new();
    for path in &paths {
        let file = path.display().to_string();
        let kind = path.file_name().unwrap().to_string_lossy().to_string();
        let with_short = |sub: &[&str], flag: &str| -> Vec<String> {
            let mut v = strings(sub);
            v.extend(strings(&SHORT));
            v.extend([flag.to_string(), file.clone()]);
            v
        };
        let mut inputs: Vec<Vec<String>> = vec![
            with_short(&["--out", "out"], "--config"),
            with_short(&["--out", "out"], "--model"),
            with_short(&["robustness", "--out", "out"], "--config"),
            with_short(&["robustness", "--out", "out"], "--plants"),
            with_short(&["compare", "--out", "out"], "--config"),
            with_short(&["compare", "--out", "out"], "--model"),
            with_short(&["eta-limit", "--out", "out"], "--config"),
            with_short(&["lifted", "--no-measure", "--out", "out"], "--config"),
            with_short(&["lifted", "--no-measure", "--out", "out"], "--model"),
            with_short(&["conditions"], "--config"),
            with_short(&["bench", "--repeat", "1", "--out", "out"], "--config"),
            strings(&["bench", "--repeat", "1", "--out", "out", "--sweep", &file]),
            strings(&["sweep", "plan", &file]),
            strings(&["sweep", "run", &file, "--out", "out"]),
            strings(&["render", &file, "--out", "o.png"]),
            strings(&["render", &trace, "--model", &file, "--out", "o.png"]),
            strings(&["chain", &file]),
        ];
        // A folder is what `sweep merge` reads; every other kind is refused.
        if kind != "folder" {
            inputs.push(strings(&["sweep", "merge", &file]));
        }
        // Files named inside a scenario: the plant's and the controller's models (MJCF and
        // chain description), resolved against the scenario's folder.
        for (key, suffix) in [("plant", ""), ("nominal", ""), ("nominal", ".json")] {
            let named = format!("{file}{suffix}");
            if suffix == ".json" && !Path::new(&named).exists() {
                std::os::unix::fs::symlink(path, &named).ok();
            }
            let scenario = dir.path().join(format!("{key}{suffix}_{kind}.json"));
            std::fs::write(
                &scenario,
                serde_json::json!({ key: { "model": named } }).to_string(),
            )
            .unwrap();
            let mut a = strings(&SHORT);
            a.extend(strings(&["--out", "out", "--config"]));
            a.push(scenario.display().to_string());
            inputs.push(a);
        }
        for args in inputs {
            cases.push(case(
                format!("{kind}: {}", args.join(" ")),
                args,
                &kind,
                false,
            ));
        }
    }
    assert_all_pass(cases);
}
