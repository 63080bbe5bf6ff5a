//! Parsers of flag values, each error saying what the flag takes.

/// A flag's value that is not what the flag takes, by what it should have been (clap prints it
/// after the flag's name).
#[derive(Debug, thiserror::Error)]
pub enum FlagValue {
    #[error("{value} is not allowed: expected a finite number > 0")]
    Positive { value: String },
    #[error("'{text}' is not a number: expected a finite number > 0")]
    Number { text: String },
    #[error("'{text}' is not allowed: expected a whole number >= 1")]
    Count { text: String },
}

pub fn positive_number(s: &str) -> Result<f64, FlagValue> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(FlagValue::Positive {
            value: mj_ilc::format::number(v),
        }),
        Err(_) => Err(FlagValue::Number { text: s.into() }),
    }
}

pub fn positive_count(s: &str) -> Result<usize, FlagValue> {
    match s.trim().parse::<usize>() {
        Ok(v) if v > 0 => Ok(v),
        _ => Err(FlagValue::Count { text: s.into() }),
    }
}
