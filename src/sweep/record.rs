//! What a sweep's folder holds besides the runs' own files: `plan.json` (the sweep) and each
//! case's `case.json` (its row of the table).

use std::path::PathBuf;

use serde::{Deserialize, Deserializer, Serialize};
use serde_json::{Map, Value};

use super::spec::{Case, Sweep, MAX_CASES};
use crate::experiment::Status;
use crate::studies::checked_run::CheckedRun;

/// Version of the layout of `plan.json`, `case.json` and `sweep.json`.
pub const SCHEMA_VERSION: u32 = 1;

/// The plan's file name.
pub(super) const PLAN: &str = "plan.json";
/// The folder of the case folders.
pub(super) const CASES: &str = "cases";
/// A case's record's file name.
pub(super) const CASE: &str = "case.json";
/// A case's run summary's file name.
pub(super) const SUMMARY: &str = "summary.json";

/// Most value columns a plan may have: far more than the key paths a scenario has.
pub(super) const MAX_COLUMNS: usize = 1000;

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
    #[serde(deserialize_with = "at_most_max_columns")]
    pub columns: Vec<String>,
    /// Each case's values, by id.
    #[serde(deserialize_with = "at_most_max_cases")]
    pub case_values: Vec<Map<String, Value>>,
}

/// A list of at most `max` elements: a longer one is refused while it is read, before it is
/// held in memory.
fn at_most<'de, D, T>(d: D, max: usize, what: &'static str) -> Result<Vec<T>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    struct Bounded<T> {
        max: usize,
        what: &'static str,
        element: std::marker::PhantomData<T>,
    }
    impl<'de, T: Deserialize<'de>> serde::de::Visitor<'de> for Bounded<T> {
        type Value = Vec<T>;
        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "a list of at most {} {}", self.max, self.what)
        }
        fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<T>, A::Error> {
            let mut out = Vec::new();
            while let Some(element) = seq.next_element()? {
                if out.len() == self.max {
                    return Err(serde::de::Error::custom(format!(
                        "more than {} {}: expected at most {}",
                        self.max, self.what, self.max
                    )));
                }
                out.push(element);
            }
            Ok(out)
        }
    }
    d.deserialize_seq(Bounded {
        max,
        what,
        element: std::marker::PhantomData,
    })
}

fn at_most_max_cases<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Map<String, Value>>, D::Error> {
    at_most(d, MAX_CASES, "cases")
}

fn at_most_max_columns<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<String>, D::Error> {
    at_most(d, MAX_COLUMNS, "columns")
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

    /// Whether `self` is `other` but perhaps for the path the sweep file was given by (tasks may
    /// name the same file differently).
    pub(super) fn same_cases(&self, other: &Plan) -> bool {
        self.schema_version == other.schema_version
            && self.sweep_sha256 == other.sweep_sha256
            && self.cases == other.cases
            && self.columns == other.columns
            && self.case_values == other.case_values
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
        study: &CheckedRun,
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

/// How a case ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CaseStatus {
    /// Every iteration ran and the error never grew past [`crate::experiment::DIVERGING_FACTOR`].
    Completed,
    /// Every iteration ran but the learning diverges.
    Diverging,
    /// The simulation blew up.
    Diverged,
    /// The case could not run (its plant file, say); its `error` says why.
    Failed,
}

impl CaseStatus {
    /// The exit status `mj_ilc` gives a single run that ends so: 0 completed, 3 diverging or
    /// diverged, 2 a case that could not run (bad input).
    pub fn exit_status(self) -> u8 {
        match self {
            CaseStatus::Completed => 0,
            CaseStatus::Diverging | CaseStatus::Diverged => 3,
            CaseStatus::Failed => 2,
        }
    }

    /// As in `case.json` and `sweep.csv`.
    pub fn as_str(self) -> &'static str {
        match self {
            CaseStatus::Completed => "completed",
            CaseStatus::Diverging => "diverging",
            CaseStatus::Diverged => "diverged",
            CaseStatus::Failed => "failed",
        }
    }
}

impl From<Status> for CaseStatus {
    fn from(s: Status) -> Self {
        match s {
            Status::Completed => CaseStatus::Completed,
            Status::Diverging => CaseStatus::Diverging,
            Status::Diverged => CaseStatus::Diverged,
        }
    }
}

/// What [`fn@super::merge`] found and wrote: the table of a sweep.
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

/// A value as a table cell: a string as it is, anything else as compact JSON; empty if unset.
pub fn cell(v: Option<&Value>) -> String {
    match v {
        None => String::new(),
        Some(Value::String(s)) => s.clone(),
        Some(other) => other.to_string(),
    }
}
