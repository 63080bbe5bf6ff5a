//! A scenario value out of range, named by its key path.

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

/// `Ok` if `ok`, else the [`InvalidValue`] of `value` at `key`.
pub(crate) fn check(key: &str, value: f64, ok: bool, expected: &str) -> Result<(), InvalidValue> {
    if ok {
        Ok(())
    } else {
        Err(InvalidValue {
            key: key.to_string(),
            value: crate::format::number(value),
            expected: expected.to_string(),
        })
    }
}
