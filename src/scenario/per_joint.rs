//! A scenario value given once for every joint or once per joint.

use serde::{Deserialize, Serialize};

use super::error::InvalidValue;

/// A number for every joint (`3`), or one number per joint (`[3, 3, 1.5]`).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum PerJoint {
    /// The same value on every joint.
    One(f64),
    /// One value per joint.
    Each(Vec<f64>),
}

impl<'de> Deserialize<'de> for PerJoint {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visit;
        impl<'de> serde::de::Visitor<'de> for Visit {
            type Value = PerJoint;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a number, or an array of numbers (one per joint)")
            }
            fn visit_f64<E>(self, v: f64) -> Result<PerJoint, E> {
                Ok(PerJoint::One(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<PerJoint, E> {
                Ok(PerJoint::One(v as f64))
            }
            fn visit_u64<E>(self, v: u64) -> Result<PerJoint, E> {
                Ok(PerJoint::One(v as f64))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<PerJoint, A::Error> {
                let mut out = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(64));
                while let Some(v) = seq.next_element::<f64>()? {
                    out.push(v);
                }
                Ok(PerJoint::Each(out))
            }
        }
        d.deserialize_any(Visit)
    }
}

/// What [`PerJoint`]'s `Deserialize` accepts: a number, or an array of numbers (any length: the
/// length is checked against the plant's n once it is known, [`PerJoint::resolve`]).
impl schemars::JsonSchema for PerJoint {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "PerJoint".into()
    }

    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "description": "A number for every joint (`3`), or one number per joint (`[3, 3, 1.5]`).",
            "anyOf": [
                { "type": "number" },
                { "type": "array", "items": { "type": "number" } }
            ]
        })
    }
}

impl PerJoint {
    /// Checks every value with `ok`; the error names `key` (and the index of an array entry).
    ///
    /// # Errors
    /// The first value `ok` refuses, named `key` (or `key[j]`).
    pub fn check(
        &self,
        key: &str,
        ok: impl Fn(f64) -> bool,
        expected: &str,
    ) -> Result<(), InvalidValue> {
        let bad = |key: String, v: f64| InvalidValue {
            key,
            value: crate::format::number(v),
            expected: expected.to_string(),
        };
        match self {
            PerJoint::One(v) if !ok(*v) => Err(bad(key.to_string(), *v)),
            PerJoint::Each(vs) => match vs.iter().position(|v| !ok(*v)) {
                Some(j) => Err(bad(format!("{key}[{j}]"), vs[j])),
                None => Ok(()),
            },
            PerJoint::One(_) => Ok(()),
        }
    }

    /// The n values; the error names `key` if an array is not n long.
    ///
    /// # Errors
    /// An array whose length is not `n`.
    pub fn resolve(&self, key: &str, n: usize) -> Result<Vec<f64>, InvalidValue> {
        match self {
            PerJoint::One(v) => Ok(vec![*v; n]),
            PerJoint::Each(vs) => {
                check_len(key, vs, n)
                    .map(|()| vs.clone())
                    .map_err(|e| InvalidValue {
                        expected: format!("a number or {}", e.expected),
                        ..e
                    })
            }
        }
    }
}

/// Checks that the array at `key` has one entry per joint.
pub(crate) fn check_len(key: &str, values: &[f64], n: usize) -> Result<(), InvalidValue> {
    if values.len() == n {
        Ok(())
    } else {
        Err(InvalidValue {
            key: key.to_string(),
            value: format!("{} number(s)", values.len()),
            expected: format!("{n} numbers, one per joint of the plant"),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A number and an array both parse; an array of the wrong length names its key and n.
    #[test]
    fn number_or_array() {
        let one: PerJoint = serde_json::from_str("3").unwrap();
        assert_eq!(one.resolve("gains.eta", 3).unwrap(), vec![3.0; 3]);
        let each: PerJoint = serde_json::from_str("[1, 2]").unwrap();
        assert_eq!(each.resolve("gains.eta", 2).unwrap(), vec![1.0, 2.0]);
        let e = each.resolve("gains.eta", 6).unwrap_err();
        assert_eq!(e.key, "gains.eta");
        assert!(e.expected.contains("6 numbers"), "{}", e.expected);
        let e = each.check("gains.eta", |v| v > 1.5, "> 1.5").unwrap_err();
        assert_eq!(e.key, "gains.eta[0]");
    }
}
