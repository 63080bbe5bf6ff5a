//! Joining a sweep's case folders into one table (`sweep.csv`, `sweep.json`) and its figure, the
//! same to the bit however the cases were run.

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::case_check::{check_case, InvalidCase};
use super::figure::figure;
use super::folder::{case_folders, read_plan, FolderError};
use super::record::{cell, CaseRecord, CaseStatus, Merged, CASES, SCHEMA_VERSION};
use crate::report::plots::write_figure;
use crate::report::{write_json, write_text, OutputError};

/// Why a sweep folder cannot be merged.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MergeError {
    /// The folder is not a sweep's output, its plan is not one, or it holds something that is
    /// not one of its cases (see [`super::folder`]).
    #[error(transparent)]
    Folder(#[from] FolderError),
    /// Case folders that are not finished cases of this sweep.
    #[error(
        "{first}{}; `mj_ilc sweep run` runs such a case again (moving its folder to replaced/)",
        if *more == 0 { String::new() } else { format!(" (and {more} more case folders fail the check)") }
    )]
    InvalidCases {
        /// The first, by id.
        first: Box<InvalidCase>,
        /// How many more.
        more: usize,
    },
    /// The table cannot be written.
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// Joins every case folder of the sweep folder `dir` into `sweep.csv` and `sweep.json`, and (with
/// `plots`) the figure `sweep.png`/`.svg`; returns the table and the paths written. Every case
/// folder is checked against the plan and its own `summary.json` first (see [`super::case_check`]).
///
/// # Errors
/// `dir` is not a sweep folder or its `plan.json` is not a valid plan; `plan.json`, `cases/` or
/// a case folder is a link; `cases/` holds something that is not one of its cases; a case folder
/// is not a finished case of this sweep (another sweep file's, say); a file cannot be written.
pub fn merge(dir: &Path, plots: bool) -> Result<(Merged, Vec<PathBuf>), MergeError> {
    let plan = read_plan(dir)?.ok_or_else(|| FolderError::NoPlan {
        dir: dir.to_path_buf(),
    })?;
    let ids = case_folders(dir, &plan)?;
    let cases_dir = dir.join(CASES);
    let checked: Vec<Result<CaseRecord, InvalidCase>> = ids
        .par_iter()
        .map(|&id| check_case(&cases_dir.join(id.to_string()), &plan, id))
        .collect();
    let (rows, invalid): (Vec<_>, Vec<_>) = checked.into_iter().partition(Result::is_ok);
    if let Some(Err(first)) = invalid.into_iter().next() {
        let more = ids.len() - rows.len() - 1;
        return Err(MergeError::InvalidCases {
            first: Box::new(first),
            more,
        });
    }
    let rows: Vec<CaseRecord> = rows.into_iter().flatten().collect();
    // Sized by the plan only now that its number of cases is known to be in range.
    let mut done = vec![false; plan.cases];
    for r in &rows {
        done[r.id] = true;
    }
    let missing = (0..plan.cases).filter(|&i| !done[i]).collect();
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
