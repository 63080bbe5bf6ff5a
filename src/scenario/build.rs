//! Planning a run: a [`ValidScenario`] and the plant's [`ArmInfo`] become one [`RunPlan`] in one
//! fallible step, every per-joint value checked against the plant's n, the nominal model and the
//! trajectory built once.

use super::error::InvalidValue;
use super::laws::law_parts;
use super::learning::LearningOutput;
use super::nominal::{Nominal, NominalError};
use super::per_joint::{self, PerJoint};
use super::spec::NoiseSpec;
use super::validate::ValidScenario;
use crate::control::{
    AntiWindup, ControllerError, DobIlc, DobIlcParts, LearningOptions, LimitsError, TorqueLimits,
};
use crate::disturbance::Disturbance;
use crate::dynamics::NominalModel;
use crate::experiment::{Noise, RunSetup};
use crate::plant::{ArmInfo, PlantOptions};
use crate::trajectory::Trajectory;

/// Everything a run of a scenario on one plant needs, built once: the pieces the loop of
/// [`crate::experiment::run`] takes, and what the checks around it need.
#[derive(Debug)]
pub struct RunPlan {
    /// The controller, starting from d̂ = 0.
    pub controller: DobIlc,
    /// Iterations, steps, the initial state, d(t) and the noise.
    pub setup: RunSetup,
    /// A second instance of the controller's model (for the d̂ check and the report's figures).
    pub nominal: Box<dyn NominalModel>,
    /// Which model the controller holds; `None` for one given in code
    /// ([`ValidScenario::plan_with_model`]).
    pub nominal_source: Option<Nominal>,
    /// q_d(t).
    pub trajectory: Trajectory,
    /// How the plant is to be made (its motors' limits on or off).
    pub plant: PlantOptions,
}

/// Why a scenario cannot be planned on a plant.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BuildError {
    /// The nominal model could not be built for this plant.
    #[error(transparent)]
    Nominal(#[from] NominalError),
    /// A scenario value does not fit the plant (a per-joint array of another length, a
    /// trajectory outside a joint's range).
    #[error(transparent)]
    Value(#[from] InvalidValue),
    /// The controller's parts do not fit together.
    #[error("the controller: {0}")]
    Controller(#[from] ControllerError),
    /// A nominal model given in code has other joints than the plant.
    #[error("the nominal model has {nominal} joints, the plant {plant}")]
    Joints {
        /// The model's n.
        nominal: usize,
        /// The plant's n.
        plant: usize,
    },
}

impl ValidScenario {
    /// The plan of this scenario on the arm `arm`: the controller with the nominal model
    /// [`Nominal::resolve`] decides, the setup, the trajectory.
    ///
    /// # Errors
    /// The nominal model cannot be built; a per-joint value that is not the plant's n long; a
    /// trajectory that leaves a joint's range.
    pub fn plan(&self, arm: &ArmInfo) -> Result<RunPlan, BuildError> {
        self.plan_with(arm, &Nominal::resolve(&self.nominal, arm)?)
    }

    /// As [`ValidScenario::plan`], with the controller's model `nominal` decided already (a
    /// study that runs one scenario on many plants decides it once, on the scenario's own).
    ///
    /// # Errors
    /// As [`ValidScenario::plan`].
    pub fn plan_with(&self, arm: &ArmInfo, nominal: &Nominal) -> Result<RunPlan, BuildError> {
        self.plan_on(arm, nominal.model()?, Some(nominal.clone()))
    }

    /// As [`ValidScenario::plan`], with the controller's model `nominal` given in code (it must
    /// have the plant's joints, and copy itself: [`NominalModel::try_clone_box`]).
    ///
    /// # Errors
    /// As [`ValidScenario::plan`]; a model of other joints, or one that cannot be copied.
    pub fn plan_with_model(
        &self,
        arm: &ArmInfo,
        nominal: Box<dyn NominalModel>,
    ) -> Result<RunPlan, BuildError> {
        self.plan_on(arm, nominal, None)
    }

    fn plan_on(
        &self,
        arm: &ArmInfo,
        nominal: Box<dyn NominalModel>,
        source: Option<Nominal>,
    ) -> Result<RunPlan, BuildError> {
        let n = arm.dof();
        if nominal.dof() != n {
            return Err(BuildError::Joints {
                nominal: nominal.dof(),
                plant: n,
            });
        }
        let copy = nominal.try_clone_box().ok_or_else(|| InvalidValue {
            key: "nominal".into(),
            value: "a model given in code".into(),
            expected: "a nominal model that can be copied (NominalModel::try_clone_box)".into(),
        })?;
        // In the order a reader fixes them: the gains, the motion, the limits, the start, the
        // ranges.
        for (key, gain) in self.gains.each() {
            gain.resolve(key, n)?;
        }
        let trajectory = self.trajectory(n)?;
        let controller = self.controller(nominal, &trajectory)?;
        let setup = self.setup(n, &trajectory)?;
        check_joint_ranges(self, arm, &trajectory)?;
        Ok(RunPlan {
            controller,
            setup,
            nominal: copy,
            nominal_source: source,
            trajectory,
            plant: PlantOptions {
                motor_limits: self.limits.from_models,
                servos: self.learning.output == LearningOutput::Reference,
            },
        })
    }

    /// The desired trajectory for `n` joints: the Fourier series of `trajectory.fourier` if
    /// given, else rest to rest; the error names a missing or wrong-length `trajectory.start`
    /// or `trajectory.travel`, or a `trajectory.fourier` list that is not n long.
    ///
    /// # Errors
    /// `trajectory.start` or `trajectory.travel` missing (for n ≠ 2) or not n long; with
    /// `trajectory.fourier`, its `offset`, `sine` or `cosine` not n long.
    pub fn trajectory(&self, n: usize) -> Result<Trajectory, InvalidValue> {
        let t = &self.trajectory;
        if let Some(fourier) = &t.fourier {
            return Ok(Trajectory::fourier(t.duration, fourier.series(n)?));
        }
        let pick = |key: &str, v: &Option<Vec<f64>>, paper: [f64; 2]| match v {
            Some(v) => per_joint::check_len(key, v, n).map(|()| v.clone()),
            None if n == 2 => Ok(paper.to_vec()),
            None => Err(InvalidValue {
                key: key.into(),
                value: "missing".into(),
                expected: format!(
                    "{n} numbers (rad), one per joint: the paper's default is for 2 joints only \
                     (analysis::arm_defaults::fill decides one for an arm, as the command line \
                     does)"
                ),
            }),
        };
        let start = pick("trajectory.start", &t.start, Trajectory::PAPER_START)?;
        let travel = pick("trajectory.travel", &t.travel, Trajectory::PAPER_TRAVEL)?;
        Ok(Trajectory::new(t.duration, &start, &travel))
    }

    /// The disturbance for `n` joints; the error names `disturbance.sines` if it does not have n
    /// lists.
    ///
    /// # Errors
    /// `disturbance.sines` without n lists.
    pub fn disturbance(&self, n: usize) -> Result<Disturbance, InvalidValue> {
        let joints = match &self.disturbance.sines {
            Some(lists) if lists.len() != n => {
                return Err(InvalidValue {
                    key: "disturbance.sines".into(),
                    value: format!("{} list(s)", lists.len()),
                    expected: format!("{n} lists of terms, one per joint"),
                })
            }
            Some(lists) => lists.clone(),
            None => Disturbance::paper(n).joints,
        };
        Ok(Disturbance {
            scale: self.disturbance.scale,
            joints,
        })
    }

    /// The controller for the `nominal` model along `trajectory`: law (16) with the scenario's
    /// gains, learning law and limits.
    fn controller(
        &self,
        nominal: Box<dyn NominalModel>,
        trajectory: &Trajectory,
    ) -> Result<DobIlc, BuildError> {
        let l = &self.learning;
        let mut gains = self.gains.clone();
        if l.output == LearningOutput::Reference && gains.eta.is_none() {
            gains.eta = Some(gains.reference_eta());
        }
        let parts = law_parts(&l.law, &gains, nominal.as_ref(), trajectory, self.dt)?;
        let limits = self.torque_limits(nominal.as_ref())?;
        if limits.is_none() && l.anti_windup != AntiWindup::None {
            return Err(InvalidValue {
                key: "learning.anti_windup".into(),
                value: l.anti_windup.as_str().into(),
                expected: "\"none\" for a controller without torque limits (give limits.tau_max, \
                           or a nominal model with motor limits)"
                    .into(),
            }
            .into());
        }
        Ok(DobIlc::new(DobIlcParts {
            model: nominal,
            feedback: parts.feedback,
            feedforward: parts.feedforward,
            law: parts.law,
            options: LearningOptions {
                lead_samples: l.lead_samples,
                qfilter_hz: l.qfilter_hz,
                forgetting: l.forgetting,
            },
            trajectory: trajectory.clone(),
            dt: self.dt,
            limits: limits.map(|limits| (limits, l.anti_windup)),
        })
        .map(|c| match l.output {
            LearningOutput::Torque => c,
            LearningOutput::Reference => c.with_reference_output(),
        })?)
    }

    /// The limits the controller saturates at for the `nominal` model: `limits.tau_max` if
    /// given, else the nominal model's motor limits if `limits.from_models`, else none.
    fn torque_limits(
        &self,
        nominal: &dyn NominalModel,
    ) -> Result<Option<TorqueLimits>, InvalidValue> {
        let key = "limits.tau_max";
        let bad = |e: LimitsError| InvalidValue {
            key: key.into(),
            value: format!("{}", e.upper),
            expected: "a finite torque > 0 (N·m)".into(),
        };
        match (&self.limits.tau_max, nominal.torque_limits()) {
            (Some(max), _) => {
                let max = PerJoint::resolve(max, key, nominal.dof())?;
                TorqueLimits::symmetric(&max).map(Some).map_err(bad)
            }
            (None, Some(ranges)) if self.limits.from_models => TorqueLimits::new(ranges)
                .map(Some)
                .map_err(|e| InvalidValue {
                    key: "nominal.model".into(),
                    value: format!("joint {} limits [{}, {}]", e.joint + 1, e.lower, e.upper),
                    expected: "motor limits with lower < 0 < upper".into(),
                }),
            _ => Ok(None),
        }
    }

    /// The loop's setup for `n` joints: iterations, steps, q(0) = q_d(0) + offset, q̇(0) = q̇_d(0),
    /// d(t) and the noise.
    fn setup(&self, n: usize, trajectory: &Trajectory) -> Result<RunSetup, InvalidValue> {
        let start = trajectory.at(0.0);
        let mut q0: Vec<f64> = start.q.iter().copied().collect();
        if let Some(offset) = &self.initial_offset {
            per_joint::check_len("initial_offset", offset, n)?;
            for (q, o) in q0.iter_mut().zip(offset) {
                *q += o;
            }
        }
        Ok(RunSetup {
            iterations: self.iterations,
            steps: self.steps(),
            q0,
            qd0: start.qd.iter().copied().collect(),
            disturbance: self.disturbance(n)?,
            noise: self.noise.as_ref().map(noise).transpose()?,
        })
    }
}

/// The desired trajectory must stay inside every limited joint's range, sampled at the control
/// period.
fn check_joint_ranges(
    scenario: &ValidScenario,
    arm: &ArmInfo,
    trajectory: &Trajectory,
) -> Result<(), InvalidValue> {
    if arm.joints.iter().all(|j| j.range.is_none()) {
        return Ok(());
    }
    for i in 0..=scenario.steps() {
        let t = i as f64 * scenario.dt;
        let q = trajectory.at(t).q;
        for (j, joint) in arm.joints.iter().enumerate() {
            if let Some([lo, hi]) = joint.range {
                if !(lo..=hi).contains(&q[j]) {
                    return Err(InvalidValue {
                        key: "trajectory".into(),
                        value: format!("q_d{} = {:.6} rad at t = {t} s", j + 1, q[j]),
                        expected: format!(
                            "a motion inside joint {}'s range [{lo}, {hi}] of the plant model",
                            j + 1
                        ),
                    });
                }
            }
        }
    }
    Ok(())
}

/// The noise generator of `spec`; an error, never a silently noiseless run, if it has no seed or
/// a bad deviation.
fn noise(spec: &NoiseSpec) -> Result<Noise, InvalidValue> {
    let seed = spec.seed.ok_or_else(|| InvalidValue {
        key: "noise.seed".into(),
        value: "missing".into(),
        expected: "a whole number >= 0: noisy runs must be reproducible".into(),
    })?;
    Noise::new(spec.q_std, spec.qd_std, seed).ok_or_else(|| InvalidValue {
        key: "noise".into(),
        value: format!("q_std {}, qd_std {}", spec.q_std, spec.qd_std),
        expected: "finite standard deviations >= 0".into(),
    })
}
