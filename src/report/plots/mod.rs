//! The figures of a run, described as data (panels of curves with their labels): the paper's
//! Figs. 1–8 for every joint (position and error at the first and last iteration), the
//! convergence of the error over the iterations, the learned d̂ against d(t) and G, the torque,
//! and the RMS comparisons of the studies. [`write_figure`] draws them (module `draw`).

mod draw;

pub use draw::write_figure;

use plotters::style::RGBColor;

use crate::experiment::{IterationStats, JointSeries, JointValues, Trace};

const REFERENCE: RGBColor = RGBColor(0, 0, 0);
const FIRST: RGBColor = RGBColor(0, 90, 200);
const SECOND: RGBColor = RGBColor(200, 30, 30);
const THIRD: RGBColor = RGBColor(0, 140, 60);
const FOURTH: RGBColor = RGBColor(230, 130, 0);
const WIDE: RGBColor = RGBColor(150, 150, 150);

/// One curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Line colour.
    pub color: RGBColor,
    /// (x, y) points; non-finite ones are left out when drawn.
    pub points: Vec<(f64, f64)>,
    /// Draw a dot at every point as well (for short series such as one value per iteration).
    pub markers: bool,
    /// Line width, px (a reference drawn wide stays visible under a curve that overlays it).
    pub width: u32,
}

/// Where a panel's legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Legend {
    /// Top right corner.
    UpperRight,
    /// Bottom right corner (for curves that rise to the right).
    LowerRight,
}

/// One set of axes.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Title of the panel (empty for none).
    pub caption: String,
    /// y-axis label, with unit.
    pub y_label: String,
    /// Logarithmic y axis (non-positive points are left out).
    pub log_y: bool,
    /// Legend position.
    pub legend: Legend,
    /// The curves.
    pub series: Vec<Series>,
}

/// A figure: a title and panels stacked vertically over a shared x quantity.
#[derive(Debug, Clone)]
pub struct Figure {
    /// File name without extension (`fig1_q1_k1`, ...).
    pub name: String,
    /// Title, naming the scenario.
    pub title: String,
    /// x-axis label, with unit.
    pub x_label: String,
    /// Names of the x positions 0, 1, 2, ... for a categorical x axis (each tick shows its
    /// name); empty for a numeric axis.
    pub x_ticks: Vec<String>,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
}

/// What the figures are drawn from.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RunData<'a> {
    /// Names the scenario in every title.
    pub label: &'a str,
    /// The first iteration's trace.
    pub first: &'a Trace,
    /// The last iteration's trace.
    pub last: &'a Trace,
    /// The last iteration's number.
    pub last_k: usize,
    /// Figures of every iteration.
    pub iterations: &'a [IterationStats],
    /// G(q) of the controller's model along the last iteration's motion, N·m.
    pub gravity: &'a JointSeries,
    /// The controller's torque limits per joint, if any: drawn on the torque figure.
    pub torque_limits: Option<&'a [[f64; 2]]>,
}

/// Every figure of a run, in the order the report shows them.
pub(crate) fn figures(run: &RunData<'_>) -> Vec<Figure> {
    let mut out = Vec::with_capacity(11);
    let kn = run.last_k;
    let shown = [(run.first, "k1", 1), (run.last, "kN", kn)];
    let mut number = 1;
    for plot in [JointPlot::Position, JointPlot::Error] {
        for j in 0..run.first.joints() {
            for iteration in shown {
                out.push(joint_figure(plot, run.label, number, j, iteration));
                number += 1;
            }
        }
    }
    out.push(convergence_figure(run.label, run.iterations));
    out.push(dhat_figure(run.label, run.last, kn, run.gravity));
    out.push(torque_figure(run, kn));
    out
}

fn joint_series(
    label: String,
    color: RGBColor,
    trace: &Trace,
    values: &JointSeries,
    j: usize,
    scale: f64,
) -> Series {
    Series {
        label,
        color,
        points: trace
            .t
            .iter()
            .zip(values.joint(j))
            .map(|(t, v)| (*t, v * scale))
            .collect(),
        markers: false,
        width: 2,
    }
}

fn single(y_label: String, legend: Legend, series: Vec<Series>) -> Vec<Panel> {
    vec![Panel {
        caption: String::new(),
        y_label,
        log_y: false,
        legend,
        series,
    }]
}

/// A reference curve: wide and grey, so the curve drawn over it stays visible where they agree.
fn wide(mut s: Series) -> Series {
    s.color = WIDE;
    s.width = 6;
    s
}

/// Which of the paper's per-joint figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum JointPlot {
    /// Desired and actual position (Figs. 1–4).
    Position,
    /// Position error (Figs. 5–8).
    Error,
}

/// One of the paper's Figs. 1–8: `number`, joint `j` (from 0), of `trace` (iteration `k`,
/// named `tag` in the file name).
fn joint_figure(
    plot: JointPlot,
    label: &str,
    number: usize,
    j: usize,
    (trace, tag, k): (&Trace, &str, usize),
) -> Figure {
    let joint = j + 1;
    let (name, what, panels) = match plot {
        JointPlot::Position => (
            format!("q{joint}"),
            "position",
            single(
                format!("q{joint} [rad]"),
                Legend::LowerRight,
                vec![
                    wide(joint_series(
                        format!("desired q_d{joint}"),
                        REFERENCE,
                        trace,
                        &trace.q_desired,
                        j,
                        1.0,
                    )),
                    joint_series(format!("actual q{joint}"), FIRST, trace, &trace.q, j, 1.0),
                ],
            ),
        ),
        JointPlot::Error => (
            format!("e{joint}"),
            "position error",
            single(
                format!("e{joint} = q_d{joint} − q{joint} [mrad]"),
                Legend::UpperRight,
                vec![joint_series(
                    format!("e{joint}"),
                    SECOND,
                    trace,
                    &trace.e,
                    j,
                    1e3,
                )],
            ),
        ),
    };
    Figure {
        name: format!("fig{number}_{name}_{tag}"),
        title: format!("Fig. {number}: joint {joint} {what}, k = {k} ({label})"),
        x_label: "t [s]".into(),
        x_ticks: Vec::new(),
        panels,
    }
}

fn convergence_figure(label: &str, iterations: &[IterationStats]) -> Figure {
    let joints = iterations.first().map_or(0, |s| s.max_abs_error.len());
    let per_k = |label: &str, color, f: &dyn Fn(&IterationStats) -> f64| Series {
        label: label.to_string(),
        color,
        points: iterations.iter().map(|s| (s.k as f64, f(s))).collect(),
        markers: iterations.len() <= 60,
        width: 2,
    };
    Figure {
        name: "convergence".into(),
        title: format!("Tracking error per iteration ({label})"),
        x_label: "iteration k".into(),
        x_ticks: Vec::new(),
        panels: vec![Panel {
            caption: String::new(),
            y_label: "error [rad] (log scale)".into(),
            log_y: true,
            legend: Legend::UpperRight,
            series: std::iter::once(per_k("RMS error", REFERENCE, &|s| s.rms_error))
                .chain((0..joints).map(|j| {
                    per_k(
                        &format!("max |e{}|", j + 1),
                        // PALETTE[0] is the RMS curve's black; joints 1 and 2 keep the
                        // two-link figures' blue and red.
                        PALETTE[1 + j % (PALETTE.len() - 1)],
                        &|s| s.max_abs_error[j],
                    )
                }))
                .collect(),
        }],
    }
}

/// A figure with one panel per joint, stacked: `series(j)` are joint j's curves (j from 0).
fn per_joint_figure(
    name: &str,
    joints: usize,
    title: String,
    y_label: impl Fn(usize) -> String,
    series: impl Fn(usize) -> Vec<Series>,
) -> Figure {
    let panel = |j: usize| Panel {
        caption: format!("joint {}", j + 1),
        y_label: y_label(j),
        log_y: false,
        legend: Legend::UpperRight,
        series: series(j),
    };
    Figure {
        name: name.into(),
        title,
        x_label: "t [s]".into(),
        x_ticks: Vec::new(),
        panels: (0..joints).map(panel).collect(),
    }
}

fn dhat_figure(label: &str, last: &Trace, k: usize, gravity: &JointSeries) -> Figure {
    let mut total = JointSeries::with_capacity(last.joints(), last.len());
    for (g, d) in gravity.iter().zip(last.d.iter()) {
        let sum: JointValues = g.iter().zip(d).map(|(g, d)| g + d).collect();
        total.push(&sum);
    }
    per_joint_figure(
        "dhat",
        last.joints(),
        format!("Learned d_hat against d(t) and G, k = {k} ({label})"),
        |j| format!("torque, joint {} [N·m]", j + 1),
        // G + d is what d̂ must learn on the nominal plant: drawn wide and first, so a d̂ that
        // has learned it shows on top of it instead of hiding under it.
        |j| {
            let target = "G(q) + d(t), the target".to_string();
            vec![
                Series {
                    width: 6,
                    ..joint_series(target, FOURTH, last, &total, j, 1.0)
                },
                joint_series("d(t)".into(), REFERENCE, last, &last.d, j, 1.0),
                joint_series("G(q) (nominal model)".into(), THIRD, last, gravity, j, 1.0),
                joint_series(
                    format!("learned d_hat (k = {k})"),
                    FIRST,
                    last,
                    &last.dhat,
                    j,
                    1.0,
                ),
            ]
        },
    )
}

fn torque_figure(run: &RunData<'_>, k: usize) -> Figure {
    let (first, last) = (run.first, run.last);
    per_joint_figure(
        "torque",
        last.joints(),
        format!("Joint torque, k = 1 and k = {k} ({})", run.label),
        |j| format!("τ{} [N·m]", j + 1),
        |j| {
            let mut series = vec![
                wide(joint_series(
                    "k = 1".into(),
                    FIRST,
                    first,
                    &first.tau,
                    j,
                    1.0,
                )),
                joint_series(format!("k = {k}"), SECOND, last, &last.tau, j, 1.0),
            ];
            let range = run.torque_limits.and_then(|l| l.get(j));
            let (t0, t1) = (
                last.t.first().copied().unwrap_or(0.0),
                last.t.last().copied().unwrap_or(0.0),
            );
            for (i, &limit) in range.into_iter().flatten().enumerate() {
                if limit.is_finite() {
                    series.push(Series {
                        label: if i == 0 {
                            "limits".into()
                        } else {
                            String::new()
                        },
                        color: FOURTH,
                        points: vec![(t0, limit), (t1, limit)],
                        markers: false,
                        width: 1,
                    });
                }
            }
            series
        },
    )
}

/// Colours for figures with many curves, in order.
const PALETTE: [RGBColor; 10] = [
    REFERENCE,
    FIRST,
    SECOND,
    THIRD,
    FOURTH,
    RGBColor(130, 60, 170),
    RGBColor(0, 160, 170),
    RGBColor(160, 100, 40),
    RGBColor(230, 90, 170),
    RGBColor(120, 120, 120),
];

/// The colours of figures with many curves, in order.
pub(crate) fn palette() -> &'static [RGBColor] {
    &PALETTE
}

/// RMS error against iteration for several runs on one log-scale panel (`compare`,
/// `robustness`): `runs` are (legend, RMS error of k = 1, 2, ...).
pub fn rms_comparison(name: &str, title: String, runs: &[(String, Vec<f64>)]) -> Figure {
    let series = runs
        .iter()
        .enumerate()
        .map(|(n, (label, rms))| Series {
            label: label.clone(),
            color: PALETTE[n % PALETTE.len()],
            points: rms
                .iter()
                .enumerate()
                .map(|(i, e)| ((i + 1) as f64, *e))
                .collect(),
            markers: rms.len() <= 30,
            width: 2,
        })
        .collect();
    Figure {
        name: name.to_string(),
        title,
        x_label: "iteration k".into(),
        x_ticks: Vec::new(),
        panels: vec![Panel {
            caption: String::new(),
            y_label: "RMS error [rad] (log scale)".into(),
            log_y: true,
            legend: Legend::UpperRight,
            series,
        }],
    }
}

/// One lead's curves for [`lifted_figure`]: the lead, (η, ρ, norm) points (ρ NaN where not
/// computed: left out), and the measured η limit (the largest η the runs found bounded), if
/// measured.
pub type LiftedCurve = (usize, Vec<(f64, f64, f64)>, Option<f64>);

/// ρ and the induced norm of law (17)'s iteration map against η (log10 η on the x axis), one
/// curve per lead, with the line 1 and each lead's measured η limit as a vertical line.
pub fn lifted_figure(name: &str, title: String, leads: &[LiftedCurve]) -> Figure {
    let x = |eta: f64| eta.log10();
    let values: Vec<f64> = leads
        .iter()
        .flat_map(|(_, points, _)| points.iter().flat_map(|p| [p.1, p.2]))
        .filter(|v| v.is_finite() && *v > 0.0)
        .collect();
    let lo = values.iter().copied().fold(1.0, f64::min);
    let hi = values.iter().copied().fold(1.0, f64::max);
    let xs: Vec<f64> = leads
        .iter()
        .flat_map(|(_, p, _)| p.iter().map(|q| x(q.0)))
        .collect();
    let x0 = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let x1 = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let panel = |label: &str, pick: fn(&(f64, f64, f64)) -> f64| {
        let mut series: Vec<Series> = leads
            .iter()
            .enumerate()
            .map(|(k, (lead, points, _))| Series {
                label: format!("lead {lead}"),
                color: PALETTE[k % PALETTE.len()],
                points: points
                    .iter()
                    .map(|p| (x(p.0), pick(p)))
                    .filter(|p| p.1.is_finite())
                    .collect(),
                markers: true,
                width: 2,
            })
            .filter(|s| !s.points.is_empty())
            .collect();
        series.push(Series {
            label: "1".into(),
            color: WIDE,
            points: vec![(x0, 1.0), (x1, 1.0)],
            markers: false,
            width: 1,
        });
        for (k, (lead, _, measured)) in leads.iter().enumerate() {
            if let Some(m) = measured {
                series.push(Series {
                    label: format!("measured η limit, lead {lead}"),
                    color: PALETTE[(k + 2) % PALETTE.len()],
                    points: vec![(x(*m), lo * 0.95), (x(*m), hi * 1.05)],
                    markers: false,
                    width: 2,
                });
            }
        }
        Panel {
            caption: label.to_string(),
            y_label: format!("{label} (log scale)"),
            log_y: true,
            legend: Legend::UpperRight,
            series,
        }
    };
    Figure {
        name: name.to_string(),
        title,
        x_label: "log10 η (η of the largest joint, N·m·s/rad)".into(),
        x_ticks: Vec::new(),
        panels: vec![
            panel("spectral radius ρ", |p| p.1),
            panel("induced 2-norm", |p| p.2),
        ],
    }
}
