//! Torque limits (assumption A4 made real): the controller saturates its own command, so the
//! torque the plant gets is the torque the controller believes it sent, and the learning law can
//! be told where the command was clipped.

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

/// Where one joint's command stood against its limits at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Saturation {
    /// Within its limits: sent as law (16) computed it.
    #[default]
    Inside,
    /// Clipped to its lower limit.
    Lower,
    /// Clipped to its upper limit.
    Upper,
}

/// Per-joint torque limits [lower_j, upper_j] with lower_j < 0 < upper_j (±∞ for a joint without
/// limits), N·m for a hinge, N for a slide.
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueLimits {
    lower: DVector<f64>,
    upper: DVector<f64>,
}

/// Limits that are not lower < 0 < upper.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("joint {joint}: torque limits [{lower}, {upper}]: expected lower < 0 < upper")]
pub struct LimitsError {
    /// The joint, from 0.
    pub joint: usize,
    /// Its lower limit.
    pub lower: f64,
    /// Its upper limit.
    pub upper: f64,
}

impl TorqueLimits {
    /// The limits [lower, upper] of each joint.
    ///
    /// # Errors
    /// A joint whose limits are not lower < 0 < upper (NaN included).
    pub fn new(ranges: &[[f64; 2]]) -> Result<Self, LimitsError> {
        for (joint, &[lower, upper]) in ranges.iter().enumerate() {
            if !(lower < 0.0 && upper > 0.0) {
                return Err(LimitsError {
                    joint,
                    lower,
                    upper,
                });
            }
        }
        Ok(TorqueLimits {
            lower: DVector::from_iterator(ranges.len(), ranges.iter().map(|r| r[0])),
            upper: DVector::from_iterator(ranges.len(), ranges.iter().map(|r| r[1])),
        })
    }

    /// The limits ±max_j.
    ///
    /// # Errors
    /// A maximum that is not > 0.
    pub fn symmetric(max: &[f64]) -> Result<Self, LimitsError> {
        let ranges: Vec<[f64; 2]> = max.iter().map(|&m| [-m, m]).collect();
        Self::new(&ranges)
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.lower.len()
    }

    /// Joint `j`'s [lower, upper].
    pub fn range(&self, j: usize) -> [f64; 2] {
        [self.lower[j], self.upper[j]]
    }

    /// Every joint's [lower, upper].
    pub fn ranges(&self) -> Vec<[f64; 2]> {
        (0..self.dof()).map(|j| self.range(j)).collect()
    }

    /// Clips `tau` to the limits in place and says, per joint, where it was clipped.
    pub fn saturate(&self, tau: &mut DVector<f64>, saturation: &mut [Saturation]) {
        for j in 0..tau.len() {
            let (lo, hi) = (self.lower[j], self.upper[j]);
            saturation[j] = if tau[j] > hi {
                tau[j] = hi;
                Saturation::Upper
            } else if tau[j] < lo {
                tau[j] = lo;
                Saturation::Lower
            } else {
                Saturation::Inside
            };
        }
    }

    /// `value` clipped to joint `j`'s limits.
    pub fn clamp(&self, j: usize, value: f64) -> f64 {
        value.clamp(self.lower[j], self.upper[j])
    }
}

/// What the learning law does where the command was saturated: law (17) keeps integrating z
/// while the torque is clipped, so d̂ can wind up without bound.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "snake_case")]
#[cfg_attr(feature = "cli", value(rename_all = "snake_case"))]
pub enum AntiWindup {
    /// The law as it is: every sample is updated.
    #[default]
    None,
    /// Conditional integration: d̂_j(t_i) is not moved further towards a limit joint j's command
    /// was clipped to at t_i (an update away from it is kept).
    Freeze,
    /// Projection: after each update d̂_j(t_i) is clipped so that the feed-forward torque law (16)
    /// would send on the reference, M̂(q_d) q̈_d + Ĉ(q_d, q̇_d) q̇_d + d̂ (d̂ alone for the PD loop),
    /// stays within joint j's limits: the "chopping" of the learned input back onto its bounds in
    /// bounded-input ILC.
    Clip,
}

impl AntiWindup {
    /// The name as written in scenario files.
    pub fn as_str(self) -> &'static str {
        match self {
            AntiWindup::None => "none",
            AntiWindup::Freeze => "freeze",
            AntiWindup::Clip => "clip",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Saturation clips to the nearer bound and reports which; values inside pass unchanged.
    #[test]
    fn saturate_clips_and_reports() {
        let l = TorqueLimits::new(&[[-1.0, 2.0], [-3.0, 3.0], [f64::NEG_INFINITY, f64::INFINITY]])
            .unwrap();
        let mut tau = DVector::from_vec(vec![5.0, -4.0, 1e9]);
        let mut s = [Saturation::Inside; 3];
        l.saturate(&mut tau, &mut s);
        assert_eq!(tau.as_slice(), &[2.0, -3.0, 1e9]);
        assert_eq!(
            s,
            [Saturation::Upper, Saturation::Lower, Saturation::Inside]
        );
        let mut tau = DVector::from_vec(vec![-1.0, 3.0, 0.0]);
        l.saturate(&mut tau, &mut s);
        assert_eq!(
            tau.as_slice(),
            &[-1.0, 3.0, 0.0],
            "a value at a bound is inside"
        );
        assert_eq!(s, [Saturation::Inside; 3]);
    }

    /// Limits must hold zero torque strictly inside; NaN is refused.
    #[test]
    fn limits_must_bracket_zero() {
        assert!(TorqueLimits::new(&[[0.0, 1.0]]).is_err());
        assert!(TorqueLimits::new(&[[-1.0, -0.5]]).is_err());
        assert!(TorqueLimits::new(&[[f64::NAN, 1.0]]).is_err());
        assert_eq!(TorqueLimits::symmetric(&[0.0]).unwrap_err().joint, 0);
        assert_eq!(
            TorqueLimits::symmetric(&[87.0, 12.0]).unwrap().ranges(),
            vec![[-87.0, 87.0], [-12.0, 12.0]]
        );
    }

    /// One name per option: the text name is serde's.
    #[test]
    fn text_names_are_serde_names() {
        for a in [AntiWindup::None, AntiWindup::Freeze, AntiWindup::Clip] {
            assert_eq!(
                serde_json::to_value(a).unwrap(),
                serde_json::json!(a.as_str())
            );
        }
    }
}
