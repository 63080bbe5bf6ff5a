//! Regression (N10, the nominal model's part): a FIFO as a `.json` nominal model blocked for
//! ever, a link to `/dev/zero` there read until memory ran out, and a 17 MiB chain JSON was
//! accepted although model files are limited to 16 MiB. Each is now refused at once (exit 2),
//! naming the file and what it is.

use crate::common;
use std::process::Command;
use std::time::Duration;

use common::{run_with_timeout, stderr};

/// Runs the main job with `nominal.model` = `model` (in `dir`), bounded in time and memory.
fn with_nominal(dir: &std::path::Path, model: &str) -> std::process::Output {
    let config = dir.join("scenario.json");
    std::fs::write(
        &config,
        serde_json::json!({ "nominal": { "model": model } }).to_string(),
    )
    .unwrap();
    let mut cmd = Command::new("prlimit");
    cmd.args(["--as=4000000000", common::bin(), "--config"])
        .arg(&config)
        .args(["--iterations", "1", "--no-plots", "--out", "out"])
        .current_dir(dir);
    run_with_timeout(cmd, dir, Duration::from_secs(20)).expect("it ends within 20 s")
}

fn refused(o: &std::process::Output, needles: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for n in needles {
        assert!(err.contains(n), "should say {n}: {err}");
    }
    assert_eq!(err.lines().count(), 1, "{err}");
}

#[test]
fn n10_a_fifo_nominal_model_is_refused_not_waited_for() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("arm.json");
    rustix::fs::mkfifoat(rustix::fs::CWD, &fifo, rustix::fs::Mode::RUSR).unwrap();
    refused(&with_nominal(dir.path(), "arm.json"), &["arm.json", "FIFO"]);
}

#[test]
fn n10_a_link_to_dev_zero_is_refused_not_read() {
    let dir = tempfile::tempdir().unwrap();
    std::os::unix::fs::symlink("/dev/zero", dir.path().join("arm.json")).unwrap();
    refused(
        &with_nominal(dir.path(), "arm.json"),
        &["arm.json", "character device"],
    );
}

/// A chain description past 16 MiB (the same bound as a model file) is refused by its size.
#[test]
fn n10_a_chain_description_over_16_mib_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let chain = dir.path().join("arm.json");
    let o = common::mj_ilc(
        dir.path(),
        &[
            "chain",
            concat!(env!("CARGO_MANIFEST_DIR"), "/models/two_link.xml"),
            "--out",
            chain.to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&chain).unwrap();
    let padded = format!(
        "{}{}}}",
        &text.trim_end()[..text.trim_end().len() - 1],
        " ".repeat(17 << 20)
    );
    std::fs::write(&chain, padded).unwrap();
    refused(
        &with_nominal(dir.path(), "arm.json"),
        &["arm.json", "16 MiB"],
    );
}
