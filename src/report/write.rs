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

/// Where a file named by the user goes, decided before anything is written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum Destination {
    /// A new name or a regular file (through a link, the file it names): written to a temporary
    /// file beside it and renamed into place, so a failed write leaves the old file whole.
    Replace(PathBuf),
    /// A device, a FIFO or a socket (`/dev/null`, `/dev/stdout`, a pipe): written straight
    /// through, never replaced by a regular file.
    Through(PathBuf),
}

impl Destination {
    /// What writing to `path` means.
    ///
    /// # Errors
    /// `path` is a folder, a link to nothing, or cannot be looked at.
    pub(crate) fn of(path: &Path) -> std::io::Result<Destination> {
        use std::os::unix::fs::FileTypeExt as _;
        let refuse = |what: &str| {
            std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!("{what}, not a file to write"),
            )
        };
        let own = match std::fs::symlink_metadata(path) {
            Ok(m) => m.file_type(),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Ok(Destination::Replace(path.to_path_buf()))
            }
            Err(e) => return Err(e),
        };
        let named = if own.is_symlink() {
            match std::fs::metadata(path) {
                Ok(m) => m.file_type(),
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                    return Err(refuse("a symbolic link to nothing"))
                }
                Err(e) => return Err(e),
            }
        } else {
            own
        };
        if named.is_dir() {
            Err(refuse("a folder"))
        } else if named.is_char_device() || named.is_fifo() || named.is_socket() {
            Ok(Destination::Through(path.to_path_buf()))
        } else if named.is_block_device() {
            Err(refuse("a block device"))
        } else if own.is_symlink() {
            // The link stays a link: the file it names is the one replaced.
            Ok(Destination::Replace(std::fs::canonicalize(path)?))
        } else {
            Ok(Destination::Replace(path.to_path_buf()))
        }
    }
}

/// Opens a device, FIFO or socket `path` for writing straight through; a FIFO that no process
/// reads is an error at once, not a wait for ever.
pub(crate) fn open_through(path: &Path) -> std::io::Result<std::fs::File> {
    use std::os::unix::fs::OpenOptionsExt as _;
    let file = std::fs::OpenOptions::new()
        .write(true)
        .custom_flags(rustix::fs::OFlags::NONBLOCK.bits() as i32)
        .open(path)
        .map_err(|e| {
            if e.raw_os_error() == Some(rustix::io::Errno::NXIO.raw_os_error()) {
                std::io::Error::other("a FIFO that no process is reading")
            } else {
                e
            }
        })?;
    rustix::fs::fcntl_setfl(&file, rustix::fs::OFlags::empty())?;
    Ok(file)
}

/// Lets `write` fill a temporary file beside `path` (a unique name, `.<name>.<random>.tmp`, so
/// two processes writing the same file never write into one another's), then renames it into
/// place; on any failure the temporary file is removed, so no partial file is left behind. A
/// `path` that is a device, a FIFO or a socket ([`Destination::Through`]) is written straight
/// through instead, and a folder or a link to nothing is refused.
pub(crate) fn write_via_temp(
    path: &Path,
    write: impl FnOnce(&Path) -> std::io::Result<()>,
) -> Result<(), OutputError> {
    let fail = |source| OutputError::Write {
        path: path.to_path_buf(),
        source,
    };
    match Destination::of(path).map_err(fail)? {
        Destination::Through(device) => {
            // Opened once here, so a FIFO without a reader fails before `write` blocks on it.
            drop(open_through(&device).map_err(fail)?);
            write(&device).map_err(fail)
        }
        Destination::Replace(file) => {
            let tmp = temp_beside(&file).map_err(fail)?;
            write(&tmp).map_err(fail)?;
            tmp.persist(&file).map_err(|e| fail(e.error))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A device is written through and stays a device; a regular file behind a link is replaced
    /// and the link stays a link; a folder and a dangling link are refused and left alone.
    #[test]
    fn devices_are_written_through_and_links_kept() {
        use std::os::unix::fs::FileTypeExt as _;
        write_text(Path::new("/dev/null"), "x").unwrap();
        assert!(std::fs::metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device());
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("file.json");
        std::fs::write(&file, "old").unwrap();
        let link = dir.path().join("link.json");
        std::os::unix::fs::symlink(&file, &link).unwrap();
        write_text(&link, "new").unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "new");
        assert!(write_text(dir.path(), "x").is_err());
        let dangling = dir.path().join("dangling");
        std::os::unix::fs::symlink(dir.path().join("nowhere"), &dangling).unwrap();
        let e = write_text(&dangling, "x").unwrap_err().to_string();
        assert!(e.contains("link to nothing"), "{e}");
        assert!(!dir.path().join("nowhere").exists());
    }

    /// A FIFO nobody reads is refused at once.
    #[test]
    fn a_fifo_without_a_reader_is_refused_not_waited_for() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("fifo");
        rustix::fs::mkfifoat(rustix::fs::CWD, &fifo, rustix::fs::Mode::RWXU).unwrap();
        let e = write_text(&fifo, "x").unwrap_err().to_string();
        assert!(e.contains("no process is reading"), "{e}");
    }
}
