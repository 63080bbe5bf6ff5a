//! Regression (issue 23): the encoder pipe of `mj_ilc render` and of a `--video` run.
//!
//! - N12: an `ffmpeg` that never read its input made `render` and a `--video` run block for
//!   ever (the run's results were lost); one that read everything, wrote nothing and exited 0
//!   made `render` report success with a 0-byte video.
//! - N13: a killed `render` left `.x.webm.<random>.tmp` beside its output for good (19 kills
//!   in 20).
//!
//! ffmpeg is faked by a shell script in a folder put first on `PATH`; the stall timeout is set to
//! 2 s (`MJ_ILC_ENCODER_STALL_S`) where the default is 30 s, so a hung encoder is told in
//! seconds. Every command runs under `BOUND` (60 s, where each takes under 5 s measured), so a
//! regression fails instead of hanging. The tests need EGL to draw the frames (and N13 the real
//! ffmpeg); without them they say `NOT RUN` and pass, except under CI, whose `.ci/run`
//! installs both.

use crate::common;
use std::os::unix::fs::PermissionsExt as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::Arc;
use std::time::{Duration, Instant};

use common::{run_with_timeout, stderr};
use mj_ilc::mujoco::{Model, Renderer};
use mj_ilc::plant::BUILTIN_MODEL_XML;
use mj_ilc::report::trace_csv::columns;
use mj_ilc::report::video::STALL_VARIABLE;

const BOUND: Duration = Duration::from_secs(60);

/// The stall timeout the tests set, s.
const STALL: &str = "2";

/// `false` (after saying `NOT RUN`) where this machine cannot draw, or lacks `program` when
/// one is named, and CI is not set.
fn possible(test: &str, program: Option<&str>) -> bool {
    let model = Arc::new(Model::from_xml_str("two_link.xml", BUILTIN_MODEL_XML).unwrap());
    let missing = match Renderer::new(model, 16, 16) {
        Err(e) if e.is_unavailable() => Some(e.to_string()),
        Err(e) => panic!("{test}: {e}"),
        Ok(_) => program
            .filter(|p| !common::on_path(p))
            .map(|p| format!("{p} is not installed")),
    };
    match missing {
        None => true,
        Some(reason) => {
            assert!(
                std::env::var_os("CI").is_none(),
                "{test}: {reason}: .ci/run installs EGL and ffmpeg"
            );
            eprintln!("{test}: NOT RUN: {reason}");
            false
        }
    }
}

/// Writes a trace of the built-in arm, `seconds` long at 10 ms a sample, swinging its first
/// joint; returns its path.
fn write_trace(dir: &Path, name: &str, seconds: f64) -> PathBuf {
    let mut text = columns(2).join(",");
    let samples = (seconds / 0.01).round() as usize;
    for i in 0..=samples {
        let t = i as f64 * 0.01;
        let q1 = -1.5 + 0.5 * t.sin();
        text.push_str(&format!("\n{t},{q1},0,{q1},0,0,0,0,0,0,0,0,0,0,0"));
    }
    text.push('\n');
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// A folder holding an executable `ffmpeg` that runs `script` (sh).
fn fake_ffmpeg(dir: &Path, name: &str, script: &str) -> PathBuf {
    let bin = dir.join(name);
    std::fs::create_dir_all(&bin).unwrap();
    let ffmpeg = bin.join("ffmpeg");
    std::fs::write(&ffmpeg, format!("#!/bin/sh\n{script}\n")).unwrap();
    std::fs::set_permissions(&ffmpeg, std::fs::Permissions::from_mode(0o755)).unwrap();
    bin
}

/// `mj_ilc args` in `dir` with `bin` first on PATH and the stall timeout at 2 s, under BOUND.
fn mj_ilc_with(dir: &Path, bin: &Path, args: &[&str]) -> Output {
    let path = std::env::var_os("PATH").unwrap_or_default();
    let mut paths = vec![bin.to_path_buf()];
    paths.extend(std::env::split_paths(&path));
    let mut cmd = Command::new(common::bin());
    cmd.args(args)
        .current_dir(dir)
        .env("PATH", std::env::join_paths(paths).unwrap())
        .env(STALL_VARIABLE, STALL)
        .env_remove("RUST_BACKTRACE");
    run_with_timeout(cmd, dir, BOUND)
        .unwrap_or_else(|| panic!("mj_ilc {args:?} did not end within {BOUND:?}"))
}

/// The names in `dir`.
fn names(dir: &Path) -> Vec<String> {
    let mut n: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    n.sort();
    n
}

/// The fakes of a hung ffmpeg: one that never reads its input, and one that reads it all and
/// then neither writes nor exits (`exec`: the process stopped is the one that hangs).
const HUNG: [(&str, &str, &str); 2] = [
    (
        "never_reads",
        "exec sleep 90",
        "took none of frame 0 for 2 s",
    ),
    (
        "never_exits",
        "cat > /dev/null\nexec sleep 90",
        "neither finished the video nor exited for 2 s",
    ),
];

/// N12: `render` through a hung ffmpeg ends (exit 1) once the encoder has made no progress for
/// the stall timeout, saying so, with nothing written.
#[test]
fn n12_render_stops_an_encoder_that_hangs() {
    if !possible("n12_render_stops_an_encoder_that_hangs", None) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let trace = write_trace(d, "trace.csv", 0.5);
    let out = d.join("out");
    std::fs::create_dir(&out).unwrap();
    for (name, script, said) in HUNG {
        let bin = fake_ffmpeg(d, name, script);
        let video = out.join("v.webm");
        let o = mj_ilc_with(
            d,
            &bin,
            &[
                "render",
                trace.to_str().unwrap(),
                "--out",
                video.to_str().unwrap(),
            ],
        );
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{name}: {err}");
        assert!(
            err.contains(said) && err.contains("v.webm"),
            "{name}: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
        assert!(names(&out).is_empty(), "{name}: left {:?}", names(&out));
    }
}

/// N12: a `--video` run whose ffmpeg hangs or writes nothing keeps its results: its files are
/// written and committed, the video is skipped with the reason (stderr, the page), and there is
/// no motion.webm.
#[test]
fn n12_a_video_run_keeps_its_results_when_its_encoder_fails() {
    if !possible(
        "n12_a_video_run_keeps_its_results_when_its_encoder_fails",
        None,
    ) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cases = [
        HUNG[0],
        (
            "writes_nothing",
            "exec cat > /dev/null",
            "ffmpeg wrote an empty file",
        ),
    ];
    for (name, script, said) in cases {
        let bin = fake_ffmpeg(d, name, script);
        let run = d.join(format!("run_{name}"));
        let o = mj_ilc_with(
            d,
            &bin,
            &[
                "--video",
                "--iterations",
                "1",
                "--duration",
                "0.2",
                "--out",
                run.to_str().unwrap(),
            ],
        );
        let err = stderr(&o);
        assert!(o.status.success(), "{name}: {err}");
        let said_video: Vec<&str> = err.lines().filter(|l| l.contains("video")).collect();
        assert_eq!(said_video.len(), 1, "{name}: {said_video:?}");
        let line = said_video[0];
        assert!(
            line.starts_with(
                "video skipped (the still arm_k1.png is written): failed: motion.webm: "
            ) && line.contains(said),
            "{name}: {line}"
        );
        for file in [
            "summary.json",
            "trace_k1.csv",
            "trace_kN.csv",
            "arm_k1.png",
            "index.html",
        ] {
            assert!(run.join(file).exists(), "{name}: {file} missing");
        }
        assert!(!run.join("motion.webm").exists(), "{name}");
        let page = std::fs::read_to_string(run.join("index.html")).unwrap();
        assert!(page.contains("No video: failed"), "{name}");
    }
}

/// N12: an ffmpeg that exits 0 having written nothing, or something that is not a WebM, is a
/// failure (exit 1) and leaves no file, not a success with a 0-byte video.
#[test]
fn n12_render_checks_that_the_encoder_wrote_a_webm() {
    if !possible("n12_render_checks_that_the_encoder_wrote_a_webm", None) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let trace = write_trace(d, "trace.csv", 0.2);
    let out = d.join("out");
    std::fs::create_dir(&out).unwrap();
    // The output is ffmpeg's last argument.
    let junk = "cat > /dev/null\nfor a; do last=\"$a\"; done\necho 'no video' > \"$last\"";
    for (name, script, said) in [
        (
            "nothing",
            "exec cat > /dev/null",
            "ffmpeg wrote an empty file",
        ),
        (
            "junk",
            junk,
            "not a WebM (it does not begin with the EBML header",
        ),
    ] {
        let bin = fake_ffmpeg(d, name, script);
        let video = out.join("v.webm");
        let o = mj_ilc_with(
            d,
            &bin,
            &[
                "render",
                trace.to_str().unwrap(),
                "--out",
                video.to_str().unwrap(),
            ],
        );
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{name}: {err}");
        assert!(err.contains(said), "{name}: {err}");
        assert!(names(&out).is_empty(), "{name}: left {:?}", names(&out));
    }
}

/// Whether process `pid` has ended (gone, or a zombie nobody has reaped yet).
fn ended(pid: &str) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        Err(_) => true,
        Ok(stat) => stat
            .rsplit_once(')')
            .is_some_and(|(_, rest)| rest.trim_start().starts_with('Z')),
    }
}

/// The real ffmpeg on PATH.
fn real_ffmpeg() -> PathBuf {
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .map(|d| d.join("ffmpeg"))
        .find(|p| p.is_file())
        .expect("ffmpeg on PATH")
}

/// N13: `render` killed (SIGKILL) while it encodes, at three moments, leaves nothing beside its
/// output, and an old video there whole; the next render writes a WebM of the right length.
#[test]
fn n13_a_killed_render_leaves_nothing_behind() {
    if !possible("n13_a_killed_render_leaves_nothing_behind", Some("ffprobe")) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // 600 frames: more than any machine draws in the time before the kill.
    let long = write_trace(d, "long.csv", 20.0);
    let mark = d.join("ffmpeg.pid");
    let wrapper = format!(
        "echo $$ > '{}'\nexec '{}' \"$@\"",
        mark.display(),
        real_ffmpeg().display()
    );
    let bin = fake_ffmpeg(d, "wrapped", &wrapper);
    let out = d.join("out");
    std::fs::create_dir(&out).unwrap();
    let video = out.join("v.webm");
    std::fs::write(&video, "an old video").unwrap();
    let path = std::env::join_paths(std::iter::once(bin.clone()).chain(std::env::split_paths(
        &std::env::var_os("PATH").unwrap_or_default(),
    )))
    .unwrap();
    for delay_ms in [100, 500, 1500] {
        let _ = std::fs::remove_file(&mark);
        let mut child = Command::new(common::bin())
            .args([
                "render",
                long.to_str().unwrap(),
                "--out",
                video.to_str().unwrap(),
            ])
            .env("PATH", &path)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let started = Instant::now();
        while !mark.exists() && started.elapsed() < BOUND {
            std::thread::sleep(Duration::from_millis(10));
        }
        std::thread::sleep(Duration::from_millis(delay_ms));
        // Still encoding (the trace takes far longer), and killed without a chance to clean.
        assert!(
            child.try_wait().unwrap().is_none(),
            "render ended before the kill"
        );
        child.kill().unwrap();
        child.wait().unwrap();
        // ffmpeg sees its input end, finishes and exits on its own.
        let pid = std::fs::read_to_string(&mark).unwrap().trim().to_string();
        let waiting = Instant::now();
        while !ended(&pid) {
            assert!(waiting.elapsed() < BOUND, "ffmpeg {pid} did not exit");
            std::thread::sleep(Duration::from_millis(20));
        }
        assert_eq!(names(&out), ["v.webm"], "killed after {delay_ms} ms");
        assert_eq!(std::fs::read_to_string(&video).unwrap(), "an old video");
    }
    // The next render replaces the old video whole, with a WebM of 0.2 s (6 frames at 30 /s).
    let short = write_trace(d, "short.csv", 0.2);
    let o = mj_ilc_with(
        d,
        &bin,
        &[
            "render",
            short.to_str().unwrap(),
            "--out",
            video.to_str().unwrap(),
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(names(&out), ["v.webm"]);
    let bytes = std::fs::read(&video).unwrap();
    assert_eq!(bytes[..4], [0x1A, 0x45, 0xDF, 0xA3], "the EBML header");
    let probe = Command::new("ffprobe")
        .args(["-v", "error", "-show_entries", "format=duration"])
        .args(["-of", "default=noprint_wrappers=1:nokey=1"])
        .arg(&video)
        .output()
        .unwrap();
    let duration: f64 = String::from_utf8_lossy(&probe.stdout)
        .trim()
        .parse()
        .unwrap();
    // The container's duration is the frames' within one frame (1/30 s).
    assert!((duration - 0.2).abs() <= 1.0 / 30.0, "duration {duration}");
}
