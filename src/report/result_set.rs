//! A result set written whole or not at all.
//!
//! Everything a command writes goes into a fresh staging folder beside the target
//! (`.<name>.staging.<pid>`, marked as the tool's by a file inside), never into the target
//! itself. [`ResultSet::commit`] then writes `manifest.json` (every file's size and SHA-256) last
//! and puts the staging folder in the target's place in one step: a plain `rename` if there is no
//! target yet, otherwise Linux's `renameat2(RENAME_EXCHANGE)`, which swaps the two folders
//! atomically. Of the old set only the files its manifest lists, with its sizes and hashes, are
//! then removed; anything else found there (a file put into the folder while the new set was
//! written) is moved into the new one. So a reader of the target sees the old set, whole, or the
//! new one, whole, whatever happens in between: an error, a full disk, SIGINT or SIGKILL (a killed
//! run leaves only its marked staging folder, removed by the next writer).
//!
//! A second writer to the same target is refused while the first holds the advisory lock
//! (`flock`) on `.<name>.lock` beside it; the lock file is removed when the set ends, and a link
//! in its place is refused, never followed. A target that exists must be empty or a result set
//! whose entries are exactly the regular files of its manifest: a folder holding anything else,
//! and a symbolic link, are refused, never replaced.

use std::fs::File;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::OutputError;

/// The manifest's file name.
pub const MANIFEST: &str = "manifest.json";

/// What `manifest.json` says: every other file of the set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// Always `"mj_ilc result set"`.
    pub format: String,
    /// The files, by name, in name order.
    pub files: Vec<ManifestEntry>,
}

/// One file of a [`Manifest`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManifestEntry {
    /// File name (the set has no subfolders).
    pub name: String,
    /// Size, bytes.
    pub bytes: u64,
    /// SHA-256 of the content, lower-case hex.
    pub sha256: String,
}

const FORMAT: &str = "mj_ilc result set";

/// A result set being written; dropped without [`ResultSet::commit`], it removes its staging
/// folder and leaves the target as it was.
#[derive(Debug)]
pub struct ResultSet {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
    // Dropped last: the staging folder is gone before another writer may start.
    _lock: Lock,
}

/// The file in a staging folder that marks it as this tool's, so that only a killed writer's
/// staging folder is ever removed, never a folder of the user's that looks like one. It is
/// removed before the set is put in place.
const STAGING_MARK: &str = ".mj_ilc-staging";

/// Whether `entry` (in the target's parent) is a killed writer's staging folder: named
/// `<prefix><pid>`, a folder (not a link to one) and holding [`STAGING_MARK`].
fn is_killed_staging(entry: &std::fs::DirEntry, prefix: &str) -> bool {
    let name = entry.file_name();
    let name = name.to_string_lossy();
    let Some(pid) = name.strip_prefix(prefix) else {
        return false;
    };
    !pid.is_empty()
        && pid.bytes().all(|b| b.is_ascii_digit())
        && entry.file_type().is_ok_and(|t| t.is_dir())
        && std::fs::symlink_metadata(entry.path().join(STAGING_MARK)).is_ok_and(|m| m.is_file())
}

/// The last component of `target` as written: a folder's name, not `.`, `..` or `/` (which
/// cannot be swapped for another folder; `out/.` is `out` itself, busy while it is in use).
fn folder_name(target: &Path) -> Result<String, OutputError> {
    let refuse = || OutputError::NotAResultSet {
        path: target.to_path_buf(),
        reason: "name a folder (not `.`, `..` or `/`, and not a path ending in them)".into(),
    };
    let raw = target.as_os_str().as_encoded_bytes();
    let trimmed = raw.strip_suffix(b"/").unwrap_or(raw);
    let last = trimmed.rsplit(|&b| b == b'/').next().unwrap_or(b"");
    if last.is_empty() || last == b"." || last == b".." {
        return Err(refuse());
    }
    let name = target.file_name().ok_or_else(refuse)?;
    Ok(name.to_string_lossy().into_owned())
}

/// The advisory lock beside a target (`.<name>.lock`): held for the life of a [`ResultSet`],
/// and removed when it ends, so no lock file stays behind.
#[derive(Debug)]
struct Lock {
    path: PathBuf,
    _file: File,
}

impl Lock {
    /// Takes the lock at `path` for `target`. A link is refused (it would create a file where it
    /// points); a lock file another writer removed between our open and our lock is opened again.
    fn take(path: &Path, target: &Path) -> Result<Lock, OutputError> {
        use std::os::unix::fs::{MetadataExt as _, OpenOptionsExt as _};
        let lock_error = |reason: String| OutputError::NotAResultSet {
            path: target.to_path_buf(),
            reason: format!("its lock {}: {reason}", path.display()),
        };
        for _ in 0..100 {
            let file = std::fs::OpenOptions::new()
                .create(true)
                .truncate(false)
                .write(true)
                .custom_flags(rustix::fs::OFlags::NOFOLLOW.bits() as i32)
                .open(path)
                .map_err(|e| {
                    if e.raw_os_error() == Some(rustix::io::Errno::LOOP.raw_os_error()) {
                        lock_error("a symbolic link, not the tool's lock file: remove it".into())
                    } else if e.kind() == std::io::ErrorKind::IsADirectory {
                        lock_error("a folder, not the tool's lock file: remove it".into())
                    } else {
                        lock_error(e.to_string())
                    }
                })?;
            let meta = file.metadata().map_err(|e| lock_error(e.to_string()))?;
            if !meta.is_file() {
                return Err(lock_error("not a regular file: remove it".into()));
            }
            match rustix::fs::flock(&file, rustix::fs::FlockOperation::NonBlockingLockExclusive) {
                Ok(()) => {}
                Err(rustix::io::Errno::WOULDBLOCK) => {
                    return Err(OutputError::Busy {
                        path: target.to_path_buf(),
                        lock: path.to_path_buf(),
                    })
                }
                Err(e) => return Err(lock_error(std::io::Error::from(e).to_string())),
            }
            // A writer that just finished removes its lock file: then ours is an orphan inode
            // and the lock must be taken on the file now at the path.
            let same = std::fs::symlink_metadata(path)
                .is_ok_and(|m| m.dev() == meta.dev() && m.ino() == meta.ino());
            if same {
                return Ok(Lock {
                    path: path.to_path_buf(),
                    _file: file,
                });
            }
        }
        Err(lock_error("it keeps being replaced".into()))
    }
}

impl Drop for Lock {
    fn drop(&mut self) {
        // Removed while still held, so no other writer can be holding this file.
        let _ = std::fs::remove_file(&self.path);
    }
}

impl ResultSet {
    /// Starts a result set for the folder `target`: takes the lock, checks that the target may be
    /// replaced, removes a killed writer's staging folder, and creates a fresh one.
    ///
    /// # Errors
    /// The parent folder cannot be created or written in; another writer holds the lock; the
    /// target is not a folder, or holds files that are not a result set's.
    pub fn create(target: &Path) -> Result<Self, OutputError> {
        // Named by the target whatever part of the way to it failed.
        let folder_error = |_: &Path, source| OutputError::Folder {
            path: target.to_path_buf(),
            source,
        };
        let name = folder_name(target)?;
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent).map_err(|e| folder_error(&parent, e))?;
        let lock = Lock::take(&parent.join(format!(".{name}.lock")), target)?;
        check_replaceable(target)?;
        // Holding the lock, every staging folder of this target that carries the tool's mark is
        // a killed writer's; anything else that merely looks like one is the user's and stays.
        let prefix = format!(".{name}.staging.");
        if let Ok(entries) = std::fs::read_dir(&parent) {
            for e in entries.flatten() {
                if is_killed_staging(&e, &prefix) {
                    let _ = std::fs::remove_dir_all(e.path());
                }
            }
        }
        let staging = parent.join(format!("{prefix}{}", std::process::id()));
        std::fs::create_dir(&staging).map_err(|e| folder_error(&parent, e))?;
        File::create(staging.join(STAGING_MARK)).map_err(|e| folder_error(&staging, e))?;
        Ok(ResultSet {
            target: target.to_path_buf(),
            staging,
            _lock: lock,
            committed: false,
        })
    }

    /// The folder to write the set's files into (the staging folder).
    pub fn dir(&self) -> &Path {
        &self.staging
    }

    /// The folder the set becomes.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Writes the manifest, syncs every file, and puts the set in the target's place in one step;
    /// the old set, if any, is then removed. Returns the manifest.
    ///
    /// # Errors
    /// A file cannot be read back or synced, the manifest cannot be written, or the folders
    /// cannot be swapped; the target is then as it was.
    pub fn commit(mut self) -> Result<Manifest, OutputError> {
        let write_error = |path: &Path, source| OutputError::Write {
            path: path.to_path_buf(),
            source,
        };
        let manifest = manifest_of(&self.staging)?;
        let path = self.staging.join(MANIFEST);
        let mut text =
            serde_json::to_string_pretty(&manifest).map_err(|source| OutputError::Serialize {
                path: path.clone(),
                source,
            })?;
        text.push('\n');
        let mut f = File::create(&path).map_err(|e| write_error(&path, e))?;
        f.write_all(text.as_bytes())
            .and_then(|()| f.sync_all())
            .map_err(|e| write_error(&path, e))?;
        // The mark goes last, just before the swap: a writer killed before this point leaves a
        // marked staging folder, which the next one removes.
        let mark = self.staging.join(STAGING_MARK);
        std::fs::remove_file(&mark).map_err(|e| write_error(&mark, e))?;
        sync_dir(&self.staging).map_err(|e| write_error(&self.staging, e))?;
        let swapped = if self.target.exists() {
            rustix::fs::renameat_with(
                rustix::fs::CWD,
                &self.staging,
                rustix::fs::CWD,
                &self.target,
                rustix::fs::RenameFlags::EXCHANGE,
            )
            .map_err(|e| write_error(&self.target, e.into()))?;
            true
        } else {
            std::fs::rename(&self.staging, &self.target)
                .map_err(|e| write_error(&self.target, e))?;
            false
        };
        self.committed = true;
        if let Some(parent) = self.target.parent() {
            let _ = sync_dir(if parent.as_os_str().is_empty() {
                Path::new(".")
            } else {
                parent
            });
        }
        if swapped {
            // The staging path now holds the old set, and whatever else was put into the
            // target while this set was written.
            retire(&self.staging, &self.target);
        }
        Ok(manifest)
    }
}

impl Drop for ResultSet {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

/// The manifest of the files in `dir` (every regular file but the manifest itself), each synced
/// to disk as it is hashed.
fn manifest_of(dir: &Path) -> Result<Manifest, OutputError> {
    let read_error = |path: &Path, source| OutputError::Write {
        path: path.to_path_buf(),
        source,
    };
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map_err(|e| read_error(dir, e))?
        .filter_map(|e| e.ok())
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != MANIFEST && n != STAGING_MARK)
        .collect();
    names.sort();
    let mut files = Vec::with_capacity(names.len());
    for name in names {
        let path = dir.join(&name);
        let (bytes, sha256) = hash_file(&path, true).map_err(|e| read_error(&path, e))?;
        files.push(ManifestEntry {
            name,
            bytes,
            sha256,
        });
    }
    Ok(Manifest {
        format: FORMAT.into(),
        files,
    })
}

/// Size and SHA-256 (hex) of the file at `path`; with `sync`, the file is also flushed to disk.
fn hash_file(path: &Path, sync: bool) -> std::io::Result<(u64, String)> {
    let mut f = File::open(path)?;
    let mut hasher = Sha256::new();
    let mut buf = vec![0u8; 1 << 16];
    let mut bytes = 0u64;
    loop {
        let n = f.read(&mut buf)?;
        if n == 0 {
            break;
        }
        bytes += n as u64;
        hasher.update(&buf[..n]);
    }
    if sync {
        f.sync_all()?;
    }
    let digest = hasher.finalize();
    Ok((bytes, digest.iter().map(|b| format!("{b:02x}")).collect()))
}

/// Removes the old set that a swap left at `old`: only the files its manifest lists, each a
/// regular file whose size and hash are the manifest's, and the manifest itself. Anything else
/// (a file put into the output folder while the new set was written, a listed name that is now
/// a folder or holds other bytes) is the user's: it is moved into the new set's folder `target`,
/// under its own name or, where the new set has that name, `<name>.kept-<n>`.
fn retire(old: &Path, target: &Path) {
    let manifest: Option<Manifest> =
        crate::files::read_text_bounded(&old.join(MANIFEST), MAX_MANIFEST_BYTES, "a manifest")
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok());
    let listed = |name: &str| {
        manifest
            .as_ref()
            .and_then(|m| m.files.iter().find(|f| f.name == name))
    };
    let Ok(entries) = std::fs::read_dir(old) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name == MANIFEST {
            continue;
        }
        let regular = e.file_type().is_ok_and(|t| t.is_file());
        let ours = regular
            && listed(&name).is_some_and(|entry| {
                hash_file(&e.path(), false)
                    .is_ok_and(|(bytes, sha)| bytes == entry.bytes && sha == entry.sha256)
            });
        if ours {
            let _ = std::fs::remove_file(e.path());
        } else {
            keep(&e.path(), target, &name);
        }
    }
    let _ = std::fs::remove_file(old.join(MANIFEST));
    // Fails, and leaves the folder, only if something could not be moved.
    let _ = std::fs::remove_dir(old);
}

/// Moves the user's `from` into `target` as `name`, or `<name>.kept-<n>` if that is taken.
fn keep(from: &Path, target: &Path, name: &str) {
    for n in 0..1000 {
        let to = if n == 0 {
            target.join(name)
        } else {
            target.join(format!("{name}.kept-{n}"))
        };
        if std::fs::symlink_metadata(&to).is_err() {
            let _ = std::fs::rename(from, &to);
            return;
        }
    }
}

/// Largest manifest read back, bytes: a set of many thousand files.
const MAX_MANIFEST_BYTES: u64 = 16 << 20;

fn sync_dir(dir: &Path) -> std::io::Result<()> {
    File::open(dir)?.sync_all()
}

/// Checks that `dir` holds exactly one complete result set: its manifest, and every file the
/// manifest lists with its size and hash, and nothing else.
///
/// # Errors
/// What is missing, extra or different.
pub fn verify(dir: &Path) -> Result<Manifest, OutputError> {
    let bad = |reason: String| OutputError::NotAResultSet {
        path: dir.to_path_buf(),
        reason,
    };
    let path = dir.join(MANIFEST);
    let text = crate::files::read_text_bounded(&path, MAX_MANIFEST_BYTES, "a manifest")
        .map_err(|e| bad(format!("{MANIFEST}: {e}")))?;
    let manifest: Manifest =
        serde_json::from_str(&text).map_err(|e| bad(format!("{MANIFEST}: {e}")))?;
    if manifest.format != FORMAT {
        return Err(bad(format!("{MANIFEST} is not an mj_ilc manifest")));
    }
    let mut present: Vec<String> = std::fs::read_dir(dir)
        .map_err(|e| bad(e.to_string()))?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != MANIFEST)
        .collect();
    present.sort();
    let listed: Vec<&str> = manifest.files.iter().map(|f| f.name.as_str()).collect();
    if present != listed {
        let extra: Vec<&String> = present
            .iter()
            .filter(|n| !listed.contains(&n.as_str()))
            .collect();
        let missing: Vec<&&str> = listed
            .iter()
            .filter(|n| !present.iter().any(|p| p == **n))
            .collect();
        return Err(bad(format!(
            "files not in its manifest: {extra:?}; listed but missing: {missing:?}"
        )));
    }
    for entry in &manifest.files {
        let (bytes, sha256) =
            hash_file(&dir.join(&entry.name), false).map_err(|e| bad(e.to_string()))?;
        if bytes != entry.bytes || sha256 != entry.sha256 {
            return Err(bad(format!(
                "{} differs from its manifest entry",
                entry.name
            )));
        }
    }
    Ok(manifest)
}

/// A target may be replaced if it does not exist, is an empty folder, or is a result set whose
/// folder holds only the files of its manifest (their content is not read here).
fn check_replaceable(target: &Path) -> Result<(), OutputError> {
    let refuse = |reason: String| OutputError::NotAResultSet {
        path: target.to_path_buf(),
        reason,
    };
    let meta = match std::fs::symlink_metadata(target) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => {
            return Err(OutputError::Folder {
                path: target.to_path_buf(),
                source: e,
            })
        }
        Ok(m) => m,
    };
    if meta.file_type().is_symlink() {
        let to = std::fs::read_link(target)
            .map(|p| p.display().to_string())
            .unwrap_or_else(|_| "?".into());
        return Err(refuse(format!(
            "it is a symbolic link (to {to}), which the new set would replace: name the folder \
             itself"
        )));
    }
    if !meta.is_dir() {
        return Err(refuse("it exists and is not a folder".into()));
    }
    let entries: Vec<String> = std::fs::read_dir(target)
        .map_err(|e| OutputError::Folder {
            path: target.to_path_buf(),
            source: e,
        })?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    if entries.is_empty() {
        return Ok(());
    }
    let manifest: Option<Manifest> =
        crate::files::read_text_bounded(&target.join(MANIFEST), MAX_MANIFEST_BYTES, "a manifest")
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .filter(|m: &Manifest| m.format == FORMAT);
    let Some(manifest) = manifest else {
        return Err(refuse(format!(
            "it holds files and no {MANIFEST} of an mj_ilc result set, so it is not replaced: \
             choose a new or empty folder"
        )));
    };
    let foreign: Vec<&String> = entries
        .iter()
        .filter(|n| *n != MANIFEST && !manifest.files.iter().any(|f| &f.name == *n))
        .collect();
    let not_files: Vec<&String> = entries
        .iter()
        .filter(|n| *n == MANIFEST || manifest.files.iter().any(|f| &f.name == *n))
        .filter(|n| !std::fs::symlink_metadata(target.join(n.as_str())).is_ok_and(|m| m.is_file()))
        .collect();
    if !not_files.is_empty() {
        return Err(refuse(format!(
            "its manifest lists entries that are not regular files ({}): it is not a result set \
             this tool wrote, so it is not replaced",
            not_files
                .iter()
                .map(|s| s.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    if !foreign.is_empty() {
        return Err(refuse(format!(
            "it holds files that are not part of its result set ({}), which a new run would \
             remove: move them, or choose another folder",
            foreign
                .iter()
                .map(|s| s.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    Ok(())
}
