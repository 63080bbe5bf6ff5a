//! The scenario's `learning` object: which law the controller runs, with its options.
//!
//! In a file the object is flat (`{"law": "inverse_model", "gamma": 0.5, "lead_samples": 1}`);
//! in Rust the law carries its own parameter ([`Law::InverseModel`]'s γ), so no other law can
//! have one. A `gamma` beside any other law is refused when the file is read, and so is a
//! `norm_optimal` object (the norm-optimal law's weights) beside any law but `norm_optimal`.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::per_joint::PerJoint;
use crate::control::AntiWindup;

/// The name of a law, without its parameters: what a flag (`--law`) or a table names; each is
/// [`Law`]'s variant of the same name (its docs are plain text: `--help` shows them). Its names
/// (`paper`, `inverse_model`, ...) are serde's, and the same for flags (`clap::ValueEnum`, with
/// the `cli` feature) and text ([`LawName::as_str`], checked against serde's by a test).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "snake_case")]
#[cfg_attr(feature = "cli", value(rename_all = "snake_case"))]
pub enum LawName {
    /// Law (16) with law (17), the paper's.
    Paper,
    /// Law (16) with d̂ updated through the nominal model's inverse (γ, `--gamma`).
    InverseModel,
    /// Law (16) with d̂ = 0 and no learning (a baseline).
    FeedbackOnly,
    /// Law (16) with d̂ the nominal gravity and no learning (a baseline).
    ComputedTorque,
    /// Arimoto's PD-type ILC on a model-free PD loop (a baseline).
    Arimoto,
    /// Law (16) with the norm-optimal update (weights in learning.norm_optimal).
    NormOptimal,
}

impl LawName {
    /// Every law, in the order `compare` shows them.
    pub const ALL: [LawName; 6] = [
        LawName::FeedbackOnly,
        LawName::ComputedTorque,
        LawName::Paper,
        LawName::InverseModel,
        LawName::Arimoto,
        LawName::NormOptimal,
    ];

    /// The name as written in scenario files.
    pub fn as_str(self) -> &'static str {
        match self {
            LawName::Paper => "paper",
            LawName::InverseModel => "inverse_model",
            LawName::FeedbackOnly => "feedback_only",
            LawName::ComputedTorque => "computed_torque",
            LawName::Arimoto => "arimoto",
            LawName::NormOptimal => "norm_optimal",
        }
    }

    /// `true` for the laws that update d̂ between iterations.
    pub fn learns(self) -> bool {
        !matches!(self, LawName::FeedbackOnly | LawName::ComputedTorque)
    }
}

/// Which law and which feedback the controller runs, with the law's own parameters.
#[derive(Debug, Clone, PartialEq)]
pub enum Law {
    /// Law (16) with law (17): d̂ ← d̂ + η z, z = ė + σe.
    Paper,
    /// Law (16) with d̂ ← d̂ + γ M̂(q)(ë + Kv ė + Kp e): the controller's model inverts the closed
    /// loop, so γ = 1 removes in one iteration all the error the model explains.
    InverseModel {
        /// The learning gain, in (0, 1].
        gamma: f64,
    },
    /// Law (16) with d̂ = 0 and no learning (a baseline).
    FeedbackOnly,
    /// Law (16) with d̂ = Ĝ(q), the controller's exact nominal gravity, and no learning (a
    /// baseline).
    ComputedTorque,
    /// Arimoto's PD-type ILC on the feed-forward torque u of a model-free PD loop:
    /// τ = (1 kg·m²)(Kp e + Kv ė) + u, u ← u + η(ė + σe) (a baseline: law (17)'s update without
    /// the model in the feedback).
    Arimoto,
    /// Law (16) with the norm-optimal update: Δ minimises ‖e_k + P_k Δ‖²_Q + ‖Δ‖²_R, P_k the
    /// nominal loop linearised about the last iteration's trajectory
    /// ([`crate::control::NormOptimalLaw`]).
    NormOptimal(NormOptimalSpec),
}

/// The norm-optimal law's weights (the file's `learning.norm_optimal` object): each a number
/// (every joint) or n numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct NormOptimalSpec {
    /// Weight of the squared error e_j(t_i)² at every sample, 1/rad²; finite, > 0.
    pub q: PerJoint,
    /// Weight of the squared change Δ_j(t_i)² of d̂ at every sample, 1/(N·m)²; finite, ≥ 0.
    /// Only the ratios r/q and s/q matter. A slow change of 1 N·m moves the error by about
    /// 1/(M̂ kp) rad (1e-4 rad or less on the paper's arm) and a fast one by less (the closed
    /// loop's bandwidth is about 20 Hz), so r/q must be far below 1e-9 rad²/(N·m)² for the law to
    /// remove in one iteration most of the error the model explains.
    pub r: PerJoint,
    /// Weight of the squared step (Δ_j(t_i) − Δ_j(t_{i−1}))² of the change between consecutive
    /// samples, 1/(N·m)²; finite, ≥ 0. At frequency f it weighs like r = s (2 sin(π f dt))²:
    /// nothing at the slow content d̂ must learn, much where the nominal model is least right
    /// (above law (16)'s closed-loop bandwidth, about 20 Hz for the paper's gains).
    pub s: PerJoint,
    /// The step weight the law switches to (each joint's s raised to at least it) once the
    /// plant's measured high-frequency response departs from the model's by more than
    /// `mismatch_limit`, 1/(N·m)²; finite, ≥ 0.
    pub s_robust: PerJoint,
    /// The high-frequency mismatch at which the law switches to `s_robust`: after each
    /// iteration, ‖D²(e_{k+1} − e_k − P Δ_k)‖ / ‖D² P Δ_k‖ (D² the second difference over the
    /// samples: the measured error change's departure from the model's prediction, at high
    /// frequency, relative to the prediction). A Newton step diverges where the plant's response
    /// exceeds the model's more than twofold, a departure above 1; `null` never switches.
    /// Finite, > 1.
    #[schemars(extend("exclusiveMinimum" = 1))]
    pub mismatch_limit: Option<f64>,
}

impl Default for NormOptimalSpec {
    fn default() -> Self {
        NormOptimalSpec {
            q: PerJoint::One(NormOptimalSpec::DEFAULT_Q),
            r: PerJoint::One(NormOptimalSpec::DEFAULT_R),
            s: PerJoint::One(NormOptimalSpec::DEFAULT_S),
            s_robust: PerJoint::One(NormOptimalSpec::DEFAULT_S_ROBUST),
            mismatch_limit: Some(NormOptimalSpec::DEFAULT_MISMATCH_LIMIT),
        }
    }
}

impl NormOptimalSpec {
    /// The default q, 1/rad².
    pub const DEFAULT_Q: f64 = 1.0;
    /// The default r, 1/(N·m)²: small enough (r/q = 1e-16 rad²/(N·m)²) that on the exact model
    /// the error falls below 1e-10 rad within 5 iterations, large enough to keep the solve's
    /// matrices R + BᵀSB far from singular.
    pub const DEFAULT_R: f64 = 1e-16;
    /// The default s, 1/(N·m)²: none, for the fastest learning on a good model. Measured
    /// (20 iterations, each plant of `models/plants/` with and without the disturbance): with
    /// s = 0 the error falls at every iteration on all but `distributed` (uniform rods, whose
    /// inertia the model overstates threefold), which diverges after k = 3; with s = 1e-9 it
    /// falls at every iteration on all of them, but the exact arm's error at k = 5 is 1.4e-7
    /// rad instead of 2.6e-11. Under `models/scenarios/noisy.json`'s noise, s = 0 stays bounded
    /// (1.1e-5 rad over 1000 iterations) but its torque peaks reach 1000 N·m, seven times the
    /// noiseless ones; s = 1e-9 keeps them at 144 N·m (5.2e-6 rad at k = 1000). The default
    /// `mismatch_limit` keeps s = 0 where the model is good and raises it to `s_robust` where it
    /// is not: on `distributed` after k = 3.
    pub const DEFAULT_S: f64 = 0.0;
    /// The default s_robust, 1/(N·m)²: the s with which the error falls at every iteration on
    /// every plant of `models/plants/` (see [`Self::DEFAULT_S`]).
    pub const DEFAULT_S_ROBUST: f64 = 1e-9;
    /// The default mismatch limit: above the 1 at which a Newton step stops converging, with
    /// room for the plants whose joints barely respond (Coulomb friction while they stick: a
    /// departure of 1, the plant not moving at all where the model moves; measured at most
    /// 1.05–1.12 over 20 iterations), which converge, slowly. Largest measured departures on the
    /// rigid-body plants of `models/plants/`: 0.28 (mass −20 %) to 0.73 (mass × 2); 2.33 after
    /// k = 3 on `distributed`, whose inertia the model overstates threefold; 0.016 on the exact
    /// arm.
    pub const DEFAULT_MISMATCH_LIMIT: f64 = 1.5;
}

impl Law {
    /// The law named `name`, with its default parameters (γ = 1).
    pub fn with_defaults(name: LawName) -> Law {
        match name {
            LawName::Paper => Law::Paper,
            LawName::InverseModel => Law::InverseModel { gamma: 1.0 },
            LawName::FeedbackOnly => Law::FeedbackOnly,
            LawName::ComputedTorque => Law::ComputedTorque,
            LawName::Arimoto => Law::Arimoto,
            LawName::NormOptimal => Law::NormOptimal(NormOptimalSpec::default()),
        }
    }

    /// Its name.
    pub fn name(&self) -> LawName {
        match self {
            Law::Paper => LawName::Paper,
            Law::InverseModel { .. } => LawName::InverseModel,
            Law::FeedbackOnly => LawName::FeedbackOnly,
            Law::ComputedTorque => LawName::ComputedTorque,
            Law::Arimoto => LawName::Arimoto,
            Law::NormOptimal(_) => LawName::NormOptimal,
        }
    }

    /// γ of the inverse-model law; `None` for every other law.
    pub fn gamma(&self) -> Option<f64> {
        match self {
            Law::InverseModel { gamma } => Some(*gamma),
            _ => None,
        }
    }

    /// The norm-optimal law's weights; `None` for every other law.
    pub fn norm_optimal(&self) -> Option<&NormOptimalSpec> {
        match self {
            Law::NormOptimal(spec) => Some(spec),
            _ => None,
        }
    }
}

/// The learning law and its sampled-data options (the scenario's `learning` object).
// Its JSON Schema is the file's flat form, `LearningFile`'s: schemars follows `try_from`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(try_from = "LearningFile", into = "LearningFile")]
pub struct Learning {
    /// The law, with its parameters.
    pub law: Law,
    /// Update d̂(t_i) from the record at t_{i+lead}; 0 is law (17) as printed. Samples.
    pub lead_samples: usize,
    /// Cutoff of the zero-phase Q-filter on the updated d̂, Hz; `None` = no filter.
    pub qfilter_hz: Option<f64>,
    /// Forgetting factor α in d̂ ← (1 − α) d̂ + Δ, in [0, 1); 0 = none.
    pub forgetting: f64,
    /// What the update does where the controller saturated its torque (needs torque limits).
    pub anti_windup: AntiWindup,
    /// What the controller sends and learns: a torque (law (16) with d̂), or a reference for
    /// the plant's own position servos (q_d + Δq, Δq learned).
    pub output: LearningOutput,
}

impl Default for Learning {
    fn default() -> Self {
        Learning {
            law: Law::Paper,
            lead_samples: 0,
            qfilter_hz: None,
            forgetting: 0.0,
            anti_windup: AntiWindup::None,
            output: LearningOutput::Torque,
        }
    }
}

/// What the controller sends the plant and learns (`learning.output`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "snake_case")]
pub enum LearningOutput {
    /// Law (16)'s torque with the learned feed-forward d̂.
    #[default]
    Torque,
    /// A position reference q_ref = q_d + Δq for the arm's own servos to track, left on as
    /// published; the law learns Δq (rad) from the errors as it would d̂.
    Reference,
}

impl LearningOutput {
    /// As a file names it.
    pub fn as_str(self) -> &'static str {
        match self {
            LearningOutput::Torque => "torque",
            LearningOutput::Reference => "reference",
        }
    }
}

/// The `learning` object as a file spells it: flat, with `gamma` beside the law's name. Its
/// schema (schemars, from these fields' docs) is what a scenario file's `learning` must be;
/// [`law_parameters_belong_to_their_law`] adds the rule [`TryFrom`] enforces below.
#[derive(Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
#[schemars(transform = law_parameters_belong_to_their_law)]
struct LearningFile {
    /// The learning law (or baseline) the controller runs.
    law: LawName,
    /// γ of the inverse-model law, in (0, 1]; only with `"law": "inverse_model"` (default 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0), range(max = 1))]
    gamma: Option<f64>,
    /// The norm-optimal law's weights; only with `"law": "norm_optimal"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    norm_optimal: Option<NormOptimalSpec>,
    /// Update d̂(t_i) from the record at t_{i+lead}; 0 is law (17) as printed. Samples, at most
    /// the number of steps N.
    lead_samples: usize,
    /// Cutoff of the zero-phase Q-filter on the updated d̂, Hz, below the Nyquist frequency
    /// 1/(2 dt); `null` = no filter.
    #[schemars(extend("exclusiveMinimum" = 0))]
    qfilter_hz: Option<f64>,
    /// Forgetting factor α in d̂ ← (1 − α) d̂ + Δ, in [0, 1); 0 = none.
    #[schemars(range(min = 0), extend("exclusiveMaximum" = 1))]
    forgetting: f64,
    /// What the update does where the controller saturated its torque (needs torque limits).
    anti_windup: AntiWindup,
    /// What the controller sends the plant and learns: `torque` (law (16) with d̂), or
    /// `reference`, a position reference q_d + Δq for the arm's own servos, Δq learned by the
    /// law (`paper`, `arimoto` or `feedback_only`).
    output: LearningOutput,
}

/// The schema of [`Learning::try_from`]'s rule: a `gamma` (not `null`) only beside
/// `"law": "inverse_model"`, a `norm_optimal` object only beside `"law": "norm_optimal"` (the
/// law is then named: its default, `paper`, has neither).
fn law_parameters_belong_to_their_law(schema: &mut schemars::Schema) {
    let only_with = |key: &str, law: LawName| {
        serde_json::json!({
            "if": {"required": [key], "properties": {key: {"not": {"type": "null"}}}},
            "then": {"required": ["law"], "properties": {"law": {"const": law.as_str()}}}
        })
    };
    schema.insert(
        "allOf".into(),
        serde_json::json!([
            only_with("gamma", LawName::InverseModel),
            only_with("norm_optimal", LawName::NormOptimal)
        ]),
    );
}

impl Default for LearningFile {
    fn default() -> Self {
        Learning::default().into()
    }
}

impl From<Learning> for LearningFile {
    fn from(l: Learning) -> Self {
        LearningFile {
            law: l.law.name(),
            gamma: l.law.gamma(),
            norm_optimal: l.law.norm_optimal().cloned(),
            lead_samples: l.lead_samples,
            qfilter_hz: l.qfilter_hz,
            forgetting: l.forgetting,
            anti_windup: l.anti_windup,
            output: l.output,
        }
    }
}

/// The error of a `gamma` beside a law that has none.
pub(crate) const GAMMA_ONLY_INVERSE: &str =
    "\"gamma\" only with \"law\": \"inverse_model\" (the other laws use gains.eta)";

/// The error of a `norm_optimal` object beside another law.
pub(crate) const WEIGHTS_ONLY_NORM_OPTIMAL: &str =
    "\"norm_optimal\" (the weights q, r) only with \"law\": \"norm_optimal\"";

impl TryFrom<LearningFile> for Learning {
    type Error = &'static str;

    fn try_from(f: LearningFile) -> Result<Self, Self::Error> {
        let law = match (f.law, f.gamma, f.norm_optimal) {
            (LawName::InverseModel, Some(gamma), None) => Law::InverseModel { gamma },
            (LawName::NormOptimal, None, Some(spec)) => Law::NormOptimal(spec),
            (name, None, None) => Law::with_defaults(name),
            (_, _, Some(_)) if f.law != LawName::NormOptimal => {
                return Err(WEIGHTS_ONLY_NORM_OPTIMAL)
            }
            (_, _, _) => return Err(GAMMA_ONLY_INVERSE),
        };
        Ok(Learning {
            law,
            lead_samples: f.lead_samples,
            qfilter_hz: f.qfilter_hz,
            forgetting: f.forgetting,
            anti_windup: f.anti_windup,
            output: f.output,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One name per law: the text name is serde's (and so the scenario file's).
    #[test]
    fn text_names_are_serde_names() {
        for law in LawName::ALL {
            let serde_name = serde_json::to_value(law).unwrap();
            assert_eq!(serde_name, serde_json::json!(law.as_str()));
            assert_eq!(Law::with_defaults(law).name(), law);
        }
    }

    /// The flat file form round-trips, γ included, and a γ beside another law is refused.
    #[test]
    fn gamma_belongs_to_the_inverse_model_law() {
        let l = Learning {
            law: Law::InverseModel { gamma: 0.25 },
            lead_samples: 1,
            ..Learning::default()
        };
        let v = serde_json::to_value(&l).unwrap();
        assert_eq!(v["law"], "inverse_model");
        assert_eq!(v["gamma"], 0.25);
        assert_eq!(serde_json::from_value::<Learning>(v).unwrap(), l);
        let paper = serde_json::to_value(Learning::default()).unwrap();
        assert!(paper.get("gamma").is_none(), "{paper}");
        let bad = serde_json::json!({"law": "paper", "gamma": 0.5});
        let e = serde_json::from_value::<Learning>(bad).unwrap_err();
        assert!(e.to_string().contains("inverse_model"), "{e}");
    }
}
