//! The scenario file's JSON Schema (`mj_ilc::scenario::schema`, `mj_ilc schema`): it accepts
//! every shipped scenario and a written summary's `scenario`, refuses bad documents for the
//! reason each is bad, and agrees with the library's own reader on every document here.

use crate::common;

use std::path::{Path, PathBuf};

use serde_json::{json, Value};

use common::{mj_ilc, shell, stderr, stdout, summary};
use mj_ilc::scenario::{Scenario, ScenarioError};

/// The draft schemars writes (its default settings: JSON Schema 2020-12).
const DRAFT: &str = "https://json-schema.org/draft/2020-12/schema";

fn validator() -> jsonschema::Validator {
    jsonschema::validator_for(&mj_ilc::scenario::schema()).expect("the schema is a valid schema")
}

/// Each error of `doc` against the schema, as (instance path, keyword), with those of every
/// branch of a failed `anyOf` (where a per-joint value or an optional object says what is wrong).
fn errors(v: &jsonschema::Validator, doc: &Value) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for e in v.iter_errors(doc) {
        flatten(&e, &mut out);
    }
    out
}

fn flatten(e: &jsonschema::ValidationError<'_>, out: &mut Vec<(String, String)>) {
    out.push((
        e.instance_path().to_string(),
        e.kind().keyword().to_string(),
    ));
    if let jsonschema::error::ValidationErrorKind::AnyOf { context } = e.kind() {
        for inner in context.iter().flatten() {
            flatten(inner, out);
        }
    }
}

/// The library's reader on `doc`, written as a scenario file into `dir`.
fn read(dir: &Path, name: &str, doc: &Value) -> Result<(), ScenarioError> {
    let path = dir.join(name);
    std::fs::write(&path, serde_json::to_string_pretty(doc).unwrap()).unwrap();
    Scenario::from_json_file(&path).map(drop)
}

fn json_files(dir: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    files
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Every file of models/scenarios/ is valid under the schema, and the reader accepts it.
#[test]
fn every_shipped_scenario_validates() {
    let v = validator();
    let files = json_files("models/scenarios");
    assert!(files.len() >= 20, "{files:?}");
    for file in files {
        assert_eq!(errors(&v, &read_json(&file)), [], "{}", file.display());
        Scenario::from_json_file(&file).unwrap_or_else(|e| panic!("{e}"));
    }
}

/// The `base` scenario of every sweep of models/sweeps/ (an object, or the path of a scenario
/// file) is valid, and the reader accepts it.
#[test]
fn every_sweep_base_validates() {
    let v = validator();
    let dir = tempfile::tempdir().unwrap();
    for file in json_files("models/sweeps") {
        let base = match &read_json(&file)["base"] {
            Value::String(p) => read_json(&file.parent().unwrap().join(p)),
            other => other.clone(),
        };
        assert!(base.is_object(), "{}: {base}", file.display());
        assert_eq!(errors(&v, &base), [], "{}", file.display());
        read(dir.path(), "base.json", &base).unwrap_or_else(|e| panic!("{e}"));
    }
}

/// Hand-written documents that use what the shipped ones do not (each law's parameters, noise,
/// per-joint limits, null for the optional keys), the paper's scenario as serialized, and `{}`:
/// the schema and the reader accept each.
#[test]
fn documents_the_reader_accepts_validate() {
    let good = [
        json!({}),
        serde_json::to_value(Scenario::default()).unwrap(),
        json!({"learning": {"law": "inverse_model", "gamma": 0.5, "anti_windup": "freeze"},
               "limits": {"tau_max": [50, 20], "from_models": false},
               "noise": {"q_std": 1e-5, "seed": 3}, "initial_offset": [0.01, -0.01]}),
        json!({"learning": {"law": "norm_optimal",
                            "norm_optimal": {"q": [1, 2], "r": 1e-16, "mismatch_limit": null}}}),
        json!({"learning": {"law": "paper", "gamma": null, "norm_optimal": null},
               "plant": {"model": null}, "noise": null, "disturbance": {"sines": null}}),
        json!({"disturbance": {"scale": 0.5,
                               "sines": [[{"amplitude": 1, "frequency_hz": 2, "phase": 0.1}], []]}}),
        json!({"trajectory": {"duration": 2, "fourier": {"base_frequency": 0.5, "offset": [0, 0.1],
                              "sine": [[0.1, -0.1], [0.2, -0.2]], "cosine": [[0, 0], [0.1, 0]]}}}),
    ];
    let v = validator();
    let dir = tempfile::tempdir().unwrap();
    for doc in good {
        assert_eq!(errors(&v, &doc), [], "{doc}");
        read(dir.path(), "good.json", &doc).unwrap_or_else(|e| panic!("{doc}: {e}"));
    }
}

/// A summary.json a run wrote: its `scenario` member is valid under the schema (the summary
/// itself is not a scenario: its other keys are unknown to the schema), and the reader accepts
/// the summary.
#[test]
fn a_written_summary_scenario_validates() {
    let dir = tempfile::tempdir().unwrap();
    let args = ["--iterations", "1", "--duration", "0.05", "--no-plots"];
    let o = mj_ilc(dir.path(), &[&args[..], &["--out", "out"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&dir.path().join("out"));
    let v = validator();
    assert_eq!(errors(&v, &s["scenario"]), []);
    assert!(errors(&v, &s).contains(&(String::new(), "additionalProperties".into())));
    Scenario::from_json_file(&dir.path().join("out/summary.json")).unwrap();
}

/// Bad documents, each with the error the schema must give (instance path, keyword); the reader
/// refuses every one as well.
#[test]
fn bad_documents_are_refused_for_their_reason() {
    let bad = [
        (
            json!({"iterations": 5, "colour": "red"}),
            "",
            "additionalProperties",
        ),
        (json!({"$schema": DRAFT}), "", "additionalProperties"),
        (
            json!({"gains": {"kv": 150, "kd": 3}}),
            "/gains",
            "additionalProperties",
        ),
        (
            json!({"learning": {"law": "norm_optimal", "norm_optimal": {"q": 1, "w": 2}}}),
            "/learning/norm_optimal",
            "additionalProperties",
        ),
        (json!({"dt": "0.001"}), "/dt", "type"),
        (json!({"iterations": 2.5}), "/iterations", "type"),
        (json!({"plant": []}), "/plant", "type"),
        (
            json!({"trajectory": {"start": ["0", 1]}}),
            "/trajectory/start/0",
            "type",
        ),
        (
            json!({"disturbance": {"sines": [[1.0, 2.0]]}}),
            "/disturbance/sines/0/0",
            "type",
        ),
        (
            json!({"disturbance": {"sines": [[{"amplitude": 1}]]}}),
            "/disturbance/sines/0/0",
            "required",
        ),
        (json!({"gains": {"eta": [1, "2"]}}), "/gains/eta/1", "type"),
        (json!({"gains": {"kv": null}}), "/gains/kv", "anyOf"),
        (
            json!({"learning": {"law": "paper", "gamma": 0.5}}),
            "/learning/law",
            "const",
        ),
        (json!({"learning": {"gamma": 0.5}}), "/learning", "required"),
        (
            json!({"trajectory": {"fourier": {"base_frequency": 0.5, "offset": [0, 0]}}}),
            "/trajectory/fourier",
            "required",
        ),
        (
            json!({"trajectory": {"fourier": {"base_frequency": 0, "offset": [0],
                                              "sine": [[0.1]], "cosine": [[0]]}}}),
            "/trajectory/fourier/base_frequency",
            "exclusiveMinimum",
        ),
        (json!({"iterations": 0}), "/iterations", "minimum"),
        (json!({"dt": 0}), "/dt", "exclusiveMinimum"),
        (
            json!({"learning": {"forgetting": 1}}),
            "/learning/forgetting",
            "exclusiveMaximum",
        ),
    ];
    let v = validator();
    let dir = tempfile::tempdir().unwrap();
    for (doc, path, keyword) in bad {
        let found = errors(&v, &doc);
        assert!(
            found.contains(&(path.to_string(), keyword.to_string())),
            "{doc}: expected {keyword} at '{path}', found {found:?}"
        );
        assert!(
            read(dir.path(), "bad.json", &doc).is_err(),
            "the reader accepts {doc}"
        );
    }
}

/// An unknown law name is refused by both.
#[test]
fn an_unknown_law_is_refused() {
    let doc = json!({"learning": {"law": "pid"}});
    let found = errors(&validator(), &doc);
    assert!(found.iter().any(|(p, _)| p == "/learning/law"), "{found:?}");
    let dir = tempfile::tempdir().unwrap();
    assert!(read(dir.path(), "bad.json", &doc).is_err());
}

/// `mj_ilc schema` exits 0 and prints the library's schema, as JSON of the 2020-12 draft;
/// `--out` writes the same to a file.
#[test]
fn the_command_prints_the_schema() {
    let dir = tempfile::tempdir().unwrap();
    let o = mj_ilc(dir.path(), &["schema"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let printed: Value = serde_json::from_str(&stdout(&o)).expect("stdout is JSON");
    assert_eq!(printed["$schema"], DRAFT);
    assert_eq!(printed, mj_ilc::scenario::schema());
    let o = mj_ilc(dir.path(), &["schema", "--out", "s.json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(read_json(&dir.path().join("s.json")), printed);
}

/// stdout that cannot be written (`> /dev/full`) is exit code 1 with one message, and a reader
/// that stops early (`| head -1`) ends it quietly: no panic either way.
#[test]
fn the_command_survives_bad_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let bin = common::bin();
    let o = shell("sh", dir.path(), &format!("{bin} schema > /dev/full"));
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("cannot write to stdout"),
        "{}",
        stderr(&o)
    );
    let o = shell("sh", dir.path(), &format!("{bin} schema | head -1"));
    assert_eq!(stdout(&o), "{\n");
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
}

/// The key paths of `node` (under `prefix`), following `$ref`s and `anyOf`/`oneOf` branches but
/// not the `if`/`then` rules: (every path, the leaf paths, whose value is not an object of keys).
fn key_paths(
    schema: &Value,
    node: &Value,
    prefix: &str,
    all: &mut std::collections::BTreeSet<String>,
    leaves: &mut std::collections::BTreeSet<String>,
) {
    let mut node = node;
    while let Some(r) = node.get("$ref").and_then(Value::as_str) {
        let name = r.rsplit('/').next().unwrap();
        node = &schema["$defs"][name];
    }
    for branch in ["anyOf", "oneOf"] {
        for alt in node
            .get(branch)
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            key_paths(schema, alt, prefix, all, leaves);
        }
    }
    match node.get("properties").and_then(Value::as_object) {
        Some(props) => {
            for (key, value) in props {
                let path = if prefix.is_empty() {
                    key.clone()
                } else {
                    format!("{prefix}.{key}")
                };
                all.insert(path.clone());
                key_paths(schema, value, &path, all, leaves);
            }
        }
        // A `null` branch (an optional object) is not a key of its own.
        None if !prefix.is_empty()
            && node.get("anyOf").is_none()
            && node.get("oneOf").is_none()
            && node.get("type") != Some(&json!("null")) =>
        {
            leaves.insert(prefix.to_string());
        }
        None => {}
    }
}

/// The keys the scenario reference's table names (`docs/guide/scenarios.md`, first column;
/// `` `a.b.q`, `.r` `` names a.b.q and a.b.r).
fn documented_keys() -> std::collections::BTreeSet<String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/guide/scenarios.md");
    let text = std::fs::read_to_string(path).unwrap();
    let mut keys = std::collections::BTreeSet::new();
    for line in text.lines().filter(|l| l.starts_with("| `")) {
        let first = line.split('|').nth(1).unwrap();
        let mut parent = String::new();
        for (k, span) in first.split('`').enumerate() {
            if k % 2 == 0 {
                continue;
            }
            let key = match span.strip_prefix('.') {
                Some(rest) => format!("{parent}.{rest}"),
                None => span.to_string(),
            };
            parent = key
                .rsplit_once('.')
                .map_or(String::new(), |(p, _)| p.to_string());
            keys.insert(key);
        }
    }
    keys
}

/// The book's scenario reference and the schema (that is, the serde types) name the same keys:
/// every documented key exists, and every key of the schema is documented, itself or as part of
/// an object the table describes whole (`noise`).
#[test]
fn the_scenario_reference_names_every_key_of_the_schema() {
    let schema = mj_ilc::scenario::schema();
    let (mut all, mut leaves) = Default::default();
    key_paths(&schema, &schema, "", &mut all, &mut leaves);
    let documented = documented_keys();
    assert!(documented.len() > 20, "{documented:?}");
    let unknown: Vec<_> = documented.iter().filter(|k| !all.contains(*k)).collect();
    assert!(
        unknown.is_empty(),
        "documented but not in the schema: {unknown:?}"
    );
    let covered = |leaf: &String| {
        documented.contains(leaf)
            || documented
                .iter()
                .any(|d| leaf.starts_with(d.as_str()) && leaf[d.len()..].starts_with('.'))
    };
    let missing: Vec<_> = leaves.iter().filter(|l| !covered(l)).collect();
    assert!(
        missing.is_empty(),
        "in the schema, not in the reference: {missing:?}"
    );
}
