//! Numbers (and sizes) in messages, in short form: `1e308`, not 309 digits; `1e-300`, not 300 decimals.

/// `v` as the shortest text that reads back to it: plain decimal between 1e-4 and 1e15 in
/// magnitude (and for 0), scientific notation beyond; `inf`, `-inf`, `NaN` as Rust writes them.
pub fn number(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-4..1e15).contains(&a) {
        v.to_string()
    } else {
        format!("{v:e}")
    }
}

/// `v` with `decimals` digits after the point while it is below 1e6 in magnitude, in scientific
/// notation with as many beyond (a diverging torque, a range given as 1e300): never hundreds of
/// digits.
pub fn fixed(v: f64, decimals: usize) -> String {
    if v.abs() < 1e6 || !v.is_finite() {
        format!("{v:.decimals$}")
    } else {
        format!("{v:.decimals$e}")
    }
}

/// A size in bytes as people write it: `1 GiB`, `64 MiB`, `512 KiB`, or `100 bytes`.
pub fn bytes(n: u64) -> String {
    match n {
        n if n >= 1 << 30 && n.is_multiple_of(1 << 30) => format!("{} GiB", n >> 30),
        n if n >= 1 << 20 && n.is_multiple_of(1 << 20) => format!("{} MiB", n >> 20),
        n if n >= 1 << 10 && n.is_multiple_of(1 << 10) => format!("{} KiB", n >> 10),
        n => format!("{n} bytes"),
    }
}

#[cfg(test)]
mod tests {
    use super::{fixed, number};

    /// Fixed point for ordinary values, scientific for huge ones; never long.
    #[test]
    fn fixed_is_fixed_until_it_would_be_long() {
        assert_eq!(fixed(12.345678, 4), "12.3457");
        assert_eq!(fixed(-0.5, 2), "-0.50");
        assert_eq!(fixed(1e300, 4), "1.0000e300");
        assert_eq!(fixed(f64::NAN, 3), "NaN");
        assert!(fixed(-1.5e200, 3).len() < 12);
    }

    /// Short in every range, and exact: the text parses back to the same bits.
    #[test]
    fn numbers_are_short_and_exact() {
        for (v, want) in [
            (1e308, "1e308"),
            (1e-300, "1e-300"),
            (3600.0, "3600"),
            (0.001, "0.001"),
            (-2.5e-7, "-2.5e-7"),
            (0.0, "0"),
            (f64::INFINITY, "inf"),
        ] {
            assert_eq!(number(v), want);
        }
        for v in [1e308, 1e-300, 0.1 + 0.2, -123456.789, 5e-324] {
            assert_eq!(number(v).parse::<f64>().unwrap().to_bits(), v.to_bits());
        }
    }
}
