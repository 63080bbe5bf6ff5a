//! The external disturbance d(t) of Eq. (1), a sum of sines per joint.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// One term a·sin(2π f t + φ).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sine {
    /// Amplitude a, N·m.
    pub amplitude: f64,
    /// Frequency f, Hz.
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
    /// The terms acting on each joint.
    pub joints: [Vec<Sine>; 2],
}

impl Disturbance {
    /// The paper's d1(t) = d2(t) = 100 sin(πt) + 50 sin(2πt) N·m.
    pub fn paper() -> Self {
        let terms = vec![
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
        Disturbance {
            scale: 1.0,
            joints: [terms.clone(), terms],
        }
    }

    /// d(t), N·m.
    pub fn at(&self, t: f64) -> Vector2<f64> {
        let joint = |terms: &[Sine]| -> f64 {
            terms
                .iter()
                .map(|s| s.amplitude * (2.0 * PI * s.frequency_hz * t + s.phase).sin())
                .sum()
        };
        Vector2::new(joint(&self.joints[0]), joint(&self.joints[1])) * self.scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The printed formula at t = 0.37 s.
    #[test]
    fn matches_paper_formula() {
        let t: f64 = 0.37;
        let want = 100.0 * (PI * t).sin() + 50.0 * (2.0 * PI * t).sin();
        let d = Disturbance::paper().at(t);
        assert_relative_eq!(d[0], want, max_relative = 1e-14);
        assert_relative_eq!(d[1], want, max_relative = 1e-14);
    }

    /// A zero scale turns the disturbance off exactly.
    #[test]
    fn zero_scale_is_off() {
        let d = Disturbance {
            scale: 0.0,
            ..Disturbance::paper()
        };
        assert_eq!(d.at(0.81), Vector2::zeros());
    }
}
