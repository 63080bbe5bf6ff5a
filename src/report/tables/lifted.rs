//! `mj_ilc lifted`'s tables: law (17)'s predicted limits beside the measured ones, and the
//! norm-optimal law's predicted run beside the measured one.

use std::fmt::Write as _;

use super::padded;
use crate::analysis::lifted::{LeadPrediction, RhoMethod, ARNOLDI_STEPS};
use crate::studies::lifted::{Lead, Lifted, NormOptimalRun};

/// `mj_ilc lifted`'s table: per lead, the largest η by ρ < 1, by the induced norm < 1, by the
/// linear map's run staying bounded and as measured; the figures at the scenario's η; and where
/// theory and the runs disagree, said in words.
pub fn lifted_text(plant: &str, l: &Lifted) -> String {
    let o = &l.options.predict;
    let mut out = format!(
        "law (17)'s iteration map on {plant}: n = {} joints, N = {} steps, linearised along the \
         reference in the nominal model ({:.2} s)\n",
        l.joints, l.steps, l.linearise_seconds
    );
    let cell = |v: Option<f64>| v.map_or("none".to_string(), |v| format!("{v:.4}"));
    let row = |out: &mut String, what: &str, f: &dyn Fn(&LeadPrediction, &Lead) -> String| {
        let _ = write!(out, "  {}", padded(what, 52));
        for lead in &l.leads {
            let _ = write!(out, "{:>18}", f(&lead.prediction, lead));
        }
        out.push('\n');
    };
    let _ = write!(
        out,
        "largest η (N·m·s/rad, of the joint with the largest η) in [{}, {}]:\n  {}",
        o.low,
        o.high,
        padded("", 52)
    );
    for lead in &l.leads {
        let _ = write!(out, "{:>18}", format!("lead {}", lead.prediction.lead));
    }
    out.push('\n');
    row(
        &mut out,
        "ρ < 1 (converges, after any transient)",
        &|d, _| match (d.rho_method, d.at_scenario_eta.rho, d.eta_max_rho) {
            (RhoMethod::Arnoldi, _, None) => "not computed".into(),
            (RhoMethod::Triangular, Some(r), None) if d.lead == 0 => format!("none (ρ = {r})"),
            (_, _, v) => match d.eta_max_rho_bracket {
                Some(b) if d.eta_max_rho_open => format!("≥ {:.4}", b[0]),
                Some(b) if b[1].is_finite() && b[1] / b[0] > 1.0 + o.tolerance * 1.001 => {
                    format!("{:.4}–{:.4}", b[0], b[1])
                }
                _ => cell(v),
            },
        },
    );
    row(
        &mut out,
        "‖T‖₂ < 1 (d̂ converges monotonically)",
        &|d, _| cell(d.eta_max_norm),
    );
    let bracket = |b: Option<[f64; 2]>| {
        b.map_or("none".to_string(), |[lo, hi]| {
            if hi.is_finite() {
                format!("{lo:.4}–{hi:.4}")
            } else {
                format!("≥ {lo:.4}")
            }
        })
    };
    row(
        &mut out,
        &format!("linear map: bounded over {} iterations", o.horizon),
        &|d, _| bracket(d.eta_max_predicted_bracket),
    );
    if l.leads.iter().any(|d| d.measured.is_some()) {
        row(
            &mut out,
            &format!(
                "measured: the plant's runs bounded over {} iterations",
                o.horizon
            ),
            &|_, lead| {
                lead.measured
                    .as_ref()
                    .map_or("–".into(), |m| bracket(Some([m.bounded, m.unbounded])))
            },
        );
    }
    let _ = writeln!(
        out,
        "  (a–b: bounded at a, not at b; the bisections stop at {} % and probe the same η)",
        o.tolerance * 100.0
    );
    at_scenario_eta(&mut out, l);
    if let Some(m) = &l.measured_rms {
        let _ = writeln!(
            out,
            "measured, the scenario's own run (its lead): RMS error {:.5e} rad at k = 1, {:.5e} at k = {}",
            m.first().copied().unwrap_or(f64::NAN),
            m.last().copied().unwrap_or(f64::NAN),
            m.len()
        );
    }
    for d in &l.leads {
        for line in disagreements(d) {
            let _ = writeln!(out, "lead {}: {line}", d.prediction.lead);
        }
    }
    out
}

/// The rows of the figures at the scenario's η.
fn at_scenario_eta(out: &mut String, l: &Lifted) {
    let o = &l.options.predict;
    let row = |out: &mut String, what: &str, f: &dyn Fn(&LeadPrediction) -> String| {
        let _ = write!(out, "  {}", padded(what, 52));
        for lead in &l.leads {
            let _ = write!(out, "{:>18}", f(&lead.prediction));
        }
        out.push('\n');
    };
    if let Some(d) = l.leads.first() {
        let _ = writeln!(
            out,
            "at the scenario's η = {}:",
            d.prediction.at_scenario_eta.eta
        );
    }
    row(out, "ρ (exact, or Arnoldi ± its bound)", &|d| match (
        d.at_scenario_eta.rho,
        d.at_scenario_eta.rho_bound,
    ) {
        (None, _) => "not computed".into(),
        (Some(r), None) => format!("{r:.6}"),
        (Some(r), Some(b)) => format!("{r:.6} ± {:.0e}", b.max(1e-15)),
    });
    row(out, "‖T‖₂ (Lanczos)", &|d| {
        format!("{:.6}", d.at_scenario_eta.norm)
    });
    row(
        out,
        &format!("linear map: largest growth over {} iterations", o.horizon),
        &|d| format!("{:.4}", d.at_scenario_eta.predicted_max_growth),
    );
    let k_last = l
        .leads
        .first()
        .map_or(0, |d| d.prediction.at_scenario_eta.predicted_rms.len());
    let ks: &[usize] = match k_last {
        0 => &[],
        1 => &[1],
        _ => &[1, k_last],
    };
    for &k in ks {
        row(
            out,
            &format!("linear map: RMS error at k = {k}, rad"),
            &|d| {
                d.at_scenario_eta
                    .predicted_rms
                    .get(k - 1)
                    .map_or("–".into(), |v| format!("{v:.5e}"))
            },
        );
    }
}

/// Where the lifted analysis and the measured limit disagree, and why, in words.
fn disagreements(lead: &Lead) -> Vec<String> {
    let mut out = Vec::new();
    let d = &lead.prediction;
    let measured = lead.measured.as_ref().map(|m| m.bounded);
    if d.rho_method == RhoMethod::Arnoldi {
        if let (true, Some([lo, hi])) = (d.eta_max_rho_open, d.eta_max_rho_bracket) {
            out.push(format!(
                "ρ < 1 decided up to η = {lo:.4}; at {hi:.4} Arnoldi's bound was not clear of 1, \
                 so the limit is only known to be at least {lo:.4}"
            ));
        }
        out.push(if d.at_scenario_eta.rho.is_none() || d.eta_max_rho.is_none() {
            format!(
                "ρ not computed (at η = {} or at some probe of its limit): T is not block \
                 triangular (the Q-filter is not causal; a lead of 2 or more reads ahead), and \
                 Arnoldi on T and Tᵀ found no estimate whose first-order bound was below 1e-3 \
                 within {} steps: the map is too far from normal for its eigenvalues to be \
                 computed; the linear map's run is the prediction",
                d.at_scenario_eta.eta,
                ARNOLDI_STEPS
            )
        } else {
            "ρ estimated by Arnoldi on T and Tᵀ (T is not block triangular: the Q-filter is not \
             causal, a lead of 2 or more reads ahead), with a first-order bound from the \
             eigenvalue's condition number; ρ < 1 decided only where the bound is clear of 1"
                .into()
        });
    } else if d.lead == 0 && d.at_scenario_eta.rho == Some(1.0) {
        out.push(
            "ρ = 1 for every η: input i is updated from z(t_i), which only earlier inputs move, \
             so the map is I plus a strictly lower triangular part. No η converges in the \
             limit; a run's fate is its transient, which the linear map's run predicts"
                .into(),
        );
    }
    if let (Some(rho), Some(m)) = (d.eta_max_rho, measured) {
        if rho > 1.5 * m {
            out.push(format!(
                "ρ < 1 up to η = {rho:.1}, yet the runs are bounded only up to {m:.2}: between, \
                 the error converges only after growing more than {}-fold (‖T‖ > 1), which the \
                 tool counts as not bounded",
                crate::experiment::DIVERGING_FACTOR
            ));
        }
    }
    if let (Some(norm), Some(m)) = (d.eta_max_norm, measured) {
        if norm < m {
            out.push(format!(
                "‖T‖ < 1 (monotone convergence of d̂) up to η = {norm:.2}, a sufficient \
                 condition: from there to {m:.2} the error grows for a while, less than 10-fold"
            ));
        }
    }
    if let (Some([p, p_hi]), Some(m)) = (d.eta_max_predicted_bracket, lead.measured.as_ref()) {
        if p == m.bounded && p_hi == m.unbounded {
            out.push(format!(
                "the linear map's run and the plant's runs change from bounded to not between the \
                 same two probes, η = {p:.4} and {p_hi:.4}: the plant behaves as its \
                 linearisation along the reference"
            ));
        } else {
            out.push(format!(
                "the linear map's run is bounded up to η = {p:.4}, the plant's runs up to {:.4} \
                 ({:+.1} %)",
                m.bounded,
                (p / m.bounded - 1.0) * 100.0
            ));
        }
    }
    out
}

/// The norm-optimal law's predicted run on the plant beside the measured one
/// (`mj_ilc lifted` with `learning.law = "norm_optimal"`).
pub fn newton_text(plant: &str, run: &NormOptimalRun) -> String {
    let p = &run.prediction;
    let mut out = format!(
        "the norm-optimal law's run on {plant}, predicted: n = {} joints, N = {} steps; the \
         lifted maps of the controller's model and of {} along the reference ({:.2} s)\n",
        p.joints,
        p.steps,
        if p.plant_differs {
            "the plant's rigid-body chain (its MJCF's masses, inertias, armature)"
        } else {
            "the same model (the plant is the nominal arm)"
        },
        p.linearise_seconds
    );
    let verdict = if p.one_step_rate >= 1.0 {
        "above 1: a Newton step diverges on this plant, whatever the error's content"
    } else {
        "below 1: the exact-inverse limit converges in the end (its transient can still grow: \
         the map is far from normal)"
    };
    let _ = writeln!(
        out,
        "one-step rate ρ(I − P_plant P_model⁻¹), the law's limit as r, s → 0: {:.4}, largest at \
         t = {:.3} s; {verdict}",
        p.one_step_rate, p.one_step_rate_time
    );
    if let Some(k) = p.switched_after {
        let _ = writeln!(
            out,
            "predicted: after k = {k} the plant's high-frequency response departs from the \
             model's by more than learning.norm_optimal.mismatch_limit, and the law switches to \
             s_robust"
        );
    }
    let _ = writeln!(
        out,
        "{:>6}{:>22}{:>22}{:>12}",
        "k", "predicted RMS e rad", "measured RMS e rad", "ratio"
    );
    let total = run
        .measured_rms
        .as_ref()
        .map_or(p.predicted_rms.len(), |m| {
            m.len().max(p.predicted_rms.len())
        });
    let shown: Vec<usize> = (1..=total)
        .filter(|&k| {
            total <= 30 || [1, 2, 3, 5, 10, 20, 50].contains(&k) || k % 100 == 0 || k == total
        })
        .collect();
    for k in shown {
        let pred = p.predicted_rms.get(k - 1).copied();
        let meas = run
            .measured_rms
            .as_ref()
            .and_then(|m| m.get(k - 1).copied());
        let cell = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.5e}"));
        let ratio = match (pred, meas) {
            (Some(a), Some(b)) if k > 1 => format!("{:.3}", a / b),
            _ => String::new(),
        };
        let _ = writeln!(out, "{k:>6}{:>22}{:>22}{ratio:>12}", cell(pred), cell(meas));
    }
    let _ = writeln!(
        out,
        "  (k = 1 is MuJoCo's first iteration, from d̂ = 0; the prediction starts from its error. \
         It is the linear maps': what the loop's nonlinearity leaves after the large first step \
         is not in it (on the exact arm, most of the error at k = 2 to 4). A plant's joint \
         damping and friction are not in its chain, so where they are what differs the \
         prediction is the rigid body's)"
    );
    out
}
