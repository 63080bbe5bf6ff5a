//! What a person reads: the per-iteration table, `summary.json`, the traces (CSV), the figures
//! (PNG and SVG), `index.html` and the video of the arm. It draws; it runs nothing.

pub mod conditions;
mod error;
pub(crate) mod html;
pub mod identification;
pub mod plots;
pub mod provenance;
pub mod result_set;
mod run_files;
mod summary;
mod table;
/// The text tables the binary prints for its studies; their layout is the command line's, not a
/// library interface, and may change with it.
#[doc(hidden)]
pub mod tables;
pub mod trace_csv;
pub mod trial_log;
pub mod video;
mod write;

pub use error::OutputError;
pub use result_set::ResultSet;
pub use run_files::{OutputOptions, RunFiles, VideoOutcome, Written, VIDEO_FILE};
pub use summary::{Summary, WarningEntry, SUMMARY_SCHEMA_VERSION};
pub use table::{joints_table, table_header, table_row};
#[cfg(feature = "render")]
pub(crate) use write::write_png;
pub(crate) use write::{open_through, temp_beside, write_text, write_via_temp, Destination};
pub use write::{write_json, write_study_json};
