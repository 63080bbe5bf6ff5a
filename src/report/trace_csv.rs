//! One iteration's trace as CSV: a header naming each column and its unit, then one row per
//! sample t_i, i = 0..=N. Numbers are written in the shortest form that reads back to the same
//! `f64`, so figures recomputed from the file equal those of `summary.json` exactly.

use std::path::{Path, PathBuf};

use super::OutputError;
use crate::experiment::{JointSeries, Trace};

/// The quantities of a trace, in column order: (name, unit); each has one column per joint,
/// named with the joint's number from 1 (`q_d3 [rad]`), after the leading `t [s]`.
pub const QUANTITIES: [(&str, &str); 7] = [
    ("q_d", "rad"),
    ("q", "rad"),
    ("e", "rad"),
    ("de/dt", "rad/s"),
    ("tau", "N*m"),
    ("d_hat", "N*m"),
    ("d", "N*m"),
];

/// The header line for `n` joints, in column order: `t [s]`, then each quantity of
/// [`QUANTITIES`] for joints 1..=n (`de3/dt` puts the joint number before `/dt`).
pub fn columns(n: usize) -> Vec<String> {
    let mut out = vec!["t [s]".to_string()];
    for (name, unit) in QUANTITIES {
        for j in 1..=n {
            out.push(match name.split_once('/') {
                Some((head, tail)) => format!("{head}{j}/{tail} [{unit}]"),
                None => format!("{name}{j} [{unit}]"),
            });
        }
    }
    out
}

/// Writes `trace` to `path` (through a temporary file renamed into place, so a failed write
/// leaves no partial file).
///
/// # Errors
/// The file cannot be written or renamed into place.
pub fn write_trace_csv(path: &Path, trace: &Trace) -> Result<(), OutputError> {
    super::write_via_temp(path, |tmp| write_rows(tmp, trace))
}

/// The rows as the `csv` crate writes them (comma-separated, `\n`-terminated, no field needing
/// quotes: the header's names hold no comma or quote, and numbers none), each number in `ryu`'s
/// shortest round-trip form (`NaN`, `inf` and `-inf` for the non-finite), written straight
/// into one buffer: the traces are most of what a run writes.
fn write_rows(path: &Path, tr: &Trace) -> std::io::Result<()> {
    use std::io::Write as _;
    let n = tr.joints();
    let series = [
        &tr.q_desired,
        &tr.q,
        &tr.e,
        &tr.ed,
        &tr.tau,
        &tr.dhat,
        &tr.d,
    ];
    // About 20 bytes a number.
    let mut text = Vec::with_capacity((tr.len() + 1) * (1 + QUANTITIES.len() * n) * 20);
    text.extend_from_slice(columns(n).join(",").as_bytes());
    text.push(b'\n');
    let mut number = ryu::Buffer::new();
    for i in 0..tr.len() {
        text.extend_from_slice(number.format(tr.t[i]).as_bytes());
        for s in series {
            for v in s.get(i) {
                text.push(b',');
                text.extend_from_slice(number.format(*v).as_bytes());
            }
        }
        text.push(b'\n');
    }
    let mut file = std::fs::File::create(path)?;
    file.write_all(&text)?;
    file.flush()
}

/// Why a file cannot be read as a trace. Every variant names the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TraceReadError {
    /// The file cannot be opened or read.
    #[error("{path}: cannot read the trace: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's or the CSV reader's error.
        #[source]
        source: csv::Error,
    },
    /// The header is not that of a trace this tool writes.
    #[error("{path}: not a trace of mj_ilc: {reason}")]
    NotATrace {
        /// The file.
        path: PathBuf,
        /// What is wrong with its header.
        reason: String,
    },
    /// A row does not hold one number per column.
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
}

/// What a trace file holds that replaying it needs: its times and joint angles.
#[derive(Debug, Clone, PartialEq)]
pub struct TraceFile {
    /// t_i, s.
    pub t: Vec<f64>,
    /// q_d(t_i), rad.
    pub q_desired: JointSeries,
    /// q(t_i), rad.
    pub q: JointSeries,
}

impl TraceFile {
    /// The number of joints.
    pub fn joints(&self) -> usize {
        self.q.joints()
    }
}

/// Reads a trace written by [`write_trace_csv`]: its header must be exactly [`columns`] for
/// some number of joints, and every row a number per column (`NaN` and `inf` are read, as a
/// diverged iteration writes them).
///
/// # Errors
/// The file cannot be read, its header is not a trace's, a row is short, long or not numeric,
/// or there is no row.
pub fn read_trace_csv(path: &Path) -> Result<TraceFile, TraceReadError> {
    let read_error = |source| TraceReadError::Read {
        path: path.to_path_buf(),
        source,
    };
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .from_path(path)
        .map_err(read_error)?;
    let header: Vec<String> = reader
        .headers()
        .map_err(read_error)?
        .iter()
        .map(str::to_string)
        .collect();
    let not_a_trace = |reason: String| TraceReadError::NotATrace {
        path: path.to_path_buf(),
        reason,
    };
    let width = header.len();
    if header.first().map(String::as_str) != Some("t [s]") {
        return Err(not_a_trace(format!(
            "its first column is {:?}, expected \"t [s]\"",
            header.first().map_or("", String::as_str)
        )));
    }
    let n = (width - 1) / QUANTITIES.len();
    if n == 0 || width != 1 + QUANTITIES.len() * n {
        return Err(not_a_trace(format!(
            "{width} columns; a trace of n joints has 1 + {} n",
            QUANTITIES.len()
        )));
    }
    if let Some((got, want)) = header.iter().zip(columns(n)).find(|(g, w)| *g != w) {
        return Err(not_a_trace(format!(
            "column {got:?} where a trace of {n} joints has {want:?}"
        )));
    }
    let (q_d_at, q_at) = (1, 1 + n);
    let mut out = TraceFile {
        t: Vec::new(),
        q_desired: JointSeries::with_capacity(n, 0),
        q: JointSeries::with_capacity(n, 0),
    };
    let mut values = vec![0.0f64; width];
    for record in reader.records() {
        let record = record.map_err(read_error)?;
        let line = record.position().map_or(0, |p| p.line());
        let row_error = |reason: String| TraceReadError::Row {
            path: path.to_path_buf(),
            line,
            reason,
        };
        if record.len() != width {
            return Err(row_error(format!(
                "{} fields, expected {width}",
                record.len()
            )));
        }
        for (c, (field, v)) in record.iter().zip(values.iter_mut()).enumerate() {
            *v = field
                .trim()
                .parse()
                .map_err(|_| row_error(format!("{}: {field:?} is not a number", header[c])))?;
        }
        out.t.push(values[0]);
        out.q_desired.push(&values[q_d_at..q_d_at + n]);
        out.q.push(&values[q_at..q_at + n]);
    }
    if out.t.is_empty() {
        return Err(TraceReadError::Empty {
            path: path.to_path_buf(),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    /// For two joints the header is the one the two-link tool always wrote.
    #[test]
    fn two_joint_header_is_unchanged() {
        let want = "t [s],q_d1 [rad],q_d2 [rad],q1 [rad],q2 [rad],e1 [rad],e2 [rad],\
                    de1/dt [rad/s],de2/dt [rad/s],tau1 [N*m],tau2 [N*m],d_hat1 [N*m],\
                    d_hat2 [N*m],d1 [N*m],d2 [N*m]";
        assert_eq!(super::columns(2).join(","), want);
        assert_eq!(super::columns(6).len(), 1 + 7 * 6);
        assert_eq!(super::columns(3)[10], "de1/dt [rad/s]");
    }
}
