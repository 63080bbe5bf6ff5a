//! Learning laws and baselines side by side on one scenario: the same plant, trajectory,
//! disturbance and gains, only `learning` differs.

use serde::Serialize;

use super::checked_run::{self, RunError};
use crate::experiment::Status;
use crate::plant::PlantFactory;
use crate::scenario::{Law, Learning, Nominal, NormOptimalSpec, ValidScenario};

/// The iterations whose RMS error the comparison reports.
pub const CHECKPOINTS: [usize; 6] = [1, 5, 10, 20, 100, 1000];

/// The RMS error thresholds whose first crossing the comparison reports, rad.
pub const THRESHOLDS: [f64; 2] = [1e-4, 1e-6];

/// One contender.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Variant {
    /// Short name for tables.
    pub name: &'static str,
    /// What it is.
    pub description: &'static str,
    /// The learning law and options it runs.
    pub learning: Learning,
}

/// The Q-filter cutoff of the filtered variants, Hz: well above the content d̂ must learn (d(t)
/// has 0.5 and 1 Hz, G and the trajectory are slower) and well below the 500 Hz Nyquist limit
/// where sampled-data learning errors accumulate.
pub const QFILTER_HZ: f64 = 20.0;

/// Every contender: the two baselines without learning, law (17) as printed and with the
/// sampled-data options, the inverse-model law, Arimoto's PD-type ILC and the norm-optimal law.
pub fn variants() -> Vec<Variant> {
    let paper = Learning::default();
    let inverse = Learning {
        law: Law::InverseModel { gamma: 1.0 },
        ..paper.clone()
    };
    vec![
        Variant {
            name: "feedback_only",
            description: "law (16) with d̂ = 0, no learning",
            learning: Learning {
                law: Law::FeedbackOnly,
                ..paper.clone()
            },
        },
        Variant {
            name: "computed_torque",
            description: "law (16) with the exact nominal G(q) added, no learning",
            learning: Learning {
                law: Law::ComputedTorque,
                ..paper.clone()
            },
        },
        Variant {
            name: "paper",
            description: "law (17) as printed",
            learning: paper.clone(),
        },
        Variant {
            name: "paper_lead1",
            description: "law (17), updated from z(t_i+1)",
            learning: Learning {
                lead_samples: 1,
                ..paper.clone()
            },
        },
        Variant {
            name: "paper_lead1_q20",
            description: "law (17), lead 1, 20 Hz zero-phase Q-filter",
            learning: Learning {
                lead_samples: 1,
                qfilter_hz: Some(QFILTER_HZ),
                ..paper.clone()
            },
        },
        Variant {
            name: "paper_forget",
            description: "law (17), lead 1, forgetting 1e-3",
            learning: Learning {
                lead_samples: 1,
                forgetting: 1e-3,
                ..paper.clone()
            },
        },
        Variant {
            name: "inverse_model",
            description: "inverse-model law, γ = 1",
            learning: inverse.clone(),
        },
        Variant {
            name: "inverse_g05_q20",
            description: "inverse-model law, γ = 0.5, 20 Hz Q-filter",
            learning: Learning {
                law: Law::InverseModel { gamma: 0.5 },
                qfilter_hz: Some(QFILTER_HZ),
                ..inverse.clone()
            },
        },
        Variant {
            name: "arimoto",
            description: "Arimoto PD-type ILC on a model-free PD loop",
            learning: Learning {
                law: Law::Arimoto,
                ..paper.clone()
            },
        },
        Variant {
            name: "norm_optimal",
            description: "norm-optimal law, default weights (q = 1, r = 1e-16, s = 0)",
            learning: Learning {
                law: Law::NormOptimal(NormOptimalSpec::default()),
                ..paper
            },
        },
    ]
}

/// The figures of one contender.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// The contender.
    pub variant: Variant,
    /// How the run ended.
    pub status: Status,
    /// (k, RMS error at k) for every checkpoint ≤ the number of iterations run, rad.
    pub rms_at: Vec<(usize, f64)>,
    /// (threshold, first k whose RMS error is below it, or `None` = never).
    pub reaches: Vec<(f64, Option<usize>)>,
    /// The iteration with the smallest RMS error and that error, rad.
    pub best: Option<(usize, f64)>,
    /// The largest growth of the RMS error over its smallest earlier value (see
    /// [`RunOutcome::max_growth`](crate::experiment::RunOutcome::max_growth)).
    pub max_growth: f64,
    /// RMS error of every iteration run, rad.
    pub rms_error: Vec<f64>,
    /// Samples of the last iteration at which the controller saturated a joint's torque, summed
    /// over the joints (0 without limits).
    pub saturated_last: u32,
}

/// Runs `variant` on `base` (whose `learning` it replaces) on a plant of `arm`, with the
/// controller's model `nominal`.
///
/// # Errors
/// The scenario does not fit the plant.
pub fn run(
    base: &ValidScenario,
    arm: &dyn PlantFactory,
    nominal: &Nominal,
    variant: &Variant,
) -> Result<Row, RunError> {
    let scenario = base.with(|s| s.learning = variant.learning.clone())?;
    let plan = scenario.plan_with(arm.info(), nominal)?;
    let outcome = checked_run::outcome_of(plan, arm, &mut |_, _| {})?;
    let rms: Vec<f64> = outcome.iterations.iter().map(|s| s.rms_error).collect();
    Ok(Row {
        variant: variant.clone(),
        status: outcome.status(),
        rms_at: CHECKPOINTS
            .iter()
            .filter(|&&k| k <= rms.len())
            .map(|&k| (k, rms[k - 1]))
            .collect(),
        reaches: THRESHOLDS
            .iter()
            .map(|&t| (t, rms.iter().position(|&e| e < t).map(|i| i + 1)))
            .collect(),
        best: outcome.best(),
        max_growth: outcome.max_growth(),
        saturated_last: outcome
            .iterations
            .last()
            .map_or(0, |s| s.saturated_samples.iter().sum()),
        rms_error: rms,
    })
}

/// The comparison: every variant of [`variants`] run on one plant (`compare.json`'s body).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// The plant's name.
    pub plant: String,
    /// One row per variant, in [`variants`]' order.
    pub laws: Vec<Row>,
}

/// Runs every variant of [`variants`] on `base` on plants of `arm` (named `plant` in the
/// result), in parallel; `on_run` is called as each run ends.
///
/// # Errors
/// The scenario does not fit the plant.
///
/// ```
/// use mj_ilc::{plant, scenario::Scenario, studies::compare};
///
/// let base = Scenario { iterations: 2, ..Default::default() }.validate()?;
/// let arm = plant::load_arm(None, base.dt)?;
/// let c = compare::run_all(&base, "nominal", &arm, &|| {})?;
/// assert_eq!(c.laws.len(), compare::variants().len());
/// // Feedback alone does not learn: its two iterations are the same run.
/// let fb = &c.laws[0];
/// assert_eq!(fb.variant.name, "feedback_only");
/// assert_eq!(fb.rms_error[0], fb.rms_error[1]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn run_all(
    base: &ValidScenario,
    plant: &str,
    arm: &dyn PlantFactory,
    on_run: &(dyn Fn() + Sync),
) -> Result<Comparison, RunError> {
    use rayon::prelude::*;
    let nominal =
        Nominal::resolve(&base.nominal, arm.info()).map_err(|e| RunError::Build(e.into()))?;
    let laws = variants()
        .par_iter()
        .map(|v| {
            let row = run(base, arm, &nominal, v);
            on_run();
            row
        })
        .collect::<Result<Vec<Row>, RunError>>()?;
    Ok(Comparison {
        plant: plant.to_string(),
        laws,
    })
}
