//! The text tables of the studies: robustness, the comparison of learning laws, the η limit.

use std::fmt::Write as _;

use crate::experiment::DIVERGING_FACTOR;
use crate::scenario::{PerJoint, Scenario};
use crate::studies::bench::LoopBench;
use crate::studies::checked_run::DhatCheck;
use crate::studies::compare::{Row, CHECKPOINTS, THRESHOLDS};
use crate::studies::eta_limit::Limit;
use crate::studies::robustness::RobustnessRow;

mod lifted;

pub use lifted::{lifted_text, newton_text};

/// The robustness table: per plant and disturbance case, the RMS error at the checkpoints that
/// were run, the last one, last/first, the best and its k, the last d̂ error, the saturated
/// samples of the last iteration (all joints) and the status.
pub fn robustness_table(rows: &[RobustnessRow]) -> String {
    let longest = rows.iter().map(|r| r.rms_error.len()).max().unwrap_or(0);
    let ks: Vec<usize> = CHECKPOINTS
        .iter()
        .copied()
        .filter(|&k| k <= longest)
        .collect();
    let mut out = format!("{:<16} {:>3}", "plant", "d");
    for k in &ks {
        let _ = write!(out, " {:>10}", format!("k={k}"));
    }
    let _ = writeln!(
        out,
        " {:>10} {:>7} {:>17} {:>8} {:>9}  status",
        "last", "ratio", "best (k)", "d̂ error", "saturated"
    );
    for r in rows {
        let _ = write!(out, "{:<16} {:>3}", r.plant, r.disturbance);
        for k in &ks {
            match r.rms_at.iter().find(|p| p.0 == *k) {
                Some((_, v)) => _ = write!(out, " {v:>10.4e}"),
                None => _ = write!(out, " {:>10}", "-"),
            }
        }
        let best = match (r.best_rms_error, r.best_k) {
            (Some(e), Some(k)) => format!("{e:.4e} ({k})"),
            _ => "-".into(),
        };
        let _ = writeln!(
            out,
            " {:>10.4e} {:>7.4} {best:>17} {:>8} {:>9}  {}",
            r.rms_error_last,
            r.ratio,
            r.dhat_error_last
                .map_or("-".to_string(), |v| format!("{v:.4}")),
            r.saturated_last,
            r.status.as_str()
        );
    }
    out
}

/// The comparison table: per law, the RMS error at the checkpoints, when it first fell below
/// each threshold, the best and its k, the saturated samples of the last iteration (all joints)
/// and the status.
pub fn compare_table(plant: &str, iterations: usize, rows: &[Row]) -> String {
    let ks: Vec<usize> = CHECKPOINTS
        .iter()
        .copied()
        .filter(|&k| k <= iterations)
        .collect();
    let mut out = format!("RMS error [rad] on plant {plant}, {iterations} iterations\n");
    let _ = write!(out, "{:<17}", "law");
    for k in &ks {
        let _ = write!(out, " {:>10}", format!("k={k}"));
    }
    for t in THRESHOLDS {
        let _ = write!(out, " {:>8}", format!("<{t:.0e}"));
    }
    let _ = writeln!(out, " {:>16} {:>9}  status", "best (k)", "saturated");
    for r in rows {
        let _ = write!(out, "{:<17}", r.variant.name);
        for k in &ks {
            let v = r.rms_at.iter().find(|(kk, _)| kk == k).map(|p| p.1);
            let _ = write!(out, " {:>10}", v.map_or("-".into(), |v| format!("{v:.3e}")));
        }
        for (_, k) in &r.reaches {
            let _ = write!(out, " {:>8}", k.map_or("never".into(), |k| k.to_string()));
        }
        let best = r.best.map_or("-".into(), |(k, e)| format!("{e:.3e} ({k})"));
        let _ = writeln!(
            out,
            " {best:>16} {:>9}  {}",
            r.saturated_last,
            r.status.as_str()
        );
    }
    out
}

/// The η limits found for `base`, one line per lead.
pub fn eta_limit_text(base: &Scenario, limits: &[Limit]) -> String {
    let mut out = format!(
        "largest η{} for which law (17) stays bounded over {} iterations (RMS error never above \
         {}× its smallest earlier value):\n",
        if matches!(base.gains.eta(), PerJoint::Each(_)) {
            " (of the joint with the largest η; the others keep the scenario's proportions)"
        } else {
            ""
        },
        base.iterations,
        DIVERGING_FACTOR
    );
    for l in limits {
        let _ = writeln!(
            out,
            "  lead {}: bounded at η = {:.4}, not at η = {:.4}",
            l.lead_samples, l.bounded, l.unbounded
        );
    }
    out
}

/// `text` padded with spaces to `width` columns: a combining mark (the hat of d̂) takes none.
pub(super) fn padded(text: &str, width: usize) -> String {
    let marks = text
        .chars()
        .filter(|c| ('\u{300}'..='\u{36f}').contains(c))
        .count();
    format!("{text:<0$}", width + marks)
}

/// The socket's cost: the run in-process and over a UNIX socket, per step, and what the socket
/// adds per step.
pub fn socket_bench_text(b: &crate::studies::bench::SocketBench) -> String {
    let steps = (b.steps * b.iterations) as f64;
    let mut out = format!(
        "{} iterations × {} steps, {} joints, {} runs of each (fastest, median per step):\n",
        b.iterations, b.steps, b.joints, b.repeat
    );
    let added = b.added_per_step();
    for (name, fastest, median) in [
        (
            "loop on the plant in this process",
            b.in_process.fastest / steps,
            b.in_process.median / steps,
        ),
        (
            "the same plant over the socket",
            b.socket.fastest / steps,
            b.socket.median / steps,
        ),
        ("the socket adds", added.fastest, added.median),
    ] {
        let _ = writeln!(
            out,
            "  {} {:>8.2} µs/step  ({:.2} µs/step)",
            padded(name, 36),
            fastest * 1e6,
            median * 1e6
        );
    }
    out
}

/// The loop's speed: per measurement its median time, time per step and speed over real time,
/// and its fastest time; the time to write a run's files (`writing`: median seconds and figure
/// count), if measured; and, of the fastest runs and of the medians, the time per step of the
/// co-simulation, of the main job's run and of the check at every iteration over the bare
/// `mj_step` loop's.
pub fn bench_text(b: &LoopBench, writing: Option<(f64, usize)>) -> String {
    let steps = b.total_steps();
    let mut out = format!(
        "{} iterations × {} steps of {} s, {} runs of each (median, per step, speed; fastest):\n",
        b.iterations, b.steps, b.dt, b.repeat
    );
    for (name, t) in [
        (
            "bare mj_step loop (same model, no controller)",
            b.bare_mj_step,
        ),
        ("loop on the MuJoCo plant", b.mujoco),
        ("the main job's run (default d̂ check)", b.default_run),
        ("MuJoCo loop + d̂ check at every iteration", b.checked),
        ("loop on the analytic RK4 plant", b.analytic),
    ] {
        let _ = writeln!(
            out,
            "  {} {:>9.3} s  {:>8.1} ns/step  {:>6.1}× real time  {:>7.3} s",
            padded(name, 45),
            t.median,
            t.median * 1e9 / steps,
            steps * b.dt / t.median,
            t.fastest
        );
    }
    if let Some((t, figures)) = writing {
        let _ = writeln!(
            out,
            "  {} {t:>9.3} s  (summary.json, 2 traces, {figures} figures × PNG+SVG, index.html)",
            padded("writing the run's files", 45)
        );
    }
    let checked = (1..=b.iterations)
        .filter(|&k| DhatCheck::default().checks(k, b.iterations))
        .count();
    let added = (b.mujoco.fastest - b.bare_mj_step.fastest) * 1e9 / steps;
    out.push_str("  per step over the bare mj_step loop, fastest runs (medians):\n");
    for (name, t, note) in [
        (
            "co-simulation",
            b.mujoco,
            format!(
                "{} joints; the controller and the loop add {added:.1} ns/step",
                b.joints
            ),
        ),
        (
            "the main job's run",
            b.default_run,
            format!("d̂ checked at {checked} of {} iterations", b.iterations),
        ),
        ("d̂ check at every iteration", b.checked, String::new()),
    ] {
        let r = b.over_bare(t);
        let line = format!(
            "    {} {:.3} ({:.3})  {note}",
            padded(name, 28),
            r.fastest,
            r.median
        );
        let _ = writeln!(out, "{}", line.trim_end());
    }
    out
}
