//! Regression (N14): a nominal chain of many links gave a "one-line" error of megabytes (it
//! listed every joint), and numbers like 1e-300 were printed with 300 digits in errors and
//! warnings. Messages now name the first difference and write numbers short.

use crate::common;
use common::{mj_ilc, stderr};

/// A chain description of `n` hinge links, compact JSON.
fn long_chain(n: usize) -> String {
    let body = |i: usize| {
        let parent = if i == 0 {
            "null".to_string()
        } else {
            (i - 1).to_string()
        };
        format!(
            r#"{{"name":"b{i}","parent":{parent},"position":[0.1,0,0],"orientation":[1,0,0,0],"joint":{{"kind":"hinge","axis":[0,1,0],"anchor":[0,0,0],"armature":0,"damping":0}},"mass":0.1,"com":[0.05,0,0],"inertia":[[1e-4,0,0],[0,1e-4,0],[0,0,1e-4]]}}"#
        )
    };
    let bodies: Vec<String> = (0..n).map(body).collect();
    format!(
        r#"{{"gravity":[0,0,-9.81],"bodies":[{}]}}"#,
        bodies.join(",")
    )
}

/// One iteration of the main job with `chain` (a chain description) as `nominal.model`: its
/// output and stderr.
fn run_with_nominal_chain(chain: &str) -> (std::process::Output, String) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("chain.json"), chain).unwrap();
    std::fs::write(
        dir.path().join("scenario.json"),
        r#"{"nominal":{"model":"chain.json"}}"#,
    )
    .unwrap();
    let o = mj_ilc(
        dir.path(),
        &[
            "--config",
            "scenario.json",
            "--iterations",
            "1",
            "--out",
            "out",
        ],
    );
    let err = stderr(&o);
    (o, err)
}

/// A nominal model of 50 000 joints for the two-joint arm: refused in one short line that says
/// how many joints each has and where they first differ.
#[test]
fn n14_a_long_chain_is_refused_in_one_short_line() {
    let (o, err) = run_with_nominal_chain(&long_chain(50_000));
    assert_eq!(o.status.code(), Some(2), "{}", &err[..err.len().min(2000)]);
    assert!(err.len() < 1000, "{} bytes", err.len());
    assert_eq!(err.lines().count(), 1);
    assert!(
        err.contains("50000 joint(s), the plant has 2") && err.contains("joint 3"),
        "{err}"
    );
}

/// A value of −1e-300 in an error is written as -1e-300, not as 300 decimals: a nominal chain
/// whose first link has that mass.
#[test]
fn n14_tiny_and_huge_numbers_are_written_short() {
    let chain = long_chain(2).replacen("\"mass\":0.1", "\"mass\":-1e-300", 1);
    let (o, err) = run_with_nominal_chain(&chain);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("-1e-300") && err.contains("mass"), "{err}");
    assert!(err.len() < 400, "{err}");
}
