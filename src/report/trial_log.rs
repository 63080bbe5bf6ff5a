//! The files of a trial-by-trial loop (`docs/guide/on-the-robot.md`): a trial's log
//! (`t,q1..qn,dq1..dqn,tau1..taun`, format 1) and a learned feed-forward (`t,dhat1..dhatn`), CSV
//! with every number in the shortest digits that read back to the same f64. Both are read
//! strictly: a header that is not the format, a row of another length, a time off the
//! scenario's grid or a number that is not finite is refused, naming the file and the line.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use nalgebra::DMatrix;

use super::write::write_via_temp;
use super::OutputError;
use crate::experiment::Trace;
use crate::scenario::LearningOutput;

/// The first line of a trial log this tool writes (optional when read; if present, its format
/// must be 1).
pub const LOG_FORMAT_LINE: &str = "# mj_ilc trial log, format 1";

/// A time may be off its sample's i·dt by this fraction of dt.
pub const TIME_TOLERANCE: f64 = 1e-2;

/// Why a log or a feed-forward file cannot be read.
#[derive(Debug, thiserror::Error)]
#[error("{}{}: {what}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct LogError {
    /// The file.
    pub path: PathBuf,
    /// The line (from 1), if one is at fault.
    pub line: Option<usize>,
    /// What is wrong, and what was expected.
    pub what: String,
}

/// A trial's log as read: q and q̇ (n rows, one column per sample) and τ.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialLog {
    /// Joint positions, rad (m).
    pub q: DMatrix<f64>,
    /// Joint velocities, rad/s (m/s): the log's, or derived from q if it has none.
    pub qd: DMatrix<f64>,
    /// The torque the controller applied, N·m (N); for a reference output, the reference it
    /// sent, rad (m).
    pub tau: DMatrix<f64>,
    /// Whether q̇ was derived from q (the log had no `dq` columns).
    pub qd_derived: bool,
}

fn push_row(out: &mut String, t: f64, values: impl Iterator<Item = f64>) {
    out.push_str(ryu::Buffer::new().format(t));
    for v in values {
        out.push(',');
        out.push_str(ryu::Buffer::new().format(v));
    }
    out.push('\n');
}

/// The name of the columns of what the controller sent: `tau`, or `qref` for a reference.
fn sent(output: LearningOutput) -> &'static str {
    match output {
        LearningOutput::Torque => "tau",
        LearningOutput::Reference => "qref",
    }
}

/// The name of the columns of a learned signal: `dhat`, or `delta_q` for a reference's
/// correction.
fn learned(output: LearningOutput) -> &'static str {
    match output {
        LearningOutput::Torque => "dhat",
        LearningOutput::Reference => "delta_q",
    }
}

/// The columns of a log of `n` joints, with or without `dq`.
fn log_columns(n: usize, with_dq: bool, output: LearningOutput) -> Vec<String> {
    let mut c = vec!["t".to_string()];
    let prefixes: &[&str] = if with_dq {
        &["q", "dq", sent(output)]
    } else {
        &["q", sent(output)]
    };
    for p in prefixes {
        c.extend((1..=n).map(|j| format!("{p}{j}")));
    }
    c
}

/// Writes `trace` as a trial log at `path` (through a temporary file): with the torque the
/// controller applied, or for a reference `output` the reference it sent (q_d + Δq).
///
/// # Errors
/// The file cannot be written.
pub fn write_trial_log(
    path: &Path,
    trace: &Trace,
    output: LearningOutput,
) -> Result<(), OutputError> {
    let n = trace.joints();
    let mut out = format!(
        "{LOG_FORMAT_LINE}\n{}\n",
        log_columns(n, true, output).join(",")
    );
    let mut q_ref = vec![0.0; n];
    for i in 0..trace.len() {
        let sent = match output {
            LearningOutput::Torque => trace.tau.get(i),
            LearningOutput::Reference => {
                let (q_d, dq) = (trace.q_desired.get(i), trace.dhat.get(i));
                for j in 0..n {
                    q_ref[j] = q_d[j] + dq[j];
                }
                &q_ref
            }
        };
        let row = trace.q.get(i).iter().chain(trace.qd.get(i)).chain(sent);
        push_row(&mut out, trace.t[i], row.copied());
    }
    write_via_temp(path, |tmp| std::fs::write(tmp, out.as_bytes()))
}

/// Writes the feed-forward `dhat` (n rows, one column per sample at `dt`) at `path`: d̂, or
/// for a reference `output` the correction Δq (`t,delta_q1..delta_qn`).
///
/// # Errors
/// The file cannot be written.
pub fn write_feedforward(
    path: &Path,
    dt: f64,
    dhat: &DMatrix<f64>,
    output: LearningOutput,
) -> Result<(), OutputError> {
    let mut out = String::from("t");
    for j in 1..=dhat.nrows() {
        let _ = write!(out, ",{}{j}", learned(output));
    }
    out.push('\n');
    for (i, col) in dhat.column_iter().enumerate() {
        push_row(&mut out, i as f64 * dt, col.iter().copied());
    }
    write_via_temp(path, |tmp| std::fs::write(tmp, out.as_bytes()))
}

/// The rows of a CSV file at `path` after its header, each with its line number, checked to be
/// `columns` wide, finite, at t = i·dt, `samples` of them.
fn rows(
    path: &Path,
    text: &str,
    columns: usize,
    dt: f64,
    samples: usize,
    first_line: usize,
) -> Result<Vec<Vec<f64>>, LogError> {
    let bad = |line: Option<usize>, what: String| LogError {
        path: path.to_path_buf(),
        line,
        what,
    };
    let mut out = Vec::with_capacity(samples);
    let mut last = first_line;
    for (k, line) in text.lines().enumerate().skip(first_line) {
        let at = k + 1;
        last = at;
        if line.trim().is_empty() {
            continue;
        }
        let i = out.len();
        if i == samples {
            return Err(bad(
                Some(at),
                format!("more than the scenario's {samples} samples"),
            ));
        }
        let row = parse_row(path, at, line, columns)?;
        let t = i as f64 * dt;
        if (row[0] - t).abs() > TIME_TOLERANCE * dt {
            return Err(bad(
                Some(at),
                format!(
                    "t = {} s; sample {i} is at {} s (one row per control sample, dt = {} s)",
                    crate::format::number(row[0]),
                    crate::format::number(t),
                    crate::format::number(dt)
                ),
            ));
        }
        out.push(row);
    }
    if out.len() < samples {
        return Err(bad(
            Some(last),
            format!(
                "{} samples end here; the scenario has {samples} (i = 0..=N at dt = {} s)",
                out.len(),
                crate::format::number(dt)
            ),
        ));
    }
    Ok(out)
}

/// The file's text, if it is at most 8 times as large as `samples` rows of `columns` numbers
/// of 40 characters: a file of a few more joints than the scenario's is read, so that its
/// header is refused for what it is, and one of unbounded size is not.
fn read_text(path: &Path, samples: usize, columns: usize) -> Result<String, LogError> {
    let max = (samples as u64 + 4) * (columns as u64 + 1) * 40 * 8 + (1 << 20);
    crate::files::read_text_bounded(path, max, "a CSV file").map_err(|e| LogError {
        path: path.to_path_buf(),
        line: None,
        what: e.to_string(),
    })
}

/// Reads the trial log at `path` of `n` joints and `samples` samples at `dt`, its last columns
/// what a controller of `output` sends (`tau`, or `qref`). Without `dq`
/// columns, q̇ is derived from q: central differences (q_{i+1} − q_{i−1}) / 2dt inside,
/// one-sided at the two ends.
///
/// # Errors
/// The file cannot be read, or is not a trial log of format 1 of these joints and samples (the
/// error names the line).
pub fn read_trial_log(
    path: &Path,
    n: usize,
    dt: f64,
    samples: usize,
    output: LearningOutput,
) -> Result<TrialLog, LogError> {
    let text = read_text(path, samples, 3 * n + 1)?;
    let (h, with_dq) = log_header(path, &text, n, output)?;
    let width = if with_dq { 3 * n + 1 } else { 2 * n + 1 };
    let rows = rows(path, &text, width, dt, samples, h)?;
    Ok(log_of_rows(&rows, n, dt, with_dq))
}

/// Where the data of the log `text` of `n` joints begin (the header's line, from 1), and
/// whether it has `dq` columns.
fn log_header(
    path: &Path,
    text: &str,
    n: usize,
    output: LearningOutput,
) -> Result<(usize, bool), LogError> {
    let bad = |line, what: String| LogError {
        path: path.to_path_buf(),
        line: Some(line),
        what,
    };
    let mut lines = text.lines().enumerate();
    let mut header = lines.next();
    if let Some((_, first)) = header.filter(|(_, l)| l.starts_with('#')) {
        if first.trim() != LOG_FORMAT_LINE {
            return Err(bad(1, format!("{first:?}: expected {LOG_FORMAT_LINE:?}")));
        }
        header = lines.next();
    }
    let Some((h, header)) = header else {
        return Err(bad(1, "no header".into()));
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let with_dq = names == log_columns(n, true, output);
    if !with_dq && names != log_columns(n, false, output) {
        return Err(bad(
            h + 1,
            format!(
                "header {header:?}: expected {:?} (dq columns optional) for the scenario's {n} joints",
                log_columns(n, true, output).join(",")
            ),
        ));
    }
    Ok((h + 1, with_dq))
}

/// The log of `rows` (t, q, [q̇,] τ) of `n` joints at `dt`, q̇ derived from q without `with_dq`.
fn log_of_rows(rows: &[Vec<f64>], n: usize, dt: f64, with_dq: bool) -> TrialLog {
    let column = |offset: usize| DMatrix::from_fn(n, rows.len(), |j, i| rows[i][offset + j]);
    let q = column(1);
    let (qd, tau) = if with_dq {
        (column(1 + n), column(1 + 2 * n))
    } else {
        (derived_velocity(&q, dt), column(1 + n))
    };
    TrialLog {
        q,
        qd,
        tau,
        qd_derived: !with_dq,
    }
}

/// q̇ from q by central differences, one-sided at the ends.
fn derived_velocity(q: &DMatrix<f64>, dt: f64) -> DMatrix<f64> {
    let last = q.ncols().saturating_sub(1);
    DMatrix::from_fn(q.nrows(), q.ncols(), |j, i| match i {
        _ if last == 0 => 0.0,
        0 => (q[(j, 1)] - q[(j, 0)]) / dt,
        i if i == last => (q[(j, last)] - q[(j, last - 1)]) / dt,
        i => (q[(j, i + 1)] - q[(j, i - 1)]) / (2.0 * dt),
    })
}

/// The measured log at `path` of `n` joints ([`read_measured_log`]) as identification takes
/// it, named by its path.
///
/// # Errors
/// As [`read_measured_log`].
pub fn read_identification_log(
    path: &Path,
    n: usize,
) -> Result<crate::identification::LogData, LogError> {
    let m = read_measured_log(path, n)?;
    Ok(crate::identification::LogData {
        name: path.display().to_string(),
        dt: m.dt,
        q: m.log.q,
        qd: m.log.qd,
        tau: m.log.tau,
    })
}

/// A measured log of any length, as identification reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredLog {
    /// Its q, q̇ and τ.
    pub log: TrialLog,
    /// Its sampling period, s: the first two rows' difference in t.
    pub dt: f64,
}

/// Largest number of rows of a measured log: an hour at 1 ms.
pub const MAX_LOG_SAMPLES: usize = crate::scenario::MAX_SAMPLES;

/// Reads the trial log at `path` of `n` joints with torque columns, of any length of at
/// least three samples, evenly spaced in t (to [`TIME_TOLERANCE`] of the first two rows'
/// step) from any start.
///
/// # Errors
/// The file cannot be read, is not a torque log of format 1 of `n` joints, has a t that does
/// not increase or is off the first step's grid, a number that is not finite, or fewer than
/// three rows (the error names the line).
pub fn read_measured_log(path: &Path, n: usize) -> Result<MeasuredLog, LogError> {
    let text = read_text(path, MAX_LOG_SAMPLES, 3 * n + 1)?;
    let bad = |line: usize, what: String| LogError {
        path: path.to_path_buf(),
        line: Some(line),
        what,
    };
    let (h, with_dq) = log_header(path, &text, n, LearningOutput::Torque)?;
    let width = if with_dq { 3 * n + 1 } else { 2 * n + 1 };
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut dt = f64::NAN;
    let mut last = h;
    for (k, line) in text.lines().enumerate().skip(h) {
        let at = k + 1;
        last = at;
        if line.trim().is_empty() {
            continue;
        }
        let row = parse_row(path, at, line, width)?;
        if let Some(prev) = rows.last() {
            let t_prev = prev[0];
            if row[0] <= t_prev {
                return Err(bad(
                    at,
                    format!(
                        "t = {} s does not increase (the row before is at {} s)",
                        crate::format::number(row[0]),
                        crate::format::number(t_prev)
                    ),
                ));
            }
            if rows.len() == 1 {
                dt = row[0] - t_prev;
            }
            let expected = rows[0][0] + rows.len() as f64 * dt;
            if (row[0] - expected).abs() > TIME_TOLERANCE * dt {
                return Err(bad(
                    at,
                    format!(
                        "t = {} s; sample {} is at {} s (evenly spaced at the first two rows' dt = {} s)",
                        crate::format::number(row[0]),
                        rows.len(),
                        crate::format::number(expected),
                        crate::format::number(dt)
                    ),
                ));
            }
        }
        rows.push(row);
    }
    if rows.len() < 3 {
        return Err(bad(
            last,
            format!("{} samples; a log needs at least 3", rows.len()),
        ));
    }
    Ok(MeasuredLog {
        log: log_of_rows(&rows, n, dt, with_dq),
        dt,
    })
}

/// Line `at` of `path`, one CSV row of `width` finite numbers.
fn parse_row(path: &Path, at: usize, line: &str, width: usize) -> Result<Vec<f64>, LogError> {
    let bad = |what: String| LogError {
        path: path.to_path_buf(),
        line: Some(at),
        what,
    };
    let row: Vec<f64> = line
        .split(',')
        .map(|f| f.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad("a field that is not a number".to_string()))?;
    if row.len() != width {
        return Err(bad(format!("{} fields; the header has {width}", row.len())));
    }
    if let Some(c) = row.iter().position(|v| !v.is_finite()) {
        return Err(bad(format!("field {} is not a finite number", c + 1)));
    }
    Ok(row)
}

/// Reads the feed-forward at `path`: `t,dhat1..dhatn` (`t,delta_q1..delta_qn` for a reference
/// `output`), `samples` rows at `dt`.
///
/// # Errors
/// The file cannot be read, or is not a feed-forward of these joints and samples.
pub fn read_feedforward(
    path: &Path,
    n: usize,
    dt: f64,
    samples: usize,
    output: LearningOutput,
) -> Result<DMatrix<f64>, LogError> {
    let text = read_text(path, samples, n + 1)?;
    let mut expected = String::from("t");
    for j in 1..=n {
        let _ = write!(expected, ",{}{j}", learned(output));
    }
    let header = text.lines().next().unwrap_or_default();
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    if names.join(",") != expected {
        return Err(LogError {
            path: path.to_path_buf(),
            line: Some(1),
            what: format!("header {header:?}: expected {expected:?} for the scenario's {n} joints"),
        });
    }
    let rows = rows(path, &text, n + 1, dt, samples, 1)?;
    Ok(DMatrix::from_fn(n, samples, |j, i| rows[i][1 + j]))
}

/// What `learn` wrote beside a feed-forward, as the next step reads it: the law that made the
/// feed-forward and what that law carried to its next step.
#[derive(Debug, Clone, PartialEq)]
pub struct StepAccount {
    /// `learning.law` of the step.
    pub law: String,
    /// What the law carried (`carried`); `None` for a law that carries nothing.
    pub carried: Option<serde_json::Value>,
}

/// Reads the account `learn` wrote at `path` for a feed-forward of `n` joints and `samples`
/// samples; `None` if there is no such file.
///
/// # Errors
/// The file cannot be read, or is not an account of format 1.
pub fn read_account(
    path: &Path,
    n: usize,
    samples: usize,
) -> Result<Option<StepAccount>, LogError> {
    if !path.exists() {
        return Ok(None);
    }
    let bad = |what: String| LogError {
        path: path.to_path_buf(),
        line: None,
        what,
    };
    // What a law carries is a few n × (N + 1) arrays; the rest is the scenario.
    let max = (samples as u64 + 1) * (n as u64) * 4 * 40 + (16 << 20);
    let text = crate::files::read_text_bounded(path, max, "a JSON file")
        .map_err(|e| bad(e.to_string()))?;
    let value: serde_json::Value = serde_json::from_str(&text).map_err(|e| LogError {
        path: path.to_path_buf(),
        line: Some(e.line()),
        what: format!("not JSON: {e}"),
    })?;
    if value.get("format").and_then(serde_json::Value::as_u64) != Some(1) {
        return Err(bad(
            "not an account of format 1 (`mj_ilc learn` writes one beside its feed-forward)".into(),
        ));
    }
    let law = value
        .get("law")
        .and_then(serde_json::Value::as_str)
        .ok_or_else(|| bad("no \"law\": expected the law's name".into()))?
        .to_string();
    let carried = value.get("carried").filter(|c| !c.is_null()).cloned();
    Ok(Some(StepAccount { law, carried }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_velocity_is_exact_on_a_line_and_a_parabola_inside() {
        let dt = 0.01;
        let line = DMatrix::from_fn(1, 5, |_, i| 2.0 * i as f64 * dt);
        assert!(derived_velocity(&line, dt)
            .iter()
            .all(|v| (v - 2.0).abs() < 1e-12));
        // q = t²: central differences are exact for a parabola, q̇ = 2t.
        let p = DMatrix::from_fn(1, 5, |_, i| (i as f64 * dt).powi(2));
        let v = derived_velocity(&p, dt);
        for i in 1..4 {
            assert!((v[(0, i)] - 2.0 * i as f64 * dt).abs() < 1e-12);
        }
    }
}
