//! One iteration's trace as CSV: a header naming each column and its unit, then one row per
//! sample t_i, i = 0..=N. Numbers are written in the shortest form that reads back to the same
//! `f64`, so figures recomputed from the file equal those of `summary.json` exactly.

use std::path::Path;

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

mod read;

pub use read::{
    max_trace_bytes, open_trace_csv, read_trace_csv, TraceReadError, TraceReader, MAX_LINE_BYTES,
    MAX_ROWS,
};

/// What a trace file holds that replaying it needs: its times and joint angles.
#[derive(Debug, Clone, PartialEq)]
pub struct TraceFile {
    /// t_i, s, strictly increasing.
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
