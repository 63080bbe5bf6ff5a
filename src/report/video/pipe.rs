//! The two pipes to ffmpeg: frames written into its input with a bound on how long it may take
//! none of them, and the tail of what it says read from its error output as it comes.

use std::io::{self, Read as _, Write as _};
use std::process::{ChildStderr, ChildStdin};
use std::sync::{mpsc, Arc, Mutex};
use std::time::{Duration, Instant};

/// Why bytes could not be written to the encoder.
#[derive(Debug)]
pub(super) enum PipeFault {
    /// It took no byte for the whole stall timeout.
    Stalled,
    /// The pipe failed: the encoder has gone (EPIPE).
    Io(io::Error),
}

/// Makes `pipe` non-blocking, so that [`write_within`] can wait on it with a timeout.
pub(super) fn set_nonblocking(pipe: &ChildStdin) -> io::Result<()> {
    let flags = rustix::fs::fcntl_getfl(pipe)?;
    rustix::fs::fcntl_setfl(pipe, flags | rustix::fs::OFlags::NONBLOCK)?;
    Ok(())
}

/// Writes all of `bytes` to the non-blocking `pipe`, waiting while it is full; fails with
/// [`PipeFault::Stalled`] once `stall` has passed with no byte taken (a slow reader makes
/// progress and is waited for however long it takes in all).
pub(super) fn write_within(
    pipe: &mut ChildStdin,
    mut bytes: &[u8],
    stall: Duration,
) -> Result<(), PipeFault> {
    use rustix::event::{poll, PollFd, PollFlags, Timespec};
    let mut progress = Instant::now();
    while !bytes.is_empty() {
        match pipe.write(bytes) {
            Ok(0) => return Err(PipeFault::Io(io::ErrorKind::WriteZero.into())),
            Ok(k) => {
                bytes = &bytes[k..];
                progress = Instant::now();
            }
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) if e.kind() == io::ErrorKind::WouldBlock => {
                let left = stall.saturating_sub(progress.elapsed());
                if left.is_zero() {
                    return Err(PipeFault::Stalled);
                }
                let timeout = Timespec::try_from(left).unwrap_or(Timespec {
                    tv_sec: 1,
                    tv_nsec: 0,
                });
                let mut fds = [PollFd::new(&*pipe, PollFlags::OUT)];
                match poll(&mut fds, Some(&timeout)) {
                    Ok(_) | Err(rustix::io::Errno::INTR) => {}
                    Err(e) => return Err(PipeFault::Io(e.into())),
                }
            }
            Err(e) => return Err(PipeFault::Io(e)),
        }
    }
    Ok(())
}

/// Most bytes of the encoder's error output kept: its end is what explains a failure, and an
/// encoder that prints without end must not fill memory.
const KEEP_BYTES: usize = 16 << 10;

/// Most characters of the encoder's output a message quotes.
const TAIL_CHARS: usize = 600;

/// The end of what the encoder writes to its error output, read on a thread of its own so that
/// the encoder never blocks on a full pipe.
#[derive(Debug)]
pub(super) struct StderrTail {
    kept: Arc<Mutex<Vec<u8>>>,
    /// Told when the output has ended (all the encoder's processes have closed it).
    ended: Option<mpsc::Receiver<()>>,
}

impl StderrTail {
    /// Starts reading `stderr` (nothing is kept if no thread can be started).
    pub(super) fn read(stderr: Option<ChildStderr>) -> StderrTail {
        let kept = Arc::new(Mutex::new(Vec::new()));
        let (tell, ended) = mpsc::channel();
        let into = Arc::clone(&kept);
        let started = stderr.map(|mut e| {
            std::thread::Builder::new()
                .name("ffmpeg stderr".into())
                .spawn(move || {
                    let mut chunk = [0u8; 4096];
                    while let Ok(k @ 1..) = e.read(&mut chunk) {
                        let mut kept = into.lock().unwrap_or_else(|p| p.into_inner());
                        kept.extend_from_slice(&chunk[..k]);
                        if kept.len() > KEEP_BYTES {
                            let extra = kept.len() - KEEP_BYTES;
                            kept.drain(..extra);
                        }
                    }
                    let _ = tell.send(());
                })
        });
        StderrTail {
            kept,
            ended: matches!(started, Some(Ok(_))).then_some(ended),
        }
    }

    /// What the encoder said, on one line, its last characters; waits up to a second for its
    /// output to end (a process it left behind may hold it open).
    pub(super) fn text(&mut self) -> String {
        if let Some(ended) = self.ended.take() {
            let _ = ended.recv_timeout(Duration::from_secs(1));
        }
        let kept = self.kept.lock().unwrap_or_else(|p| p.into_inner());
        let text = String::from_utf8_lossy(&kept);
        let text = text.trim().replace('\n', "; ");
        match text.char_indices().rev().nth(TAIL_CHARS) {
            Some((at, _)) => format!("…{}", &text[at..]),
            None => text,
        }
    }
}
