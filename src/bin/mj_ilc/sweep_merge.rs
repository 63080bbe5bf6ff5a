//! `mj_ilc sweep merge`: the table of a sweep folder, and what it lacks.

use std::path::Path;

use mj_ilc::sweep::{self as layout, CaseStatus, MergeError};

use crate::sweep::folder_failure;
use crate::sweep_share::ranges;
use crate::Failure;

pub fn merge(dir: &Path, plots: bool) -> Result<(), Failure> {
    let (merged, written) = layout::merge(dir, plots).map_err(|e| match e {
        MergeError::Output(o) => Failure::output(o),
        MergeError::Folder(f) => folder_failure(f),
        other => Failure::input(other),
    })?;
    outln!(
        "{} of {} cases merged into {}",
        merged.rows.len(),
        merged.cases,
        written
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    if !merged.failed.is_empty() {
        outln!(
            "failed ({}): {}",
            merged.failed.len(),
            ranges(&merged.failed)
        );
        for r in merged
            .rows
            .iter()
            .filter(|r| r.status == CaseStatus::Failed)
        {
            outln!("  case {}: {}", r.id, r.error.as_deref().unwrap_or(""));
        }
    }
    if !merged.diverged.is_empty() {
        outln!(
            "diverged or diverging ({}): {}",
            merged.diverged.len(),
            ranges(&merged.diverged)
        );
    }
    if merged.missing.is_empty() {
        Ok(())
    } else {
        Err(Failure {
            code: 5,
            message: format!(
                "{} of {} cases are missing (not run yet, still running, or killed): {}; run \
                 `mj_ilc sweep run` again to finish them",
                merged.missing.len(),
                merged.cases,
                ranges(&merged.missing)
            ),
        })
    }
}
