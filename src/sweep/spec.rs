//! The sweep file: one base scenario, the full product of axes of values (and/or an explicit
//! list of cases), each case a complete, validated scenario with a stable id.

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use super::partition::Partition;
use crate::scenario::{self, ScenarioError, ValidScenario};

/// The axis name that stands for `noise.seed`.
pub const SEEDS: &str = "seeds";

/// Most cases a sweep may have: far beyond the thousands of a study on a cluster, it keeps a
/// typo (three axes of a hundred values) from building millions of scenarios (about 1 kB each)
/// before anything runs.
pub const MAX_CASES: usize = 100_000;

/// Largest sweep file read, bytes.
pub const MAX_SWEEP_BYTES: u64 = 64 << 20;

/// Why a sweep file cannot be used. Every variant names the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// The file cannot be read.
    #[error("{path}: cannot read the sweep file: {source}")]
    Read {
        /// The sweep file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not a sweep object (unknown key, wrong type, not JSON).
    #[error("{path}: {key}: {message}")]
    Parse {
        /// The sweep file.
        path: PathBuf,
        /// Key path of the problem in the sweep file (`.` for the top level).
        key: String,
        /// What is wrong and what is expected.
        message: String,
    },
    /// An axis or a case names a key the scenario does not have.
    #[error(
        "{path}: {at}: the scenario has no key \"{key}\" (expected a key path of a scenario \
         file, e.g. gains.eta, learning.law, plant.model, noise.q_std, or \"seeds\")"
    )]
    UnknownKey {
        /// The sweep file.
        path: PathBuf,
        /// Where in the sweep file (`axes`, `cases[2]`).
        at: String,
        /// The key path.
        key: String,
    },
    /// An axis without values.
    #[error("{path}: axes.{key}: an empty list: expected at least one value")]
    EmptyAxis {
        /// The sweep file.
        path: PathBuf,
        /// The axis.
        key: String,
    },
    /// Neither axes nor cases.
    #[error("{path}: no cases: expected \"axes\" with values, or \"cases\", or both")]
    NoCases {
        /// The sweep file.
        path: PathBuf,
    },
    /// More cases than [`MAX_CASES`].
    #[error("{path}: {count_} cases: expected at most {MAX_CASES}", count_ = crate::format::number(*.count))]
    TooManyCases {
        /// The sweep file.
        path: PathBuf,
        /// How many the axes and cases make.
        count: f64,
    },
    /// The base scenario file cannot be used.
    #[error("{path}: base: {source}")]
    Base {
        /// The sweep file.
        path: PathBuf,
        /// What is wrong with the base scenario.
        #[source]
        source: ScenarioError,
    },
    /// A case is not a valid scenario.
    #[error("{path}: case {id} ({values}): {problem}")]
    Case {
        /// The sweep file.
        path: PathBuf,
        /// The case id.
        id: usize,
        /// Its values, as `key = value, ...`.
        values: String,
        /// What is wrong, by scenario key path.
        problem: String,
    },
}

/// The sweep file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    #[serde(default)]
    base: Option<Value>,
    #[serde(default)]
    axes: Map<String, Value>,
    #[serde(default)]
    cases: Vec<Map<String, Value>>,
}

/// One axis: a key path and its values, as written.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Axis {
    /// The key path (`seeds` for `noise.seed`).
    pub key: String,
    /// Its values, as written in the sweep file.
    pub values: Vec<Value>,
}

/// One case of a sweep.
#[derive(Debug, Clone)]
pub struct Case {
    /// Its id, from 0 (see the module's documentation for the order).
    pub id: usize,
    /// The values it sets, key path → value as written in the sweep file.
    pub values: Map<String, Value>,
    /// The complete scenario.
    pub scenario: ValidScenario,
}

impl Case {
    /// Its values as `key = value, ...` (values as compact JSON).
    pub fn describe(&self) -> String {
        describe(&self.values)
    }
}

fn describe(values: &Map<String, Value>) -> String {
    let parts: Vec<String> = values.iter().map(|(k, v)| format!("{k} = {v}")).collect();
    if parts.is_empty() {
        "the base scenario".into()
    } else {
        parts.join(", ")
    }
}

/// A sweep: every case, built and validated.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The sweep file.
    pub file: PathBuf,
    /// SHA-256 of the sweep file's bytes, lower-case hex: what ties a case's results to the file
    /// that defined it.
    pub sha256: String,
    /// The axes, in the order written.
    pub axes: Vec<Axis>,
    /// Every key path a case sets: the axes' in order, then the explicit cases' new ones in the
    /// order they first appear.
    pub columns: Vec<String>,
    /// The cases, by id.
    pub cases: Vec<Case>,
}

impl Sweep {
    /// Reads the sweep file at `path` and builds every case.
    ///
    /// # Errors
    /// The file cannot be read or is not a sweep object; an axis or case names a key the
    /// scenario does not have; an empty axis; no cases; a case that is not a valid scenario
    /// (named by its id and values).
    pub fn from_file(path: &Path) -> Result<Sweep, SweepError> {
        let bytes = crate::files::read_bounded(path, MAX_SWEEP_BYTES, "a sweep file").map_err(
            |source| SweepError::Read {
                path: path.to_path_buf(),
                source,
            },
        )?;
        let parse = |key: String, message: String| SweepError::Parse {
            path: path.to_path_buf(),
            key,
            message,
        };
        let text = std::str::from_utf8(&bytes)
            .map_err(|e| parse(".".into(), format!("not UTF-8 text: {e}")))?;
        let mut de = serde_json::Deserializer::from_str(text);
        let file: SweepFile = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let key = e.path().to_string();
            parse(key, e.into_inner().to_string())
        })?;
        de.end()
            .map_err(|e| parse(".".into(), format!("not valid JSON: {e}")))?;
        let dir = path.parent().unwrap_or(Path::new("")).to_path_buf();
        let base = base_value(path, &dir, file.base)?;

        let mut axes = Vec::with_capacity(file.axes.len());
        for (key, values) in file.axes {
            check_key(path, "axes", &key)?;
            let Value::Array(values) = values else {
                return Err(parse(
                    format!("axes.{key}"),
                    format!("expected a list of values, found {values}"),
                ));
            };
            if values.is_empty() {
                return Err(SweepError::EmptyAxis {
                    path: path.to_path_buf(),
                    key,
                });
            }
            axes.push(Axis { key, values });
        }
        for (i, case) in file.cases.iter().enumerate() {
            for key in case.keys() {
                check_key(path, &format!("cases[{i}]"), key)?;
            }
        }
        let product = if axes.is_empty() {
            0.0
        } else {
            axes.iter().map(|a| a.values.len() as f64).product::<f64>()
        };
        let count = product + file.cases.len() as f64;
        if count == 0.0 {
            return Err(SweepError::NoCases {
                path: path.to_path_buf(),
            });
        }
        if count > MAX_CASES as f64 {
            return Err(SweepError::TooManyCases {
                path: path.to_path_buf(),
                count,
            });
        }
        let mut columns: Vec<String> = axes.iter().map(|a| a.key.clone()).collect();
        for case in &file.cases {
            for key in case.keys() {
                if !columns.contains(key) {
                    columns.push(key.clone());
                }
            }
        }
        let mut values: Vec<Map<String, Value>> = (0..product as usize)
            .map(|id| product_values(&axes, id))
            .collect();
        values.extend(file.cases);
        let cases = values
            .into_par_iter()
            .enumerate()
            .map(|(id, values)| build_case(path, &dir, &base, id, values))
            .collect::<Result<Vec<Case>, SweepError>>()?;
        Ok(Sweep {
            file: path.to_path_buf(),
            sha256: crate::plant::sha256_hex(&bytes),
            axes,
            columns,
            cases,
        })
    }

    /// The cases `partition` owns, in id order.
    pub fn owned(&self, partition: Partition) -> impl Iterator<Item = &Case> {
        self.cases.iter().filter(move |c| partition.owns(c.id))
    }
}

/// The values of product case `id`: the first axis outermost, the last fastest.
fn product_values(axes: &[Axis], id: usize) -> Map<String, Value> {
    let mut rest = id;
    let mut picks = vec![0; axes.len()];
    for (pick, axis) in picks.iter_mut().zip(axes).rev() {
        *pick = rest % axis.values.len();
        rest /= axis.values.len();
    }
    axes.iter()
        .zip(picks)
        .map(|(a, i)| (a.key.clone(), a.values[i].clone()))
        .collect()
}

/// The base scenario as a JSON object, its model paths resolved.
fn base_value(path: &Path, dir: &Path, base: Option<Value>) -> Result<Value, SweepError> {
    match base {
        None => Ok(Value::Object(Map::new())),
        Some(Value::String(file)) => {
            let file = dir.join(file);
            let (value, prefix) =
                scenario::scenario_value(&file).map_err(|source| SweepError::Base {
                    path: path.to_path_buf(),
                    source,
                })?;
            // A summary's scenario is re-checked as a scenario of its own file.
            scenario::from_value(value.clone(), &file, prefix).map_err(|source| {
                SweepError::Base {
                    path: path.to_path_buf(),
                    source,
                }
            })?;
            Ok(value)
        }
        Some(mut value @ Value::Object(_)) => {
            scenario::resolve_model_paths(&mut value, dir);
            Ok(value)
        }
        Some(other) => Err(SweepError::Parse {
            path: path.to_path_buf(),
            key: "base".into(),
            message: format!(
                "expected a scenario object or the path of a scenario file, found {other}"
            ),
        }),
    }
}

fn check_key(path: &Path, at: &str, key: &str) -> Result<(), SweepError> {
    if key == SEEDS || scenario::has_key(key) {
        Ok(())
    } else {
        Err(SweepError::UnknownKey {
            path: path.to_path_buf(),
            at: at.into(),
            key: key.into(),
        })
    }
}

/// The base with `values` set, as a validated scenario.
fn build_case(
    path: &Path,
    dir: &Path,
    base: &Value,
    id: usize,
    values: Map<String, Value>,
) -> Result<Case, SweepError> {
    let fail = |problem: String| SweepError::Case {
        path: path.to_path_buf(),
        id,
        values: describe(&values),
        problem,
    };
    let mut doc = base.clone();
    for (key, value) in &values {
        let key = if key == SEEDS { "noise.seed" } else { key };
        let mut value = value.clone();
        if let (Value::String(p), "plant.model" | "nominal.model") = (&mut value, key) {
            if Path::new(p.as_str()).is_relative() {
                *p = dir.join(p.as_str()).to_string_lossy().into_owned();
            }
        }
        if let Some(at) = scenario::set_path(&mut doc, key, value) {
            return Err(fail(format!("{at}: holds a value, not an object")));
        }
    }
    let scenario = scenario::validated(doc, path).map_err(|e| fail(e.to_string()))?;
    if values.contains_key(SEEDS) {
        let noisy = scenario
            .noise
            .is_some_and(|n| n.q_std > 0.0 || n.qd_std > 0.0);
        if !noisy {
            return Err(fail(
                "seeds: the scenario has no noise to seed (give noise.q_std or noise.qd_std > 0)"
                    .into(),
            ));
        }
    }
    Ok(Case {
        id,
        values,
        scenario,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axes(lens: &[usize]) -> Vec<Axis> {
        lens.iter()
            .enumerate()
            .map(|(a, &n)| Axis {
                key: format!("a{a}"),
                values: (0..n).map(|v| Value::from(v as u64)).collect(),
            })
            .collect()
    }

    /// The documented order: nested loops, the first axis outermost.
    #[test]
    fn product_ids_run_like_nested_loops() {
        let ax = axes(&[2, 3, 4]);
        let mut id = 0;
        for i in 0..2u64 {
            for j in 0..3u64 {
                for k in 0..4u64 {
                    let v = product_values(&ax, id);
                    assert_eq!(
                        (v["a0"].as_u64(), v["a1"].as_u64(), v["a2"].as_u64()),
                        (Some(i), Some(j), Some(k)),
                        "id {id}"
                    );
                    id += 1;
                }
            }
        }
    }
}
