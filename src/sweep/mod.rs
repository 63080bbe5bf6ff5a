//! Parameter sweeps: one base scenario, the full product of axes of values (and/or an explicit
//! list of cases), each case a complete, validated scenario with a stable id.
//!
//! A sweep file is JSON:
//!
//! ```json
//! {
//!   "base": { "iterations": 20 },
//!   "axes": { "gains.eta": [1, 3, 10], "plant.model": ["../models/plants/payload.xml"] },
//!   "cases": [ { "learning.law": "arimoto" } ]
//! }
//! ```
//!
//! - `base`: a scenario object, or the path of a scenario file (or of a `summary.json`); `{}`
//!   (the paper's scenario) if absent.
//! - `axes`: key path → the values it takes. A key path is any key of a scenario file, written
//!   with dots (`gains.eta`, `learning.law`, `plant.model`, `noise.q_std`); `seeds` is
//!   `noise.seed`. A value replaces the base's value at that key whole.
//! - `cases`: further cases, each an object of key path → value applied to the base.
//!
//! Case ids: the product of the axes first, numbered like nested loops in the order the axes are
//! written, the first axis outermost and the last one varying fastest
//! (id = ((i₁ n₂ + i₂) n₃ + i₃)… for value indices i and axis lengths n); then the explicit
//! cases, in their order. Relative model paths in the sweep file resolve against its folder; in
//! a base scenario file, against that file's folder.
//!
//! [`Sweep::from_file`] builds and validates every case before anything runs, so a value a key
//! does not accept is an error naming the case. A case's plant file is only loaded when the case
//! runs ([`Models`], [`run_case`]): a missing or wrong plant fails that case, not the sweep.
//!
//! The folder a sweep runs into:
//!
//! ```text
//! DIR/plan.json           the sweep: its file, SHA-256, axes and every case's values
//! DIR/cases/<id>/         one folder per finished case, put in place whole (renamed from a
//!   case.json             staging folder DIR/cases/.<id>.staging.<pid>.*), so a case folder
//!   summary.json          that exists is complete: the run's summary (and with --plots its
//!                         figures, traces and index.html); case.json is the case's row
//! DIR/replaced/<id>.*/    a case folder that failed the check, moved aside when its case ran
//!                         again
//! DIR/sweep.csv           written by merge: one row per case
//! DIR/sweep.json          the same rows, with the missing and failed cases
//! DIR/sweep.png / .svg    final RMS error against the first axis
//! ```
//!
//! Any number of processes, on any number of machines sharing the folder, may run disjoint
//! shares of the cases into it at once; every file is written under a unique temporary name and
//! renamed into place.
//!
//! The folder holds only what `mj_ilc` writes there, and every case folder is checked before it
//! counts as done ([`folder`], [`case_check`]).
//!
//! The parts, one file each: [`spec`] (the file and its cases), [`partition`] (one task's
//! share), [`models`] (the plants, loaded once), [`runner`] (a case run into its folder),
//! [`staging`] (its staging folder), [`record`] (`plan.json`, `case.json`), [`folder`] (what the
//! folder may hold, reading the plan), [`case_check`] (a case folder against the plan and its
//! summary), [`mod@merge`] and [`figure`] (the table and its figure).

pub mod case_check;
pub mod figure;
pub mod folder;
pub mod merge;
pub mod models;
pub mod partition;
pub mod record;
pub mod runner;
pub mod spec;
pub mod staging;

pub use case_check::{CaseProblem, InvalidCase};
pub use folder::{FolderError, MAX_PLAN_BYTES};
pub use merge::{merge, MergeError, RESULT_COLUMNS};
pub use models::{run_case, CaseError, Models};
pub use partition::{Partition, PartitionError};
pub use record::{cell, CaseRecord, CaseStatus, Merged, Plan, SCHEMA_VERSION};
pub use runner::{CaseStage, CaseState, SweepDir, REPLACED};
pub use spec::{Axis, Case, Sweep, SweepError, MAX_CASES, MAX_SWEEP_BYTES, SEEDS};
