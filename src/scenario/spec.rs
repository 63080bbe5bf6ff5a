//! The scenario as a file spells it: the serde types, with the paper's values as defaults, so
//! that `{}` is the paper's scenario. Unknown keys are refused.

use std::path::PathBuf;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::learning::Learning;
use super::per_joint::PerJoint;
use crate::disturbance::Sine;
use crate::dynamics::TwoLinkArm;
use crate::plant::socket::{self, SocketAddress};
use crate::plant::PlantFactory;
use crate::trajectory::Trajectory;

/// The gains of section 4: kv = 150 1/s, kp = 18000 1/s² (= σ kv), σ = 120 1/s,
/// η = 3 N·m·s/rad, the same on every joint.
pub const PAPER_GAINS: [f64; 4] = [150.0, 18000.0, 120.0, 3.0];

/// The plant to simulate.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct PlantSpec {
    /// MJCF or URDF file of the plant; `null` means the built-in arm of section 4
    /// (`models/two_link.xml`).
    pub model: Option<PathBuf>,
    /// The joints the controller drives, by name, base to tip; `null`: every joint of the model.
    /// Other joints (a gripper's fingers) keep their own actuators and constraints; the nominal
    /// model holds them rigid at their reference pose.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joints: Option<Vec<String>>,
    /// A plant served by another process, `unix:PATH` or `tcp:HOST:PORT`, driven by protocol 1
    /// (`docs/reference/socket-protocol.md`) instead of a model file; needs `nominal.model`,
    /// which is then all the tool knows of the arm.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(with = "Option<String>", extend("pattern" = "^(unix:.+|tcp:.+:[0-9]+)$"))]
    pub socket: Option<SocketAddress>,
    /// How long a socket plant's answer is awaited, s; `null`: 10 s.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0, "maximum" = 86400))]
    pub timeout: Option<f64>,
}

impl PlantSpec {
    /// The plant this names, timed to the control period `dt`: the model file loaded with its
    /// chain handed to the controller ([`crate::plant::load_arm_chain`]), or, with `socket`, the
    /// plant at that address known by the nominal model file `nominal`
    /// ([`crate::plant::socket::load_socket_arm`]).
    ///
    /// # Errors
    /// As those two; a socket without a nominal model file.
    pub fn load(
        &self,
        nominal: Option<&std::path::Path>,
        dt: f64,
    ) -> Result<std::sync::Arc<dyn PlantFactory>, crate::plant::ModelError> {
        let joints = self.joints.as_deref();
        let Some(address) = &self.socket else {
            let arm = crate::plant::load_arm_chain(self.model.as_deref(), joints, dt)?;
            return Ok(std::sync::Arc::new(arm));
        };
        let timeout = self.timeout.unwrap_or(socket::DEFAULT_TIMEOUT);
        let timeout = socket::timeout_of(timeout).unwrap_or_default();
        let nominal = nominal.ok_or(crate::plant::ModelError::SocketWithoutNominal)?;
        let arm = socket::load_socket_arm(address.clone(), timeout, nominal, joints, dt)?;
        Ok(std::sync::Arc::new(arm))
    }
}

/// The controller's nominal model (it may differ from the plant): the file's `nominal` object.
/// Which model it makes is [`super::Nominal::resolve`]'s one rule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct NominalSpec {
    /// A nominal MJCF file, or a JSON chain description (`.json`), read into the rigid-body model.
    /// `null`: for a two-joint plant the paper's closed-form model with the values below; for
    /// any other n the plant's own model (the exact-model case).
    pub model: Option<PathBuf>,
    /// Mass of link 1, kg (closed-form model only).
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub m1: f64,
    /// Mass of link 2, kg (closed-form model only).
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub m2: f64,
    /// Length of link 1, m (closed-form model only).
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub l1: f64,
    /// Length of link 2, m (closed-form model only).
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub l2: f64,
    /// Gravity, m/s² (closed-form model only).
    #[schemars(range(min = 0))]
    pub g: f64,
}

impl Default for NominalSpec {
    fn default() -> Self {
        let p = TwoLinkArm::PAPER;
        NominalSpec {
            model: None,
            m1: p.m1,
            m2: p.m2,
            l1: p.l1,
            l2: p.l2,
            g: p.g,
        }
    }
}

impl NominalSpec {
    /// The closed-form point-mass arm these values describe.
    pub fn params(&self) -> TwoLinkArm {
        TwoLinkArm::point_masses(self.m1, self.m2, self.l1, self.l2, self.g)
    }
}

/// The gains of laws (16) and (17); each a number (the same on every joint) or n numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct GainsSpec {
    /// Kv, 1/s.
    pub kv: PerJoint,
    /// Kp, 1/s² (the paper sets kp = σ kv).
    pub kp: PerJoint,
    /// σ of z = ė + σe, 1/s.
    pub sigma: PerJoint,
    /// η of law (17), N·m·s/rad; `null`: the paper's 3 on a two-joint arm, and on any other the
    /// largest η whose predicted run falls at every iteration, halved
    /// (`analysis::arm_defaults`); with `learning.output: "reference"`, 0.5/σ s.
    pub eta: Option<PerJoint>,
}

impl Default for GainsSpec {
    fn default() -> Self {
        let [kv, kp, sigma, _] = PAPER_GAINS;
        GainsSpec {
            kv: PerJoint::One(kv),
            kp: PerJoint::One(kp),
            sigma: PerJoint::One(sigma),
            eta: None,
        }
    }
}

/// The paper's η, N·m·s/rad, where the scenario gives none.
const PAPER_ETA: PerJoint = PerJoint::One(PAPER_GAINS[3]);

impl GainsSpec {
    /// Each gain with its key path.
    pub(crate) fn each(&self) -> [(&'static str, &PerJoint); 4] {
        [
            ("gains.kv", &self.kv),
            ("gains.kp", &self.kp),
            ("gains.sigma", &self.sigma),
            ("gains.eta", self.eta()),
        ]
    }

    /// η of law (17): the scenario's, or the paper's 3 N·m·s/rad where it gives none (the arm
    /// defaults fill it in before a run of an arm of other than two joints).
    pub fn eta(&self) -> &PerJoint {
        self.eta.as_ref().unwrap_or(&PAPER_ETA)
    }

    /// η of a controller whose output is a position reference (`learning.output:
    /// "reference"`) where the scenario gives none: 0.5/σ_j, s. Then ησ = 0.5, and each trial
    /// takes half the error where the servos track their reference (Δq ← Δq + η(ė + σe)).
    pub fn reference_eta(&self) -> PerJoint {
        match &self.sigma {
            PerJoint::One(s) => PerJoint::One(0.5 / s),
            PerJoint::Each(v) => PerJoint::Each(v.iter().map(|s| 0.5 / s).collect()),
        }
    }
}

/// The desired trajectory: q_d,j(t) = start_j + travel_j (s − sin(2πs)/(2π)), s = t/T, or with
/// `fourier` a periodic Fourier series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct TrajectorySpec {
    /// Horizon T, s.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub duration: f64,
    /// q_d(0) per joint, rad; `null`: the paper's (−π/2, 0), for n = 2 only. Not with `fourier`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub start: Option<Vec<f64>>,
    /// q_d(T) − q_d(0) per joint, rad; `null`: the paper's (π/2, π/2), for n = 2 only. Not with
    /// `fourier`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub travel: Option<Vec<f64>>,
    /// A periodic q_d(t) instead of the rest-to-rest one: a finite Fourier series per joint
    /// (`start` and `travel` then absent); `null`: rest to rest.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fourier: Option<FourierSpec>,
}

impl Default for TrajectorySpec {
    fn default() -> Self {
        TrajectorySpec {
            duration: Trajectory::PAPER_DURATION,
            start: None,
            travel: None,
            fourier: None,
        }
    }
}

/// A finite Fourier series per joint (Swevers' form), ω_f = 2π·`base_frequency`, l = 1..L:
/// q_d,j(t) = offset_j + Σ_l [a_jl/(l ω_f) sin(l ω_f t) − b_jl/(l ω_f) cos(l ω_f t)], with
/// a = `sine` and b = `cosine`. The plant starts at q_d(0) with q̇_d(0) = Σ_l a_jl: a series
/// whose `sine` coefficients sum to 0 on every joint starts at rest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FourierSpec {
    /// The base frequency f, Hz (the period is 1/f); > 0, and L·f at most the Nyquist frequency
    /// 1/(2 dt).
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub base_frequency: f64,
    /// offset_j per joint, rad (n numbers).
    pub offset: Vec<f64>,
    /// a_jl, rad/s: n lists of L numbers, the same L for every joint and for `cosine`
    /// (1 ≤ L ≤ 50).
    pub sine: Vec<Vec<f64>>,
    /// b_jl, rad/s: n lists of L numbers, as `sine`.
    pub cosine: Vec<Vec<f64>>,
}

/// The external disturbance d(t).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NoiseSpec {
    /// Standard deviation of the noise on each measured joint angle, rad.
    #[serde(default)]
    #[schemars(range(min = 0))]
    pub q_std: f64,
    /// Standard deviation of the noise on each measured joint velocity, rad/s.
    #[serde(default)]
    #[schemars(range(min = 0))]
    pub qd_std: f64,
    /// Seed of the random sequence (required: a noisy run must be reproducible).
    #[serde(default)]
    pub seed: Option<u64>,
}

/// Everything a run needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// The plant.
    pub plant: PlantSpec,
    /// The controller's model.
    pub nominal: NominalSpec,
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
    #[schemars(range(min = 1, max = MAX_ITERATIONS))]
    pub iterations: usize,
    /// Control period and plant step, s (at most 0.1).
    #[schemars(extend("exclusiveMinimum" = 0), range(max = 0.1))]
    pub dt: f64,
    /// The learning law and its options.
    pub learning: Learning,
    /// The torque limits.
    pub limits: LimitsSpec,
    /// Measurement noise; `None` (`null` or absent in a file) = exact measurements.
    pub noise: Option<NoiseSpec>,
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario {
            plant: PlantSpec::default(),
            nominal: NominalSpec::default(),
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

impl Scenario {
    /// The number of steps N = T/dt of one iteration (samples are i = 0..=N).
    pub fn steps(&self) -> usize {
        (self.trajectory.duration / self.dt).round() as usize
    }

    /// The plant `plant` names, stepped every `dt` ([`PlantSpec::load`], a socket's known by
    /// `nominal.model`).
    ///
    /// # Errors
    /// As [`PlantSpec::load`].
    pub fn load_plant(&self) -> Result<std::sync::Arc<dyn PlantFactory>, crate::plant::ModelError> {
        self.plant.load(self.nominal.model.as_deref(), self.dt)
    }
}
