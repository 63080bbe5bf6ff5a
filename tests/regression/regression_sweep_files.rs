//! Regression (issue 23): what stands in a sweep folder's places.
//!
//! - N10: a FIFO as `plan.json` blocked `sweep run` and `sweep merge` for ever; a link to
//!   `/dev/zero` was read until memory ran out. Every sweep file is now read bounded, and only if
//!   it is a regular file.
//! - N17: a user's `cases/.0.notes/` was deleted as if it were a killed run's staging folder. Only
//!   staging folders the tool made (named `.<id>.staging.<pid>.*`, holding its marker, whose
//!   writer is gone) are removed; anything else in `cases/` is refused or left alone.
//! - N18: links were followed: `cases` as a link sent the case folders out of the sweep folder. A
//!   link as `plan.json`, `cases` or a case folder is refused, naming it, and nothing is written
//!   through it.

use crate::common;
use std::path::Path;

use common::sweep_dir::{entries, finished_sweep, out, refused, sweep};
use common::{stderr, stdout};

fn mkfifo(path: &Path) {
    rustix::fs::mkfifoat(
        rustix::fs::CWD,
        path,
        rustix::fs::Mode::RUSR | rustix::fs::Mode::WUSR,
    )
    .unwrap();
}

/// Both commands on the folder `dir/out` are refused, naming each needle.
fn both_refused(dir: &Path, what: &str, needles: &[&str]) {
    let o = sweep(dir, &["merge", "out", "--no-plots"]);
    refused(&o, &format!("merge: {what}"), needles);
    let o = sweep(dir, &["run", "s.json", "--out", "out"]);
    refused(&o, &format!("run: {what}"), needles);
}

/// A FIFO as `plan.json` is refused at once, as a FIFO, by both commands.
#[test]
fn n10_a_fifo_as_plan_json_is_refused_without_blocking() {
    let dir = finished_sweep();
    let plan = out(&dir).join("plan.json");
    std::fs::remove_file(&plan).unwrap();
    mkfifo(&plan);
    both_refused(dir.path(), "FIFO", &["out/plan.json", "FIFO"]);
}

/// A link to `/dev/zero` as `plan.json` is refused without a byte read, and a folder in its
/// place is refused too.
#[test]
fn n10_dev_zero_or_a_folder_as_plan_json_is_refused_without_reading_it() {
    let dir = finished_sweep();
    let plan = out(&dir).join("plan.json");
    std::fs::remove_file(&plan).unwrap();
    std::os::unix::fs::symlink("/dev/zero", &plan).unwrap();
    both_refused(dir.path(), "/dev/zero", &["out/plan.json", "symbolic link"]);
    std::fs::remove_file(&plan).unwrap();
    std::fs::create_dir(&plan).unwrap();
    both_refused(dir.path(), "a folder", &["out/plan.json", "folder"]);
}

/// A user's folder in `cases/` whose name starts like a staging folder's is never deleted: a
/// foreign name is refused (naming it) and nothing runs.
#[test]
fn n17_a_users_dot_folder_in_cases_is_refused_not_deleted() {
    let dir = finished_sweep();
    let cases = out(&dir).join("cases");
    std::fs::remove_dir_all(cases.join("0")).unwrap();
    std::fs::create_dir(cases.join(".0.notes")).unwrap();
    std::fs::write(cases.join(".0.notes/notes.txt"), "the user's").unwrap();
    let o = sweep(dir.path(), &["run", "s.json", "--out", "out"]);
    refused(&o, "run", &["out/cases/.0.notes", "move it out"]);
    assert_eq!(
        std::fs::read_to_string(cases.join(".0.notes/notes.txt")).unwrap(),
        "the user's"
    );
    let o = sweep(dir.path(), &["merge", "out"]);
    refused(&o, "merge", &["out/cases/.0.notes"]);
}

/// A folder named like a staging folder but without the tool's marker is not the tool's: the
/// case runs beside it and the folder stays, with its file.
#[test]
fn n17_a_staging_look_alike_without_the_marker_is_kept() {
    let dir = finished_sweep();
    let cases = out(&dir).join("cases");
    std::fs::remove_dir_all(cases.join("0")).unwrap();
    let mine = cases.join(".0.staging.1.mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("keep.txt"), "mine").unwrap();
    let o = sweep(dir.path(), &["run", "s.json", "--out", "out"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("1 already done, 1 to run"),
        "{}",
        stdout(&o)
    );
    assert_eq!(
        std::fs::read_to_string(mine.join("keep.txt")).unwrap(),
        "mine"
    );
    assert!(cases.join("0/summary.json").is_file());
    let o = sweep(dir.path(), &["merge", "out", "--no-plots"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// `cases` as a link to a folder elsewhere is refused by both commands, and nothing is written
/// through it.
#[test]
fn n18_cases_as_a_link_is_refused_and_nothing_is_written_through_it() {
    let dir = finished_sweep();
    let elsewhere = dir.path().join("elsewhere");
    std::fs::create_dir(&elsewhere).unwrap();
    let cases = out(&dir).join("cases");
    std::fs::remove_dir_all(&cases).unwrap();
    std::os::unix::fs::symlink(&elsewhere, &cases).unwrap();
    both_refused(dir.path(), "cases link", &["out/cases", "symbolic link"]);
    assert!(entries(&elsewhere).is_empty(), "written through the link");
}

/// A case folder or `plan.json` that is a link, even to a valid copy, is refused naming it.
#[test]
fn n18_a_case_folder_or_plan_json_that_is_a_link_is_refused() {
    let dir = finished_sweep();
    let copy = dir.path().join("copy");
    common::sweep_dir::copy_tree(&out(&dir), &copy);
    let case = out(&dir).join("cases/1");
    std::fs::remove_dir_all(&case).unwrap();
    std::os::unix::fs::symlink(copy.join("cases/1"), &case).unwrap();
    both_refused(dir.path(), "case link", &["out/cases/1", "symbolic link"]);

    let dir = finished_sweep();
    let plan = out(&dir).join("plan.json");
    std::fs::rename(&plan, dir.path().join("plan.json")).unwrap();
    std::os::unix::fs::symlink(dir.path().join("plan.json"), &plan).unwrap();
    both_refused(dir.path(), "plan link", &["out/plan.json", "symbolic link"]);
}
