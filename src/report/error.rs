//! Why output could not be written.

use std::path::PathBuf;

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
        /// What failed ([`super::video::MotionError`]).
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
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
