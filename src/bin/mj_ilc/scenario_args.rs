//! The scenario flags every command shares, the output flags, and how they override a file.

use std::path::{Path, PathBuf};

use clap::Args;

use mj_ilc::scenario::{
    AntiWindup, Law, LawName, LearningOutput, PerJoint, Scenario, ValidScenario,
};

pub use crate::flag_values::{positive_count, positive_number};
use crate::Failure;

/// The scenario: a file, and flags that override it.
#[derive(Debug, Args)]
pub struct ScenarioArgs {
    /// JSON scenario file (keys in docs/guide/scenarios.md, its schema from `mj_ilc schema`; a
    /// summary.json written by mj_ilc is accepted and re-runs that result). Flags override its values. [default: the paper's scenario]
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,

    /// Number of iterations (trials) [default: 20]
    #[arg(long, value_name = "N", value_parser = positive_count)]
    pub iterations: Option<usize>,

    /// Duration T of each iteration, s; a whole multiple of the 1 ms period [default: 4]
    #[arg(long, value_name = "SECONDS", value_parser = positive_number)]
    duration: Option<f64>,

    /// Velocity gain kv of law (16), Kv = kv·I, 1/s [default: 150]
    #[arg(long, value_name = "KV", value_parser = positive_number)]
    kv: Option<f64>,

    /// Position gain kp of law (16), Kp = kp·I, 1/s²; the paper takes kp = σ·kv [default: 18000]
    #[arg(long, value_name = "KP", value_parser = positive_number)]
    kp: Option<f64>,

    /// σ of z = ė + σe in law (17), 1/s [default: 120]
    #[arg(long, value_name = "SIGMA", value_parser = positive_number)]
    sigma: Option<f64>,

    /// Learning gain η of law (17), d̂ ← d̂ + η z, N·m·s/rad [default: 3]
    #[arg(long, value_name = "ETA", value_parser = positive_number)]
    eta: Option<f64>,

    /// Learning law: paper, inverse_model, feedback_only, computed_torque, arimoto, norm_optimal
    /// [default: paper]
    #[arg(long, value_name = "LAW", value_enum)]
    law: Option<LawName>,

    /// Update d̂(t_i) from the record at t_{i+LEAD}, samples [default: 0, law (17) as printed]
    #[arg(long, value_name = "LEAD")]
    lead_samples: Option<usize>,

    /// Cutoff of the zero-phase Q-filter on the updated d̂, Hz [default: none]
    #[arg(long, value_name = "HZ", value_parser = positive_number)]
    qfilter_hz: Option<f64>,

    /// No Q-filter, even if the scenario file sets one
    #[arg(long, conflicts_with = "qfilter_hz")]
    no_qfilter: bool,

    /// Forgetting factor α in d̂ ← (1 − α) d̂ + Δ, in [0, 1) [default: 0]
    #[arg(long, value_name = "ALPHA")]
    forgetting: Option<f64>,

    /// Gain γ of the inverse-model law, in (0, 1] [default: 1]
    #[arg(long, value_name = "GAMMA")]
    gamma: Option<f64>,

    /// Saturate the controller's torque at ±TAU on every joint, N·m [default: the nominal
    /// model's motor limits, none if it has none]
    #[arg(long, value_name = "TAU", value_parser = positive_number)]
    tau_max: Option<f64>,

    /// Ignore the models' torque limits: the plant's MuJoCo motors do not clamp, and the
    /// controller saturates only at --tau-max if given (the paper's unlimited arm)
    #[arg(long)]
    no_model_limits: bool,

    /// What the learning does where the torque was saturated: none (law (17) as it is), freeze
    /// (no update further into the limit), clip (d̂ clipped to the limits) [default: none]
    #[arg(long, value_name = "HOW", value_enum)]
    anti_windup: Option<AntiWindup>,

    /// What the controller sends and learns: torque (law (16) with d̂), or reference (q_d + Δq
    /// for the arm's own position servos, Δq learned) [default: torque]
    #[arg(long, value_name = "WHAT", value_enum)]
    learning_output: Option<LearningOutput>,

    /// Drive a plant served by another process instead of a model file: unix:PATH or
    /// tcp:HOST:PORT, protocol 1 (docs/reference/socket-protocol.md); needs --nominal
    #[arg(long, value_name = "ADDRESS")]
    plant_socket: Option<String>,

    /// How long the socket plant's answer is awaited, s [default: 10]
    #[arg(long, value_name = "SECONDS", value_parser = positive_number, requires = "plant_socket")]
    plant_timeout: Option<f64>,

    /// The controller's nominal model (nominal.model): an MJCF, URDF or .json chain file of the
    /// plant's joints [default: the paper's closed form on a two-joint arm, else the plant's own]
    #[arg(long, value_name = "FILE")]
    nominal: Option<PathBuf>,
}

/// Where a command writes, and whether it draws.
#[derive(Debug, Args)]
pub struct OutputArgs {
    /// Output folder (the JSON, the figures, and for a run its traces and index.html); created
    /// if missing, and checked to be writable before anything runs
    #[arg(long, value_name = "DIR", default_value = "results")]
    pub out: PathBuf,

    /// Skip the figures (PNG and SVG); everything else is still written
    #[arg(long)]
    pub no_plots: bool,
}

/// The scenario of the file (or the paper's), with the flags applied, validated. A bad value from
/// a flag is reported under the flag's name, one from the file under the file and key path.
pub fn build_scenario(args: &ScenarioArgs, model: Option<&Path>) -> Result<ValidScenario, Failure> {
    validated(args, with_flags(args, model)?)
}

/// The scenario of the file (or the paper's) with the flags applied, not yet validated.
pub fn with_flags(args: &ScenarioArgs, model: Option<&Path>) -> Result<Scenario, Failure> {
    let mut s = match &args.config {
        Some(path) => Scenario::from_json_file(path)
            .map_err(Failure::input)?
            .into_inner(),
        None => Scenario::default(),
    };
    if let Some(m) = model {
        s.plant.model = Some(m.to_path_buf());
    }
    if let Some(n) = args.iterations {
        s.iterations = n;
    }
    if let Some(t) = args.duration {
        s.trajectory.duration = t;
    }
    let g = &mut s.gains;
    for (flag, gain) in [
        (args.kv, &mut g.kv),
        (args.kp, &mut g.kp),
        (args.sigma, &mut g.sigma),
    ] {
        if let Some(v) = flag {
            *gain = PerJoint::One(v);
        }
    }
    if let Some(v) = args.eta {
        g.eta = Some(PerJoint::One(v));
    }
    let l = &mut s.learning;
    // A law named again keeps the file's parameters; another law starts from its defaults.
    if let Some(name) = args.law.filter(|&name| name != l.law.name()) {
        l.law = Law::with_defaults(name);
    }
    l.lead_samples = args.lead_samples.unwrap_or(l.lead_samples);
    l.anti_windup = args.anti_windup.unwrap_or(l.anti_windup);
    l.output = args.learning_output.unwrap_or(l.output);
    l.qfilter_hz = if args.no_qfilter {
        None
    } else {
        args.qfilter_hz.or(l.qfilter_hz)
    };
    l.forgetting = args.forgetting.unwrap_or(l.forgetting);
    if let Some(g) = args.gamma {
        match &mut l.law {
            Law::InverseModel { gamma } => *gamma = g,
            other => {
                return Err(Failure::input(format!(
                    "--gamma {g}: only with the inverse-model law (--law inverse_model); the \
                     scenario's law is {}",
                    other.name().as_str()
                )))
            }
        }
    }
    if let Some(t) = args.tau_max {
        s.limits.tau_max = Some(PerJoint::One(t));
    }
    if args.no_model_limits {
        s.limits.from_models = false;
    }
    if let Some(text) = &args.plant_socket {
        let address = text
            .parse()
            .map_err(|e| Failure::input(format!("--plant-socket {e}")))?;
        s.plant.socket = Some(address);
        // The plant is the one served there, whatever model the file names.
        s.plant.model = None;
    }
    if let Some(t) = args.plant_timeout {
        s.plant.timeout = Some(t);
    }
    if let Some(nominal) = &args.nominal {
        s.nominal.model = Some(nominal.clone());
    }
    Ok(s)
}

/// `s` validated; a bad value that came from a flag is named by the flag.
pub fn validated(args: &ScenarioArgs, s: Scenario) -> Result<ValidScenario, Failure> {
    s.validate().map_err(|e| {
        let flag = match e.key.as_str() {
            "trajectory.duration" if args.duration.is_some() => Some("--duration".to_string()),
            "iterations" if args.iterations.is_some() => Some("--iterations".to_string()),
            k if k.starts_with("gains.") && !k.contains('[') => Some(format!("--{}", &k[6..])),
            "learning.lead_samples" if args.lead_samples.is_some() => {
                Some("--lead-samples".to_string())
            }
            "learning.qfilter_hz" if args.qfilter_hz.is_some() => Some("--qfilter-hz".to_string()),
            "learning.forgetting" if args.forgetting.is_some() => Some("--forgetting".to_string()),
            "learning.gamma" if args.gamma.is_some() => Some("--gamma".to_string()),
            "learning.anti_windup" if args.anti_windup.is_some() => {
                Some("--anti-windup".to_string())
            }
            "learning.law" if args.learning_output.is_some() && args.law.is_some() => {
                Some("--law".to_string())
            }
            "limits.tau_max" if args.tau_max.is_some() => Some("--tau-max".to_string()),
            "plant.timeout" if args.plant_timeout.is_some() => Some("--plant-timeout".to_string()),
            "nominal.model" if args.plant_socket.is_some() && args.nominal.is_none() => {
                Some("--nominal".to_string())
            }
            _ => None,
        };
        match (flag, &args.config) {
            (Some(flag), _) => {
                Failure::input(format!("{flag} {}: expected {}", e.value, e.expected))
            }
            (None, Some(file)) => Failure::input(format!("{}: {e}", file.display())),
            (None, None) => Failure::input(e),
        }
    })
}

/// An error found once the plant is known, named under the scenario file if there is one.
pub fn in_config(args: &ScenarioArgs, e: impl std::fmt::Display) -> Failure {
    match &args.config {
        Some(file) => Failure::input(format!("{}: {e}", file.display())),
        None => Failure::input(e),
    }
}
