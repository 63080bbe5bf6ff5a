//! A sweep's output folder, and the table merged from it.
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

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use super::plots::{self, Figure, Legend, Panel, Series};
use super::{write_json, write_text, OutputError, OutputOptions, RunFiles, Summary};
use crate::plant::BUILTIN_MODEL_NAME;
use crate::studies::sweep::{run_case, Case, CaseStatus, Models, Sweep};
use crate::study::Study;

/// Version of the layout of `plan.json`, `case.json` and `sweep.json`.
pub const SCHEMA_VERSION: u32 = 1;

const PLAN: &str = "plan.json";
const CASES: &str = "cases";
const CASE: &str = "case.json";

/// `plan.json`: what the folder's cases belong to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    /// [`SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The sweep file, as given to `sweep run`.
    pub sweep_file: PathBuf,
    /// SHA-256 of the sweep file's bytes.
    pub sweep_sha256: String,
    /// The number of cases N (ids 0..N−1).
    pub cases: usize,
    /// Every key path a case sets, in table order.
    pub columns: Vec<String>,
    /// Each case's values, by id.
    pub case_values: Vec<Map<String, Value>>,
}

impl Plan {
    /// The plan of `sweep`.
    pub fn of(sweep: &Sweep) -> Plan {
        Plan {
            schema_version: SCHEMA_VERSION,
            sweep_file: sweep.file.clone(),
            sweep_sha256: sweep.sha256.clone(),
            cases: sweep.cases.len(),
            columns: sweep.columns.clone(),
            case_values: sweep.cases.iter().map(|c| c.values.clone()).collect(),
        }
    }
}

/// `case.json`: one case's row of the table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseRecord {
    /// [`SCHEMA_VERSION`].
    pub schema_version: u32,
    /// SHA-256 of the sweep file the case belongs to.
    pub sweep_sha256: String,
    /// The case id.
    pub id: usize,
    /// The values the case sets, key path → value as written in the sweep file.
    pub values: Map<String, Value>,
    /// How it ended.
    pub status: CaseStatus,
    /// The exit status `mj_ilc` would give this case run alone (0, 2 or 3).
    pub exit_status: u8,
    /// Why a failed case could not run, or where a diverged one blew up; `null` otherwise.
    pub error: Option<String>,
    /// The iteration with the smallest RMS error.
    pub best_k: Option<usize>,
    /// Its RMS error, rad.
    pub best_rms_error: Option<f64>,
    /// The RMS error of the last iteration, rad; `null` if the run diverged (or failed).
    pub final_rms_error: Option<f64>,
    /// The largest growth of the RMS error over its smallest earlier value; `null` if infinite.
    pub max_growth: Option<f64>,
    /// Iterations run.
    pub iterations_run: usize,
    /// Time spent in the run itself (the loop and its d̂ check), s; the rest of the wall time is
    /// the case's overhead (folder, model checks, JSON). Not in `sweep.csv`.
    pub simulation_time_s: f64,
    /// Wall time of the case (model checks, run, files), s. The only figure that depends on the
    /// machine and its load.
    pub wall_time_s: f64,
}

impl CaseRecord {
    /// The record of `case`, run as `study` in `wall_time_s` seconds.
    pub fn ran(
        case: &Case,
        sweep_sha256: &str,
        study: &Study,
        [simulation_time_s, wall_time_s]: [f64; 2],
    ) -> CaseRecord {
        let outcome = &study.outcome;
        let status = CaseStatus::from(outcome.status());
        CaseRecord {
            schema_version: SCHEMA_VERSION,
            sweep_sha256: sweep_sha256.into(),
            id: case.id,
            values: case.values.clone(),
            status,
            exit_status: status.exit_status(),
            error: outcome.divergence.as_ref().map(|d| {
                format!(
                    "diverged in iteration {} at t = {} s: {}",
                    d.k, d.t, d.reason
                )
            }),
            best_k: outcome.best().map(|b| b.0),
            best_rms_error: outcome.best().map(|b| b.1),
            final_rms_error: outcome
                .iterations
                .last()
                .filter(|_| outcome.divergence.is_none())
                .map(|s| s.rms_error)
                .filter(|e| e.is_finite()),
            max_growth: Some(outcome.max_growth()).filter(|g| g.is_finite()),
            iterations_run: outcome.iterations.len(),
            simulation_time_s,
            wall_time_s,
        }
    }

    /// The record of `case`, which could not run because of `error`.
    pub fn failed(case: &Case, sweep_sha256: &str, error: String, wall_time_s: f64) -> CaseRecord {
        CaseRecord {
            schema_version: SCHEMA_VERSION,
            sweep_sha256: sweep_sha256.into(),
            id: case.id,
            values: case.values.clone(),
            status: CaseStatus::Failed,
            exit_status: CaseStatus::Failed.exit_status(),
            error: Some(error),
            best_k: None,
            best_rms_error: None,
            final_rms_error: None,
            max_growth: None,
            iterations_run: 0,
            simulation_time_s: 0.0,
            wall_time_s,
        }
    }
}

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
            Ok((model, study)) => {
                let name = case.scenario.plant.model.as_ref().map_or_else(
                    || BUILTIN_MODEL_NAME.to_string(),
                    |p| p.display().to_string(),
                );
                let summary = Summary::new(&case.scenario, name, &study);
                match files {
                    Some(files) => {
                        let label = format!("sweep case {}: {}", case.id, case.describe());
                        // The nominal model was built for this plant by the run just made.
                        let mut nominal = case.scenario.nominal_model(&model).map_err(|e| {
                            OutputError::NotAResultSet {
                                path: stage.path().to_path_buf(),
                                reason: e.to_string(),
                            }
                        })?;
                        files.finish(&summary, &label, nominal.as_mut())?;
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

enum PlanError {
    Missing,
    Bad(String),
}

fn read_plan(dir: &Path) -> Result<Plan, PlanError> {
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

fn read_case(case_dir: &Path) -> Result<CaseRecord, String> {
    let path = case_dir.join(CASE);
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text)
        .map_err(|e| format!("{}: not an mj_ilc case.json: {e}", path.display()))
}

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

/// What [`merge`] found and wrote.
#[derive(Debug, Clone, Serialize)]
pub struct Merged {
    /// [`SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The sweep file.
    pub sweep_file: PathBuf,
    /// Its SHA-256.
    pub sweep_sha256: String,
    /// The number of cases of the sweep.
    pub cases: usize,
    /// The key paths of the value columns.
    pub columns: Vec<String>,
    /// The ids without a finished case folder.
    pub missing: Vec<usize>,
    /// The ids of the cases that could not run.
    pub failed: Vec<usize>,
    /// The ids of the cases that diverged or are diverging.
    pub diverged: Vec<usize>,
    /// Every finished case, by id.
    pub rows: Vec<CaseRecord>,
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
        let record = read_case(&path).map_err(|reason| MergeError::NotASweep {
            path: path.clone(),
            reason,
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
        let [png, svg] = plots::write_figure(dir, &figure(&merged))?;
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

/// A value as a table cell: a string as it is, anything else as compact JSON; empty if unset.
pub fn cell(v: Option<&Value>) -> String {
    match v {
        None => String::new(),
        Some(Value::String(s)) => s.clone(),
        Some(other) => other.to_string(),
    }
}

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

/// The sweep's figure: the final RMS error (log scale) against the first value column, one curve
/// per combination of the other columns' values (per value of the second when there are two).
/// A numeric first column is a numeric axis; any other is categorical, in the order its values
/// first appear. Cases without a final error (diverged, failed) or without a value of the first
/// column (explicit cases that keep the base's) are left out and counted in the title.
pub fn figure(m: &Merged) -> Figure {
    let x_key = m.columns.first().cloned();
    fn value_of<'r>(x_key: Option<&String>, r: &'r CaseRecord) -> Option<&'r Value> {
        x_key.and_then(|k| r.values.get(k))
    }
    let x_of = |r| value_of(x_key.as_ref(), r);
    let numeric = m.rows.iter().all(|r| x_of(r).is_none_or(Value::is_number))
        && m.rows.iter().any(|r| x_of(r).is_some());
    let mut ticks: Vec<String> = Vec::new();
    let mut x_position = |r: &CaseRecord| -> f64 {
        match (x_key.as_ref(), value_of(x_key.as_ref(), r)) {
            (None, _) => r.id as f64,
            (Some(_), Some(v)) if numeric => v.as_f64().unwrap_or(f64::NAN),
            (Some(_), _) => {
                let v = value_of(x_key.as_ref(), r);
                let name = cell(v);
                let name = if name.is_empty() {
                    "(base)".into()
                } else {
                    short(&name)
                };
                match ticks.iter().position(|t| *t == name) {
                    Some(i) => i as f64,
                    None => {
                        ticks.push(name);
                        (ticks.len() - 1) as f64
                    }
                }
            }
        }
    };
    let mut curves: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    let (mut no_error, mut no_x) = (0, 0);
    for r in &m.rows {
        if x_key.is_some() && x_of(r).is_none() {
            no_x += 1; // an explicit case that keeps the base's value
            continue;
        }
        let Some(y) = r.final_rms_error else {
            no_error += 1;
            continue;
        };
        let x = x_position(r);
        let label: Vec<String> = m
            .columns
            .iter()
            .skip(1)
            .filter_map(|c| {
                r.values
                    .get(c)
                    .map(|v| format!("{c} = {}", short(&cell(Some(v)))))
            })
            .collect();
        let label = label.join(", ");
        match curves.iter_mut().find(|(l, _)| *l == label) {
            Some((_, points)) => points.push((x, y)),
            None => curves.push((label, vec![(x, y)])),
        }
    }
    for (_, points) in &mut curves {
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    let palette = plots::palette();
    let series = curves
        .into_iter()
        .enumerate()
        .map(|(n, (label, points))| Series {
            label,
            color: palette[n % palette.len()],
            points,
            markers: true,
            width: 2,
        })
        .collect();
    let mut title = format!("Sweep of {} cases: final RMS error", m.cases);
    if no_error > 0 {
        title.push_str(&format!("; {no_error} without one (diverged or failed)"));
    }
    if no_x > 0 {
        title.push_str(&format!("; {no_x} without a value of the x axis"));
    }
    Figure {
        name: "sweep".into(),
        title,
        x_label: x_key.unwrap_or_else(|| "case id".into()),
        x_ticks: if numeric { Vec::new() } else { ticks },
        panels: vec![Panel {
            caption: String::new(),
            y_label: "final RMS error [rad] (log scale)".into(),
            log_y: true,
            legend: Legend::UpperRight,
            series,
        }],
    }
}

/// A value for a tick or legend: a path by its file name.
fn short(s: &str) -> String {
    if s.contains('/') {
        Path::new(s)
            .file_name()
            .map_or_else(|| s.to_string(), |n| n.to_string_lossy().into_owned())
    } else {
        s.to_string()
    }
}
