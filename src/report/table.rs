//! The per-iteration table the main job prints.

use std::fmt::Write as _;

use crate::experiment::IterationStats;

/// The header of the per-iteration table for `n` joints: k, max|e_j| per joint, the RMS error,
/// max|τ_j| per joint, and for a `limited` controller the samples at which it saturated (summed
/// over the joints; `summary.json` has them per joint).
pub fn table_header(n: usize, limited: bool) -> String {
    let mut h = format!("{:>5}", "k");
    for j in 1..=n {
        let _ = write!(h, "  {:>12}", format!("max|e{j}| rad"));
    }
    let _ = write!(h, "  {:>12}", "RMS e rad");
    for j in 1..=n {
        let _ = write!(h, "  {:>11}", format!("max|τ{j}| N·m"));
    }
    if limited {
        let _ = write!(h, "  {:>9}", "saturated");
    }
    h
}

/// One row of the per-iteration table (columns of [`table_header`]).
pub fn table_row(s: &IterationStats, limited: bool) -> String {
    let mut row = format!("{:>5}", s.k);
    for e in &s.max_abs_error {
        let _ = write!(row, "  {e:>12.5e}");
    }
    let _ = write!(row, "  {:>12.5e}", s.rms_error);
    for t in &s.max_abs_torque {
        let _ = write!(row, "  {:>11}", torque(*t));
    }
    if limited {
        let _ = write!(row, "  {:>9}", s.saturated_samples.iter().sum::<u32>());
    }
    if s.diverged {
        let _ = write!(row, "  diverged");
    }
    row
}

/// A torque for the table: fixed point while it fits, scientific beyond (a diverging run).
fn torque(v: f64) -> String {
    crate::format::fixed(v, 4)
}
