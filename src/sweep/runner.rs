//! A sweep's output folder, and running cases into it.
//!
//! ```text
//! DIR/plan.json           the sweep: its file, SHA-256, axes and every case's values
//! DIR/cases/<id>/         one folder per finished case, put in place whole (renamed from a
//!   case.json             staging folder DIR/cases/.<id>.*), so a case folder that exists is
//!   summary.json          complete: the run's summary (and with --plots its figures, traces
//!                         and index.html); case.json is the case's row of the table
//! DIR/sweep.csv           written by merge: one row per case
//! DIR/sweep.json          the same rows, with the missing and failed cases
//! DIR/sweep.png / .svg    final RMS error against the first axis
//! ```
//!
//! Any number of processes, on any number of machines sharing the folder, may run disjoint
//! shares of the cases into it at once; every file is written under a unique temporary name and
//! renamed into place.

use std::path::{Path, PathBuf};

use super::models::{run_case, Models};
use super::record::{CaseRecord, Plan, CASE, CASES, PLAN};
use super::spec::{Case, Sweep};
use crate::report::{write_json, OutputError, OutputOptions, RunFiles, Summary};

/// A sweep's output folder, open for running cases into.
#[derive(Debug)]
pub struct SweepDir {
    dir: PathBuf,
    sha256: String,
}

impl SweepDir {
    /// Opens (creating it if needed) the output folder `dir` of `sweep`: writes `plan.json`, or
    /// checks that the one there is this sweep's.
    ///
    /// # Errors
    /// The folder cannot be created or written in; it holds the cases of another sweep file, or a
    /// `plan.json` that is not one.
    pub fn open(dir: &Path, sweep: &Sweep) -> Result<SweepDir, OutputError> {
        let folder = |source| OutputError::Folder {
            path: dir.to_path_buf(),
            source,
        };
        if let Some(other) = foreign_entry(dir) {
            return Err(OutputError::NotAResultSet {
                path: dir.to_path_buf(),
                reason: format!(
                    "it holds {other}, and no {PLAN}: not a sweep's folder (choose a new or empty \
                     --out)"
                ),
            });
        }
        std::fs::create_dir_all(dir.join(CASES)).map_err(folder)?;
        let plan_path = dir.join(PLAN);
        let plan = Plan::of(sweep);
        match read_plan(dir) {
            Ok(found) if found.sweep_sha256 == plan.sweep_sha256 => {}
            Ok(found) => {
                return Err(OutputError::NotAResultSet {
                    path: dir.to_path_buf(),
                    reason: format!(
                        "it holds the cases of another sweep file ({}, SHA-256 {}); {} has \
                         SHA-256 {}: choose another --out",
                        found.sweep_file.display(),
                        found.sweep_sha256,
                        sweep.file.display(),
                        plan.sweep_sha256
                    ),
                })
            }
            Err(PlanError::Missing) => write_json(&plan_path, &plan)?,
            Err(PlanError::Bad(reason)) => {
                return Err(OutputError::NotAResultSet {
                    path: dir.to_path_buf(),
                    reason,
                })
            }
        }
        Ok(SweepDir {
            dir: dir.to_path_buf(),
            sha256: plan.sweep_sha256,
        })
    }

    /// Whether case `id` is finished: its folder is in place with this sweep's `case.json`.
    pub fn is_done(&self, id: usize) -> bool {
        read_case(&self.case_dir(id)).is_ok_and(|r| r.sweep_sha256 == self.sha256 && r.id == id)
    }

    fn case_dir(&self, id: usize) -> PathBuf {
        self.dir.join(CASES).join(id.to_string())
    }

    /// A fresh staging folder for case `id` (a killed run's staging folders of that id are
    /// removed first: each id belongs to one task).
    ///
    /// # Errors
    /// The folder cannot be created.
    pub fn stage(&self, id: usize) -> Result<CaseStage, OutputError> {
        let cases = self.dir.join(CASES);
        let prefix = format!(".{id}.");
        if let Ok(entries) = std::fs::read_dir(&cases) {
            for e in entries.flatten() {
                if e.file_name().to_string_lossy().starts_with(&prefix) {
                    let _ = std::fs::remove_dir_all(e.path());
                }
            }
        }
        // 0777 less the umask, as a folder made directly would be (tempfile's default is 0700).
        use std::os::unix::fs::PermissionsExt as _;
        let staging = tempfile::Builder::new()
            .prefix(&prefix)
            .permissions(std::fs::Permissions::from_mode(0o777))
            .tempdir_in(&cases)
            .map_err(|source| OutputError::Folder {
                path: cases.clone(),
                source,
            })?;
        Ok(CaseStage {
            staging,
            target: self.case_dir(id),
        })
    }
}

impl SweepDir {
    /// Runs `case` (its plant from `models`) into its folder: `summary.json`, with `plots` also
    /// the figures, traces and `index.html` of a run, then `case.json`, and puts the folder in
    /// place. A case that cannot run is recorded as failed, with its error.
    ///
    /// # Errors
    /// A file cannot be written (a full disk, say): a fault of the sweep, not of the case.
    pub fn run_case(
        &self,
        case: &Case,
        models: &Models,
        plots: bool,
    ) -> Result<CaseRecord, OutputError> {
        let started = std::time::Instant::now();
        let stage = self.stage(case.id)?;
        let options = OutputOptions {
            plots,
            trace_every: None,
        };
        let mut files = plots.then(|| RunFiles::new(stage.path(), options));
        let run_started = std::time::Instant::now();
        let ran = run_case(case, models, &mut |stats, trace| {
            if let Some(files) = &mut files {
                files.observe(stats, trace);
            }
        });
        let simulation = run_started.elapsed().as_secs_f64();
        let record = match ran {
            Ok((arm, study)) => {
                let summary = Summary::new(&case.scenario, arm.info(), &study);
                match files {
                    Some(files) => {
                        let label = format!("sweep case {}: {}", case.id, case.describe());
                        files.finish(&summary, &label, study.nominal.as_ref())?;
                    }
                    None => write_json(&stage.path().join("summary.json"), &summary)?,
                }
                let wall = started.elapsed().as_secs_f64();
                CaseRecord::ran(case, &self.sha256, &study, [simulation, wall])
            }
            Err(e) => {
                let wall = started.elapsed().as_secs_f64();
                CaseRecord::failed(case, &self.sha256, e.to_string(), wall)
            }
        };
        stage.commit(&record)?;
        Ok(record)
    }
}

/// A case's files being written; dropped without [`CaseStage::commit`], they are removed.
#[derive(Debug)]
pub struct CaseStage {
    staging: tempfile::TempDir,
    target: PathBuf,
}

impl CaseStage {
    /// The staging folder to write the case's files into.
    pub fn path(&self) -> &Path {
        self.staging.path()
    }

    /// Writes `case.json` and puts the case's folder in place. If another task finished the same
    /// case meanwhile, its folder is kept and this one dropped.
    ///
    /// # Errors
    /// `case.json` cannot be written, or the folder cannot be renamed into place.
    pub fn commit(self, record: &CaseRecord) -> Result<(), OutputError> {
        write_json(&self.staging.path().join(CASE), record)?;
        let staging = self.staging.keep();
        match std::fs::rename(&staging, &self.target) {
            Ok(()) => Ok(()),
            Err(e)
                if [rustix::io::Errno::NOTEMPTY, rustix::io::Errno::EXIST]
                    .iter()
                    .any(|errno| e.raw_os_error() == Some(errno.raw_os_error())) =>
            {
                let _ = std::fs::remove_dir_all(&staging);
                Ok(())
            }
            Err(source) => {
                let _ = std::fs::remove_dir_all(&staging);
                Err(OutputError::Write {
                    path: self.target.clone(),
                    source,
                })
            }
        }
    }
}

/// In a folder without `plan.json`, an entry that another task starting the same sweep would not
/// have made (`cases/`, the plan's temporary file); `None` for a new or empty folder.
fn foreign_entry(dir: &Path) -> Option<String> {
    if dir.join(PLAN).exists() {
        return None;
    }
    let entries = std::fs::read_dir(dir).ok()?;
    entries.flatten().find_map(|e| {
        let name = e.file_name().to_string_lossy().into_owned();
        let ours = name == CASES || name.starts_with(&format!(".{PLAN}."));
        (!ours).then_some(name)
    })
}

pub(super) enum PlanError {
    Missing,
    Bad(String),
}

pub(super) fn read_plan(dir: &Path) -> Result<Plan, PlanError> {
    let path = dir.join(PLAN);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Err(PlanError::Missing),
        Err(e) => return Err(PlanError::Bad(format!("{}: {e}", path.display()))),
    };
    serde_json::from_str(&text).map_err(|e| {
        PlanError::Bad(format!(
            "{}: not the plan.json of an mj_ilc sweep: {e}",
            path.display()
        ))
    })
}

/// Why a `case.json` cannot be read.
#[derive(Debug, thiserror::Error)]
pub(super) enum CaseReadError {
    /// The file cannot be read.
    #[error("{path}: {source}")]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// It is not a case record.
    #[error("{path}: not an mj_ilc case.json: {source}")]
    Parse {
        path: PathBuf,
        #[source]
        source: serde_json::Error,
    },
}

/// Largest `case.json` read, bytes (a record is under 1 kB).
const MAX_CASE_BYTES: u64 = 1 << 20;

pub(super) fn read_case(case_dir: &Path) -> Result<CaseRecord, CaseReadError> {
    let path = case_dir.join(CASE);
    let text = crate::files::read_text_bounded(&path, MAX_CASE_BYTES, "a case.json").map_err(
        |source| CaseReadError::Read {
            path: path.clone(),
            source,
        },
    )?;
    serde_json::from_str(&text).map_err(|source| CaseReadError::Parse { path, source })
}
