//! `mj_ilc bench --process`: the whole main job as a process, start to exit, against a process
//! that only loads the plant and steps it as often (measured and printed, never asserted).

use std::process::{Command, Stdio};
use std::time::Instant;

use crate::{Failure, ScenarioArgs};

/// The scenario flags this process was given, to hand on to the processes it times: every
/// argument but `bench` and the benchmark's own flags.
fn scenario_flags() -> Vec<String> {
    let mut out = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "bench" | "--process" => {}
            "--repeat" | "--out" => {
                args.next();
            }
            other if other.starts_with("--repeat=") || other.starts_with("--out=") => {}
            _ => out.push(a),
        }
    }
    out
}

/// Runs `command` to its end, its output kept aside; its wall time, s.
fn timed(mut command: Command) -> Result<f64, Failure> {
    let started = Instant::now();
    let out = command
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .output()
        .map_err(|e| Failure::output(format!("cannot start mj_ilc again: {e}")))?;
    let seconds = started.elapsed().as_secs_f64();
    if !out.status.success() {
        let said = String::from_utf8_lossy(&out.stderr);
        return Err(Failure::input(format!(
            "the timed process failed ({}): {}",
            out.status,
            said.trim()
        )));
    }
    Ok(seconds)
}

/// The fastest and the median of `times`.
fn fastest_and_median(mut times: Vec<f64>) -> (f64, f64) {
    times.sort_by(f64::total_cmp);
    (times[0], times[times.len() / 2])
}

pub fn bench_process(_: &ScenarioArgs, repeat: usize) -> Result<(), Failure> {
    let exe = std::env::current_exe()
        .map_err(|e| Failure::output(format!("cannot find this program's file: {e}")))?;
    let flags = scenario_flags();
    let dir = tempfile::tempdir().map_err(Failure::output)?;
    let (mut main_job, mut bare) = (Vec::new(), Vec::new());
    // Interleaved, so a change of the machine's load falls on both alike.
    for i in 0..repeat {
        let mut run = Command::new(&exe);
        run.args(&flags)
            .args(["--no-plots", "--out"])
            .arg(dir.path().join(format!("run{i}")));
        main_job.push(timed(run)?);
        let mut steps = Command::new(&exe);
        steps.arg("bench").arg("--bare-steps").args(&flags);
        bare.push(timed(steps)?);
    }
    let (run_fast, run_median) = fastest_and_median(main_job);
    let (bare_fast, bare_median) = fastest_and_median(bare);
    outln!("whole processes, start to exit, fastest of {repeat} (median):");
    outln!("  mj_ilc --no-plots (the main job)           {run_fast:>8.3} s ({run_median:.3} s)");
    outln!("  bare stepping only (bench --bare-steps)    {bare_fast:>8.3} s ({bare_median:.3} s)");
    outln!(
        "  the main job over bare stepping            {:>8.3}   ({:.3})",
        run_fast / bare_fast,
        run_median / bare_median
    );
    Ok(())
}
