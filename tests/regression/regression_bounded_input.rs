//! Regression: inputs that were not bounded (an allocation of 16 TB, a search that never ends, a
//! scenario path read without end or blocking forever, a 52 MB error message, numbers printed
//! with 309 digits, a page of a million rows) and scenario files that did not mean what they said
//! (arrays read as objects, a summary.json whose other keys were ignored).

use crate::common;
use std::process::Command;

use common::{mj_ilc, stderr, summary};
use mj_ilc::scenario::{Scenario, SUMMARY_KEYS};

/// Asserts exit 2 with every needle in a short, panic-free stderr, and nothing written.
fn refused(args: &[&str], needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mut a = args.to_vec();
    a.extend(["--out", out.to_str().unwrap()]);
    let o = mj_ilc(dir.path(), &a);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: should say {n}: {err}");
    }
    assert!(err.len() < 1000, "{args:?}: {} bytes of error", err.len());
    assert!(!err.contains("panicked"), "{err}");
    assert!(!out.exists(), "{args:?}: wrote output");
}

/// `bench --repeat` beyond 10 000 asked for 16 TB (or overflowed the capacity) and aborted.
#[test]
fn bench_repeat_is_bounded() {
    refused(
        &["bench", "--repeat", "1000000000000"],
        &["--repeat", "10000"],
    );
    refused(
        &["bench", "--repeat", "18446744073709551615"],
        &["--repeat", "10000"],
    );
}

/// `eta-limit --tolerance 1e-300` probed the same η forever; the number is printed short.
#[test]
fn eta_limit_tolerance_is_bounded() {
    refused(
        &["eta-limit", "--tolerance", "1e-300"],
        &["--tolerance 1e-300", "at least 1e-9"],
    );
}

/// `--config /dev/zero` read without bound and a FIFO without writer blocked forever: only a
/// regular file is read.
#[test]
fn config_must_be_a_regular_file() {
    refused(
        &["--config", "/dev/zero"],
        &["/dev/zero", "not a regular file"],
    );
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    refused(
        &["--config", fifo.to_str().unwrap()],
        &["not a regular file"],
    );
}

/// A 5 MB wrong-typed value was echoed whole in the one-line error: the message now quotes at
/// most an excerpt.
#[test]
fn errors_quote_an_excerpt() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("big.json");
    let text = format!("{{\"iterations\": \"{}\"}}", "x".repeat(5_000_000));
    std::fs::write(&p, text).unwrap();
    refused(
        &["--config", p.to_str().unwrap()],
        &["iterations", "characters in all"],
    );
}

/// `--duration 3600` is exactly the largest horizon (3 600 000 steps) and is accepted; one step
/// more is refused for its length; 1e308 is refused for its length (not as "not a multiple"),
/// printed as 1e308.
#[test]
fn duration_bounds_say_the_right_reason() {
    let at = |t: f64| {
        let mut s = Scenario::default();
        s.trajectory.duration = t;
        s.validate().map(|_| ()).map_err(|e| e.to_string())
    };
    at(3600.0).unwrap();
    assert!(at(3600.001).unwrap_err().contains("at most 3600000 steps"));
    refused(
        &["--duration", "1e308"],
        &["--duration 1e308", "at most 3600000"],
    );
    refused(
        &["--duration", "1e-300"],
        &["--duration 1e-300", "multiple of dt"],
    );
}

/// A plant file above 16 MiB is refused before MuJoCo's compiler spends minutes on it.
#[test]
fn huge_model_files_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("huge.xml");
    let mut xml = String::from("<mujoco><!--");
    xml.push_str(&" ".repeat(17 << 20));
    xml.push_str("--></mujoco>");
    std::fs::write(&p, xml).unwrap();
    refused(
        &["--model", p.to_str().unwrap()],
        &["huge.xml", "larger than the 16 MiB"],
    );
}

/// JSON arrays where the scenario has objects were read field by field in order (`[]` ran the
/// paper's scenario): objects only, at every depth, named by key path.
#[test]
fn arrays_are_not_objects() {
    let dir = tempfile::tempdir().unwrap();
    for (json, key) in [
        ("[]", "."),
        (r#"{"gains": [150, 18000, 120, 3]}"#, "gains"),
        (
            r#"{"disturbance": {"sines": [[[100, 0.5]], [[50, 1]]]}}"#,
            "disturbance.sines[0][0]",
        ),
        (r#"{"noise": [1e-5, 0, 7]}"#, "noise"),
    ] {
        let p = dir.path().join("a.json");
        std::fs::write(&p, json).unwrap();
        refused(
            &["--config", p.to_str().unwrap()],
            &[&format!("{key}: expected an object")],
        );
    }
}

/// A file with `mujoco_version` and `scenario` is a summary.json; everything else in it was
/// ignored, unknown keys included. Only the keys `mj_ilc` writes are accepted now, and those are
/// exactly the keys of a summary it wrote.
#[test]
fn summaries_are_read_as_strictly_as_scenarios() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = mj_ilc(
        dir.path(),
        &[
            "--iterations",
            "1",
            "--no-plots",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let mut s = summary(&out);
    let mut keys: Vec<&str> = s.as_object().unwrap().keys().map(String::as_str).collect();
    let mut known = SUMMARY_KEYS.to_vec();
    keys.sort_unstable();
    known.sort_unstable();
    assert_eq!(keys, known);
    s["bogus"] = serde_json::json!(1);
    let p = dir.path().join("s.json");
    std::fs::write(&p, s.to_string()).unwrap();
    refused(
        &["--config", p.to_str().unwrap()],
        &["bogus", "unknown key"],
    );
}

/// The report page of a long run showed every iteration (147 MB for a million): at most 1000 rows
/// now, with k = 1 and the last; summary.json keeps them all.
#[test]
fn the_page_table_is_thinned() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = mj_ilc(
        dir.path(),
        &[
            "--iterations",
            "2500",
            "--duration",
            "0.001",
            "--no-plots",
            "--print-every",
            "2500",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    let rows = page.matches("<tr><td>").count();
    assert!((800..=1001).contains(&rows), "{rows} rows");
    assert!(page.contains("<tr><td>1</td>") && page.contains("<tr><td>2500</td>"));
    assert!(page.contains("summary.json has them all"));
    assert_eq!(summary(&out)["iterations"].as_array().unwrap().len(), 2500);
}
