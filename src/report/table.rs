//! The per-iteration table the main job prints.

use std::fmt::Write as _;

use crate::experiment::IterationStats;

/// The header of the per-iteration table for `n` joints: k, max|e_j| per joint, the RMS error,
/// max|τ_j| per joint, and for a `limited` controller the samples at which it saturated (summed
/// over the joints; `summary.json` has them per joint). Without `torques` (a controller whose
/// output is a position reference, which applies no torque of its own) the τ columns are left
/// out.
pub fn table_header(n: usize, limited: bool, torques: bool) -> String {
    let mut h = format!("{:>5}", "k");
    for j in 1..=n {
        let _ = write!(h, "  {:>12}", format!("max|e{j}| rad"));
    }
    let _ = write!(h, "  {:>12}", "RMS e rad");
    for j in (1..=n).filter(|_| torques) {
        let _ = write!(h, "  {:>11}", format!("max|τ{j}| N·m"));
    }
    if limited {
        let _ = write!(h, "  {:>9}", "saturated");
    }
    h
}

/// One row of the per-iteration table (columns of [`table_header`]).
pub fn table_row(s: &IterationStats, limited: bool, torques: bool) -> String {
    let mut row = format!("{:>5}", s.k);
    for e in &s.max_abs_error {
        let _ = write!(row, "  {e:>12.5e}");
    }
    let _ = write!(row, "  {:>12.5e}", s.rms_error);
    for t in s.max_abs_torque.iter().filter(|_| torques) {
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

/// The driven joints, how the torque reaches each and their limits, with where each limit comes
/// from; `None` for an arm of plain unlimited torque motors (the paper's), which needs no word.
/// With `servos`, the plant tracks references with its own position servos, left as published.
pub fn joints_table(arm: &crate::plant::ArmInfo, servos: bool) -> Option<String> {
    use crate::plant::{DriveKind, LimitSource};
    let plain = arm.joints.iter().all(|j| {
        matches!(j.drive, DriveKind::Motor | DriveKind::Direct)
            && j.torque_limit.source == LimitSource::None
    });
    if plain {
        return None;
    }
    let mut t = format!(
        "{:>5}  {:<16}  {:<28}  {:>22}  from",
        "joint", "name", "drive", "torque limit"
    );
    for (i, j) in arm.joints.iter().enumerate() {
        let drive = match (j.drive, j.actuators.as_slice()) {
            (DriveKind::Direct, _) if servos => "the plant's own servo".into(),
            (_, [a]) if servos => format!("'{a}' servo, as published"),
            (DriveKind::Motor, [a]) => format!("motor '{a}'"),
            (DriveKind::ActuatorMadeMotor, [a]) => format!("'{a}' made a torque motor"),
            (DriveKind::Applied, []) => "applied (no actuator)".into(),
            (DriveKind::Applied, acts) => format!("applied ({} switched off)", acts.len()),
            _ => "direct".into(),
        };
        let range = j.torque_limit.range_text();
        let _ = write!(
            t,
            "\n{:>5}  {:<16}  {:<28}  {:>22}  {}",
            i + 1,
            j.name,
            drive,
            range,
            j.torque_limit.source.describe()
        );
    }
    Some(t)
}
