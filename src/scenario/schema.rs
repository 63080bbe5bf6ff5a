//! The JSON Schema of a scenario file, generated from the serde types of [`super::spec`] (with
//! schemars, which reads their `#[serde]` attributes and takes their docs as descriptions), so
//! that an editor can check a scenario file and the schema cannot drift from the reader.
//!
//! What the schema does not say is left to [`super::Scenario::validate`]: bounds that depend on
//! other values (`trajectory.duration` a whole multiple of `dt`, `learning.qfilter_hz` below the
//! Nyquist frequency, `learning.lead_samples` at most N, the norm-optimal law's options), the
//! per-joint lengths (checked against the plant's n), the gains' and weights' signs, and that a
//! `noise` object names its `seed`.

use super::spec::Scenario;

/// The JSON Schema (draft 2020-12) of a scenario file: what [`Scenario::from_json_file`] reads
/// from a scenario object. A `summary.json` is read through its `"scenario"` member, which
/// follows this schema; the summary itself does not.
pub fn schema() -> serde_json::Value {
    let mut generated = schemars::schema_for!(Scenario).to_value();
    unwrap_descriptions(&mut generated);
    // The draft, title and description first, for a person reading it.
    let mut schema = serde_json::json!({
        "$schema": generated["$schema"].take(),
        "title": "mj_ilc scenario file",
        "description": "A scenario for mj_ilc (--config FILE): every key is optional, and a missing \
                        one takes the paper's value, so {} is the paper's scenario (section 4).",
    });
    if let (Some(head), serde_json::Value::Object(rest)) = (schema.as_object_mut(), generated) {
        for (key, value) in rest {
            head.entry(key).or_insert(value);
        }
    }
    schema
}

/// Every `description` in `value` with the doc comments' line breaks inside a paragraph made
/// spaces (an editor shows a description as it is, and the lines were wrapped for the source);
/// paragraph breaks are kept.
fn unwrap_descriptions(value: &mut serde_json::Value) {
    use serde_json::Value;
    match value {
        Value::Object(map) => {
            for (key, v) in map.iter_mut() {
                match v {
                    Value::String(text) if key == "description" => {
                        *text = text
                            .split("\n\n")
                            .map(|p| p.split('\n').map(str::trim).collect::<Vec<_>>().join(" "))
                            .collect::<Vec<_>>()
                            .join("\n\n");
                    }
                    _ => unwrap_descriptions(v),
                }
            }
        }
        Value::Array(items) => items.iter_mut().for_each(unwrap_descriptions),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The schema is a 2020-12 document whose top level refuses unknown keys, as the reader does.
    #[test]
    fn is_a_closed_object() {
        let s = schema();
        assert_eq!(s["$schema"], "https://json-schema.org/draft/2020-12/schema");
        assert_eq!(s["type"], "object");
        assert_eq!(s["additionalProperties"], false);
        assert!(s["properties"]["gains"].is_object(), "{s}");
    }

    /// A description keeps its paragraphs but not the source's line wrapping.
    #[test]
    fn descriptions_are_unwrapped() {
        let mut v = serde_json::json!({"a": [{"description": "one\ntwo\n\nthree"}],
                                       "properties": {"description": {"description": "x\ny"}}});
        unwrap_descriptions(&mut v);
        assert_eq!(v["a"][0]["description"], "one two\n\nthree");
        assert_eq!(v["properties"]["description"]["description"], "x y");
    }
}
