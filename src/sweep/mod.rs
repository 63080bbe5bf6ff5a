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
//!
//! The parts, one file each: [`spec`] (the file and its cases), [`partition`] (one task's
//! share), [`models`] (the plants, loaded once), [`runner`] (a case run into its folder),
//! [`record`] (`plan.json`, `case.json`), [`mod@merge`] and [`figure`] (the table and its figure).

pub mod figure;
pub mod merge;
pub mod models;
pub mod partition;
pub mod record;
pub mod runner;
pub mod spec;

pub use merge::{merge, MergeError, RESULT_COLUMNS};
pub use models::{run_case, CaseError, Models};
pub use partition::{Partition, PartitionError};
pub use record::{cell, CaseRecord, CaseStatus, Merged, Plan, SCHEMA_VERSION};
pub use runner::{CaseStage, SweepDir};
pub use spec::{Axis, Case, Sweep, SweepError, MAX_CASES, MAX_SWEEP_BYTES, SEEDS};
