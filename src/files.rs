//! Reading input files with a bound: a regular file (not a FIFO, a device, a socket or a folder,
//! which could block, never end or mean something else) of at most a given size.
//!
//! The file is opened without blocking (`O_NONBLOCK`: opening a FIFO with no writer would wait
//! for ever) and its kind is taken from the open file itself (`fstat`), so a path swapped for a
//! FIFO between a check and the open is refused too. A symbolic link is followed: what counts is
//! the file it names (a link to `/dev/zero` is refused as a device). Errors name the kind found,
//! never the file's contents.

use std::fs::File;
use std::io::Read;
use std::os::unix::fs::{FileTypeExt as _, OpenOptionsExt as _};
use std::path::Path;

/// What a file type is, in a few words (`a folder`, `a FIFO (named pipe)`, ...); a link is
/// named as one (for a type taken without following it).
pub(crate) fn kind_of(t: std::fs::FileType) -> &'static str {
    if t.is_symlink() {
        "a symbolic link"
    } else if t.is_dir() {
        "a folder"
    } else if t.is_file() {
        "a file"
    } else if t.is_fifo() {
        "a FIFO (named pipe)"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_socket() {
        "a socket"
    } else {
        "not a file or folder"
    }
}

/// Opens `path` for reading if it is a regular file, without blocking on a FIFO.
///
/// # Errors
/// The file cannot be opened, or is not a regular file (the error says what it is).
pub fn open_regular(path: &Path) -> std::io::Result<File> {
    let file = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(rustix::fs::OFlags::NONBLOCK.bits() as i32)
        .open(path)?;
    let t = file.metadata()?.file_type();
    if !t.is_file() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("{}, not a regular file", kind_of(t)),
        ));
    }
    // A regular file never blocks; the flag is cleared so that reads behave as usual.
    rustix::fs::fcntl_setfl(&file, rustix::fs::OFlags::empty())?;
    Ok(file)
}

/// The bytes of the file at `path`: a regular file of at most `max_bytes`; a larger one is an
/// error saying it is the most `what` may be.
///
/// # Errors
/// The file cannot be read, is not a regular file, or is larger than `max_bytes`.
pub fn read_bounded(path: &Path, max_bytes: u64, what: &str) -> std::io::Result<Vec<u8>> {
    let file = open_regular(path)?;
    let too_large = || {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "larger than {}, the most {what} may be",
                crate::format::bytes(max_bytes)
            ),
        )
    };
    let size = file.metadata()?.len();
    if size > max_bytes {
        return Err(too_large());
    }
    let mut bytes = Vec::with_capacity(size as usize);
    // Bounded again while reading: the file may grow after its size was taken.
    file.take(max_bytes + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_large());
    }
    Ok(bytes)
}

/// The text of the file at `path` (see [`read_bounded`]), which must be UTF-8.
///
/// # Errors
/// As [`read_bounded`]; the bytes are not UTF-8.
pub fn read_text_bounded(path: &Path, max_bytes: u64, what: &str) -> std::io::Result<String> {
    let bytes = read_bounded(path, max_bytes, what)?;
    String::from_utf8(bytes).map_err(|e| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "not UTF-8 text (the first invalid byte is at offset {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A FIFO with no writer is refused at once (opening it for reading would block), and so
    /// is a device behind a link; the errors say what the path is.
    #[test]
    fn fifos_devices_and_folders_are_refused_without_blocking() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("fifo");
        rustix::fs::mkfifoat(rustix::fs::CWD, &fifo, rustix::fs::Mode::RUSR).unwrap();
        let e = read_bounded(&fifo, 10, "x").unwrap_err();
        assert!(e.to_string().contains("FIFO"), "{e}");
        let link = dir.path().join("zero");
        std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
        let e = read_bounded(&link, 10, "x").unwrap_err();
        assert!(e.to_string().contains("character device"), "{e}");
        let e = read_bounded(dir.path(), 10, "x").unwrap_err();
        assert!(e.to_string().contains("folder"), "{e}");
    }

    /// The bound holds at exactly max_bytes and one byte over it.
    #[test]
    fn the_bound_is_inclusive() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f");
        std::fs::write(&p, b"12345").unwrap();
        assert_eq!(read_bounded(&p, 5, "x").unwrap(), b"12345");
        let e = read_bounded(&p, 4, "a test file").unwrap_err();
        assert!(e.to_string().contains("the most a test file may be"), "{e}");
    }

    /// Bytes that are not UTF-8 are refused by offset, without quoting them.
    #[test]
    fn invalid_utf8_is_named_by_offset_not_quoted() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f");
        std::fs::write(&p, b"root:\xff\xfesecret").unwrap();
        let e = read_text_bounded(&p, 100, "x").unwrap_err().to_string();
        assert!(e.contains("offset 5") && !e.contains("secret"), "{e}");
    }
}
