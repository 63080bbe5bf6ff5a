//! Writing files so that a failed write leaves no partial file behind: each goes through a
//! temporary file beside it, renamed into place.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::OutputError;
use crate::scenario::Scenario;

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

#[cfg(feature = "render")]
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
pub(crate) fn write_via_temp(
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
