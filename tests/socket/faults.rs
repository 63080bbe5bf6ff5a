//! Each fault of a socket plant ends the run with its exit code and one line naming the address
//! and the step: a lost plant (closed, silent, malformed, reporting an error, unreachable) is exit
//! 1 with no result set; a state gone non-finite is a divergence, exit 3, as in-process; a plant
//! that is not the nominal model's arm is exit 2. Nothing hangs or panics.

use std::path::Path;
use std::process::Output;

use super::common::{mj_ilc, stderr, stdout};
use super::servers::{at_rest, fake_plant, repo, Answer};

/// A short run (2 iterations of 50 steps) on the plant at `address`, into `dir/out`.
fn short_run(dir: &Path, address: &str, extra: &[&str]) -> Output {
    let nominal = repo("models/two_link.xml");
    let out = dir.join("out");
    let mut args = vec![
        "--plant-socket",
        address,
        "--nominal",
        nominal.to_str().unwrap(),
        "--iterations",
        "2",
        "--duration",
        "0.05",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    mj_ilc(dir, &args)
}

/// Exit `code`, one line on stderr holding every one of `words`, no panic, and no result set.
fn failed_without_result(o: &Output, dir: &Path, code: i32, words: &[&str]) {
    let err = stderr(o);
    assert_eq!(
        o.status.code(),
        Some(code),
        "stderr: {err}\nstdout: {}",
        stdout(o)
    );
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    for w in words {
        assert!(err.contains(w), "{w:?} not in: {err}");
    }
    assert!(
        !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
        "{err}"
    );
    assert!(
        !dir.join("out/summary.json").exists(),
        "no result set is written"
    );
}

/// The fake at rest, with `answer` for line `at` (0: hello, 1: the first reset, 1 + i: step i
/// of iteration 1).
fn at_rest_but(
    at: usize,
    answer: impl Fn() -> Answer + Send + 'static,
) -> impl Fn(usize, &str) -> Answer + Send + 'static {
    move |i, line| if i == at { answer() } else { at_rest(line) }
}

#[test]
fn a_plant_that_closes_mid_run_is_exit_1_naming_the_address_and_the_step() {
    let dir = tempfile::tempdir().unwrap();
    let address = fake_plant(dir.path(), at_rest_but(21, || Answer::Close));
    let o = short_run(dir.path(), &address, &[]);
    let words = [
        address.as_str(),
        "closed the connection",
        "at step 20 of iteration 1",
    ];
    failed_without_result(&o, dir.path(), 1, &words);
}

#[test]
fn a_plant_that_stops_answering_is_exit_1_after_the_timeout() {
    let dir = tempfile::tempdir().unwrap();
    let address = fake_plant(dir.path(), at_rest_but(3, || Answer::Silent));
    let o = short_run(dir.path(), &address, &["--plant-timeout", "0.3"]);
    let words = [
        address.as_str(),
        "no answer within 0.3 s",
        "at step 2 of iteration 1",
    ];
    failed_without_result(&o, dir.path(), 1, &words);
}

#[test]
fn a_malformed_line_is_exit_1_naming_the_step_and_its_first_80_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let junk = format!("this is not JSON {}", "x".repeat(100));
    let line = junk.clone();
    let address = fake_plant(
        dir.path(),
        at_rest_but(4, move || Answer::Line(line.clone())),
    );
    let o = short_run(dir.path(), &address, &[]);
    failed_without_result(
        &o,
        dir.path(),
        1,
        &["malformed", "at step 3 of iteration 1", &junk[..80]],
    );
    assert!(
        !stderr(&o).contains(&junk[..81]),
        "only the first 80 bytes are quoted"
    );
}

#[test]
fn a_state_of_the_wrong_length_is_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    let three = r#"{"t":0.001,"q":[0.0,0.0,0.0],"dq":[0.0,0.0]}"#;
    let address = fake_plant(
        dir.path(),
        at_rest_but(2, move || Answer::Line(three.into())),
    );
    let o = short_run(dir.path(), &address, &[]);
    failed_without_result(
        &o,
        dir.path(),
        1,
        &["q and dq of 2 numbers", "at step 1 of iteration 1"],
    );
}

#[test]
fn an_error_the_plant_reports_is_exit_1_in_its_words() {
    let dir = tempfile::tempdir().unwrap();
    let stop = r#"{"ok":false,"error":"the arm's e-stop is pressed"}"#;
    let address = fake_plant(
        dir.path(),
        at_rest_but(30, move || Answer::Line(stop.into())),
    );
    let o = short_run(dir.path(), &address, &[]);
    failed_without_result(
        &o,
        dir.path(),
        1,
        &["the arm's e-stop is pressed", "at step 29"],
    );
}

#[test]
fn no_plant_at_the_address_is_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    let address = format!("unix:{}", dir.path().join("nobody.sock").display());
    let o = short_run(dir.path(), &address, &[]);
    failed_without_result(&o, dir.path(), 1, &[&address, "cannot connect"]);
}

#[test]
fn a_plant_of_other_joints_or_protocol_is_exit_2_at_hello() {
    for (hello, words) in [
        (
            r#"{"ok":true,"protocol":1,"joints":3}"#,
            "the plant has 3 joints; the nominal model has 2",
        ),
        (
            r#"{"ok":true,"protocol":2,"joints":2}"#,
            "the plant speaks protocol 2; this tool speaks 1",
        ),
        (
            r#"{"ok":false,"error":"I am a 6-joint arm"}"#,
            "the plant refused: I am a 6-joint arm",
        ),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let address = fake_plant(
            dir.path(),
            at_rest_but(0, move || Answer::Line(hello.into())),
        );
        let o = short_run(dir.path(), &address, &[]);
        failed_without_result(&o, dir.path(), 2, &[&address, words]);
        // Nothing of a run's table comes before a plant that never answered as one.
        assert_eq!(stdout(&o), "", "{}", stderr(&o));
    }
}

#[test]
fn a_state_gone_non_finite_is_a_divergence_exit_3_with_its_result() {
    // JSON's null (as serde_json writes a NaN) and Python's NaN token alike.
    for state in [
        r#"{"t":0.004,"q":[null,0.0],"dq":[0.0,0.0]}"#,
        r#"{"t":0.004,"q":[0.0,0.0],"dq":[NaN,Infinity]}"#,
    ] {
        let dir = tempfile::tempdir().unwrap();
        let address = fake_plant(
            dir.path(),
            at_rest_but(5, move || Answer::Line(state.into())),
        );
        let o = short_run(dir.path(), &address, &[]);
        assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
        assert!(
            stdout(&o).contains("diverged in iteration 1 at t = 0.004 s"),
            "{}",
            stdout(&o)
        );
        let summary = std::fs::read_to_string(dir.path().join("out/summary.json")).unwrap();
        assert!(summary.contains("the state became non-finite"), "{summary}");
    }
}

#[test]
fn a_plant_that_reports_its_own_divergence_is_exit_3() {
    let dir = tempfile::tempdir().unwrap();
    let unstable = r#"{"ok":false,"error":"MuJoCo raised mjWARN_BADQACC","diverged":true}"#;
    let address = fake_plant(
        dir.path(),
        at_rest_but(10, move || Answer::Line(unstable.into())),
    );
    let o = short_run(dir.path(), &address, &[]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(stdout(&o).contains("mjWARN_BADQACC"), "{}", stdout(&o));
}

#[test]
fn a_socket_needs_a_nominal_model_and_a_well_formed_address() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let out = out.to_str().unwrap();
    let o = mj_ilc(
        dir.path(),
        &["--plant-socket", "unix:/tmp/x.sock", "--out", out],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--nominal") && stderr(&o).contains("plant.socket"),
        "{}",
        stderr(&o)
    );
    let o = mj_ilc(
        dir.path(),
        &[
            "--plant-socket",
            "/tmp/x.sock",
            "--nominal",
            "m.xml",
            "--out",
            out,
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("expected unix:PATH or tcp:HOST:PORT"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.path().join("out/summary.json").exists());
}
