//! Regression (N7, N16, N17, N18, N19): what the output folder's writer removed or followed that
//! was not its own. A file put into the output folder while a run was writing was deleted at the
//! swap; `--out out/.` ran the whole job and then failed; a user's `.out.staging.mine/` and a
//! folder listed in a hand-made `manifest.json` were deleted; a dangling `.out.lock` link created
//! a file where it pointed; every output folder left its `.NAME.lock` behind; a lock that is a
//! folder, and a link to a result set, were reported in words that did not say so.

use crate::common;
use std::path::Path;
use std::time::Duration;

use common::{mj_ilc, stderr};

/// A quick run into `out` (one iteration, no figures).
fn run(dir: &Path, out: &str) -> std::process::Output {
    mj_ilc(dir, &["--iterations", "1", "--no-plots", "--out", out])
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A file written into the output folder while a 40-iteration run writes its new set is still
/// there, with its content, after the swap (and the new set is whole around it).
#[test]
fn n7_a_file_put_into_the_folder_during_a_run_is_kept() {
    let dir = tempfile::tempdir().unwrap();
    assert_eq!(run(dir.path(), "out").status.code(), Some(0));
    let mut child = std::process::Command::new(common::bin())
        .args(["--iterations", "40", "--no-plots", "--out", "out"])
        .current_dir(dir.path())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(300));
    let notes = dir.path().join("out/notes.txt");
    std::fs::write(&notes, "my notes\n").unwrap();
    assert!(child.wait().unwrap().success());
    assert_eq!(std::fs::read_to_string(&notes).unwrap(), "my notes\n");
    let summary = common::summary(&dir.path().join("out"));
    assert_eq!(summary["iterations"].as_array().unwrap().len(), 40);
}

/// `--out out/.` and `--out out/..` are refused before anything runs; the set in `out` is left.
#[test]
fn n16_a_path_ending_in_a_dot_is_refused_up_front() {
    let dir = tempfile::tempdir().unwrap();
    assert_eq!(run(dir.path(), "out").status.code(), Some(0));
    let before = names(&dir.path().join("out"));
    for out in ["out/.", "out/..", "out/./", "."] {
        let o = run(dir.path(), out);
        assert_eq!(o.status.code(), Some(2), "{out}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("name a folder"),
            "{out}: {}",
            stderr(&o)
        );
        assert!(
            !String::from_utf8_lossy(&o.stdout).contains("k "),
            "{out}: it ran"
        );
    }
    assert_eq!(names(&dir.path().join("out")), before);
    assert_eq!(names(dir.path()), ["out"]);
}

/// Folders beside the output that look like the tool's staging folders but are the user's are
/// never removed: without the tool's mark they are not a killed writer's.
#[test]
fn n17_look_alike_staging_folders_are_the_users() {
    let dir = tempfile::tempdir().unwrap();
    for name in [".out.staging.mine", ".out.staging.123"] {
        std::fs::create_dir(dir.path().join(name)).unwrap();
        std::fs::write(dir.path().join(name).join("keep.txt"), "mine").unwrap();
    }
    assert_eq!(run(dir.path(), "out").status.code(), Some(0));
    for name in [".out.staging.mine", ".out.staging.123"] {
        let kept = dir.path().join(name).join("keep.txt");
        assert_eq!(std::fs::read_to_string(kept).unwrap(), "mine", "{name}");
    }
}

/// A hand-made manifest that lists a folder does not make the folder the tool's: the output is
/// refused (exit 2) and the folder kept.
#[test]
fn n17_a_manifest_listing_a_folder_is_not_a_result_set() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir_all(out.join("data")).unwrap();
    std::fs::write(out.join("data/thesis.tex"), "chapter 1").unwrap();
    let manifest = serde_json::json!({
        "format": "mj_ilc result set",
        "files": [{ "name": "data", "bytes": 0, "sha256": "00" }]
    });
    std::fs::write(out.join("manifest.json"), manifest.to_string()).unwrap();
    let o = run(dir.path(), "out");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("not regular files"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(out.join("data/thesis.tex")).unwrap(),
        "chapter 1"
    );
}

/// A dangling link as the lock is refused, naming the lock, and nothing is created where it
/// points.
#[test]
fn n18_a_lock_link_is_not_followed() {
    let dir = tempfile::tempdir().unwrap();
    let aim = dir.path().join("elsewhere.txt");
    std::os::unix::fs::symlink(&aim, dir.path().join(".out.lock")).unwrap();
    let o = run(dir.path(), "out");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(".out.lock") && stderr(&o).contains("symbolic link"),
        "{}",
        stderr(&o)
    );
    assert!(!aim.exists(), "the link's target was created");
    assert!(!dir.path().join("out").exists());
}

/// No lock file stays beside the output: after a run, nor after a refused one.
#[test]
fn n18_no_lock_file_stays_behind() {
    let dir = tempfile::tempdir().unwrap();
    assert_eq!(run(dir.path(), "out").status.code(), Some(0));
    assert_eq!(names(dir.path()), ["out"]);
    std::fs::create_dir(dir.path().join("other")).unwrap();
    std::fs::write(dir.path().join("other/thesis.tex"), "x").unwrap();
    assert_eq!(run(dir.path(), "other").status.code(), Some(2));
    assert_eq!(names(dir.path()), ["other", "out"]);
}

/// A lock that is a folder is named as the lock; a link to a result set is called a link.
#[test]
fn n19_the_lock_and_a_link_are_named_for_what_they_are() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join(".out.lock")).unwrap();
    let o = run(dir.path(), "out");
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains(".out.lock") && stderr(&o).contains("a folder"),
        "{}",
        stderr(&o)
    );
    assert_eq!(run(dir.path(), "real").status.code(), Some(0));
    std::os::unix::fs::symlink("real", dir.path().join("link")).unwrap();
    let o = run(dir.path(), "link");
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("symbolic link"), "{}", stderr(&o));
    assert!(dir.path().join("real/manifest.json").is_file());
}
