//! One iteration's trace as CSV: a header naming each column and its unit, then one row per
//! sample t_i, i = 0..=N. Numbers are written in the shortest form that reads back to the same
//! `f64`, so figures recomputed from the file equal those of `summary.json` exactly.

use std::path::Path;

use super::OutputError;
use crate::experiment::Trace;

/// The header line, in column order.
pub const COLUMNS: [&str; 15] = [
    "t [s]",
    "q_d1 [rad]",
    "q_d2 [rad]",
    "q1 [rad]",
    "q2 [rad]",
    "e1 [rad]",
    "e2 [rad]",
    "de1/dt [rad/s]",
    "de2/dt [rad/s]",
    "tau1 [N*m]",
    "tau2 [N*m]",
    "d_hat1 [N*m]",
    "d_hat2 [N*m]",
    "d1 [N*m]",
    "d2 [N*m]",
];

/// Writes `trace` to `path` (through a temporary file renamed into place, so a failed write
/// leaves no partial file).
pub fn write_trace_csv(path: &Path, trace: &Trace) -> Result<(), OutputError> {
    super::write_via_temp(path, |tmp| write_rows(tmp, trace))
}

fn write_rows(path: &Path, tr: &Trace) -> std::io::Result<()> {
    let mut w = csv::Writer::from_path(path)?;
    w.write_record(COLUMNS)?;
    let mut row = [0.0f64; 15];
    for i in 0..tr.len() {
        row[0] = tr.t[i];
        for j in 0..2 {
            row[1 + j] = tr.q_desired[i][j];
            row[3 + j] = tr.q[i][j];
            row[5 + j] = tr.e[i][j];
            row[7 + j] = tr.ed[i][j];
            row[9 + j] = tr.tau[i][j];
            row[11 + j] = tr.dhat[i][j];
            row[13 + j] = tr.d[i][j];
        }
        w.serialize(row)?;
    }
    w.flush()
}
