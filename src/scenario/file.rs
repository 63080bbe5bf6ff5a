//! Reading a scenario file: bounded, strict (unknown keys, arrays where objects belong and
//! wrong types are refused at their key path), and accepting a `summary.json`, whose scenario
//! re-runs its result.

use std::path::{Path, PathBuf};

use super::error::InvalidValue;
use super::learning::{Law, NormOptimalSpec};
use super::per_joint::PerJoint;
use super::spec::{FourierSpec, NoiseSpec, Scenario};
use super::validate::ValidScenario;
use crate::disturbance::Sine;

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

impl Scenario {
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

/// The text of the scenario file at `path` (see [`crate::files::read_bounded`]), at most
/// [`MAX_SCENARIO_BYTES`].
fn read_limited(path: &Path) -> std::io::Result<String> {
    crate::files::read_text_bounded(path, MAX_SCENARIO_BYTES, "a scenario or summary file")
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
    if let Some(key) = array_for_object(&value, &shape(), prefix.trim_end_matches('.')) {
        return Err(parse_err(
            key,
            "expected an object ({...}), found an array".into(),
        ));
    }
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
    s.plant.joints = Some(Vec::new());
    s.plant.socket = Some(crate::plant::socket::SocketAddress::Unix(PathBuf::new()));
    s.plant.timeout = Some(1.0);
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
pub const SUMMARY_KEYS: [&str; 18] = [
    "schema_version",
    "provenance",
    "mujoco_version",
    "model",
    "plant_simulator",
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
    "torque_limits_from",
    "joints",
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
    s.trajectory.fourier = Some(FourierSpec {
        base_frequency: 1.0,
        offset: vec![0.0],
        sine: vec![vec![0.0]],
        cosine: vec![vec![0.0]],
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
/// `shape` has an object, if any.
fn array_for_object(
    value: &serde_json::Value,
    shape: &serde_json::Value,
    path: &str,
) -> Option<String> {
    use serde_json::Value;
    let at = |key: &str| {
        if path.is_empty() {
            key.to_string()
        } else {
            format!("{path}.{key}")
        }
    };
    match (value, shape) {
        (Value::Array(_), Value::Object(_)) => Some(if path.is_empty() {
            ".".into()
        } else {
            path.to_string()
        }),
        (Value::Object(o), Value::Object(s)) => o
            .iter()
            .find_map(|(k, v)| s.get(k).and_then(|sv| array_for_object(v, sv, &at(k)))),
        (Value::Array(items), Value::Array(s)) => s.first().and_then(|first| {
            items
                .iter()
                .enumerate()
                .find_map(|(i, v)| array_for_object(v, first, &format!("{path}[{i}]")))
        }),
        _ => None,
    }
}
