//! Checking a scenario: [`Scenario::validate`] is the only way to a [`ValidScenario`], the only
//! kind a run is planned from; the error names the key path of the first bad value.

use serde::Serialize;

use super::error::{check, InvalidValue};
use super::learning::{Law, LearningOutput, NormOptimalSpec};
use super::spec::{Scenario, MAX_ITERATIONS, MAX_SAMPLES};

/// A scenario whose every value has been checked ([`Scenario::validate`]): the only kind the
/// pieces of a run are built from. It reads as a [`Scenario`] (`Deref`) but cannot be changed;
/// to change a value, use [`ValidScenario::with`], or take the scenario out
/// ([`ValidScenario::into_inner`]) and validate it again.
///
/// A [`Scenario`] that has not been validated has no run plan:
///
/// ```compile_fail
/// let s = mj_ilc::scenario::Scenario { dt: -1e-3, ..Default::default() };
/// let arm = mj_ilc::plant::AnalyticArm::two_link(mj_ilc::dynamics::TwoLinkArm::PAPER, 1e-3);
/// let plan = s.plan(mj_ilc::plant::PlantFactory::info(&arm)); // `plan` is on `ValidScenario` only
/// ```
///
/// ```
/// use mj_ilc::dynamics::TwoLinkArm;
/// use mj_ilc::plant::{AnalyticArm, PlantFactory};
/// use mj_ilc::scenario::Scenario;
///
/// let bad = Scenario { dt: -1e-3, ..Default::default() };
/// assert_eq!(bad.validate().unwrap_err().key, "dt");
/// let s = Scenario::default().validate()?;
/// let arm = AnalyticArm::two_link(TwoLinkArm::PAPER, s.dt);
/// assert_eq!(s.plan(arm.info())?.setup.steps, 4000);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(transparent)]
pub struct ValidScenario(Scenario);

impl std::ops::Deref for ValidScenario {
    type Target = Scenario;

    fn deref(&self) -> &Scenario {
        &self.0
    }
}

impl Default for ValidScenario {
    /// The paper's scenario.
    fn default() -> Self {
        Scenario::default()
            .validate()
            .expect("the paper's scenario is valid (tested)")
    }
}

impl Scenario {
    /// Checks every value and returns the scenario as a [`ValidScenario`]; the error names the key
    /// path of the first bad value. Per-joint arrays are checked against n later, once the plant
    /// is known ([`ValidScenario::plan`]).
    ///
    /// # Errors
    /// The first value out of range, by key path.
    pub fn validate(self) -> Result<ValidScenario, InvalidValue> {
        self.check_values()?;
        Ok(ValidScenario(self))
    }
}

impl ValidScenario {
    /// The scenario, to change and validate again.
    pub fn into_inner(self) -> Scenario {
        self.0
    }

    /// A copy with `change` applied, validated again.
    ///
    /// # Errors
    /// The changed scenario has a value out of range.
    pub fn with(&self, change: impl FnOnce(&mut Scenario)) -> Result<ValidScenario, InvalidValue> {
        let mut s = self.0.clone();
        change(&mut s);
        s.validate()
    }

    /// A copy whose plant and nominal model paths are absolute (those that exist), so that the
    /// scenario written into a result re-runs from any folder.
    ///
    /// # Errors
    /// As [`ValidScenario::with`] (the paths alone change, so in practice none).
    pub fn with_absolute_model_paths(&self) -> Result<ValidScenario, InvalidValue> {
        self.with(|s| {
            for p in [&mut s.plant.model, &mut s.nominal.model]
                .into_iter()
                .flatten()
            {
                if let Ok(abs) = std::fs::canonicalize(&*p) {
                    *p = abs;
                }
            }
        })
    }

    /// How a run of this scenario is named in figure titles and the report page: the file it
    /// came from (`config`, or the paper's scenario) and the plant.
    pub fn run_label(&self, config: Option<&std::path::Path>) -> String {
        let file_name = |p: &std::path::Path| {
            p.file_name().map_or_else(
                || p.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            )
        };
        let scenario_name = config.map_or_else(|| "paper's scenario".to_string(), file_name);
        let plant = match (&self.plant.socket, &self.plant.model) {
            (Some(address), _) => address.to_string(),
            (None, Some(p)) => file_name(p),
            (None, None) => "built-in two_link.xml".to_string(),
        };
        format!("{scenario_name}, plant {plant}")
    }
}

/// Most joints `plant.joints` may name (far beyond any arm).
pub const MAX_CHAIN_JOINTS: usize = 1000;

impl Scenario {
    /// Every check of [`Scenario::validate`].
    fn check_values(&self) -> Result<(), InvalidValue> {
        self.check_joint_names()?;
        self.check_socket()?;
        self.check_numbers()?;
        self.check_horizon()?;
        if let Some(fourier) = &self.trajectory.fourier {
            fourier.check(&self.trajectory, self.dt)?;
        }
        self.check_disturbance()?;
        self.validate_learning()?;
        self.validate_noise()
    }

    /// `plant.joints`: 1 to [`MAX_CHAIN_JOINTS`] names, none empty.
    fn check_joint_names(&self) -> Result<(), InvalidValue> {
        let Some(names) = &self.plant.joints else {
            return Ok(());
        };
        let bad = |key: String, value: String, expected: &str| InvalidValue {
            key,
            value,
            expected: expected.into(),
        };
        if names.is_empty() || names.len() > MAX_CHAIN_JOINTS {
            return Err(bad(
                "plant.joints".into(),
                format!("{} name(s)", names.len()),
                &format!("1 to {MAX_CHAIN_JOINTS} joint names, base to tip (null: every joint)"),
            ));
        }
        match names.iter().position(|n| n.trim().is_empty()) {
            Some(j) => Err(bad(
                format!("plant.joints[{j}]"),
                format!("{:?}", names[j]),
                "a joint's name in the model",
            )),
            None => Ok(()),
        }
    }

    /// `plant.socket`: with `nominal.model` and without `plant.model`; `plant.timeout` a
    /// timeout, and only with a socket.
    fn check_socket(&self) -> Result<(), InvalidValue> {
        let bad = |key: &str, value: String, expected: &str| InvalidValue {
            key: key.into(),
            value,
            expected: expected.into(),
        };
        if let Some(t) = self.plant.timeout {
            if self.plant.socket.is_none() {
                return Err(bad(
                    "plant.timeout",
                    crate::format::number(t),
                    "no timeout without plant.socket (only a plant in another process is waited for)",
                ));
            }
            if crate::plant::socket::timeout_of(t).is_none() {
                return Err(bad(
                    "plant.timeout",
                    crate::format::number(t),
                    "a number of seconds > 0 and at most 86400",
                ));
            }
        }
        let Some(address) = &self.plant.socket else {
            return Ok(());
        };
        if let Some(model) = &self.plant.model {
            return Err(bad(
                "plant.model",
                model.display().to_string(),
                &format!("null with plant.socket {address} (the plant is the one served there)"),
            ));
        }
        if self.nominal.model.is_none() {
            return Err(bad(
                "nominal.model",
                "null".into(),
                &format!(
                    "a model file with plant.socket {address}: an MJCF, URDF or .json chain of the \
                     plant's joints (all the tool knows of a plant in another process)"
                ),
            ));
        }
        Ok(())
    }

    /// The positive numbers, the gains, the limits and the trajectory's angles.
    fn check_numbers(&self) -> Result<(), InvalidValue> {
        let positive = [
            ("nominal.m1", self.nominal.m1),
            ("nominal.m2", self.nominal.m2),
            ("nominal.l1", self.nominal.l1),
            ("nominal.l2", self.nominal.l2),
            ("trajectory.duration", self.trajectory.duration),
            ("dt", self.dt),
        ];
        for (key, v) in positive {
            check(key, v, v.is_finite() && v > 0.0, "a finite number > 0")?;
        }
        for (key, gain) in self.gains.each() {
            gain.check(key, |v| v.is_finite() && v > 0.0, "a finite number > 0")?;
        }
        if let Some(t) = &self.limits.tau_max {
            t.check(
                "limits.tau_max",
                |v| v.is_finite() && v > 0.0,
                "a finite torque > 0 (N·m)",
            )?;
        }
        for (key, v) in [
            ("trajectory.start", &self.trajectory.start),
            ("trajectory.travel", &self.trajectory.travel),
        ] {
            for (j, x) in v.iter().flatten().enumerate() {
                check(
                    &format!("{key}[{j}]"),
                    *x,
                    x.is_finite(),
                    "a finite angle (rad)",
                )?;
            }
        }
        check(
            "nominal.g",
            self.nominal.g,
            self.nominal.g.is_finite() && self.nominal.g >= 0.0,
            "a finite number >= 0",
        )
    }

    /// The period, the horizon, the iterations and the initial offset.
    fn check_horizon(&self) -> Result<(), InvalidValue> {
        check("dt", self.dt, self.dt <= 0.1, "at most 0.1 s")?;
        let steps = self.trajectory.duration / self.dt;
        check(
            "trajectory.duration",
            self.trajectory.duration,
            steps.round() <= MAX_SAMPLES as f64,
            &format!(
                "at most {MAX_SAMPLES} steps of dt ({} s at dt = {} s)",
                crate::format::number(MAX_SAMPLES as f64 * self.dt),
                crate::format::number(self.dt)
            ),
        )?;
        check(
            "trajectory.duration",
            self.trajectory.duration,
            (steps - steps.round()).abs() < 1e-6 && steps.round() >= 1.0,
            &format!(
                "a whole multiple of dt = {} s",
                crate::format::number(self.dt)
            ),
        )?;
        if self.iterations == 0 || self.iterations > MAX_ITERATIONS {
            return Err(InvalidValue {
                key: "iterations".into(),
                value: self.iterations.to_string(),
                expected: format!("a whole number from 1 to {MAX_ITERATIONS}"),
            });
        }
        for (j, v) in self.initial_offset.iter().flatten().enumerate() {
            check(
                &format!("initial_offset[{j}]"),
                *v,
                v.is_finite() && v.abs() <= std::f64::consts::PI,
                "a finite angle within ±π rad",
            )?;
        }
        Ok(())
    }

    /// d(t)'s scale and terms.
    fn check_disturbance(&self) -> Result<(), InvalidValue> {
        check(
            "disturbance.scale",
            self.disturbance.scale,
            self.disturbance.scale.is_finite(),
            "a finite number",
        )?;
        if let Some(joints) = &self.disturbance.sines {
            for (j, terms) in joints.iter().enumerate() {
                for (n, s) in terms.iter().enumerate() {
                    let at = format!("disturbance.sines[{j}][{n}]");
                    check(
                        &format!("{at}.amplitude"),
                        s.amplitude,
                        s.amplitude.is_finite(),
                        "a finite number (N·m)",
                    )?;
                    check(
                        &format!("{at}.frequency_hz"),
                        s.frequency_hz,
                        s.frequency_hz.is_finite() && s.frequency_hz >= 0.0,
                        "a finite frequency >= 0 Hz",
                    )?;
                    check(
                        &format!("{at}.phase"),
                        s.phase,
                        s.phase.is_finite(),
                        "a finite phase (rad)",
                    )?;
                }
            }
        }
        Ok(())
    }

    fn validate_learning(&self) -> Result<(), InvalidValue> {
        let l = &self.learning;
        let steps = self.steps();
        if l.lead_samples > steps {
            return Err(InvalidValue {
                key: "learning.lead_samples".into(),
                value: l.lead_samples.to_string(),
                expected: format!("a whole number of samples from 0 to N = {steps}"),
            });
        }
        if let Some(f) = l.qfilter_hz {
            let nyquist = 0.5 / self.dt;
            check(
                "learning.qfilter_hz",
                f,
                f.is_finite() && f > 0.0 && f < nyquist,
                &format!("a cutoff in (0, {nyquist}) Hz (below the Nyquist frequency 1/(2 dt))"),
            )?;
        }
        check(
            "learning.forgetting",
            l.forgetting,
            l.forgetting.is_finite() && (0.0..1.0).contains(&l.forgetting),
            "a factor in [0, 1)",
        )?;
        if let Law::InverseModel { gamma } = l.law {
            check(
                "learning.gamma",
                gamma,
                gamma.is_finite() && gamma > 0.0 && gamma <= 1.0,
                "a gain in (0, 1]",
            )?;
        }
        if let Law::NormOptimal(spec) = &l.law {
            self.validate_norm_optimal(spec)?;
        }
        if l.output == LearningOutput::Reference {
            self.validate_reference_output()?;
        }
        Ok(())
    }

    /// What a controller that sends a position reference does not combine with: a law that
    /// learns a torque through the nominal model, or torque limits and what learning does at
    /// them (the servos' forces are the plant's).
    fn validate_reference_output(&self) -> Result<(), InvalidValue> {
        let l = &self.learning;
        let why = "with \"output\": \"reference\" (the servos track q_d + Δq; the law learns Δq \
                   from the errors alone)";
        let refuse = |key: &str, value: String, expected: &str| InvalidValue {
            key: key.into(),
            value,
            expected: format!("{expected} {why}"),
        };
        match l.law {
            Law::Paper | Law::Arimoto | Law::FeedbackOnly => {}
            _ => {
                return Err(refuse(
                    "learning.law",
                    l.law.name().as_str().into(),
                    "paper, arimoto or feedback_only",
                ))
            }
        }
        if l.anti_windup != crate::control::AntiWindup::None {
            return Err(refuse(
                "learning.anti_windup",
                l.anti_windup.as_str().into(),
                "\"none\"",
            ));
        }
        if self.limits.tau_max.is_some() {
            return Err(refuse("limits.tau_max", "a torque".into(), "null"));
        }
        Ok(())
    }

    /// The weights, and the options the norm-optimal law does not combine with: its Δ is the
    /// minimiser for d̂ + Δ at the sample it is applied at, so a lead, forgetting or a Q-filter
    /// after it would only move it off the minimum (the weight r is its own filter).
    fn validate_norm_optimal(&self, spec: &NormOptimalSpec) -> Result<(), InvalidValue> {
        spec.q.check(
            "learning.norm_optimal.q",
            |v| v.is_finite() && v > 0.0,
            "a finite weight > 0 (1/rad²)",
        )?;
        for (key, w) in [
            ("learning.norm_optimal.r", &spec.r),
            ("learning.norm_optimal.s", &spec.s),
            ("learning.norm_optimal.s_robust", &spec.s_robust),
        ] {
            w.check(
                key,
                |v| v.is_finite() && v >= 0.0,
                "a finite weight >= 0 (1/(N·m)²)",
            )?;
        }
        if let Some(m) = spec.mismatch_limit {
            if !(m.is_finite() && m > 1.0) {
                return Err(InvalidValue {
                    key: "learning.norm_optimal.mismatch_limit".into(),
                    value: crate::format::number(m),
                    expected: "a finite number > 1, or null (never switch to s_robust)".into(),
                });
            }
        }
        let l = &self.learning;
        let refuse = |key: &str, value: String, why: &str| InvalidValue {
            key: key.into(),
            value,
            expected: format!(
                "{why} with \"law\": \"norm_optimal\" (its update already is the \
                 minimiser over the whole iteration)"
            ),
        };
        if l.lead_samples != 0 {
            return Err(refuse(
                "learning.lead_samples",
                l.lead_samples.to_string(),
                "0",
            ));
        }
        if let Some(f) = l.qfilter_hz {
            return Err(refuse(
                "learning.qfilter_hz",
                crate::format::number(f),
                "no Q-filter (null; the weight r smooths the update)",
            ));
        }
        if l.forgetting != 0.0 {
            return Err(refuse(
                "learning.forgetting",
                crate::format::number(l.forgetting),
                "0",
            ));
        }
        Ok(())
    }

    fn validate_noise(&self) -> Result<(), InvalidValue> {
        let Some(n) = &self.noise else {
            return Ok(());
        };
        for (key, v, unit) in [
            ("noise.q_std", n.q_std, "rad"),
            ("noise.qd_std", n.qd_std, "rad/s"),
        ] {
            check(
                key,
                v,
                v.is_finite() && v >= 0.0,
                &format!("a finite standard deviation >= 0 {unit}"),
            )?;
        }
        if n.seed.is_none() {
            return Err(InvalidValue {
                key: "noise.seed".into(),
                value: "missing".into(),
                expected: "a whole number >= 0: noisy runs must be reproducible".into(),
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{NoiseSpec, PerJoint, TrajectorySpec};

    #[test]
    fn empty_object_is_the_paper_scenario() {
        let s: Scenario = serde_json::from_str("{}").unwrap();
        assert_eq!(s, Scenario::default());
        assert_eq!(s.steps(), 4000);
        s.validate().unwrap();
    }

    #[test]
    fn bad_gain_names_its_key() {
        let mut s = Scenario::default();
        s.gains.eta = Some(PerJoint::One(f64::NAN));
        assert_eq!(s.validate().unwrap_err().key, "gains.eta");
    }

    /// Regression: a noise spec without a seed made the setup silently noiseless when the
    /// scenario was built in code (the file path validated it); now no scenario without a seed
    /// becomes a [`ValidScenario`], the only kind the setup is built from.
    #[test]
    fn noise_without_seed_is_an_error_not_silence() {
        let s = Scenario {
            noise: Some(NoiseSpec {
                q_std: 1e-5,
                qd_std: 0.0,
                seed: None,
            }),
            ..Scenario::default()
        };
        assert_eq!(s.validate().unwrap_err().key, "noise.seed");
    }

    #[test]
    fn duration_must_be_a_multiple_of_dt() {
        let s = Scenario {
            trajectory: TrajectorySpec {
                duration: 1.0005,
                ..TrajectorySpec::default()
            },
            ..Scenario::default()
        };
        assert_eq!(s.validate().unwrap_err().key, "trajectory.duration");
    }
}
