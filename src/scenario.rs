//! Everything a run needs: [`Scenario`], the serde type of a scenario file, and
//! [`ValidScenario`], the checked scenario the pieces of a run are built from.
//!
//! Every key has the paper's value as its default, so `{}` is the paper's scenario. Unknown keys
//! are rejected. [`Scenario::validate`] names the key path of the first bad value and is the only
//! way to a [`ValidScenario`]; once the plant (and so n) is known,
//! [`ValidScenario::controller`] and [`ValidScenario::setup`] check every per-joint array against
//! n and build what the loop of [`crate::experiment`] takes.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::control::{
    DobIlc, FeedbackForm, FeedbackLaw, Feedforward, Gains, InverseModelLaw, LearningLaw,
    LearningOptions, LimitsError, NoLearning, NormOptimalLaw, NormOptimalWeights, PaperLaw,
    TorqueLimits,
};
use crate::disturbance::{Disturbance, Sine};
use crate::dynamics::{ArmParams, NominalModel};
use crate::experiment::{Noise, RunSetup};
use crate::trajectory::Trajectory;

mod learning;
mod nominal;
mod per_joint;

pub use crate::control::AntiWindup;
pub use learning::{Law, LawName, Learning, NormOptimalSpec};
pub use nominal::NominalError;
pub use per_joint::PerJoint;

/// A scenario value that is out of range; names the key path, the value and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key} = {value}: expected {expected}")]
pub struct InvalidValue {
    /// Key path, e.g. `gains.eta`.
    pub key: String,
    /// The offending value, as written.
    pub value: String,
    /// What is allowed.
    pub expected: String,
}

/// Why a scenario file could not be used. Every variant names the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file cannot be read.
    #[error("{path}: cannot read the scenario file: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not JSON, or a key is unknown or of the wrong type.
    #[error("{path}: {key}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// Key path of the problem (`.` for the top level), e.g. `gains.eta`.
        key: String,
        /// What is wrong and what is expected.
        message: String,
    },
    /// A value is out of range.
    #[error("{path}: {invalid}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The key, value and allowed range.
        invalid: InvalidValue,
    },
}

/// The plant to simulate.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlantSpec {
    /// MJCF file of the plant; `null` means the built-in arm of section 4 (`models/two_link.xml`).
    pub model: Option<PathBuf>,
}

/// The controller's nominal model (it may differ from the plant).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Nominal {
    /// A nominal MJCF file, or a JSON chain description (`.json`), read into the rigid-body model.
    /// `null`: for a two-joint plant the paper's closed-form model with the values below; for
    /// any other n the plant's own model (the exact-model case).
    pub model: Option<PathBuf>,
    /// Mass of link 1, kg (closed-form model only).
    pub m1: f64,
    /// Mass of link 2, kg (closed-form model only).
    pub m2: f64,
    /// Length of link 1, m (closed-form model only).
    pub l1: f64,
    /// Length of link 2, m (closed-form model only).
    pub l2: f64,
    /// Gravity, m/s² (closed-form model only).
    pub g: f64,
}

impl Default for Nominal {
    fn default() -> Self {
        let p = ArmParams::PAPER;
        Nominal {
            model: None,
            m1: p.m1,
            m2: p.m2,
            l1: p.l1,
            l2: p.l2,
            g: p.g,
        }
    }
}

impl Nominal {
    /// The closed-form point-mass arm these values describe.
    pub fn params(&self) -> ArmParams {
        ArmParams::point_masses(self.m1, self.m2, self.l1, self.l2, self.g)
    }
}

/// The gains of laws (16) and (17); each a number (the same on every joint) or n numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GainsSpec {
    /// Kv, 1/s.
    pub kv: PerJoint,
    /// Kp, 1/s² (the paper sets kp = σ kv).
    pub kp: PerJoint,
    /// σ of z = ė + σe, 1/s.
    pub sigma: PerJoint,
    /// η of law (17), N·m·s/rad.
    pub eta: PerJoint,
}

impl Default for GainsSpec {
    fn default() -> Self {
        let [kv, kp, sigma, eta] = Gains::PAPER;
        GainsSpec {
            kv: PerJoint::One(kv),
            kp: PerJoint::One(kp),
            sigma: PerJoint::One(sigma),
            eta: PerJoint::One(eta),
        }
    }
}

impl GainsSpec {
    fn each(&self) -> [(&'static str, &PerJoint); 4] {
        [
            ("gains.kv", &self.kv),
            ("gains.kp", &self.kp),
            ("gains.sigma", &self.sigma),
            ("gains.eta", &self.eta),
        ]
    }

    /// The gains for `n` joints; the error names a gain whose array is not n long.
    ///
    /// # Errors
    /// A gain array whose length is not `n`.
    pub fn resolve(&self, n: usize) -> Result<Gains, InvalidValue> {
        let [kv, kp, sigma, eta] = self.each().map(|(key, g)| g.resolve(key, n));
        Ok(Gains {
            kv: kv?.into(),
            kp: kp?.into(),
            sigma: sigma?.into(),
            eta: eta?.into(),
        })
    }
}

/// The desired trajectory: q_d,j(t) = start_j + travel_j (s − sin(2πs)/(2π)), s = t/T.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrajectorySpec {
    /// Horizon T, s.
    pub duration: f64,
    /// q_d(0) per joint, rad; `null`: the paper's (−π/2, 0), for n = 2 only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub start: Option<Vec<f64>>,
    /// q_d(T) − q_d(0) per joint, rad; `null`: the paper's (π/2, π/2), for n = 2 only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub travel: Option<Vec<f64>>,
}

impl Default for TrajectorySpec {
    fn default() -> Self {
        TrajectorySpec {
            duration: Trajectory::PAPER_DURATION,
            start: None,
            travel: None,
        }
    }
}

/// The external disturbance d(t).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DisturbanceSpec {
    /// Factor on d(t); 0 turns it off.
    pub scale: f64,
    /// Terms per joint, `[[joint 1 terms], [joint 2 terms], ...]` (n lists); `null` means the
    /// paper's 100 sin(πt) + 50 sin(2πt) N·m on every joint.
    pub sines: Option<Vec<Vec<Sine>>>,
}

impl Default for DisturbanceSpec {
    fn default() -> Self {
        DisturbanceSpec {
            scale: 1.0,
            sines: None,
        }
    }
}

/// The motors' torque limits (assumption A4 made real).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LimitsSpec {
    /// The limits ±tau_max the controller saturates its torque at: a number or n numbers, N·m
    /// (N on a slide joint); `null` = the nominal model's motor limits (none if it has none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tau_max: Option<PerJoint>,
    /// `true`: the models' limits hold: the plant's MuJoCo motors clamp at their `ctrlrange` /
    /// `forcerange`, and the controller takes the nominal model's unless `tau_max` is given.
    /// `false`: both are ignored (the plant's motors unclamped; the paper's unlimited arm), and
    /// only `tau_max`, if given, limits the controller.
    pub from_models: bool,
}

impl Default for LimitsSpec {
    fn default() -> Self {
        LimitsSpec {
            tau_max: None,
            from_models: true,
        }
    }
}

/// Gaussian measurement noise on what the controller reads (the plant is not affected).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseSpec {
    /// Standard deviation of the noise on each measured joint angle, rad.
    #[serde(default)]
    pub q_std: f64,
    /// Standard deviation of the noise on each measured joint velocity, rad/s.
    #[serde(default)]
    pub qd_std: f64,
    /// Seed of the random sequence (required: a noisy run must be reproducible).
    #[serde(default)]
    pub seed: Option<u64>,
}

/// Everything a run needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// The plant.
    pub plant: PlantSpec,
    /// The controller's model.
    pub nominal: Nominal,
    /// Gains of laws (16) and (17).
    pub gains: GainsSpec,
    /// The desired trajectory.
    pub trajectory: TrajectorySpec,
    /// The disturbance.
    pub disturbance: DisturbanceSpec,
    /// q(0) − q_d(0) at the start of every iteration, rad, n entries (zero satisfies assumption
    /// A3); `null` = zero.
    pub initial_offset: Option<Vec<f64>>,
    /// Number of iterations k = 1..=iterations.
    pub iterations: usize,
    /// Control period and plant step, s.
    pub dt: f64,
    /// The learning law and its options.
    pub learning: Learning,
    /// The torque limits.
    pub limits: LimitsSpec,
    /// Measurement noise; `None` = exact measurements.
    pub noise: Option<NoiseSpec>,
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario {
            plant: PlantSpec::default(),
            nominal: Nominal::default(),
            gains: GainsSpec::default(),
            trajectory: TrajectorySpec::default(),
            disturbance: DisturbanceSpec::default(),
            initial_offset: None,
            iterations: 20,
            dt: 0.001,
            learning: Learning::default(),
            limits: LimitsSpec::default(),
            noise: None,
        }
    }
}

/// Largest accepted iteration count: far beyond any study (the η limit is searched over 1000),
/// and its per-iteration figures (about 0.5 kB each) stay within 0.5 GB.
pub const MAX_ITERATIONS: usize = 1_000_000;
/// Largest accepted number of samples per iteration (one hour at 1 ms).
pub const MAX_SAMPLES: usize = 3_600_000;

/// A scenario whose every value has been checked ([`Scenario::validate`]): the only kind the
/// pieces of a run are built from. It reads as a [`Scenario`] (`Deref`) but cannot be changed;
/// to change a value, use [`ValidScenario::with`], or take the scenario out
/// ([`ValidScenario::into_inner`]) and validate it again.
///
/// A [`Scenario`] that has not been validated has no controller:
///
/// ```compile_fail
/// let s = mj_ilc::scenario::Scenario { dt: -1e-3, ..Default::default() };
/// let setup = s.setup(2); // no such method: `setup` is on `ValidScenario` only
/// ```
///
/// ```
/// use mj_ilc::scenario::Scenario;
/// let bad = Scenario { dt: -1e-3, ..Default::default() };
/// assert_eq!(bad.validate().unwrap_err().key, "dt");
/// let s = Scenario::default().validate().unwrap();
/// assert_eq!(s.setup(2).unwrap().steps, 4000);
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
    /// The number of steps N = T/dt of one iteration (samples are i = 0..=N).
    pub fn steps(&self) -> usize {
        (self.trajectory.duration / self.dt).round() as usize
    }

    /// Checks every value and returns the scenario as a [`ValidScenario`]; the error names the key
    /// path of the first bad value. Per-joint arrays are checked against n later, once the plant
    /// is known ([`ValidScenario::controller`], [`ValidScenario::setup`]).
    ///
    /// # Errors
    /// The first value out of range, by key path.
    pub fn validate(self) -> Result<ValidScenario, InvalidValue> {
        self.check_values()?;
        Ok(ValidScenario(self))
    }

    /// Reads a scenario from a JSON file: either a scenario object, or a `summary.json` written by
    /// `mj_ilc` (its `"scenario"` member is used, so any result can be re-run from its own output).
    /// Missing keys take the paper's values. A relative `plant.model` or `nominal.model` is
    /// resolved against the file's folder.
    ///
    /// # Errors
    /// The file cannot be read, is not JSON, has an unknown key or a wrong type (named by its key
    /// path), or a value out of range.
    pub fn from_json_file(path: &Path) -> Result<ValidScenario, ScenarioError> {
        read_json_file(path)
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

    /// The desired trajectory for `n` joints; the error names a missing or wrong-length
    /// `trajectory.start` or `trajectory.travel`.
    ///
    /// # Errors
    /// `trajectory.start` or `trajectory.travel` missing (for n ≠ 2) or not n long.
    pub fn trajectory(&self, n: usize) -> Result<Trajectory, InvalidValue> {
        let t = &self.trajectory;
        let pick = |key: &str, v: &Option<Vec<f64>>, paper: [f64; 2]| match v {
            Some(v) => per_joint::check_len(key, v, n).map(|()| v.clone()),
            None if n == 2 => Ok(paper.to_vec()),
            None => Err(InvalidValue {
                key: key.into(),
                value: "missing".into(),
                expected: format!(
                    "{n} numbers (rad), one per joint: the paper's default is for 2 joints only"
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

    /// The controller for the `nominal` model (whose n sets every array's length): law (16) with
    /// the scenario's gains and learning law.
    ///
    /// # Errors
    /// A gain or the trajectory that does not fit the model's n.
    pub fn controller(&self, nominal: Box<dyn NominalModel>) -> Result<DobIlc, InvalidValue> {
        let n = nominal.dof();
        let gains = self.gains.resolve(n)?;
        let l = &self.learning;
        let paper = || -> Box<dyn LearningLaw> {
            Box::new(PaperLaw {
                eta: gains.eta.clone(),
                sigma: gains.sigma.clone(),
            })
        };
        let (form, feedforward, law): (_, _, Box<dyn LearningLaw>) = match &l.law {
            Law::Paper => (FeedbackForm::ModelBased, Feedforward::Learned, paper()),
            Law::Arimoto => (FeedbackForm::Pd, Feedforward::Learned, paper()),
            Law::InverseModel { gamma } => (
                FeedbackForm::ModelBased,
                Feedforward::Learned,
                Box::new(InverseModelLaw::new(
                    *gamma,
                    gains.kv.clone(),
                    gains.kp.clone(),
                )),
            ),
            Law::FeedbackOnly => (
                FeedbackForm::ModelBased,
                Feedforward::Learned,
                Box::new(NoLearning),
            ),
            Law::ComputedTorque => (
                FeedbackForm::ModelBased,
                Feedforward::NominalGravity,
                Box::new(NoLearning),
            ),
            Law::NormOptimal(spec) => {
                let weights = NormOptimalWeights {
                    q: spec.q.resolve("learning.norm_optimal.q", n)?,
                    r: spec.r.resolve("learning.norm_optimal.r", n)?,
                    s: spec.s.resolve("learning.norm_optimal.s", n)?,
                    s_robust: spec.s_robust.resolve("learning.norm_optimal.s_robust", n)?,
                    mismatch_limit: spec.mismatch_limit,
                };
                let law = NormOptimalLaw::new(
                    FeedbackLaw::new(FeedbackForm::ModelBased, gains.clone()),
                    nominal.as_ref(),
                    self.trajectory(n)?,
                    self.dt,
                    weights,
                )
                .ok_or_else(|| InvalidValue {
                    key: "learning.law".into(),
                    value: "norm_optimal".into(),
                    expected: "a law other than norm_optimal for this nominal model: the \
                               norm-optimal law copies the model to linearise the loop, and \
                               this one cannot be copied (NominalModel::try_clone_box)"
                        .into(),
                })?;
                (
                    FeedbackForm::ModelBased,
                    Feedforward::Learned,
                    Box::new(law),
                )
            }
        };
        let options = LearningOptions {
            lead_samples: l.lead_samples,
            qfilter_hz: l.qfilter_hz,
            forgetting: l.forgetting,
        };
        let limits = self.torque_limits(nominal.as_ref())?;
        if limits.is_none() && l.anti_windup != AntiWindup::None {
            return Err(InvalidValue {
                key: "learning.anti_windup".into(),
                value: l.anti_windup.as_str().into(),
                expected: "\"none\" for a controller without torque limits (give limits.tau_max, \
                           or a nominal model with motor limits)"
                    .into(),
            });
        }
        let controller = DobIlc::new(
            nominal,
            FeedbackLaw::new(form, gains),
            feedforward,
            law,
            options,
            self.trajectory(n)?,
            self.dt,
        );
        Ok(match limits {
            Some(limits) => controller.with_limits(limits, l.anti_windup),
            None => controller,
        })
    }

    /// The limits the controller saturates at for the `nominal` model: `limits.tau_max` if
    /// given, else the nominal model's motor limits if `limits.from_models`, else none.
    ///
    /// # Errors
    /// `limits.tau_max` not one number or n of them.
    pub fn torque_limits(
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
                let max = max.resolve(key, nominal.dof())?;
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
    /// d(t) and the noise. The error names a per-joint array of the wrong length.
    ///
    /// # Errors
    /// A per-joint value that is not n long.
    pub fn setup(&self, n: usize) -> Result<RunSetup, InvalidValue> {
        let start = self.trajectory(n)?.at(0.0);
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

    /// Runs this scenario on any `plant` with the controller's `nominal` model: the pieces of
    /// [`ValidScenario::controller`] and [`ValidScenario::setup`] handed to [`crate::experiment::run`].
    ///
    /// # Errors
    /// A per-joint value whose length is not the plant's n; a plant whose step is not `dt`.
    pub fn run_on(
        &self,
        plant: &mut dyn crate::plant::Plant,
        nominal: Box<dyn NominalModel>,
        on_iteration: &mut dyn FnMut(&crate::experiment::IterationStats, &crate::experiment::Trace),
    ) -> Result<crate::experiment::RunOutcome, crate::experiment::RunError> {
        let mut controller = self.controller(nominal)?;
        let setup = self.setup(plant.dof())?;
        Ok(crate::experiment::run(
            plant,
            &mut controller,
            &setup,
            on_iteration,
        )?)
    }
}

/// Largest scenario file read, bytes: a scenario is 1 kB, but a `summary.json` (which re-runs
/// its result) of the 1 000 000 iterations allowed is about 0.5 GB; the bound keeps a wrong path
/// (a huge log) from being read without end.
pub const MAX_SCENARIO_BYTES: u64 = 1 << 30;

/// Longest excerpt of the file's own text an error message quotes, characters.
const MAX_MESSAGE_CHARS: usize = 300;

/// `text` cut to [`MAX_MESSAGE_CHARS`] characters, with an ellipsis if it was longer.
fn excerpt(text: String) -> String {
    match text.char_indices().nth(MAX_MESSAGE_CHARS) {
        Some((at, _)) => format!(
            "{}… ({} characters in all)",
            &text[..at],
            text.chars().count()
        ),
        None => text,
    }
}

/// The bytes of the file at `path`: a regular file (not a FIFO or a device, which could block or
/// never end) of at most `max_bytes`; a larger one is an error saying it is the most `what` may
/// be.
pub(crate) fn read_bounded(path: &Path, max_bytes: u64, what: &str) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(std::io::Error::other("not a regular file"));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(max_bytes + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return Err(std::io::Error::other(format!(
            "larger than {}, the most {what} may be",
            crate::text::bytes(max_bytes)
        )));
    }
    Ok(bytes)
}

/// The text of the scenario file at `path` (see [`read_bounded`]), at most
/// [`MAX_SCENARIO_BYTES`].
fn read_limited(path: &Path) -> std::io::Result<String> {
    let bytes = read_bounded(path, MAX_SCENARIO_BYTES, "a scenario or summary file")?;
    String::from_utf8(bytes)
        .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, e.utf8_error()))
}

fn read_json_file(path: &Path) -> Result<ValidScenario, ScenarioError> {
    let (value, prefix) = scenario_value(path)?;
    from_value(value, path, prefix)
}

/// The scenario object of the JSON file at `path` (a scenario file, or the `"scenario"` member of
/// a `summary.json`, returned with the key prefix `"scenario."` its messages need), its relative
/// `plant.model` and `nominal.model` resolved against the file's folder.
///
/// # Errors
/// The file cannot be read, is not JSON (located at its key path where possible), or is a summary
/// with a key `mj_ilc` does not write.
pub(crate) fn scenario_value(
    path: &Path,
) -> Result<(serde_json::Value, &'static str), ScenarioError> {
    let text = read_limited(path).map_err(|source| ScenarioError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let parse_err = |key: String, message: String| ScenarioError::Parse {
        path: path.to_path_buf(),
        key,
        message: excerpt(message),
    };
    let value: serde_json::Value = match serde_json::from_str(&text) {
        Ok(v) => v,
        Err(e) => {
            // Reading straight into the scenario locates errors the generic parse cannot
            // (e.g. a number too large for f64) at their key path.
            let mut de = serde_json::Deserializer::from_str(&text);
            return Err(
                match serde_path_to_error::deserialize::<_, Scenario>(&mut de) {
                    Err(pe) if !matches!(pe.path().to_string().as_str(), "." | "?") => {
                        parse_err(pe.path().to_string(), pe.into_inner().to_string())
                    }
                    _ => parse_err(".".into(), format!("not valid JSON: {e}")),
                },
            );
        }
    };
    let is_summary = value.get("mujoco_version").is_some() && value.get("scenario").is_some();
    let (mut value, prefix) = if is_summary {
        // A summary is checked as strictly as a scenario: only the keys `mj_ilc` writes.
        if let Some(key) = value
            .as_object()
            .and_then(|o| o.keys().find(|k| !SUMMARY_KEYS.contains(&k.as_str())))
        {
            return Err(parse_err(
                key.clone(),
                format!(
                    "unknown key in a summary.json (expected one of {})",
                    SUMMARY_KEYS.join(", ")
                ),
            ));
        }
        (value["scenario"].clone(), "scenario.")
    } else {
        (value, "")
    };
    resolve_model_paths(&mut value, path.parent().unwrap_or(Path::new("")));
    Ok((value, prefix))
}

/// Joins a relative `plant.model` or `nominal.model` of the scenario object `value` to `dir`
/// (anything that is not a string path is left for the parse to report).
pub(crate) fn resolve_model_paths(value: &mut serde_json::Value, dir: &Path) {
    for section in ["plant", "nominal"] {
        if let Some(serde_json::Value::String(model)) =
            value.get_mut(section).and_then(|s| s.get_mut("model"))
        {
            let p = Path::new(model.as_str());
            if p.is_relative() {
                *model = dir.join(p).to_string_lossy().into_owned();
            }
        }
    }
}

/// The scenario of the JSON object `value`, read from the file `path` (which errors name, with
/// `prefix` before every key path): objects where the scenario has objects, no unknown key, every
/// value of its type and in range. Model paths are taken as they are (see
/// [`resolve_model_paths`]).
///
/// # Errors
/// An array where an object belongs, an unknown key, a wrong type, or a value out of range.
pub(crate) fn from_value(
    value: serde_json::Value,
    path: &Path,
    prefix: &str,
) -> Result<ValidScenario, ScenarioError> {
    let parse_err = |key: String, message: String| ScenarioError::Parse {
        path: path.to_path_buf(),
        key,
        message: excerpt(message),
    };
    objects_only(&value, &shape(), prefix.trim_end_matches('.'))
        .map_err(|key| parse_err(key, "expected an object ({...}), found an array".into()))?;
    let scenario: Scenario = serde_path_to_error::deserialize(value).map_err(|e| {
        let key = e.path().to_string();
        let key = if key == "." {
            prefix.trim_end_matches('.').to_string()
        } else {
            format!("{prefix}{key}")
        };
        parse_err(
            if key.is_empty() { ".".into() } else { key },
            e.into_inner().to_string(),
        )
    })?;
    scenario
        .validate()
        .map_err(|invalid| ScenarioError::Invalid {
            path: path.to_path_buf(),
            invalid,
        })
}

/// Whether `key` (a dotted path such as `gains.eta` or `noise.seed`) names a key of the scenario
/// file, optional ones included.
pub(crate) fn has_key(key: &str) -> bool {
    let mut at = &full_shape();
    for part in key.split('.') {
        match at.get(part) {
            Some(next) => at = next,
            None => return false,
        }
    }
    true
}

/// [`shape`] with every optional key present too.
fn full_shape() -> serde_json::Value {
    let mut s = Scenario {
        initial_offset: Some(vec![0.0]),
        ..Scenario::default()
    };
    s.plant.model = Some(PathBuf::new());
    s.nominal.model = Some(PathBuf::new());
    s.trajectory.start = Some(vec![0.0]);
    s.trajectory.travel = Some(vec![0.0]);
    s.limits.tau_max = Some(PerJoint::One(1.0));
    s.learning.law = Law::InverseModel { gamma: 1.0 };
    s.learning.qfilter_hz = Some(1.0);
    shape_of(s)
}

/// `learning.norm_optimal` in a shape: it cannot be serialized beside `gamma` (one law's
/// parameters at a time), but every shape must know it is an object.
fn with_norm_optimal(mut shape: serde_json::Value) -> serde_json::Value {
    if let Some(l) = shape.get_mut("learning").and_then(|l| l.as_object_mut()) {
        l.insert(
            "norm_optimal".into(),
            serde_json::to_value(NormOptimalSpec::default()).unwrap_or_default(),
        );
    }
    shape
}

/// The top-level keys of a `summary.json` (`report::Summary`, checked against a written one by a
/// test).
pub const SUMMARY_KEYS: [&str; 15] = [
    "schema_version",
    "provenance",
    "mujoco_version",
    "model",
    "scenario",
    "status",
    "best_k",
    "best_rms_error",
    "max_growth",
    "divergence",
    "mujoco_warnings",
    "iterations",
    "dhat_error",
    "torque_limits",
    "warnings",
];

/// The scenario's shape as JSON: every optional object filled in, so that every key that must
/// hold an object is one.
fn shape() -> serde_json::Value {
    shape_of(Scenario::default())
}

/// `s` as JSON with its noise and disturbance terms filled in (optional objects).
fn shape_of(mut s: Scenario) -> serde_json::Value {
    s.noise = Some(NoiseSpec {
        q_std: 0.0,
        qd_std: 0.0,
        seed: Some(0),
    });
    s.disturbance.sines = Some(vec![vec![Sine {
        amplitude: 0.0,
        frequency_hz: 0.0,
        phase: 0.0,
    }]]);
    with_norm_optimal(serde_json::to_value(&s).unwrap_or_default())
}

/// serde reads a struct from a JSON array too, field by field in order; a scenario file must use
/// objects where the scenario has them. Returns the key path of the first array found where
/// `shape` has an object.
fn objects_only(
    value: &serde_json::Value,
    shape: &serde_json::Value,
    path: &str,
) -> Result<(), String> {
    use serde_json::Value;
    let at = |key: &str| {
        if path.is_empty() {
            key.to_string()
        } else {
            format!("{path}.{key}")
        }
    };
    match (value, shape) {
        (Value::Array(_), Value::Object(_)) => Err(if path.is_empty() {
            ".".into()
        } else {
            path.to_string()
        }),
        (Value::Object(o), Value::Object(s)) => {
            for (k, v) in o {
                if let Some(sv) = s.get(k) {
                    objects_only(v, sv, &at(k))?;
                }
            }
            Ok(())
        }
        (Value::Array(items), Value::Array(s)) => match s.first() {
            Some(first) => {
                for (i, v) in items.iter().enumerate() {
                    objects_only(v, first, &format!("{path}[{i}]"))?;
                }
                Ok(())
            }
            None => Ok(()),
        },
        _ => Ok(()),
    }
}

impl Scenario {
    /// Every check of [`Scenario::validate`].
    fn check_values(&self) -> Result<(), InvalidValue> {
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
        )?;
        check("dt", self.dt, self.dt <= 0.1, "at most 0.1 s")?;
        let steps = self.trajectory.duration / self.dt;
        check(
            "trajectory.duration",
            self.trajectory.duration,
            steps.round() <= MAX_SAMPLES as f64,
            &format!(
                "at most {MAX_SAMPLES} steps of dt ({} s at dt = {} s)",
                crate::text::number(MAX_SAMPLES as f64 * self.dt),
                crate::text::number(self.dt)
            ),
        )?;
        check(
            "trajectory.duration",
            self.trajectory.duration,
            (steps - steps.round()).abs() < 1e-6 && steps.round() >= 1.0,
            &format!(
                "a whole multiple of dt = {} s",
                crate::text::number(self.dt)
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
        self.validate_learning()?;
        self.validate_noise()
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
                    value: crate::text::number(m),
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
                crate::text::number(f),
                "no Q-filter (null; the weight r smooths the update)",
            ));
        }
        if l.forgetting != 0.0 {
            return Err(refuse(
                "learning.forgetting",
                crate::text::number(l.forgetting),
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

fn check(key: &str, value: f64, ok: bool, expected: &str) -> Result<(), InvalidValue> {
    if ok {
        Ok(())
    } else {
        Err(InvalidValue {
            key: key.to_string(),
            value: crate::text::number(value),
            expected: expected.to_string(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        s.gains.eta = PerJoint::One(f64::NAN);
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
