//! A scenario with values set by dotted key path (`gains.eta`, `noise.seed`, `plant.model`), as
//! a sweep's axes and the Python module's `Scenario.with_values` name them; `null` clears an
//! optional key.

use std::path::Path;

use serde_json::{Map, Value};

use super::file::{from_value, has_key, ScenarioError};
use super::validate::ValidScenario;

/// Why values could not be set on a scenario.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ValuesError {
    /// The key names no key of a scenario file.
    #[error("{key}: not a key of a scenario file (the keys are in docs/guide/scenarios.md)")]
    UnknownKey {
        /// The dotted key.
        key: String,
    },
    /// A key on the way holds a value, not an object (`gains.eta.x` where `gains.eta` is a
    /// number).
    #[error("{at}: holds a value, not an object")]
    NotAnObject {
        /// The key path of the value.
        at: String,
    },
    /// The scenario with the values set is not valid: the key path and what was expected.
    #[error("{0}")]
    Invalid(String),
}

impl ValidScenario {
    /// This scenario with each dotted key of `values` set to its value (`null` clears an
    /// optional key), read and validated as a scenario file would be.
    ///
    /// # Errors
    /// A key that names no scenario key, a value under a key that holds a number, or a value
    /// that is not valid there (the message a scenario file with it gets, without a file name).
    pub fn with_values<'k>(
        &self,
        values: impl IntoIterator<Item = (&'k str, Value)>,
    ) -> Result<ValidScenario, ValuesError> {
        let mut doc = serde_json::to_value(&**self)
            .map_err(|e| ValuesError::Invalid(format!("the scenario cannot be written: {e}")))?;
        for (key, value) in values {
            if !has_key(key) {
                return Err(ValuesError::UnknownKey { key: key.into() });
            }
            if let Some(at) = set_path(&mut doc, key, value) {
                return Err(ValuesError::NotAnObject { at });
            }
        }
        validated(doc, Path::new(""))
    }
}

/// `doc` read as a scenario of the file `path` (its key paths in the message, not the file's
/// name): a message of one line, `key: what is wrong`.
pub(crate) fn validated(doc: Value, path: &Path) -> Result<ValidScenario, ValuesError> {
    from_value(doc, path, "").map_err(|e| {
        ValuesError::Invalid(match e {
            ScenarioError::Parse { key, message, .. } => format!("{key}: {message}"),
            ScenarioError::Invalid { invalid, .. } => invalid.to_string(),
            other => other.to_string(),
        })
    })
}

/// Sets the dotted `key` of the object `doc` to `value`, creating the objects on the way (a
/// `null` on the way becomes an object); returns the key path at which a non-object stands, if
/// one does (and then sets nothing).
pub(crate) fn set_path(doc: &mut Value, key: &str, value: Value) -> Option<String> {
    let mut at = doc;
    let parts: Vec<&str> = key.split('.').collect();
    for (n, part) in parts.iter().enumerate() {
        if at.is_null() {
            *at = Value::Object(Map::new());
        }
        let Value::Object(map) = at else {
            return Some(parts[..n].join("."));
        };
        if n + 1 == parts.len() {
            map.insert((*part).to_string(), value);
            return None;
        }
        at = map
            .entry((*part).to_string())
            .or_insert(Value::Object(Map::new()));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{PerJoint, Scenario};

    fn paper() -> ValidScenario {
        Scenario::default()
            .validate()
            .expect("the paper's scenario is valid")
    }

    #[test]
    fn set_path_creates_objects_and_refuses_values_on_the_way() {
        let mut doc = serde_json::json!({"gains": {"eta": 3.0}, "noise": null});
        assert_eq!(set_path(&mut doc, "gains.kv", Value::from(10.0)), None);
        assert_eq!(set_path(&mut doc, "noise.seed", Value::from(4)), None);
        assert_eq!(doc["gains"]["eta"], 3.0);
        assert_eq!(doc["gains"]["kv"], 10.0);
        assert_eq!(doc["noise"]["seed"], 4);
        assert_eq!(
            set_path(&mut doc, "gains.eta.x", Value::from(1)),
            Some("gains.eta".to_string())
        );
    }

    #[test]
    fn values_set_clear_and_refuse_by_key() {
        let s = paper()
            .with_values([
                ("gains.eta", Value::from(5.0)),
                ("learning.qfilter_hz", Value::from(40.0)),
            ])
            .expect("valid values");
        assert_eq!(s.gains.eta, Some(PerJoint::One(5.0)));
        assert_eq!(s.learning.qfilter_hz, Some(40.0));
        let cleared = s
            .with_values([("learning.qfilter_hz", Value::Null)])
            .expect("null clears an optional key");
        assert_eq!(cleared.learning.qfilter_hz, None);
        assert!(matches!(
            paper().with_values([("gains.etta", Value::from(1.0))]),
            Err(ValuesError::UnknownKey { .. })
        ));
        let Err(ValuesError::Invalid(message)) =
            paper().with_values([("gains.eta", Value::from(-1.0))])
        else {
            panic!("a negative η is refused");
        };
        assert!(message.starts_with("gains.eta"), "{message}");
    }
}
