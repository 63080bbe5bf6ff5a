//! One trial at a time, as on a robot: [`play`] runs one trial of law (16) with a given d̂ on a
//! plant and returns what a robot would log; [`learn`] makes one learning step from such a log,
//! a pure function of the scenario, the log, the d̂ the trial ran with and what the law carried
//! from the step that made it ([`Previous`]). Alternating them
//! gives the in-process run, trial by trial, to the bit: the log holds the same q and q̇ the
//! controller read, and the step replays them through the same controller.

use nalgebra::DMatrix;
use serde::Serialize;

use super::checked_run::RunError;
use crate::analysis::lifted::{predict_next_trial, NextTrial};
use crate::control::{Controller, DobIlc, EstimateShape};
use crate::experiment::{self, IterationStats, Trace};
use crate::plant::{ArmInfo, PlantFactory};
use crate::scenario::ValidScenario;

/// Why a trial could not be played, or learned from.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TrialError {
    /// The scenario cannot run on the plant.
    #[error(transparent)]
    Run(#[from] RunError),
    /// The d̂ given does not fit the scenario.
    #[error("{file}: {source}")]
    Feedforward {
        /// Which d̂: the file's name as the caller gave it.
        file: String,
        /// How it differs.
        #[source]
        source: EstimateShape,
    },
    /// The log does not have the scenario's joints and samples.
    #[error(
        "the log has {found_joints} joints × {found_samples} samples; the scenario has \
         {joints} × {samples}"
    )]
    LogShape {
        /// The scenario's n.
        joints: usize,
        /// The scenario's N + 1.
        samples: usize,
        /// The log's n.
        found_joints: usize,
        /// The log's samples.
        found_samples: usize,
    },
    /// The law carries state from one trial to the next, and the previous step's was not given.
    #[error(
        "learning.law {law} carries its state from one learning step to the next in the account \
         the step wrote beside its feed-forward; give the account of the step that wrote {file}"
    )]
    CarryMissing {
        /// The law.
        law: &'static str,
        /// The previous feed-forward, as the caller named it.
        file: String,
    },
    /// What the previous step's law carried cannot be taken up by this one.
    #[error("the account beside {file}: {source}")]
    Carry {
        /// The previous feed-forward, as the caller named it.
        file: String,
        /// Why.
        #[source]
        source: crate::control::LearningError,
    },
    /// The scenario adds measurement noise, which a trial's log already has.
    #[error(
        "noise: a trial's log holds what the robot measured, noise and all; give a scenario \
         without noise"
    )]
    Noise,
    /// The law could not make the step.
    #[error("the learning step failed: {0}")]
    Learning(#[from] crate::control::LearningError),
}

/// One trial's record and figures.
#[derive(Debug, Clone)]
pub struct Played {
    /// The trial's figures (k = 1: a trial knows no other).
    pub stats: IterationStats,
    /// Its trace: t, q, q̇, τ and the rest, one sample per column.
    pub trace: Trace,
}

/// Plays one trial of `scenario` on a plant of `arm`: law (16) with the learned `dhat` (one
/// column per sample; `None`: d̂ = 0, the first trial), as the in-process run plays iteration k
/// with the d̂ learned from k − 1. `label` names `dhat` in errors.
///
/// # Errors
/// The scenario does not fit the plant; `dhat` is not n × (N + 1); noise is set; the plant was
/// lost.
pub fn play(
    scenario: &ValidScenario,
    arm: &dyn PlantFactory,
    dhat: Option<(&DMatrix<f64>, &str)>,
) -> Result<Played, TrialError> {
    if scenario.noise.is_some() {
        return Err(TrialError::Noise);
    }
    let one = scenario
        .with(|s| s.iterations = 1)
        .map_err(RunError::from)?;
    let mut plan = one.plan(arm.info()).map_err(RunError::from)?;
    if let Some((dhat, label)) = dhat {
        plan.controller
            .set_estimate(dhat)
            .map_err(|source| TrialError::Feedforward {
                file: label.to_string(),
                source,
            })?;
    }
    let mut plant = arm.plant(plan.plant).map_err(RunError::from)?;
    let mut played = None;
    experiment::run(
        plant.as_mut(),
        &mut plan.controller,
        &plan.setup,
        &mut |stats, trace| played = Some((stats.clone(), trace.clone())),
    )
    .map_err(RunError::from)?;
    let (stats, trace) = played.ok_or(TrialError::LogShape {
        joints: arm.info().dof(),
        samples: scenario.steps() + 1,
        found_joints: 0,
        found_samples: 0,
    })?;
    Ok(Played { stats, trace })
}

/// The trial a learning step learns from was played with this: the feed-forward, and what the
/// law carried after the step that made it.
#[derive(Debug, Clone, Copy)]
pub struct Previous<'a> {
    /// d̂ the trial ran with, one column per sample, N·m.
    pub dhat: &'a DMatrix<f64>,
    /// Its name in errors (the file's, as the caller gave it).
    pub label: &'a str,
    /// What the law carried after the step that made `dhat` ([`Step::carried`]); required
    /// for a law that carries anything.
    pub carried: Option<&'a serde_json::Value>,
}

/// What one learning step gives.
#[derive(Debug, Clone)]
pub struct Step {
    /// d̂ for the next trial, one column per sample, N·m.
    pub dhat: DMatrix<f64>,
    /// The logged trial's figures, as the controller sees them (its τ is the controller's, which
    /// may differ from the log's if the robot changed it).
    pub trial: IterationStats,
    /// The next trial predicted along this one ([`predict_next_trial`]), or why it could not be.
    pub predicted: Predicted,
    /// The controller's torque limits [lower, upper] per joint, N·m; `None`: unlimited.
    pub limits: Option<Vec<[f64; 2]>>,
    /// The safety gate's verdict on the step.
    pub gate: Gate,
    /// What the law carries to the next step besides d̂ (its [`Previous::carried`] then);
    /// `None` for a law that carries nothing.
    pub carried: Option<serde_json::Value>,
    /// A change the law made to itself with this step, in one line (the norm-optimal law
    /// switching to its robust weight).
    pub notice: Option<String>,
}

/// The next trial as predicted, or why it could not be.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Predicted {
    /// The prediction.
    Trial(NextTrial),
    /// The loop could not be linearised along the trial (the error's words).
    Unpredictable {
        /// Why.
        reason: String,
    },
}

impl Predicted {
    /// The prediction, if there is one.
    pub fn trial(&self) -> Option<&NextTrial> {
        match self {
            Predicted::Trial(t) => Some(t),
            Predicted::Unpredictable { .. } => None,
        }
    }
}

/// The predicted RMS error may be at most this many times the trial's measured one: a step
/// predicted to make the tracking worse than that is refused.
pub const GATE_GROWTH: f64 = 2.0;

/// The safety gate's verdict: what it refuses in a step, one line each (empty: it passes).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Gate {
    /// Why the step is refused: a joint whose predicted peak torque exceeds its limit (naming
    /// the limit and the excess), a predicted RMS error above [`GATE_GROWTH`] × the measured one,
    /// or a next trial that could not be predicted.
    pub refusals: Vec<String>,
}

impl Gate {
    /// Whether the step may be flown.
    pub fn passes(&self) -> bool {
        self.refusals.is_empty()
    }

    /// The verdict on `predicted` against the `limits` and the trial's `measured` RMS error.
    pub fn of(predicted: &Predicted, limits: Option<&[[f64; 2]]>, measured: f64) -> Gate {
        let number = crate::format::number;
        let p = match predicted {
            Predicted::Trial(p) => p,
            Predicted::Unpredictable { reason: why } => {
                return Gate {
                    refusals: vec![format!("the next trial could not be predicted: {why}")],
                }
            }
        };
        let mut refusals = Vec::new();
        for (j, [lo, hi]) in limits.unwrap_or_default().iter().enumerate() {
            let [min, max] = p.torque_range[j];
            let (peak, limit, excess) = if max - hi >= lo - min {
                (max, *hi, max - hi)
            } else {
                (min, *lo, lo - min)
            };
            if excess > 0.0 {
                refusals.push(format!(
                    "joint {}: predicted peak torque {} N·m is beyond its limit {} N·m by {} N·m",
                    j + 1,
                    crate::format::fixed(peak, 4),
                    number(limit),
                    crate::format::fixed(excess, 4)
                ));
            }
        }
        if p.rms_error > GATE_GROWTH * measured {
            refusals.push(format!(
                "predicted RMS error {:.5e} rad is {:.3}× the trial's {:.5e} rad (at most {}×)",
                p.rms_error,
                p.rms_error / measured,
                measured,
                number(GATE_GROWTH)
            ));
        }
        Gate { refusals }
    }
}

impl Gate {
    /// The verdict on the next reference `q_ref` (n rows, one column per sample) a controller
    /// of reference output is to send: each joint's reference stays inside its range on `arm`.
    pub fn of_reference(q_ref: &DMatrix<f64>, arm: &ArmInfo) -> Gate {
        let mut refusals = Vec::new();
        for (j, joint) in arm.joints.iter().enumerate() {
            let Some([lo, hi]) = joint.range else {
                continue;
            };
            let row = q_ref.row(j);
            let (min, max) = (row.min(), row.max());
            let (at, limit, excess) = if max - hi >= lo - min {
                (max, hi, max - hi)
            } else {
                (min, lo, lo - min)
            };
            if excess > 0.0 {
                refusals.push(format!(
                    "joint {}: the next reference reaches {} rad, beyond its range's {} rad by {} \
                     rad",
                    j + 1,
                    crate::format::fixed(at, 6),
                    crate::format::number(limit),
                    crate::format::fixed(excess, 6)
                ));
            }
        }
        Gate { refusals }
    }
}

/// One learning step of `scenario`'s law on the arm `arm`: the logged trial's q and q̇ (n rows,
/// one column per sample) replayed through the controller that ran with `previous` (`None`:
/// d̂ = 0 and the law as new, the first trial), then the law's update. A pure function of its
/// inputs.
///
/// # Errors
/// The scenario does not fit the arm; the log or `previous` is not n × (N + 1); a law that
/// carries state without what it carried; noise is set; the law's update failed.
pub fn learn(
    scenario: &ValidScenario,
    arm: &ArmInfo,
    q: &DMatrix<f64>,
    qd: &DMatrix<f64>,
    previous: Option<Previous<'_>>,
) -> Result<Step, TrialError> {
    if scenario.noise.is_some() {
        return Err(TrialError::Noise);
    }
    let mut plan = scenario.plan(arm).map_err(RunError::from)?;
    let (n, samples) = (arm.dof(), scenario.steps() + 1);
    for m in [q, qd] {
        if m.shape() != (n, samples) {
            return Err(TrialError::LogShape {
                joints: n,
                samples,
                found_joints: m.nrows(),
                found_samples: m.ncols(),
            });
        }
    }
    let controller = &mut plan.controller;
    if let Some(previous) = previous {
        resume(controller, scenario, previous)?;
    }
    let mut trace = Trace::with_capacity(n, samples);
    let zeros = vec![0.0; n];
    for i in 0..samples {
        let (qi, qdi) = (q.column(i), qd.column(i));
        let cmd = controller.command(i, qi.as_slice(), qdi.as_slice());
        trace.push(
            i as f64 * scenario.dt,
            qi.as_slice(),
            qdi.as_slice(),
            cmd,
            &zeros,
        );
    }
    let trial = trace.stats(1, false);
    let ran_with = controller.estimate().clone();
    let learned = controller.end_iteration()?;
    let dhat = controller.estimate().clone();
    let limits = controller.torque_limits().map(|l| l.ranges());
    let (predicted, gate) = if controller.outputs_reference() {
        let q_ref = DMatrix::from_fn(n, samples, |j, i| {
            plan.trajectory.at(i as f64 * scenario.dt).q[j] + dhat[(j, i)]
        });
        let reason = "learning.output \"reference\": the servos are not in the nominal model, so \
                      the next trial is not predicted";
        let predicted = Predicted::Unpredictable {
            reason: reason.into(),
        };
        (predicted, Gate::of_reference(&q_ref, arm))
    } else {
        let predicted = match predict_next_trial(scenario, arm, q, qd, &ran_with, &dhat) {
            Ok(p) => Predicted::Trial(p),
            Err(e) => Predicted::Unpredictable {
                reason: e.to_string(),
            },
        };
        let gate = Gate::of(&predicted, limits.as_deref(), trial.rms_error);
        (predicted, gate)
    };
    Ok(Step {
        dhat,
        trial,
        predicted,
        limits,
        gate,
        carried: controller.learner().carried(),
        notice: learned.notice,
    })
}

/// Puts `controller` where the step that made `previous` left it: its d̂, and what its law
/// carried.
fn resume(
    controller: &mut DobIlc,
    scenario: &ValidScenario,
    previous: Previous<'_>,
) -> Result<(), TrialError> {
    let file = || previous.label.to_string();
    controller
        .set_estimate(previous.dhat)
        .map_err(|source| TrialError::Feedforward {
            file: file(),
            source,
        })?;
    if controller.learner().carried().is_some() {
        let carried = previous.carried.ok_or_else(|| TrialError::CarryMissing {
            law: scenario.learning.law.name().as_str(),
            file: file(),
        })?;
        controller
            .learner_mut()
            .restore(carried)
            .map_err(|source| TrialError::Carry {
                file: file(),
                source,
            })?;
    }
    Ok(())
}
