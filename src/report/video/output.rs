//! The file ffmpeg writes a video into, and how it is put in place.
//!
//! Into an unnamed file (`O_TMPFILE`) in the target's folder, linked to its name once the video
//! is whole and checked: a render killed at any moment leaves nothing behind, as the kernel frees
//! an unnamed file when its last descriptor closes (ffmpeg's too: it finishes and exits when
//! its input ends). ffmpeg writes it through `/proc/self/fd/1`, its standard output: that path
//! opens the same file with ffmpeg's own seekable file protocol, so the WebM muxer goes back to
//! write the duration and the cues in its header (writing to `pipe:1` would not: a pipe cannot
//! seek, and the video would have no duration). The descriptor is handed over as standard
//! output because that needs no code of ours between fork and exec (no `pre_exec` hook).
//!
//! Where the folder's file system has no `O_TMPFILE` (NFS, old kernels) or `/proc` is not
//! mounted, a named temporary file beside the target is renamed into place, as for every other
//! output ([`crate::report::temp_beside`]): there a kill may leave `.<name>.<random>.tmp`. A
//! device, a FIFO or a socket is written straight through ([`Destination::Through`]).

use std::ffi::OsString;
use std::fs::File;
use std::io::{self, Read as _};
use std::os::fd::AsRawFd as _;
use std::os::unix::fs::FileExt as _;
use std::path::{Path, PathBuf};
use std::process::Stdio;

use crate::report::Destination;

/// The first bytes of every WebM (and Matroska) file: the EBML header's ID.
pub(super) const EBML_MAGIC: [u8; 4] = [0x1A, 0x45, 0xDF, 0xA3];

/// Where ffmpeg writes the video.
#[derive(Debug)]
pub(super) enum Output {
    /// An unnamed file in `target`'s folder, linked to `target` by [`Output::persist`].
    Unnamed { file: File, target: PathBuf },
    /// A named temporary file beside `target`, renamed to it.
    Named {
        tmp: tempfile::TempPath,
        target: PathBuf,
    },
    /// A device, FIFO or socket, written straight through.
    Through { file: File },
}

/// `true` for the errors that say a folder cannot hold an unnamed file, rather than that it
/// cannot be written at all.
fn unnamed_unsupported(e: &rustix::io::Errno) -> bool {
    use rustix::io::Errno;
    // EISDIR: a kernel older than 3.11 reads O_TMPFILE as O_DIRECTORY.
    [Errno::OPNOTSUPP, Errno::ISDIR, Errno::INVAL, Errno::NOSYS].contains(e)
}

/// A new unnamed file in `dir`, readable as a file written directly would be (0666 less the
/// umask), or `None` where the file system cannot make one.
fn unnamed_in(dir: &Path) -> io::Result<Option<File>> {
    use rustix::fs::{Mode, OFlags};
    if !Path::new("/proc/self/fd").is_dir() {
        return Ok(None);
    }
    match rustix::fs::openat(
        rustix::fs::CWD,
        dir,
        OFlags::TMPFILE | OFlags::RDWR | OFlags::CLOEXEC,
        Mode::from_raw_mode(0o666),
    ) {
        Ok(fd) => Ok(Some(File::from(fd))),
        Err(e) if unnamed_unsupported(&e) => Ok(None),
        Err(e) => Err(e.into()),
    }
}

fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

impl Output {
    /// The file to write the video `path` into, decided before ffmpeg starts.
    ///
    /// # Errors
    /// `path` is a folder or a link to nothing; its folder cannot be written in; it is a FIFO
    /// that no process reads.
    pub(super) fn create(path: &Path) -> io::Result<Output> {
        match Destination::of(path)? {
            Destination::Through(device) => Ok(Output::Through {
                file: crate::report::open_through(&device)?,
            }),
            Destination::Replace(target) => match unnamed_in(folder_of(&target))? {
                Some(file) => Ok(Output::Unnamed { file, target }),
                None => Ok(Output::Named {
                    tmp: crate::report::temp_beside(&target)?,
                    target,
                }),
            },
        }
    }

    /// The output ffmpeg is told to write, and what its standard output is.
    pub(super) fn for_ffmpeg(&self) -> io::Result<(OsString, Stdio)> {
        Ok(match self {
            Output::Unnamed { file, .. } => ("/proc/self/fd/1".into(), file.try_clone()?.into()),
            Output::Named { tmp, .. } => (tmp.as_os_str().to_owned(), Stdio::null()),
            Output::Through { file } => ("pipe:1".into(), file.try_clone()?.into()),
        })
    }

    /// Bytes written so far, where that can be known (not through a device).
    pub(super) fn size(&self) -> Option<u64> {
        match self {
            Output::Unnamed { file, .. } => file.metadata().ok().map(|m| m.len()),
            Output::Named { tmp, .. } => std::fs::metadata(tmp).ok().map(|m| m.len()),
            Output::Through { .. } => None,
        }
    }

    /// What is wrong with the finished file, if it is not plausibly a WebM: empty, or not
    /// beginning with the EBML header. A device written through cannot be read back, and is
    /// taken as written.
    pub(super) fn fault(&self) -> io::Result<Option<&'static str>> {
        let mut head = [0u8; 4];
        let got = match self {
            Output::Unnamed { file, .. } => read_head(|b| file.read_at(b, 0), &mut head)?,
            Output::Named { tmp, .. } => {
                let mut f = File::open(tmp)?;
                read_head(|b| f.read(b), &mut head)?
            }
            Output::Through { .. } => return Ok(None),
        };
        Ok(match got {
            0 => Some("ffmpeg wrote an empty file"),
            _ if head[..got] != EBML_MAGIC => {
                Some("ffmpeg wrote a file that is not a WebM (it does not begin with the EBML header 1A 45 DF A3)")
            }
            _ => None,
        })
    }

    /// Puts the finished video at its name.
    ///
    /// # Errors
    /// It cannot be linked or renamed into place.
    pub(super) fn persist(self) -> io::Result<()> {
        match self {
            Output::Unnamed { file, target } => link_into_place(&file, &target),
            Output::Named { tmp, target } => tmp.persist(target).map_err(|e| e.error),
            Output::Through { .. } => Ok(()),
        }
    }
}

/// Reads up to `head.len()` bytes from the start with `read`; returns how many.
fn read_head(
    mut read: impl FnMut(&mut [u8]) -> io::Result<usize>,
    head: &mut [u8],
) -> io::Result<usize> {
    let mut got = 0;
    while got < head.len() {
        match read(&mut head[got..]) {
            Ok(0) => break,
            Ok(k) => got += k,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(got)
}

/// Links the unnamed `file` to `target`: straight to its name if there is none (one atomic
/// step), or else to a unique name beside it renamed over it (an old video is replaced whole;
/// a kill in the microseconds between the two leaves that name behind).
fn link_into_place(file: &File, target: &Path) -> io::Result<()> {
    use rustix::fs::{linkat, AtFlags, CWD};
    use rustix::io::Errno;
    // Linking by the descriptor itself (AT_EMPTY_PATH) needs CAP_DAC_READ_SEARCH; through /proc
    // it needs only the right to write in the folder.
    let from = format!("/proc/self/fd/{}", file.as_raw_fd());
    match linkat(CWD, from.as_str(), CWD, target, AtFlags::SYMLINK_FOLLOW) {
        Ok(()) => return Ok(()),
        Err(Errno::EXIST) => {}
        Err(e) => return Err(e.into()),
    }
    let name = target.file_name().unwrap_or_default().to_string_lossy();
    for _ in 0..16 {
        let beside = folder_of(target).join(format!(".{name}.{:016x}.tmp", rand::random::<u64>()));
        match linkat(CWD, from.as_str(), CWD, &beside, AtFlags::SYMLINK_FOLLOW) {
            Ok(()) => {
                return std::fs::rename(&beside, target).inspect_err(|_| {
                    let _ = std::fs::remove_file(&beside);
                })
            }
            Err(Errno::EXIST) => continue,
            Err(e) => return Err(e.into()),
        }
    }
    Err(io::Error::new(
        io::ErrorKind::AlreadyExists,
        "no free temporary name beside the video",
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write as _;

    /// Written, checked and linked: the name appears only at the end, replaces an old file
    /// whole, and nothing else is left in the folder; dropped unlinked, nothing at all.
    #[test]
    fn an_unnamed_file_appears_only_when_persisted() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("v.webm");
        for old in [None, Some("old video")] {
            if let Some(text) = old {
                std::fs::write(&target, text).unwrap();
            }
            let out = Output::create(&target).unwrap();
            let Output::Unnamed { file, .. } = &out else {
                eprintln!("NOT RUN: the temporary folder's file system has no O_TMPFILE");
                return;
            };
            assert_eq!(out.fault().unwrap(), Some("ffmpeg wrote an empty file"));
            (&*file).write_all(&EBML_MAGIC).unwrap();
            assert_eq!(out.fault().unwrap(), None);
            assert_eq!(out.size(), Some(4));
            out.persist().unwrap();
            assert_eq!(std::fs::read(&target).unwrap(), EBML_MAGIC);
            assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        }
        std::fs::remove_file(&target).unwrap();
        let out = Output::create(&target).unwrap();
        drop(out);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    /// A file that does not begin with the EBML header is said to be no WebM.
    #[test]
    fn a_file_without_the_ebml_header_is_no_webm() {
        let dir = tempfile::tempdir().unwrap();
        let out = Output::create(&dir.path().join("v.webm")).unwrap();
        if let Output::Unnamed { file, .. } = &out {
            (&*file).write_all(b"RIFF....").unwrap();
        }
        assert!(out.fault().unwrap().unwrap().contains("not a WebM"));
    }
}
