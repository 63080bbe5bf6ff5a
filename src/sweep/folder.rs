//! What a sweep's folder may hold, and reading its plan: the checks that come before anything is
//! read through, written into or sized by the folder.
//!
//! A sweep folder holds what `mj_ilc` writes there and nothing it would have to guess about:
//! `plan.json` is a regular file, `cases/` a folder, and every entry of `cases/` is a case folder
//! named by an id of the plan or one of `mj_ilc`'s own staging folders (`.<id>.staging.*`). A
//! symbolic link in any of these places, or any other entry in `cases/`, is refused with its path
//! (exit 2): nothing is followed out of the folder, and nothing of the user's is removed or
//! taken for a case. Other entries beside `plan.json`, `cases/` and `replaced/` are neither read
//! nor touched, but for the table and figure `sweep merge` writes (`sweep.csv`, `.json`, `.png`,
//! `.svg`).

use std::fs::FileType;
use std::path::{Path, PathBuf};

use super::record::SCHEMA_VERSION;
use super::record::{Plan, CASES, PLAN};
use super::spec::{MAX_CASES, MAX_SWEEP_BYTES};
use crate::report::OutputError;

/// Largest `plan.json` read, bytes: the plan repeats each case's values (at most a sweep file's
/// worth, pretty-printed); reading it holds a small multiple of this in memory.
pub const MAX_PLAN_BYTES: u64 = 2 * MAX_SWEEP_BYTES;

/// What follows `.<id>` in the name of a staging folder (`.<id>.staging.<pid>.<random>`).
pub(super) const STAGING_MARK: &str = ".staging.";

/// Why a folder cannot be used or read as a sweep's folder. Every variant names the path.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FolderError {
    /// No `plan.json`.
    #[error(
        "{dir}: no plan.json: not the output folder of `mj_ilc sweep run` (expected plan.json \
         and cases/)"
    )]
    NoPlan {
        /// The folder.
        dir: PathBuf,
    },
    /// A folder without `plan.json` that holds something else is not taken over.
    #[error(
        "{dir}: not a sweep's folder: it holds {entry} and no plan.json (choose a new or empty \
         --out)"
    )]
    Occupied {
        /// The folder.
        dir: PathBuf,
        /// One entry it holds.
        entry: String,
    },
    /// `plan.json`, `cases/` or a case folder is a link, or not the kind of entry `mj_ilc`
    /// writes there.
    #[error(
        "{path}: {found}, not {expected}: a sweep folder holds only what mj_ilc writes there \
         (it follows no link)"
    )]
    NotOurs {
        /// The entry.
        path: PathBuf,
        /// What it is (`a symbolic link`, `a FIFO (named pipe)`, ...).
        found: &'static str,
        /// What `mj_ilc` writes there.
        expected: &'static str,
    },
    /// An entry of `cases/` that `mj_ilc` does not write.
    #[error(
        "{path}: not something mj_ilc writes in cases/ (expected case folders named by the ids \
         0 to {last} and its own staging folders .<id>.staging.*): move it out of the sweep \
         folder"
    )]
    Foreign {
        /// The entry.
        path: PathBuf,
        /// The plan's last id.
        last: usize,
    },
    /// A file or folder cannot be read.
    #[error("{path}: cannot read: {source}")]
    Read {
        /// The file or folder.
        path: PathBuf,
        /// The operating system's (or the bounded reader's) error.
        #[source]
        source: std::io::Error,
    },
    /// `plan.json` is not a plan.
    #[error("{path}: not the plan.json of an mj_ilc sweep: {}", clip(source))]
    PlanSyntax {
        /// The plan.
        path: PathBuf,
        /// serde_json's error.
        #[source]
        source: serde_json::Error,
    },
    /// A value of `plan.json` out of range.
    #[error("{path}: {key} = {found}: expected {expected}")]
    PlanValue {
        /// The plan.
        path: PathBuf,
        /// The key.
        key: &'static str,
        /// The value found (shortened).
        found: String,
        /// What was expected.
        expected: String,
    },
    /// The folder holds another sweep file's cases.
    #[error(
        "{dir}: it holds the cases of another sweep file ({file}, SHA-256 {found}); {sweep} has \
         SHA-256 {expected}: choose another --out"
    )]
    OtherSweep {
        /// The folder.
        dir: PathBuf,
        /// The sweep file its plan names.
        file: PathBuf,
        /// Its SHA-256.
        found: String,
        /// The sweep file given.
        sweep: PathBuf,
        /// Its SHA-256.
        expected: String,
    },
    /// `plan.json` has the sweep file's SHA-256 but not its cases.
    #[error(
        "{path}: its cases are not those of {sweep}, which has the SHA-256 it records: not the \
         plan.json mj_ilc wrote for it (choose another --out)"
    )]
    PlanMismatch {
        /// The plan.
        path: PathBuf,
        /// The sweep file given.
        sweep: PathBuf,
    },
    /// The folder cannot be created or written in.
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// `text`, cut to a length that fits a one-line message.
pub(super) fn clip(text: &dyn std::fmt::Display) -> String {
    const MAX: usize = 200;
    let text = text.to_string();
    match text.char_indices().nth(MAX) {
        Some((at, _)) => format!("{}…", &text[..at]),
        None => text,
    }
}

/// What a file type is, in a few words.
pub(super) fn kind(t: FileType) -> &'static str {
    crate::files::kind_of(t)
}

/// The type of `path` itself (a link is not followed); `None` if nothing is there.
///
/// # Errors
/// `path` cannot be examined.
pub(super) fn entry_type(path: &Path) -> Result<Option<FileType>, FolderError> {
    match std::fs::symlink_metadata(path) {
        Ok(m) => Ok(Some(m.file_type())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(source) => Err(FolderError::Read {
            path: path.to_path_buf(),
            source,
        }),
    }
}

/// Refuses `path` unless it is a folder (not a link to one) or, with `absent_ok`, absent.
///
/// # Errors
/// It is something else; it cannot be examined.
pub(super) fn expect_folder(path: &Path, absent_ok: bool) -> Result<bool, FolderError> {
    match entry_type(path)? {
        Some(t) if t.is_dir() => Ok(true),
        None if absent_ok => Ok(false),
        None => Err(FolderError::Read {
            path: path.to_path_buf(),
            source: rustix::io::Errno::NOENT.into(),
        }),
        Some(t) => Err(FolderError::NotOurs {
            path: path.to_path_buf(),
            found: kind(t),
            expected: "a folder",
        }),
    }
}

/// The plan of the sweep folder `dir`: `plan.json`, a regular file (not a link) of at most
/// [`MAX_PLAN_BYTES`], whose values are in range ([`plan_problem`]); `None` if there is none.
///
/// # Errors
/// It is a link or not a regular file, cannot be read, is not a plan, or a value is out of range.
pub(super) fn read_plan(dir: &Path) -> Result<Option<Plan>, FolderError> {
    let path = dir.join(PLAN);
    match entry_type(&path)? {
        None => return Ok(None),
        Some(t) if t.is_symlink() => {
            return Err(FolderError::NotOurs {
                path,
                found: kind(t),
                expected: "the plan.json mj_ilc writes",
            })
        }
        Some(_) => {}
    }
    let bytes = crate::files::read_bounded(&path, MAX_PLAN_BYTES, "a sweep's plan.json").map_err(
        |source| FolderError::Read {
            path: path.clone(),
            source,
        },
    )?;
    let plan: Plan = serde_json::from_slice(&bytes).map_err(|source| FolderError::PlanSyntax {
        path: path.clone(),
        source,
    })?;
    match plan_problem(&plan) {
        None => Ok(Some(plan)),
        Some((key, found, expected)) => Err(FolderError::PlanValue {
            path,
            key,
            found,
            expected,
        }),
    }
}

/// What is out of range in a plan read from a file, if anything: the schema, the SHA-256's
/// form, the number of cases (1 to [`MAX_CASES`], one per entry of `case_values`), the
/// columns (each once, every key a case sets among them). Checked before anything is sized
/// by the plan.
fn plan_problem(plan: &Plan) -> Option<(&'static str, String, String)> {
    let problem = |key, found: String, expected: String| Some((key, found, expected));
    if plan.schema_version != SCHEMA_VERSION {
        return problem(
            "schema_version",
            plan.schema_version.to_string(),
            format!("{SCHEMA_VERSION}"),
        );
    }
    if !is_sha256_hex(&plan.sweep_sha256) {
        return problem(
            "sweep_sha256",
            clip(&format!("{:?}", plan.sweep_sha256)),
            "64 lower-case hexadecimal digits".into(),
        );
    }
    if plan.cases == 0 || plan.cases > MAX_CASES || plan.cases != plan.case_values.len() {
        return problem(
            "cases",
            plan.cases.to_string(),
            format!(
                "the number of entries of case_values ({}), from 1 to {MAX_CASES}",
                plan.case_values.len()
            ),
        );
    }
    let mut seen = std::collections::HashSet::new();
    if let Some(twice) = plan.columns.iter().find(|c| !seen.insert(c.as_str())) {
        return problem(
            "columns",
            clip(&format!("{twice:?} twice")),
            "each key path once".into(),
        );
    }
    for (id, values) in plan.case_values.iter().enumerate() {
        if let Some(key) = values.keys().find(|k| !seen.contains(k.as_str())) {
            return problem(
                "case_values",
                clip(&format!("case {id} sets {key:?}")),
                "keys among the columns".into(),
            );
        }
    }
    None
}

fn is_sha256_hex(s: &str) -> bool {
    s.len() == 64 && s.bytes().all(|b| matches!(b, b'0'..=b'9' | b'a'..=b'f'))
}

/// The id of a staging folder's name (`.<id>.staging.…`), if it is one.
pub(super) fn staging_id(name: &str) -> Option<usize> {
    let rest = name.strip_prefix('.')?;
    let (id, _) = rest.split_once(STAGING_MARK)?;
    canonical_id(id)
}

/// `name` as a case id, if it is one written the way `mj_ilc` writes ids (no sign, no leading
/// zero).
pub(super) fn canonical_id(name: &str) -> Option<usize> {
    name.parse::<usize>()
        .ok()
        .filter(|id| id.to_string() == name)
}

/// Checks every entry of the sweep folder's `cases/` (see the module's documentation) and returns
/// the ids that have a case folder, in id order.
///
/// # Errors
/// `cases/` is not a folder or cannot be read; an entry is a link, is not a folder, or is not
/// a case of `plan` or a staging folder.
pub(super) fn case_folders(dir: &Path, plan: &Plan) -> Result<Vec<usize>, FolderError> {
    let cases = dir.join(CASES);
    expect_folder(&cases, false)?;
    let read_error = |source| FolderError::Read {
        path: cases.clone(),
        source,
    };
    let mut ids = Vec::new();
    for entry in std::fs::read_dir(&cases).map_err(read_error)? {
        let entry = entry.map_err(read_error)?;
        let path = entry.path();
        let t = entry.file_type().map_err(|source| FolderError::Read {
            path: path.clone(),
            source,
        })?;
        let name = entry.file_name();
        let name = name.to_str().unwrap_or("");
        let foreign = || FolderError::Foreign {
            path: path.clone(),
            last: plan.cases - 1,
        };
        let (id, staging) = match (canonical_id(name), staging_id(name)) {
            (Some(id), _) => (id, false),
            (None, Some(id)) => (id, true),
            (None, None) => return Err(foreign()),
        };
        if id >= plan.cases {
            return Err(foreign());
        }
        if !t.is_dir() {
            return Err(FolderError::NotOurs {
                path,
                found: kind(t),
                expected: if staging {
                    "a staging folder"
                } else {
                    "a case folder"
                },
            });
        }
        if !staging {
            ids.push(id);
        }
    }
    ids.sort_unstable();
    Ok(ids)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_and_staging_names_are_read_strictly() {
        assert_eq!(canonical_id("12"), Some(12));
        for not in ["012", "+1", "-1", "1 ", "", "1.0", ".1"] {
            assert_eq!(canonical_id(not), None, "{not:?}");
        }
        assert_eq!(staging_id(".3.staging.123.abc"), Some(3));
        for not in [
            ".0.notes",
            ".03.staging.1.a",
            "3.staging.1.a",
            ".x.staging.1",
        ] {
            assert_eq!(staging_id(not), None, "{not:?}");
        }
    }

    #[test]
    fn long_messages_are_clipped_on_a_character_boundary() {
        let long = "é".repeat(500);
        let clipped = clip(&long);
        assert_eq!(clipped.chars().count(), 201);
        assert!(clipped.ends_with('…'));
        assert_eq!(clip(&"short"), "short");
    }
}
