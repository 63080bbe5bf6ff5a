//! Reading input files with a bound: a regular file (not a FIFO or a device, which could block or
//! never end) of at most a given size.

use std::io::Read;
use std::path::Path;

/// The bytes of the file at `path`: a regular file of at most `max_bytes`; a larger one is an
/// error saying it is the most `what` may be.
///
/// # Errors
/// The file cannot be read, is not a regular file, or is larger than `max_bytes`.
pub fn read_bounded(path: &Path, max_bytes: u64, what: &str) -> std::io::Result<Vec<u8>> {
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(std::io::Error::other("not a regular file"));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(max_bytes + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return Err(std::io::Error::other(format!(
            "larger than {}, the most {what} may be",
            crate::format::bytes(max_bytes)
        )));
    }
    Ok(bytes)
}

/// The text of the file at `path` (see [`read_bounded`]), which must be UTF-8.
///
/// # Errors
/// As [`read_bounded`]; the bytes are not UTF-8.
pub fn read_text_bounded(path: &Path, max_bytes: u64, what: &str) -> std::io::Result<String> {
    let bytes = read_bounded(path, max_bytes, what)?;
    String::from_utf8(bytes)
        .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, e.utf8_error()))
}
