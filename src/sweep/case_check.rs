//! Whether a case folder holds a finished case of its sweep: its `case.json` against the plan's
//! values for its id and against its own `summary.json`.
//!
//! A case folder that `mj_ilc` wrote always passes: it is renamed into place whole. One that
//! fails was edited, forged, damaged or written by another version; `sweep run` runs its case
//! again and `sweep merge` refuses it, each naming the folder and what is wrong.

use std::io::Read as _;
use std::path::{Path, PathBuf};

use serde::de::{IgnoredAny, SeqAccess, Visitor};
use serde::Deserialize;
use serde_json::{Map, Value};

use super::folder::{clip, kind};
use super::record::{CaseRecord, CaseStatus, Plan, CASE, SCHEMA_VERSION, SUMMARY};
use super::spec::MAX_SWEEP_BYTES;
use crate::report::SUMMARY_SCHEMA_VERSION;

/// Largest `case.json` read, bytes: a record is well under 1 kB, but for a case's values, which
/// can be as long as a sweep file.
const MAX_CASE_BYTES: u64 = 2 * MAX_SWEEP_BYTES;

/// Largest `summary.json` read, bytes: a run of [`crate::scenario::MAX_ITERATIONS`] iterations of
/// an arm of a dozen joints writes about 2 GB. It is read as a stream and only its figures kept.
const MAX_SUMMARY_BYTES: u64 = 4 << 30;

/// A case folder that does not hold a finished case of its sweep.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {problem}")]
pub struct InvalidCase {
    /// The file (or folder) at fault.
    pub path: PathBuf,
    /// What is wrong with it.
    pub problem: CaseProblem,
}

/// What is wrong with a case folder.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CaseProblem {
    /// The file is missing.
    #[error("missing: every finished case folder has one")]
    Missing,
    /// The file is a link or not a regular file.
    #[error("{found}, not the file mj_ilc writes (no link is followed)")]
    NotAFile {
        /// What it is.
        found: &'static str,
    },
    /// The file cannot be read (too large, not UTF-8, ...).
    #[error("cannot read: {0}")]
    Read(#[source] std::io::Error),
    /// The file is not what `mj_ilc` writes.
    #[error("not the {file} of an mj_ilc sweep case: {}", clip(.source))]
    Syntax {
        /// `case.json` or `summary.json`.
        file: &'static str,
        /// serde_json's error.
        #[source]
        source: serde_json::Error,
    },
    /// `case.json` belongs to another sweep file.
    #[error(
        "a case of another sweep file (SHA-256 {found}; this folder's plan.json has {expected}): \
         the folders of different sweeps cannot be merged"
    )]
    OtherSweep {
        /// Its sweep's SHA-256.
        found: String,
        /// The plan's.
        expected: String,
    },
    /// `case.json` records another case, or other values than the plan's for its id.
    #[error("{key} = {found}: expected {expected}, as plan.json has for case {id}")]
    NotThePlans {
        /// The case's id (its folder's name).
        id: usize,
        /// The key of `case.json`.
        key: &'static str,
        /// Its value (shortened).
        found: String,
        /// The plan's (shortened).
        expected: String,
    },
    /// A value of `case.json` out of range, or at odds with another of its values.
    #[error("{key} = {found}: expected {expected}")]
    OutOfRange {
        /// The key.
        key: &'static str,
        /// Its value.
        found: String,
        /// What was expected.
        expected: String,
    },
    /// `summary.json` and `case.json` disagree on a figure.
    #[error(
        "{key} = {summary}, but case.json has {record}: the run's figures are not its record's"
    )]
    Disagree {
        /// The key (as in `case.json`).
        key: &'static str,
        /// The summary's value.
        summary: String,
        /// The record's value.
        record: String,
    },
}

/// The finished case `id` of `plan` in `case_dir`, or why the folder does not hold one.
///
/// # Errors
/// `case.json` or (for a case that ran) `summary.json` is missing, a link, not a regular file,
/// unreadable, or not what `mj_ilc` writes; the record is not the plan's case `id`; a figure is
/// out of range or disagrees with the summary's.
pub(super) fn check_case(
    case_dir: &Path,
    plan: &Plan,
    id: usize,
) -> Result<CaseRecord, InvalidCase> {
    let record_path = case_dir.join(CASE);
    let at = |path: &Path| {
        let path = path.to_path_buf();
        move |problem| InvalidCase { path, problem }
    };
    let text = regular_file(&record_path)
        .and_then(|()| {
            crate::files::read_text_bounded(&record_path, MAX_CASE_BYTES, "a case.json")
                .map_err(CaseProblem::Read)
        })
        .map_err(at(&record_path))?;
    let record: CaseRecord = serde_json::from_str(&text)
        .map_err(|source| CaseProblem::Syntax { file: CASE, source })
        .map_err(at(&record_path))?;
    against_plan(&record, plan, id).map_err(at(&record_path))?;
    in_range(&record).map_err(at(&record_path))?;
    if record.status != CaseStatus::Failed {
        // A case that could not run has no summary.json (nothing ran).
        let summary_path = case_dir.join(SUMMARY);
        let figures = regular_file(&summary_path)
            .and_then(|()| read_figures(&summary_path))
            .map_err(at(&summary_path))?;
        agree(&record, &figures).map_err(at(&summary_path))?;
    }
    Ok(record)
}

/// Refuses `path` unless it is a regular file (a link is not followed).
fn regular_file(path: &Path) -> Result<(), CaseProblem> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_file() => Ok(()),
        Ok(m) => Err(CaseProblem::NotAFile {
            found: kind(m.file_type()),
        }),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(CaseProblem::Missing),
        Err(e) => Err(CaseProblem::Read(e)),
    }
}

fn json(v: &impl serde::Serialize) -> String {
    clip(&serde_json::to_string(v).unwrap_or_default())
}

/// The record is the plan's case `id`: the sweep, the id and the values.
fn against_plan(record: &CaseRecord, plan: &Plan, id: usize) -> Result<(), CaseProblem> {
    let not = |key, found: String, expected: String| {
        Err(CaseProblem::NotThePlans {
            id,
            key,
            found,
            expected,
        })
    };
    if record.schema_version != SCHEMA_VERSION {
        return Err(CaseProblem::OutOfRange {
            key: "schema_version",
            found: record.schema_version.to_string(),
            expected: SCHEMA_VERSION.to_string(),
        });
    }
    if record.sweep_sha256 != plan.sweep_sha256 {
        return Err(CaseProblem::OtherSweep {
            found: clip(&record.sweep_sha256),
            expected: plan.sweep_sha256.clone(),
        });
    }
    if record.id != id {
        return not("id", record.id.to_string(), id.to_string());
    }
    let expected: &Map<String, Value> = &plan.case_values[id];
    if record.values != *expected {
        return not("values", json(&record.values), json(expected));
    }
    Ok(())
}

/// Every figure of the record in its range, and its status, exit status and error in accord.
fn in_range(r: &CaseRecord) -> Result<(), CaseProblem> {
    let bad = |key, found: String, expected: &str| {
        Err(CaseProblem::OutOfRange {
            key,
            found,
            expected: expected.into(),
        })
    };
    if r.exit_status != r.status.exit_status() {
        return bad(
            "exit_status",
            r.exit_status.to_string(),
            &format!(
                "{} for a {} case",
                r.status.exit_status(),
                r.status.as_str()
            ),
        );
    }
    let figures = [
        ("best_rms_error", r.best_rms_error),
        ("final_rms_error", r.final_rms_error),
        ("max_growth", r.max_growth),
        ("simulation_time_s", Some(r.simulation_time_s)),
        ("wall_time_s", Some(r.wall_time_s)),
    ];
    for (key, v) in figures {
        if let Some(v) = v.filter(|v| !(v.is_finite() && *v >= 0.0)) {
            return bad(key, crate::format::number(v), "a finite number >= 0");
        }
    }
    let failed = r.status == CaseStatus::Failed;
    if r.best_k.is_some() != r.best_rms_error.is_some()
        || r.best_k.is_some_and(|k| k == 0 || k > r.iterations_run)
    {
        return bad(
            "best_k",
            json(&r.best_k),
            "an iteration from 1 to iterations_run, given with best_rms_error",
        );
    }
    if failed && (r.iterations_run != 0 || r.best_k.is_some() || r.final_rms_error.is_some()) {
        return bad(
            "iterations_run",
            r.iterations_run.to_string(),
            "0 and no figures for a case that could not run",
        );
    }
    if !failed && r.iterations_run == 0 {
        return bad(
            "iterations_run",
            "0".into(),
            "at least 1 for a case that ran",
        );
    }
    let has_error = matches!(r.status, CaseStatus::Failed | CaseStatus::Diverged);
    if r.error.is_some() != has_error {
        return bad(
            "error",
            json(&r.error),
            if has_error {
                "why the case failed or where it diverged"
            } else {
                "null for a case that did not fail or diverge"
            },
        );
    }
    if r.status == CaseStatus::Diverged && r.final_rms_error.is_some() {
        return bad(
            "final_rms_error",
            json(&r.final_rms_error),
            "null for a diverged run",
        );
    }
    Ok(())
}

/// The figures of a `summary.json` that its case's record repeats.
#[derive(Debug, Deserialize)]
struct SummaryFigures {
    schema_version: u32,
    status: CaseStatus,
    best_k: Option<usize>,
    best_rms_error: Option<f64>,
    max_growth: Option<f64>,
    divergence: Option<IgnoredAny>,
    iterations: IterationsDigest,
}

/// Of the per-iteration entries, their number and the last one's RMS error (`None` where
/// `summary.json` has `null`, a non-finite error): all a record repeats, kept without holding the
/// entries.
#[derive(Debug, Default)]
struct IterationsDigest {
    count: usize,
    last_rms_error: Option<f64>,
}

impl<'de> Deserialize<'de> for IterationsDigest {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        struct Entry {
            rms_error: Option<f64>,
        }
        struct Digest;
        impl<'de> Visitor<'de> for Digest {
            type Value = IterationsDigest;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a list of iterations")
            }
            fn visit_seq<A: SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<IterationsDigest, A::Error> {
                let mut digest = IterationsDigest::default();
                while let Some(entry) = seq.next_element::<Entry>()? {
                    digest.count += 1;
                    digest.last_rms_error = entry.rms_error;
                }
                Ok(digest)
            }
        }
        d.deserialize_seq(Digest)
    }
}

/// The figures of the `summary.json` at `path`, read as a stream of at most
/// [`MAX_SUMMARY_BYTES`] from a regular file ([`crate::files::open_regular`]: a FIFO or a device
/// is refused without blocking).
fn read_figures(path: &Path) -> Result<SummaryFigures, CaseProblem> {
    let file = crate::files::open_regular(path).map_err(CaseProblem::Read)?;
    let mut limited = file.take(MAX_SUMMARY_BYTES + 1);
    let parsed = {
        let mut de = serde_json::Deserializer::from_reader(std::io::BufReader::new(&mut limited));
        SummaryFigures::deserialize(&mut de).and_then(|f| de.end().map(|()| f))
    };
    if limited.limit() == 0 {
        return Err(CaseProblem::Read(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "larger than {}, the most a summary.json may be",
                crate::format::bytes(MAX_SUMMARY_BYTES)
            ),
        )));
    }
    parsed.map_err(|source| match source.classify() {
        serde_json::error::Category::Io => CaseProblem::Read(std::io::Error::other(source)),
        _ => CaseProblem::Syntax {
            file: SUMMARY,
            source,
        },
    })
}

/// The record's figures are the summary's.
fn agree(r: &CaseRecord, s: &SummaryFigures) -> Result<(), CaseProblem> {
    let differ = |key, summary: String, record: String| {
        Err(CaseProblem::Disagree {
            key,
            summary,
            record,
        })
    };
    if s.schema_version != SUMMARY_SCHEMA_VERSION {
        return Err(CaseProblem::OutOfRange {
            key: "schema_version",
            found: s.schema_version.to_string(),
            expected: SUMMARY_SCHEMA_VERSION.to_string(),
        });
    }
    let diverged = r.status == CaseStatus::Diverged;
    let final_rms = s
        .iterations
        .last_rms_error
        .filter(|e| !diverged && e.is_finite());
    let bits = |v: Option<f64>| v.map(f64::to_bits);
    if s.status != r.status {
        return differ("status", json(&s.status), json(&r.status));
    }
    if s.divergence.is_some() != diverged {
        let found = if diverged { "null" } else { "a divergence" };
        return differ("divergence", found.into(), json(&r.status));
    }
    if s.iterations.count != r.iterations_run {
        let found = s.iterations.count.to_string();
        return differ("iterations_run", found, r.iterations_run.to_string());
    }
    let pairs = [
        ("best_rms_error", s.best_rms_error, r.best_rms_error),
        ("final_rms_error", final_rms, r.final_rms_error),
        ("max_growth", s.max_growth, r.max_growth),
    ];
    if s.best_k != r.best_k {
        return differ("best_k", json(&s.best_k), json(&r.best_k));
    }
    for (key, summary, record) in pairs {
        if bits(summary) != bits(record) {
            return differ(key, json(&summary), json(&record));
        }
    }
    Ok(())
}
