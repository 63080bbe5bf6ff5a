//! The external disturbance d(t) of Eq. (1), a sum of sines per joint.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// One term a·sin(2π f t + φ).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Sine {
    /// Amplitude a, N·m.
    pub amplitude: f64,
    /// Frequency f, Hz.
    #[schemars(range(min = 0))]
    pub frequency_hz: f64,
    /// Phase φ, rad.
    #[serde(default)]
    pub phase: f64,
}

/// d(t) = scale · Σ a sin(2π f t + φ), per joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Disturbance {
    /// Factor on every term; 0 turns the disturbance off.
    pub scale: f64,
    /// The terms acting on each joint (one list per joint).
    pub joints: Vec<Vec<Sine>>,
}

impl Disturbance {
    /// The paper's 100 sin(πt) + 50 sin(2πt) N·m.
    pub const PAPER_TERMS: [Sine; 2] = [
        Sine {
            amplitude: 100.0,
            frequency_hz: 0.5,
            phase: 0.0,
        },
        Sine {
            amplitude: 50.0,
            frequency_hz: 1.0,
            phase: 0.0,
        },
    ];

    /// The paper's d(t) = 100 sin(πt) + 50 sin(2πt) N·m on each of `n` joints.
    pub fn paper(n: usize) -> Self {
        Disturbance {
            scale: 1.0,
            joints: vec![Self::PAPER_TERMS.to_vec(); n],
        }
    }

    /// d(t), N·m, written into `out` (one entry per joint; allocation-free).
    pub fn at_into(&self, t: f64, out: &mut [f64]) {
        for (o, terms) in out.iter_mut().zip(&self.joints) {
            let sum: f64 = terms
                .iter()
                .map(|s| s.amplitude * (2.0 * PI * s.frequency_hz * t + s.phase).sin())
                .sum();
            *o = sum * self.scale;
        }
    }

    /// d(t), N·m.
    pub fn at(&self, t: f64) -> Vec<f64> {
        let mut out = vec![0.0; self.joints.len()];
        self.at_into(t, &mut out);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The printed formula at t = 0.37 s, on every joint.
    #[test]
    fn matches_paper_formula() {
        let t: f64 = 0.37;
        let want = 100.0 * (PI * t).sin() + 50.0 * (2.0 * PI * t).sin();
        for d in Disturbance::paper(3).at(t) {
            assert_relative_eq!(d, want, max_relative = 1e-14);
        }
    }

    /// A zero scale turns the disturbance off exactly.
    #[test]
    fn zero_scale_is_off() {
        let d = Disturbance {
            scale: 0.0,
            ..Disturbance::paper(2)
        };
        assert_eq!(d.at(0.81), vec![0.0, 0.0]);
    }
}
