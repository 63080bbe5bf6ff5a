//! What a run writes: the per-iteration table, `summary.json`, the traces (CSV), the figures
//! (PNG and SVG) and `index.html`.

pub mod conditions;
pub(crate) mod html;
pub mod motion;
pub mod plots;
pub mod provenance;
pub mod result_set;
mod run_files;
pub mod sweep;
pub mod tables;
pub mod trace_csv;
pub mod video;

pub use result_set::ResultSet;
pub use run_files::{OutputOptions, RunFiles, VideoOutcome, Written, VIDEO_FILE};

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::experiment::{Divergence, IterationStats, Status};
use crate::scenario::Scenario;
use crate::study::Study;

/// Why output could not be written. Every variant names the file or folder.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// The folder cannot be created or written in.
    #[error("{path}: cannot use as output folder: {source}")]
    Folder {
        /// The folder.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A file cannot be written or renamed into place.
    #[error("{path}: {source}")]
    Write {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A value does not serialize as JSON (a non-string map key, say).
    #[error("{path}: cannot serialize: {source}")]
    Serialize {
        /// The file it was for.
        path: PathBuf,
        /// serde_json's error.
        #[source]
        source: serde_json::Error,
    },
    /// plotters could not draw a figure.
    #[error("{path}: cannot draw the figure: {source}")]
    Draw {
        /// The figure's file.
        path: PathBuf,
        /// plotters' error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// The font embedded at build time could not be registered with plotters.
    #[error("the font embedded at build time is not a valid TrueType font")]
    Font,
    /// Another writer holds the output folder's lock.
    #[error(
        "{path}: another mj_ilc is writing this output folder (it holds {lock}); wait for it to \
         finish, or choose another --out"
    )]
    Busy {
        /// The output folder.
        path: PathBuf,
        /// The lock file.
        lock: PathBuf,
    },
    /// The arm's video or still could not be made.
    #[error("{path}: cannot show the arm's motion: {source}")]
    Motion {
        /// The video.
        path: PathBuf,
        /// What failed.
        #[source]
        source: Box<motion::MotionError>,
    },
    /// The output folder exists and may not be replaced, or is not a complete result set.
    #[error("{path}: not replaced as an output folder: {reason}")]
    NotAResultSet {
        /// The folder.
        path: PathBuf,
        /// Why.
        reason: String,
    },
}

/// Version of the layout of `summary.json`: 2 added `schema_version` and `provenance`, and
/// `null` entries in `dhat_error` (iterations the d̂ check skipped).
pub const SUMMARY_SCHEMA_VERSION: u32 = 2;

/// The content of `summary.json` (schema in the README).
#[derive(Debug, Clone, Serialize)]
pub struct Summary<'a> {
    /// [`SUMMARY_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// What produced it, on which machine.
    pub provenance: provenance::Provenance,
    /// The MuJoCo library's version string.
    pub mujoco_version: String,
    /// The plant's MJCF path (or `builtin:models/two_link.xml`).
    pub model: String,
    /// Every parameter of the run.
    pub scenario: &'a Scenario,
    /// `"completed"`, `"diverging"` (the RMS error grew past 10× its minimum) or `"diverged"`
    /// (the simulation blew up and the run stopped).
    pub status: Status,
    /// The iteration with the smallest RMS error (`null` if none completed).
    pub best_k: Option<usize>,
    /// Its RMS error, rad.
    pub best_rms_error: Option<f64>,
    /// The largest growth of the RMS error over its smallest earlier value (1 = never grew;
    /// `"diverging"` beyond 10). `null` if infinite (a non-finite error).
    pub max_growth: Option<f64>,
    /// Where the run diverged, or `null`.
    pub divergence: Option<&'a Divergence>,
    /// MuJoCo warnings of the last iteration that did not stop it, name → count (the plant
    /// resets its counters with each iteration).
    pub mujoco_warnings: Vec<(&'static str, u32)>,
    /// One entry per iteration.
    pub iterations: &'a [IterationStats],
    /// Per iteration, relative error of the learned d̂ against the torque the controller's model is
    /// missing along the motion flown (see `analysis::MissingTorque`); `null` where not checked.
    pub dhat_error: &'a [Option<f64>],
    /// The controller's torque limits [lower, upper] per joint, N·m; `null` = unlimited.
    pub torque_limits: Option<&'a [[f64; 2]]>,
    /// What the run noticed that is not an error, each with its `kind` and a `message`.
    pub warnings: Vec<WarningEntry<'a>>,
}

/// A [`crate::study::RunWarning`] in `summary.json`: its fields and its text.
#[derive(Debug, Clone, Serialize)]
pub struct WarningEntry<'a> {
    /// The warning's fields, with its `kind`.
    #[serde(flatten)]
    pub warning: &'a crate::study::RunWarning,
    /// What it says, as printed on stderr.
    pub message: String,
}

impl<'a> Summary<'a> {
    /// The summary of `study`, a run of `scenario` on the plant `model`.
    pub fn new(scenario: &'a Scenario, model: String, study: &'a Study) -> Self {
        let outcome = &study.outcome;
        Summary {
            schema_version: SUMMARY_SCHEMA_VERSION,
            provenance: provenance::Provenance::collect(
                scenario.plant.model.as_deref(),
                scenario.nominal.model.as_deref(),
            ),
            mujoco_version: crate::mujoco::version_string(),
            model,
            scenario,
            status: outcome.status(),
            best_k: outcome.best().map(|b| b.0),
            best_rms_error: outcome.best().map(|b| b.1),
            max_growth: Some(outcome.max_growth()).filter(|g| g.is_finite()),
            divergence: outcome.divergence.as_ref(),
            mujoco_warnings: study.mujoco_warnings.clone(),
            iterations: &outcome.iterations,
            dhat_error: &study.dhat_error,
            torque_limits: study.torque_limits.as_deref(),
            warnings: study
                .warnings
                .iter()
                .map(|w| WarningEntry {
                    warning: w,
                    message: w.to_string(),
                })
                .collect(),
        }
    }
}

/// Writes `value` as pretty JSON to `path`, through a temporary file renamed into place, so a
/// failed write leaves no partial file behind.
///
/// # Errors
/// `value` does not serialize, or the file cannot be written or renamed into place.
pub fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), OutputError> {
    // Streamed to the file: a summary of a million iterations is not built in memory first.
    let mut serialize_error = None;
    let result = write_via_temp(path, |tmp| {
        use std::io::Write as _;
        let mut w = std::io::BufWriter::new(std::fs::File::create(tmp)?);
        if let Err(e) = serde_json::to_writer_pretty(&mut w, value) {
            if e.is_io() {
                return Err(e.into());
            }
            serialize_error = Some(e);
            return Err(std::io::Error::other("serialization failed"));
        }
        w.write_all(b"\n")?;
        w.flush()
    });
    match serialize_error {
        Some(source) => Err(OutputError::Serialize {
            path: path.to_path_buf(),
            source,
        }),
        None => result,
    }
}

/// Writes `dir/file` for a study of many runs: `{"mujoco_version", "scenario", ...}` followed by
/// the members of `body` (which must serialize as an object); returns the path.
///
/// # Errors
/// As [`write_json`].
pub fn write_study_json<T: Serialize>(
    dir: &Path,
    file: &str,
    scenario: &Scenario,
    body: &T,
) -> Result<PathBuf, OutputError> {
    #[derive(Serialize)]
    struct Document<'a, T> {
        mujoco_version: String,
        scenario: &'a Scenario,
        #[serde(flatten)]
        body: &'a T,
    }
    let path = dir.join(file);
    let document = Document {
        mujoco_version: crate::mujoco::version_string(),
        scenario,
        body,
    };
    write_json(&path, &document)?;
    Ok(path)
}

/// Writes `text` to `path` through a temporary file renamed into place.
pub(crate) fn write_text(path: &Path, text: &str) -> Result<(), OutputError> {
    write_via_temp(path, |tmp| std::fs::write(tmp, text))
}

/// Writes an 8-bit RGB image (`width` × `height` pixels, rows top-down) to `path` as PNG,
/// through a temporary file renamed into place.
pub(crate) fn write_png(
    path: &Path,
    width: u32,
    height: u32,
    rgb: &[u8],
) -> Result<(), OutputError> {
    write_via_temp(path, |tmp| {
        // Unbuffered: the encoder writes whole chunks, and a buffer's flush on drop would hide
        // a write error.
        let file = std::fs::File::create(tmp)?;
        let mut encoder = png::Encoder::new(file, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(std::io::Error::other)?;
        writer
            .write_image_data(rgb)
            .map_err(std::io::Error::other)?;
        writer.finish().map_err(std::io::Error::other)?;
        Ok(())
    })
}

/// A new empty file in `path`'s folder under a unique name, `.<name>.<random>.tmp`, removed when
/// dropped unless persisted (renamed to `path`). The caller writes it by its path.
pub(crate) fn temp_beside(path: &Path) -> std::io::Result<tempfile::TempPath> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let prefix = format!(
        ".{}.",
        path.file_name().unwrap_or_default().to_string_lossy()
    );
    // Readable by others as a file written directly would be (0666 less the umask, which the
    // kernel applies): tempfile's own default, 0600, left summary.json, the traces, the page and
    // the video unreadable to a web server serving the report, beside figures that were not.
    use std::os::unix::fs::PermissionsExt as _;
    Ok(tempfile::Builder::new()
        .prefix(&prefix)
        .suffix(".tmp")
        .permissions(std::fs::Permissions::from_mode(0o666))
        .tempfile_in(dir)?
        .into_temp_path())
}

/// Lets `write` fill a temporary file beside `path` (a unique name, `.<name>.<random>.tmp`, so
/// two processes writing the same file never write into one another's), then renames it into
/// place; on any failure the temporary file is removed, so no partial file is left behind.
fn write_via_temp(
    path: &Path,
    write: impl FnOnce(&Path) -> std::io::Result<()>,
) -> Result<(), OutputError> {
    let fail = |source| OutputError::Write {
        path: path.to_path_buf(),
        source,
    };
    let tmp = temp_beside(path).map_err(fail)?;
    write(&tmp).map_err(fail)?;
    tmp.persist(path).map_err(|e| fail(e.error))
}

/// The header of the per-iteration table for `n` joints: k, max|e_j| per joint, the RMS error,
/// max|τ_j| per joint, and for a `limited` controller the samples at which it saturated (summed
/// over the joints; `summary.json` has them per joint).
pub fn table_header(n: usize, limited: bool) -> String {
    let mut h = format!("{:>5}", "k");
    for j in 1..=n {
        let _ = write!(h, "  {:>12}", format!("max|e{j}| rad"));
    }
    let _ = write!(h, "  {:>12}", "RMS e rad");
    for j in 1..=n {
        let _ = write!(h, "  {:>11}", format!("max|τ{j}| N·m"));
    }
    if limited {
        let _ = write!(h, "  {:>9}", "saturated");
    }
    h
}

/// One row of the per-iteration table (columns of [`table_header`]).
pub fn table_row(s: &IterationStats, limited: bool) -> String {
    let mut row = format!("{:>5}", s.k);
    for e in &s.max_abs_error {
        let _ = write!(row, "  {e:>12.5e}");
    }
    let _ = write!(row, "  {:>12.5e}", s.rms_error);
    for t in &s.max_abs_torque {
        let _ = write!(row, "  {:>11}", torque(*t));
    }
    if limited {
        let _ = write!(row, "  {:>9}", s.saturated_samples.iter().sum::<u32>());
    }
    if s.diverged {
        let _ = write!(row, "  diverged");
    }
    row
}

/// A torque for the table: fixed point while it fits, scientific beyond (a diverging run).
fn torque(v: f64) -> String {
    if v.abs() < 1e6 {
        format!("{v:.4}")
    } else {
        format!("{v:.4e}")
    }
}
