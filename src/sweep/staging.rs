//! A case's staging folder: where a case's files are written before its folder is put in place
//! whole, and which of them a later task may remove.
//!
//! A staging folder is `cases/.<id>.staging.<pid>.<random>`, and while it is written it holds a
//! marker file, `.mj_ilc-staging`, on which its writer holds an exclusive `flock`. The kernel releases
//! the lock when the writer dies, however it dies, so a task that starts case `id` removes exactly
//! the staging folders of `id` whose writers are gone: those named so that hold the marker
//! unlocked, and empty ones (a writer killed before it made its marker). Nothing else is removed:
//! an entry that only looks like one (`.0.notes/`, or a staging name without the marker and with
//! files in it) is not the tool's.

use std::fs::File;
use std::io::Write as _;
use std::os::unix::fs::{OpenOptionsExt as _, PermissionsExt as _};
use std::path::{Path, PathBuf};

use super::folder::{staging_id, STAGING_MARK};
use crate::report::OutputError;

/// The marker file of a staging folder being written.
pub(super) const MARKER: &str = ".mj_ilc-staging";

/// A case's files being written; dropped without being committed
/// ([`super::SweepDir::commit`]), they are removed.
#[derive(Debug)]
pub struct CaseStage {
    pub(super) staging: tempfile::TempDir,
    /// The marker file, locked for as long as the stage lives.
    pub(super) marker: File,
    pub(super) target: PathBuf,
    pub(super) id: usize,
}

impl CaseStage {
    /// Removes the staging folders of case `id` in `cases` whose writers are gone (see the
    /// module's documentation), then starts a fresh one for the case folder `target`.
    ///
    /// # Errors
    /// The folder or its marker cannot be created.
    pub(super) fn start(
        cases: &Path,
        id: usize,
        target: PathBuf,
    ) -> Result<CaseStage, OutputError> {
        remove_dead(cases, id);
        let folder = |source| OutputError::Folder {
            path: cases.to_path_buf(),
            source,
        };
        // 0777 less the umask, as a folder made directly would be (tempfile's default is 0700).
        let staging = tempfile::Builder::new()
            .prefix(&format!(".{id}{STAGING_MARK}{}.", std::process::id()))
            .permissions(std::fs::Permissions::from_mode(0o777))
            .tempdir_in(cases)
            .map_err(folder)?;
        let marker_path = staging.path().join(MARKER);
        let write_error = |source| OutputError::Write {
            path: marker_path.clone(),
            source,
        };
        let mut marker = File::create_new(&marker_path).map_err(write_error)?;
        rustix::fs::flock(
            &marker,
            rustix::fs::FlockOperation::NonBlockingLockExclusive,
        )
        .map_err(|e| write_error(e.into()))?;
        writeln!(
            marker,
            "the staging folder of case {id}, being written by mj_ilc process {}",
            std::process::id()
        )
        .map_err(write_error)?;
        Ok(CaseStage {
            staging,
            marker,
            target,
            id,
        })
    }

    /// The staging folder to write the case's files into.
    pub fn path(&self) -> &Path {
        self.staging.path()
    }
}

/// Removes the staging folders of case `id` in `cases` whose writers are gone; leaves anything
/// it cannot prove is one (and says nothing: a folder left is skipped by every reader).
fn remove_dead(cases: &Path, id: usize) {
    let Ok(entries) = std::fs::read_dir(cases) else {
        return;
    };
    for entry in entries.flatten() {
        let ours = entry
            .file_name()
            .to_str()
            .is_some_and(|name| staging_id(name) == Some(id));
        if !ours || !entry.file_type().is_ok_and(|t| t.is_dir()) {
            continue;
        }
        let path = entry.path();
        if std::fs::remove_dir(&path).is_ok() {
            continue; // empty: its writer died before it made its marker
        }
        if writer_is_gone(&path.join(MARKER)) {
            let _ = std::fs::remove_dir_all(&path);
        }
    }
}

/// Whether `marker` is a staging marker (a regular file, not a link) that no process holds
/// locked.
fn writer_is_gone(marker: &Path) -> bool {
    if !std::fs::symlink_metadata(marker).is_ok_and(|m| m.file_type().is_file()) {
        return false;
    }
    let flags = rustix::fs::OFlags::NONBLOCK | rustix::fs::OFlags::NOFOLLOW;
    let Ok(file) = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(flags.bits() as i32)
        .open(marker)
    else {
        return false;
    };
    // Taken and released at once (when `file` closes): the writer, if alive, holds it.
    rustix::fs::flock(&file, rustix::fs::FlockOperation::NonBlockingLockExclusive).is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A live stage's folder is kept, a dead writer's removed, and look-alikes are left alone.
    #[test]
    fn only_dead_writers_staging_folders_are_removed() {
        let dir = tempfile::tempdir().unwrap();
        let cases = dir.path();
        let live = CaseStage::start(cases, 0, cases.join("0")).unwrap();
        // A dead writer's: its marker is there and nobody holds it.
        let dead = cases.join(".0.staging.1.dead");
        std::fs::create_dir(&dead).unwrap();
        std::fs::write(dead.join(MARKER), "").unwrap();
        std::fs::write(dead.join("summary.json"), "{}").unwrap();
        let empty = cases.join(".0.staging.2.empty");
        std::fs::create_dir(&empty).unwrap();
        // The user's: a note beside, a staging-like name without a marker, another case's.
        let notes = cases.join(".0.notes");
        std::fs::create_dir(&notes).unwrap();
        std::fs::write(notes.join(MARKER), "").unwrap();
        let unmarked = cases.join(".0.staging.3.mine");
        std::fs::create_dir(&unmarked).unwrap();
        std::fs::write(unmarked.join("keep.txt"), "mine").unwrap();
        let other = cases.join(".1.staging.4.other");
        std::fs::create_dir(&other).unwrap();
        std::fs::write(other.join(MARKER), "").unwrap();

        let second = CaseStage::start(cases, 0, cases.join("0")).unwrap();
        assert!(
            live.path().join(MARKER).is_file(),
            "a live stage was removed"
        );
        assert!(second.path().is_dir());
        assert!(!dead.exists() && !empty.exists());
        for kept in [&notes, &unmarked, &other] {
            assert!(kept.is_dir(), "{} was removed", kept.display());
        }
        drop(live);
        drop(second);
        assert!(!cases.read_dir().unwrap().flatten().any(|e| e
            .file_name()
            .to_string_lossy()
            .starts_with(&format!(".0{STAGING_MARK}{}", std::process::id()))));
    }
}
