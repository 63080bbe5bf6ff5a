//! WebM video from RGB frames, encoded by Debian's `ffmpeg` (VP8): the frames are piped to it as
//! raw RGB, as MuJoCo's `record` sample does. The file is written unnamed in the target folder
//! and linked into place when ffmpeg has finished and the file is checked (`output.rs`), so a
//! failed or killed encoding leaves no partial video. An ffmpeg that takes no frame, or does not
//! finish, for [`STALL_TIMEOUT`] is stopped, and the video fails, rather than waited for ever.

use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use super::output::Output;
use super::pipe::{self, PipeFault, StderrTail};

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
    /// ffmpeg made no progress for the stall timeout, and was stopped.
    #[error(
        "{path}: ffmpeg {what} for {seconds_} s, and was stopped (it hangs; \
         {STALL_VARIABLE} sets how many seconds to wait)", seconds_ = crate::format::number(*.seconds))]
    Stalled {
        /// The video.
        path: PathBuf,
        /// What it did not do (`took none of frame 3`).
        what: String,
        /// The stall timeout, s.
        seconds: f64,
    },
    /// ffmpeg said it succeeded, but what it wrote is not a video.
    #[error("{path}: {reason}, though it reported success")]
    NotAVideo {
        /// The video.
        path: PathBuf,
        /// What is wrong with the file.
        reason: &'static str,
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

/// How long ffmpeg may take no byte of a frame, or (its input closed) neither grow the video nor
/// exit, before it is taken to hang: 30 s. ffmpeg takes a frame as soon as it has encoded the ones
/// before (measured with these settings on two shared cores, ffmpeg's test pattern, busier than
/// any arm: 0.09 s a frame at 1280 × 480, a run's video, and 2.2 s at 8192 × 4096, the largest
/// allowed), and when its input ends it writes the last frames and the cues; 30 s without a byte
/// taken or written is a hung encoder, not a slow one. [`STALL_VARIABLE`] overrides it.
pub const STALL_TIMEOUT: Duration = Duration::from_secs(30);

/// The environment variable that sets the stall timeout, in seconds (0.1 to 3600; any other
/// value is ignored): for a machine slower than any measured, and for tests of a hung encoder.
pub const STALL_VARIABLE: &str = "MJ_ILC_ENCODER_STALL_S";

/// [`STALL_TIMEOUT`], or what [`STALL_VARIABLE`] sets.
fn stall_timeout() -> Duration {
    std::env::var(STALL_VARIABLE)
        .ok()
        .and_then(|v| v.trim().parse::<f64>().ok())
        .filter(|s| (0.1..=3600.0).contains(s))
        .map_or(STALL_TIMEOUT, Duration::from_secs_f64)
}

/// A WebM file being encoded; dropped without [`Video::finish`], the encoder is stopped and its
/// file, unnamed, is gone.
#[derive(Debug)]
pub struct Video {
    path: PathBuf,
    /// `None` once finished.
    output: Option<Output>,
    child: Child,
    stdin: Option<ChildStdin>,
    stderr: StderrTail,
    stall: Duration,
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

/// ffmpeg, reading raw RGB frames of `width` × `height` at `fps` on its input and writing VP8 in
/// WebM to the output given after these arguments.
fn ffmpeg(width: u32, height: u32, fps: u32) -> Command {
    let mut command = Command::new("ffmpeg");
    command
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
        .args(["-f", "webm"]);
    command
}

impl Video {
    /// Starts encoding `path` (a `.webm`): `width` × `height` pixels (even, at least 16), `fps`
    /// frames per second. A `path` that is a device, a FIFO or a socket is written straight
    /// through (and cannot be checked afterwards); any other is replaced only when the video is
    /// whole.
    ///
    /// # Errors
    /// A size or rate out of range; `path` is a folder or its folder cannot be written in;
    /// ffmpeg cannot be started.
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
        let write_error = |source| VideoError::Write {
            path: path.to_path_buf(),
            source,
        };
        let output = Output::create(path).map_err(write_error)?;
        let (target, stdout) = output.for_ffmpeg().map_err(write_error)?;
        let mut child = ffmpeg(width, height, fps)
            .arg(target)
            .stdin(Stdio::piped())
            .stdout(stdout)
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|source| VideoError::NoEncoder { source })?;
        let stderr = StderrTail::read(child.stderr.take());
        let video = Video {
            path: path.to_path_buf(),
            output: Some(output),
            stdin: child.stdin.take(),
            child,
            stderr,
            stall: stall_timeout(),
            frame_bytes: width as usize * height as usize * 3,
            fps,
            frames: 0,
        };
        // Dropped on an error, the video stops ffmpeg.
        if let Some(stdin) = &video.stdin {
            pipe::set_nonblocking(stdin).map_err(write_error)?;
        }
        Ok(video)
    }

    /// Appends one frame: `width × height` RGB pixels, rows top-down.
    ///
    /// # Errors
    /// The frame has another size; ffmpeg stopped (its message is returned), or took none of
    /// the frame for the stall timeout (it is stopped).
    pub fn push(&mut self, rgb: &[u8]) -> Result<(), VideoError> {
        if rgb.len() != self.frame_bytes {
            return Err(VideoError::BadFrame {
                index: self.frames,
                got: rgb.len(),
                expected: self.frame_bytes,
            });
        }
        let written = match &mut self.stdin {
            Some(stdin) => pipe::write_within(stdin, rgb, self.stall),
            None => Err(PipeFault::Io(std::io::ErrorKind::BrokenPipe.into())),
        };
        match written {
            Ok(()) => {}
            Err(PipeFault::Stalled) => {
                self.stop();
                return Err(self.stalled(format!("took none of frame {}", self.frames)));
            }
            Err(PipeFault::Io(e)) => {
                // ffmpeg has gone: what it said is the reason.
                drop(self.stdin.take());
                let status = self.wait_within()?;
                return Err(VideoError::Encoder {
                    path: self.path.clone(),
                    status: status.map_or_else(|| e.to_string(), |s| s.to_string()),
                    stderr: self.stderr.text(),
                });
            }
        }
        self.frames += 1;
        Ok(())
    }

    /// Frames pushed so far.
    pub fn frames(&self) -> usize {
        self.frames
    }

    fn stalled(&self, what: String) -> VideoError {
        VideoError::Stalled {
            path: self.path.clone(),
            what,
            seconds: self.stall.as_secs_f64(),
        }
    }

    /// Stops ffmpeg, at once.
    fn stop(&mut self) {
        drop(self.stdin.take());
        let _ = self.child.kill();
        let _ = self.child.wait();
    }

    /// Waits for ffmpeg to exit, its input closed, for as long as it makes progress (the video
    /// grows) and at least the stall timeout; `None` if its status cannot be had.
    ///
    /// # Errors
    /// It neither exits nor writes for the stall timeout: it is stopped.
    fn wait_within(&mut self) -> Result<Option<ExitStatus>, VideoError> {
        let size = |v: &Video| v.output.as_ref().and_then(Output::size);
        let mut last = size(self);
        let mut progress = Instant::now();
        loop {
            match self.child.try_wait() {
                Ok(Some(status)) => return Ok(Some(status)),
                Ok(None) => {}
                Err(_) => return Ok(None),
            }
            let now = size(self);
            if now != last {
                last = now;
                progress = Instant::now();
            }
            if progress.elapsed() >= self.stall {
                self.stop();
                return Err(self.stalled("neither finished the video nor exited".into()));
            }
            std::thread::sleep(Duration::from_millis(10));
        }
    }

    /// Ends the stream, waits for ffmpeg, checks that it wrote a WebM and puts it in place.
    ///
    /// # Errors
    /// No frame was pushed; ffmpeg failed or hung; what it wrote is empty or not a WebM; the
    /// file cannot be put in place.
    pub fn finish(mut self) -> Result<VideoInfo, VideoError> {
        drop(self.stdin.take());
        let status = self.wait_within()?;
        // At `-loglevel error` ffmpeg says nothing when all went well; what it says is an error,
        // even with exit status 0, which it gives when writing the file's end fails ("Error
        // writing trailer of …: No space left on device").
        let said = self.stderr.text();
        let succeeded = status.is_some_and(|s| s.success());
        if !succeeded || self.frames == 0 || !said.is_empty() {
            return Err(VideoError::Encoder {
                path: self.path.clone(),
                status: match status {
                    _ if self.frames == 0 => "no frames".into(),
                    Some(s) if s.success() => format!("{s}, with errors"),
                    Some(s) => s.to_string(),
                    None => "its exit status is unknown".into(),
                },
                stderr: said,
            });
        }
        let write_error = |path: &Path, source| VideoError::Write {
            path: path.to_path_buf(),
            source,
        };
        let output = self.output.take().ok_or_else(|| {
            write_error(
                &self.path,
                std::io::Error::other("the video's file is gone"),
            )
        })?;
        if let Some(reason) = output.fault().map_err(|e| write_error(&self.path, e))? {
            return Err(VideoError::NotAVideo {
                path: self.path.clone(),
                reason,
            });
        }
        output.persist().map_err(|e| write_error(&self.path, e))?;
        Ok(VideoInfo {
            frames: self.frames,
            duration: self.frames as f64 / f64::from(self.fps),
        })
    }
}

impl Drop for Video {
    fn drop(&mut self) {
        if self.output.is_some() {
            // Not finished: stop the encoder; its file goes with `output`.
            self.stop();
        }
    }
}
