//! Reading a trace back, bounded: only a regular file ([`crate::files::open_regular`]: a FIFO
//! or a device is refused without blocking), no line longer than [`MAX_LINE_BYTES`], no more rows
//! than the longest run writes ([`MAX_ROWS`]) and no more bytes than such a trace takes
//! ([`max_trace_bytes`]); the times strictly increasing, at least two samples. Errors name the
//! file, the line and what was expected, never the file's contents (a file that is not a trace,
//! `/etc/shadow` say, must not be quoted back).

use std::fs::File;
use std::io::{BufRead as _, BufReader, Read as _};
use std::path::{Path, PathBuf};

use super::{columns, TraceFile, QUANTITIES};
use crate::experiment::JointSeries;
use crate::scenario::MAX_SAMPLES;

/// The longest line of a trace, header or row, bytes (its end, `\n` or `\r\n`, not counted).
/// A header of n joints takes about 100 n bytes (7 n names of at most 15 characters), a row as
/// this tool writes it at most 25 n bytes per quantity (ryu's shortest form of an `f64` is at
/// most 24 characters): 64 KiB is a header of 600 joints and a row of 370, and is all a line
/// costs in memory while it is read.
pub const MAX_LINE_BYTES: usize = 64 << 10;

/// The most samples a trace holds: a run's N + 1, i = 0..=N, with N at most
/// [`MAX_SAMPLES`] steps (the longest allowed run).
pub const MAX_ROWS: usize = MAX_SAMPLES + 1;

/// Bytes one number of a row may take with its separator, for [`max_trace_bytes`]: ryu writes at
/// most 24 characters and the comma; 32 leaves room for a writer that pads or keeps more digits.
const NUMBER_BYTES: u64 = 32;

/// The largest trace file of `joints` joints that is read: a header line and [`MAX_ROWS`] rows of
/// 1 + 7 n numbers of at most 32 bytes each. For the paper's two-link arm that is 1.7 GB, where
/// the longest run (3 600 001 samples) writes about 0.93 GB (measured: 258 bytes a row); a
/// larger file is not a run's trace, and is refused before its rows are read.
pub fn max_trace_bytes(joints: usize) -> u64 {
    let numbers = 1 + QUANTITIES.len() as u64 * joints as u64;
    MAX_LINE_BYTES as u64 + MAX_ROWS as u64 * numbers * NUMBER_BYTES
}

/// Why a file cannot be read as a trace. Every variant names the file, and none quotes it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TraceReadError {
    /// The file cannot be opened or read, or is not a regular file.
    #[error("{path}: cannot read the trace: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's error, or what the path is instead of a regular file.
        #[source]
        source: std::io::Error,
    },
    /// The header is not that of a trace this tool writes.
    #[error("{path}: not a trace of mj_ilc: {reason}")]
    NotATrace {
        /// The file.
        path: PathBuf,
        /// What is wrong with its header.
        reason: String,
    },
    /// A line is longer than any line of a trace.
    #[error("{path}, line {line}: longer than {max} bytes, the longest line a trace may have")]
    LineTooLong {
        /// The file.
        path: PathBuf,
        /// Line number, from 1.
        line: u64,
        /// [`MAX_LINE_BYTES`].
        max: usize,
    },
    /// The file is larger than a trace of its joints can be.
    #[error(
        "{path}: larger than {max_bytes} bytes, the most a trace of {joints} joints takes \
         ({MAX_ROWS} samples, the longest run)"
    )]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The joints its header names.
        joints: usize,
        /// [`max_trace_bytes`] of them.
        max_bytes: u64,
    },
    /// More rows than the longest run writes.
    #[error("{path}, line {line}: more than {max} samples, the most a run writes")]
    TooManyRows {
        /// The file.
        path: PathBuf,
        /// The first row too many.
        line: u64,
        /// [`MAX_ROWS`].
        max: usize,
    },
    /// A row does not hold one number per column, or its time does not follow the row before.
    #[error("{path}, line {line}: {reason}")]
    Row {
        /// The file.
        path: PathBuf,
        /// Line number, from 1 (the header is line 1).
        line: u64,
        /// What is wrong.
        reason: String,
    },
    /// The trace has a header and no sample.
    #[error("{path}: the trace has no sample")]
    Empty {
        /// The file.
        path: PathBuf,
    },
    /// The trace has one sample: no motion.
    #[error("{path}, line {line}: the only sample; a trace has at least two, at increasing times")]
    OneSample {
        /// The file.
        path: PathBuf,
        /// The sample's line.
        line: u64,
    },
}

/// A trace file whose header has been read: [`TraceReader::joints`] is known before a row is
/// read (and memory spent on them), so a caller can refuse a trace of another arm at once.
#[derive(Debug)]
pub struct TraceReader {
    path: PathBuf,
    input: BufReader<File>,
    joints: usize,
    /// Lines read so far.
    line: u64,
    /// Bytes read so far.
    consumed: u64,
    /// The most bytes read before the file is refused as too large.
    max_bytes: u64,
    /// The current line, without its end.
    buf: Vec<u8>,
}

/// Opens a trace written by [`super::write_trace_csv`] and reads its header, which must be exactly
/// [`columns`] for some number of joints.
///
/// # Errors
/// The file cannot be read or is not a regular file; its header is too long or not a trace's;
/// the file is larger than [`max_trace_bytes`] of its joints.
pub fn open_trace_csv(path: &Path) -> Result<TraceReader, TraceReadError> {
    let read_error = |source| TraceReadError::Read {
        path: path.to_path_buf(),
        source,
    };
    let file = crate::files::open_regular(path).map_err(read_error)?;
    let size = file.metadata().map_err(read_error)?.len();
    let mut reader = TraceReader {
        path: path.to_path_buf(),
        input: BufReader::with_capacity(MAX_LINE_BYTES, file),
        joints: 0,
        line: 0,
        consumed: 0,
        // The header's own bound is the line's.
        max_bytes: u64::MAX,
        buf: Vec::new(),
    };
    reader.joints = reader.header()?;
    reader.max_bytes = max_trace_bytes(reader.joints);
    if size > reader.max_bytes {
        return Err(reader.too_large());
    }
    Ok(reader)
}

/// Reads a trace written by [`super::write_trace_csv`] ([`open_trace_csv`], then
/// [`TraceReader::read`]). `NaN` and `inf` are read in q and q_d, as a diverged iteration
/// writes them; the times must be finite and strictly increasing.
///
/// # Errors
/// As [`open_trace_csv`] and [`TraceReader::read`].
pub fn read_trace_csv(path: &Path) -> Result<TraceFile, TraceReadError> {
    open_trace_csv(path)?.read()
}

/// A field without the spaces around it and the quotes a spreadsheet may put around it.
fn field(raw: &[u8]) -> &[u8] {
    let f = raw.trim_ascii();
    match f {
        [b'"', inner @ .., b'"'] => inner,
        f => f,
    }
}

impl TraceReader {
    /// The number of joints the header names.
    pub fn joints(&self) -> usize {
        self.joints
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn too_large(&self) -> TraceReadError {
        TraceReadError::TooLarge {
            path: self.path.clone(),
            joints: self.joints,
            max_bytes: self.max_bytes,
        }
    }

    fn row_error(&self, reason: String) -> TraceReadError {
        TraceReadError::Row {
            path: self.path.clone(),
            line: self.line,
            reason,
        }
    }

    /// Reads the next line into `buf`, without its end; `false` at the end of the file.
    fn next_line(&mut self) -> Result<bool, TraceReadError> {
        self.buf.clear();
        // The longest line and its end, "\r\n": a line that has not ended by then is too long.
        let limit = MAX_LINE_BYTES as u64 + 2;
        let got = (&mut self.input)
            .take(limit)
            .read_until(b'\n', &mut self.buf)
            .map_err(|source| TraceReadError::Read {
                path: self.path.clone(),
                source,
            })?;
        if got == 0 {
            return Ok(false);
        }
        self.line += 1;
        self.consumed += got as u64;
        let ended = self.buf.last() == Some(&b'\n');
        if ended {
            self.buf.pop();
            if self.buf.last() == Some(&b'\r') {
                self.buf.pop();
            }
        }
        if self.buf.len() > MAX_LINE_BYTES || (!ended && got as u64 == limit) {
            return Err(TraceReadError::LineTooLong {
                path: self.path.clone(),
                line: self.line,
                max: MAX_LINE_BYTES,
            });
        }
        if self.consumed > self.max_bytes {
            // The file grew after its size was taken.
            return Err(self.too_large());
        }
        Ok(true)
    }

    /// Reads the header (the first line that is not empty) and returns the joints it names.
    fn header(&mut self) -> Result<usize, TraceReadError> {
        let not_a_trace = |path: &Path, reason: String| TraceReadError::NotATrace {
            path: path.to_path_buf(),
            reason,
        };
        loop {
            if !self.next_line()? {
                return Err(not_a_trace(&self.path, "the file is empty".into()));
            }
            if !self.buf.is_empty() {
                break;
            }
        }
        let line = self.line;
        let names: Vec<&[u8]> = self.buf.split(|&b| b == b',').map(field).collect();
        if names[0] != b"t [s]" {
            return Err(not_a_trace(
                &self.path,
                format!("line {line} does not begin with the column \"t [s]\""),
            ));
        }
        let width = names.len();
        let n = (width - 1) / QUANTITIES.len();
        if n == 0 || width != 1 + QUANTITIES.len() * n {
            return Err(not_a_trace(
                &self.path,
                format!(
                    "line {line} has {width} columns; a trace of n joints has 1 + {} n",
                    QUANTITIES.len()
                ),
            ));
        }
        let want = columns(n);
        if let Some(c) = (0..width).find(|&c| names[c] != want[c].as_bytes()) {
            return Err(not_a_trace(
                &self.path,
                format!(
                    "line {line}: column {} is not {:?}, as in a trace of {n} joints",
                    c + 1,
                    want[c]
                ),
            ));
        }
        Ok(n)
    }

    /// Reads every row: one number per column, at times that are finite and strictly
    /// increasing, at least two and at most [`MAX_ROWS`]. Empty lines are skipped.
    ///
    /// # Errors
    /// A line is too long or a row not numbers; the times do not increase; there are fewer than
    /// two rows or more than [`MAX_ROWS`]; the file grew beyond [`max_trace_bytes`].
    pub fn read(mut self) -> Result<TraceFile, TraceReadError> {
        let n = self.joints;
        let names = columns(n);
        let (q_d_at, q_at) = (1, 1 + n);
        let mut out = TraceFile {
            t: Vec::new(),
            q_desired: JointSeries::with_capacity(n, 0),
            q: JointSeries::with_capacity(n, 0),
        };
        let mut values = vec![0.0f64; names.len()];
        // The time and line of the row before.
        let mut before: Option<(f64, u64)> = None;
        while self.next_line()? {
            if self.buf.is_empty() {
                continue;
            }
            if out.t.len() == MAX_ROWS {
                return Err(TraceReadError::TooManyRows {
                    path: self.path.clone(),
                    line: self.line,
                    max: MAX_ROWS,
                });
            }
            self.parse_row(&names, &mut values)?;
            let t = values[0];
            if !t.is_finite() {
                return Err(self.row_error("its time (column 1, t [s]) is not finite".into()));
            }
            if let Some((_, at)) = before.filter(|&(previous, _)| t <= previous) {
                return Err(self.row_error(format!(
                    "its time is not later than line {at}'s; expected strictly increasing times"
                )));
            }
            before = Some((t, self.line));
            out.t.push(t);
            out.q_desired.push(&values[q_d_at..q_d_at + n]);
            out.q.push(&values[q_at..q_at + n]);
        }
        match (out.t.len(), before) {
            (2.., _) => Ok(out),
            (1, Some((_, line))) => Err(TraceReadError::OneSample {
                path: self.path,
                line,
            }),
            _ => Err(TraceReadError::Empty { path: self.path }),
        }
    }

    /// Parses the current line into `values`, one number per column of `names`.
    fn parse_row(&self, names: &[String], values: &mut [f64]) -> Result<(), TraceReadError> {
        let fields = self.buf.split(|&b| b == b',').count();
        if fields != names.len() {
            return Err(self.row_error(format!("{fields} fields, expected {}", names.len())));
        }
        for (c, (raw, v)) in self
            .buf
            .split(|&b| b == b',')
            .zip(values.iter_mut())
            .enumerate()
        {
            *v = std::str::from_utf8(field(raw))
                .ok()
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| {
                    self.row_error(format!("column {} ({}) is not a number", c + 1, names[c]))
                })?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = "t [s],q_d1 [rad],q1 [rad],e1 [rad],de1/dt [rad/s],tau1 [N*m],\
                          d_hat1 [N*m],d1 [N*m]";

    fn read(text: &[u8]) -> Result<TraceFile, TraceReadError> {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.csv");
        std::fs::write(&p, text).unwrap();
        read_trace_csv(&p)
    }

    /// CRLF line ends, quoted names, spaces and empty lines read as the tool's own form.
    #[test]
    fn other_writers_forms_read_the_same() {
        let quoted = HEADER
            .split(',')
            .map(|c| format!("\"{c}\""))
            .collect::<Vec<_>>()
            .join(",");
        let text = format!("{quoted}\r\n0, 1,2,0,0,0,0,0\r\n\r\n0.5,NaN,inf,0,0,0,0,0\r\n");
        let t = read(text.as_bytes()).unwrap();
        assert_eq!(t.t, [0.0, 0.5]);
        assert_eq!(t.q_desired.get(0), [1.0]);
        assert!(t.q_desired.get(1)[0].is_nan() && t.q.get(1)[0].is_infinite());
    }

    /// A line of exactly the bound is read; one byte more is refused by its number.
    #[test]
    fn the_line_bound_is_exact() {
        let pad = |len: usize| format!("0{}", " ".repeat(len - 1));
        let row = |first: &str| format!("{first},0,0,0,0,0,0,0");
        let at_bound = row(&pad(MAX_LINE_BYTES - row("").len()));
        assert_eq!(at_bound.len(), MAX_LINE_BYTES);
        let text = format!("{HEADER}\n{at_bound}\n1,0,0,0,0,0,0,0\n");
        assert_eq!(read(text.as_bytes()).unwrap().t.len(), 2);
        let over = format!("{HEADER}\n1,0,0,0,0,0,0,0\n {at_bound}\n");
        let e = read(over.as_bytes()).unwrap_err();
        assert!(
            matches!(e, TraceReadError::LineTooLong { line: 3, .. }),
            "{e}"
        );
    }

    /// Times that stay, go back or are not finite are refused by line.
    #[test]
    fn times_must_increase() {
        for (rows, line) in [
            ("0,0,0,0,0,0,0,0\n0,0,0,0,0,0,0,0\n", 3),
            ("1,0,0,0,0,0,0,0\n0.5,0,0,0,0,0,0,0\n", 3),
            ("NaN,0,0,0,0,0,0,0\n", 2),
            ("0,0,0,0,0,0,0,0\ninf,0,0,0,0,0,0,0\n", 3),
        ] {
            let e = read(format!("{HEADER}\n{rows}").as_bytes()).unwrap_err();
            assert!(
                matches!(e, TraceReadError::Row { line: l, .. } if l == line),
                "{rows:?}: {e}"
            );
        }
        let e = read(format!("{HEADER}\n0,0,0,0,0,0,0,0\n").as_bytes()).unwrap_err();
        assert!(
            matches!(e, TraceReadError::OneSample { line: 2, .. }),
            "{e}"
        );
    }

    /// The size bound is the longest run's rows of 32-byte numbers, and a header of n joints
    /// bounds what the reader will take.
    #[test]
    fn the_size_bound_follows_the_joints() {
        assert_eq!(
            max_trace_bytes(2),
            (64 << 10) + 3_600_001 * 15 * 32,
            "two joints: 15 numbers a row"
        );
        // What this tool writes for the longest run (258 bytes a row measured for two
        // joints, at most 25 a number) is within it.
        assert!(3_600_001 * 15 * 25 < max_trace_bytes(2));
    }
}
