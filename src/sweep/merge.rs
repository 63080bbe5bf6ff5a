//! Joining a sweep's case folders into one table (`sweep.csv`, `sweep.json`) and its figure, the
//! same to the bit however the cases were run.

use std::path::{Path, PathBuf};

use super::figure::figure;
use super::record::{cell, CaseRecord, CaseStatus, Merged, CASE, CASES, PLAN, SCHEMA_VERSION};
use super::runner::{read_case, read_plan, PlanError};
use crate::report::plots::write_figure;
use crate::report::{write_json, write_text, OutputError};

/// Why a sweep folder cannot be merged.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MergeError {
    /// The folder is not a sweep's output, or holds something that is not one of its cases.
    #[error("{path}: {reason}")]
    NotASweep {
        /// The folder or file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// A case folder belongs to another sweep file.
    #[error(
        "{path}: a case of another sweep file (SHA-256 {found}; this folder's plan.json has \
         {expected}): the folders of different sweeps cannot be merged"
    )]
    OtherSweep {
        /// The case's `case.json`.
        path: PathBuf,
        /// Its sweep's SHA-256.
        found: String,
        /// The plan's.
        expected: String,
    },
    /// The table cannot be written.
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// Joins every case folder of the sweep folder `dir` into `sweep.csv` and `sweep.json`, and (with
/// `plots`) the figure `sweep.png`/`.svg`; returns the table and the paths written.
///
/// # Errors
/// `dir` is not a sweep folder; a case folder is not one of its cases or belongs to another
/// sweep file; a file cannot be written.
pub fn merge(dir: &Path, plots: bool) -> Result<(Merged, Vec<PathBuf>), MergeError> {
    let plan = read_plan(dir).map_err(|e| MergeError::NotASweep {
        path: dir.to_path_buf(),
        reason: match e {
            PlanError::Missing => format!(
                "no {PLAN}: not the output folder of `mj_ilc sweep run` (expected {PLAN} and {CASES}/)"
            ),
            PlanError::Bad(reason) => reason,
        },
    })?;
    let cases_dir = dir.join(CASES);
    let mut found: Vec<Option<CaseRecord>> = vec![None; plan.cases];
    let entries = std::fs::read_dir(&cases_dir).map_err(|e| MergeError::NotASweep {
        path: cases_dir.clone(),
        reason: format!("cannot read the case folders: {e}"),
    })?;
    for entry in entries {
        let entry = entry.map_err(|e| MergeError::NotASweep {
            path: cases_dir.clone(),
            reason: format!("cannot read the case folders: {e}"),
        })?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') {
            continue; // a staging folder of a case still running, or killed
        }
        let path = entry.path();
        let id = name
            .parse::<usize>()
            .ok()
            .filter(|&id| id < plan.cases && id.to_string() == name)
            .ok_or_else(|| MergeError::NotASweep {
                path: path.clone(),
                reason: format!(
                    "not a case of this sweep (expected folders named by the ids 0 to {})",
                    plan.cases.saturating_sub(1)
                ),
            })?;
        let record = read_case(&path).map_err(|e| MergeError::NotASweep {
            path: path.clone(),
            reason: e.to_string(),
        })?;
        if record.sweep_sha256 != plan.sweep_sha256 {
            return Err(MergeError::OtherSweep {
                path: path.join(CASE),
                found: record.sweep_sha256,
                expected: plan.sweep_sha256,
            });
        }
        if record.id != id {
            return Err(MergeError::NotASweep {
                path: path.join(CASE),
                reason: format!("records case {} in the folder of case {id}", record.id),
            });
        }
        found[id] = Some(record);
    }
    let missing = (0..plan.cases).filter(|&i| found[i].is_none()).collect();
    let rows: Vec<CaseRecord> = found.into_iter().flatten().collect();
    let ids_with = |f: fn(CaseStatus) -> bool| {
        rows.iter()
            .filter(|r| f(r.status))
            .map(|r| r.id)
            .collect::<Vec<_>>()
    };
    let merged = Merged {
        schema_version: SCHEMA_VERSION,
        sweep_file: plan.sweep_file.clone(),
        sweep_sha256: plan.sweep_sha256.clone(),
        cases: plan.cases,
        columns: plan.columns.clone(),
        missing,
        failed: ids_with(|s| s == CaseStatus::Failed),
        diverged: ids_with(|s| matches!(s, CaseStatus::Diverged | CaseStatus::Diverging)),
        rows,
    };
    let csv_path = dir.join("sweep.csv");
    write_text(&csv_path, &csv_table(&merged))?;
    let json_path = dir.join("sweep.json");
    write_json(&json_path, &merged)?;
    let mut written = vec![csv_path, json_path];
    if plots {
        let [png, svg] = write_figure(dir, &figure(&merged))?;
        written.extend([png, svg]);
    }
    Ok((merged, written))
}

/// The columns of `sweep.csv` after the id and the values.
pub const RESULT_COLUMNS: [&str; 9] = [
    "status",
    "best_k",
    "best_rms_error",
    "final_rms_error",
    "max_growth",
    "iterations_run",
    "exit_status",
    "error",
    "wall_time_s",
];

fn opt<T: ToString>(v: Option<T>) -> String {
    v.map_or_else(String::new, |v| v.to_string())
}

/// `sweep.csv`: a header, then one row per finished case in id order. Numbers are written in
/// the shortest form that reads back to the same f64.
fn csv_table(m: &Merged) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["id".to_string()];
    header.extend(m.columns.iter().cloned());
    header.extend(RESULT_COLUMNS.iter().map(|s| s.to_string()));
    // Writing to memory cannot fail; a record of the wrong length cannot happen (fixed columns).
    let _ = w.write_record(&header);
    for r in &m.rows {
        let mut row = vec![r.id.to_string()];
        row.extend(m.columns.iter().map(|c| cell(r.values.get(c))));
        row.extend([
            r.status.as_str().to_string(),
            opt(r.best_k),
            opt(r.best_rms_error),
            opt(r.final_rms_error),
            opt(r.max_growth),
            r.iterations_run.to_string(),
            r.exit_status.to_string(),
            r.error.clone().unwrap_or_default(),
            r.wall_time_s.to_string(),
        ]);
        let _ = w.write_record(&row);
    }
    String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
}
