//! Regression (N5, N22): a single output file (`chain --out`) was written to a temporary file and
//! renamed over whatever the path named, so a device node or a link to one (as root:
//! `/dev/null`, `/dev/full`, the `/dev/stdout` link) became a regular file holding the JSON, and
//! `chain arm.xml --out arm.xml` replaced its own input.
//!
//! The links below live in a temporary folder, so the tests never touch the machine's `/dev`:
//! before the fix each link was replaced by a regular file, the same defect.

use crate::common;
use std::os::unix::fs::FileTypeExt as _;
use std::path::Path;

use common::{mj_ilc, stderr, stdout};

fn two_link() -> String {
    format!("{}/models/two_link.xml", env!("CARGO_MANIFEST_DIR"))
}

fn is_link(p: &Path) -> bool {
    std::fs::symlink_metadata(p)
        .map(|m| m.file_type().is_symlink())
        .unwrap_or(false)
}

/// A link to `/dev/null` stays a link and `/dev/null` a device: the JSON goes through to it.
#[test]
fn n5_a_device_is_written_through_not_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("null.json");
    std::os::unix::fs::symlink("/dev/null", &link).unwrap();
    let o = mj_ilc(
        dir.path(),
        &["chain", &two_link(), "--out", link.to_str().unwrap()],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(is_link(&link), "the link was replaced by a file");
    assert!(std::fs::metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());
}

/// Through a link to `/dev/full` the write fails as the device does (exit 1, no space left), and
/// the link is left as it was.
#[test]
fn n5_a_full_device_fails_the_write_and_stays() {
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("full.json");
    std::os::unix::fs::symlink("/dev/full", &link).unwrap();
    let o = mj_ilc(
        dir.path(),
        &["chain", &two_link(), "--out", link.to_str().unwrap()],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("No space left"), "{}", stderr(&o));
    assert!(is_link(&link), "the link was replaced by a file");
}

/// A link to the process's own stdout (what `/dev/stdout` is) receives the JSON.
#[test]
fn n5_stdout_through_a_link_gets_the_json() {
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("stdout.json");
    std::os::unix::fs::symlink("/proc/self/fd/1", &link).unwrap();
    let o = mj_ilc(
        dir.path(),
        &["chain", &two_link(), "--out", link.to_str().unwrap()],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(is_link(&link), "the link was replaced by a file");
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON on stdout");
    assert_eq!(json["bodies"].as_array().map(Vec::len), Some(2));
}

/// `chain arm.xml --out arm.xml` is refused (exit 2) and the model is left byte for byte, also
/// when the two paths differ (through a link).
#[test]
fn n22_the_input_is_never_the_output() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("arm.xml");
    std::fs::copy(two_link(), &model).unwrap();
    let before = std::fs::read(&model).unwrap();
    let alias = dir.path().join("alias.xml");
    std::os::unix::fs::symlink(&model, &alias).unwrap();
    for out in [&model, &alias] {
        let o = mj_ilc(
            dir.path(),
            &[
                "chain",
                model.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ],
        );
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(
            stderr(&o).contains("the MJCF file itself"),
            "{}",
            stderr(&o)
        );
        assert_eq!(std::fs::read(&model).unwrap(), before);
    }
}
