//! The desired trajectory q_d(t) with its analytic derivatives.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, PI};

/// The rest-to-rest trajectory of section 4, per joint
/// q_dj(t) = start_j + amplitude_j (2π t/T − sin(2π t/T)), 0 ≤ t ≤ T.
///
/// With the paper's values (T = 4 s, start = (−π/2, 0) rad, amplitude = ¼ rad) each joint turns by
/// π/2 rad, starting and ending at rest. Changing `duration` stretches the same shape over the new
/// horizon, so it stays rest-to-rest.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// Horizon T, s.
    pub duration: f64,
    /// q_d(0), rad.
    pub start: [f64; 2],
    /// Amplitude of the (2πt/T − sin 2πt/T) term, rad.
    pub amplitude: [f64; 2],
}

/// Desired position, velocity and acceleration at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// q_d, rad.
    pub q: Vector2<f64>,
    /// q̇_d, rad/s.
    pub qd: Vector2<f64>,
    /// q̈_d, rad/s².
    pub qdd: Vector2<f64>,
}

impl Trajectory {
    /// The trajectory of section 4.
    pub const PAPER: Trajectory = Trajectory {
        duration: 4.0,
        start: [-FRAC_PI_2, 0.0],
        amplitude: [0.25, 0.25],
    };

    /// q_d, q̇_d, q̈_d at time `t`, s.
    pub fn at(&self, t: f64) -> Reference {
        let w = 2.0 * PI / self.duration;
        let (s, c) = (w * t).sin_cos();
        let a = Vector2::from(self.amplitude);
        Reference {
            q: Vector2::from(self.start) + a * (w * t - s),
            qd: a * (w * (1.0 - c)),
            qdd: a * (w * w * s),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The printed formula at t = 1.3 s, to rounding.
    #[test]
    fn matches_paper_formula() {
        let t: f64 = 1.3;
        let r = Trajectory::PAPER.at(t);
        let phase = 2.0 * PI * t / 4.0;
        assert_relative_eq!(
            r.q[0],
            -FRAC_PI_2 + 0.25 * (phase - phase.sin()),
            max_relative = 1e-15
        );
        assert_relative_eq!(r.q[1], 0.25 * (phase - phase.sin()), max_relative = 1e-15);
    }

    /// Rest to rest: zero velocity at both ends, and a net turn of π/2 rad per joint.
    #[test]
    fn rest_to_rest() {
        let p = Trajectory::PAPER;
        assert!(p.at(0.0).qd.amax() < 1e-15);
        assert!(p.at(p.duration).qd.amax() < 1e-14);
        assert_relative_eq!(
            p.at(p.duration).q[1] - p.at(0.0).q[1],
            FRAC_PI_2,
            max_relative = 1e-14
        );
    }

    /// The analytic derivatives agree with central differences of the position. h = 1e-5 s gives a
    /// truncation error ~h²·|q'''| ≈ 2.5e-10 and rounding ~1e-16/h ≈ 1e-11; 1e-8 bounds both.
    #[test]
    fn derivatives_match_differences() {
        let p = Trajectory::PAPER;
        let h = 1e-5;
        for i in 0..=40 {
            let t = 0.1 * f64::from(i);
            let (a, b, r) = (p.at(t - h), p.at(t + h), p.at(t));
            assert!(((b.q - a.q) / (2.0 * h) - r.qd).amax() < 1e-8);
            assert!(((b.qd - a.qd) / (2.0 * h) - r.qdd).amax() < 1e-8);
        }
    }
}
