//! WebM video from RGB frames, encoded by Debian's `ffmpeg` (VP8): the frames are piped to it as
//! raw RGB, as MuJoCo's `record` sample does. The file is written under a unique temporary name
//! in the target folder and renamed into place when ffmpeg has finished, so a failed or killed
//! encoding leaves no partial video.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};

/// Why a video could not be made. Every variant says what to do or names the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum VideoError {
    /// `ffmpeg` is not installed (or cannot be started).
    #[error(
        "ffmpeg cannot be started ({source}): install Debian's ffmpeg (apt-get install ffmpeg)"
    )]
    NoEncoder {
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A frame of another size than the video's.
    #[error("frame {index}: {got} bytes, expected {expected} (width × height × 3, RGB)")]
    BadFrame {
        /// The frame, from 0.
        index: usize,
        /// Its length.
        got: usize,
        /// width × height × 3.
        expected: usize,
    },
    /// A size or frame rate ffmpeg's VP8 encoder does not take.
    #[error("{what}: expected {expected}")]
    BadFormat {
        /// What is out of range, with its value.
        what: String,
        /// What is allowed.
        expected: &'static str,
    },
    /// The video file cannot be written or put in place.
    #[error("{path}: {source}")]
    Write {
        /// The video.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// ffmpeg stopped with an error.
    #[error("{path}: ffmpeg failed ({status}): {stderr}")]
    Encoder {
        /// The video.
        path: PathBuf,
        /// Its exit status.
        status: String,
        /// The end of what it printed.
        stderr: String,
    },
}

/// A WebM file being encoded; dropped without [`Video::finish`], the encoder is stopped and its
/// temporary file removed.
#[derive(Debug)]
pub struct Video {
    path: PathBuf,
    tmp: Option<tempfile::TempPath>,
    child: Child,
    stdin: Option<ChildStdin>,
    stderr: Option<std::thread::JoinHandle<String>>,
    frame_bytes: usize,
    fps: u32,
    frames: usize,
}

/// What [`Video::finish`] wrote.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VideoInfo {
    /// Frames written.
    pub frames: usize,
    /// Their duration, s (frames / fps).
    pub duration: f64,
}

/// Most characters of ffmpeg's output a message quotes.
const STDERR_TAIL: usize = 600;

impl Video {
    /// Starts encoding `path` (a `.webm`): `width` × `height` pixels (even, at least 16), `fps`
    /// frames per second.
    ///
    /// # Errors
    /// A size or rate out of range; the folder cannot be written in; ffmpeg cannot be started.
    pub fn create(path: &Path, width: u32, height: u32, fps: u32) -> Result<Video, VideoError> {
        for (what, v) in [("width", width), ("height", height)] {
            if !(16..=8192).contains(&v) || v % 2 != 0 {
                return Err(VideoError::BadFormat {
                    what: format!("{what} {v}"),
                    expected: "an even number of pixels from 16 to 8192",
                });
            }
        }
        if !(1..=240).contains(&fps) {
            return Err(VideoError::BadFormat {
                what: format!("fps {fps}"),
                expected: "1 to 240 frames per second",
            });
        }
        let tmp = crate::report::temp_beside(path).map_err(|source| VideoError::Write {
            path: path.to_path_buf(),
            source,
        })?;
        let mut child = Command::new("ffmpeg")
            .args([
                "-hide_banner",
                "-nostdin",
                "-nostats",
                "-loglevel",
                "error",
                "-y",
            ])
            .args(["-f", "rawvideo", "-pix_fmt", "rgb24"])
            .args(["-s", &format!("{width}x{height}"), "-r", &fps.to_string()])
            .args(["-i", "pipe:0"])
            // VP8 at a constant quality, real-time speed; yuv420p plays everywhere.
            .args([
                "-c:v", "libvpx", "-pix_fmt", "yuv420p", "-b:v", "0", "-crf", "10",
            ])
            .args([
                "-deadline",
                "realtime",
                "-cpu-used",
                "8",
                "-auto-alt-ref",
                "0",
            ])
            .args(["-f", "webm"])
            .arg(&*tmp)
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|source| VideoError::NoEncoder { source })?;
        // ffmpeg's messages are read as they come, so it never blocks on a full pipe.
        let stderr = child.stderr.take().map(|mut e| {
            std::thread::spawn(move || {
                let mut text = String::new();
                let _ = e.read_to_string(&mut text);
                text
            })
        });
        Ok(Video {
            path: path.to_path_buf(),
            tmp: Some(tmp),
            stdin: child.stdin.take(),
            child,
            stderr,
            frame_bytes: width as usize * height as usize * 3,
            fps,
            frames: 0,
        })
    }

    /// Appends one frame: `width × height` RGB pixels, rows top-down.
    ///
    /// # Errors
    /// The frame has another size; ffmpeg stopped (its message is returned).
    pub fn push(&mut self, rgb: &[u8]) -> Result<(), VideoError> {
        if rgb.len() != self.frame_bytes {
            return Err(VideoError::BadFrame {
                index: self.frames,
                got: rgb.len(),
                expected: self.frame_bytes,
            });
        }
        let written = match &mut self.stdin {
            Some(stdin) => stdin.write_all(rgb),
            None => Err(std::io::Error::from(std::io::ErrorKind::BrokenPipe)),
        };
        if let Err(e) = written {
            // ffmpeg has gone: what it said is the reason.
            self.stdin = None;
            let status = self
                .child
                .wait()
                .map_or_else(|_| e.to_string(), |s| s.to_string());
            return Err(VideoError::Encoder {
                path: self.path.clone(),
                status,
                stderr: self.stderr_text(),
            });
        }
        self.frames += 1;
        Ok(())
    }

    /// Frames pushed so far.
    pub fn frames(&self) -> usize {
        self.frames
    }

    fn stderr_text(&mut self) -> String {
        let text = self
            .stderr
            .take()
            .and_then(|h| h.join().ok())
            .unwrap_or_default();
        let text = text.trim().replace('\n', "; ");
        let text = text.as_str();
        match text.char_indices().rev().nth(STDERR_TAIL) {
            Some((at, _)) => format!("…{}", &text[at..]),
            None => text.to_string(),
        }
    }

    /// Ends the stream, waits for ffmpeg and puts the video in place.
    ///
    /// # Errors
    /// No frame was pushed; ffmpeg failed; the file cannot be renamed into place.
    pub fn finish(mut self) -> Result<VideoInfo, VideoError> {
        drop(self.stdin.take());
        let status = self.child.wait().map_err(|source| VideoError::Write {
            path: self.path.clone(),
            source,
        })?;
        // At `-loglevel error` ffmpeg says nothing when all went well; what it says is an error,
        // even with exit status 0, which it gives when writing the file's end fails ("Error
        // writing trailer of …: No space left on device").
        let said = self.stderr_text();
        if !status.success() || self.frames == 0 || !said.is_empty() {
            return Err(VideoError::Encoder {
                path: self.path.clone(),
                status: if self.frames == 0 {
                    "no frames".into()
                } else if status.success() {
                    format!("{status}, with errors")
                } else {
                    status.to_string()
                },
                stderr: said,
            });
        }
        let tmp = self.tmp.take().ok_or_else(|| VideoError::Write {
            path: self.path.clone(),
            source: std::io::Error::other("the temporary file is gone"),
        })?;
        tmp.persist(&self.path).map_err(|e| VideoError::Write {
            path: self.path.clone(),
            source: e.error,
        })?;
        Ok(VideoInfo {
            frames: self.frames,
            duration: self.frames as f64 / f64::from(self.fps),
        })
    }
}

impl Drop for Video {
    fn drop(&mut self) {
        if self.tmp.is_some() {
            // Not finished: stop the encoder; the temporary file goes with `tmp`.
            drop(self.stdin.take());
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}
