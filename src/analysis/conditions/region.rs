//! The regions of the joint space the numerical route takes its suprema over: the desired
//! trajectory, and a box of the joint space around it.

use std::f64::consts::PI;

use nalgebra::DVector;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::error::ConditionsError;
use crate::dynamics::JointKind;
use crate::trajectory::{Reference, Trajectory};

/// The configurations a set of constants was taken over.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Region {
    /// Every configuration of the two-link arm: the torus [0, 2π)², M and G being 2π-periodic in
    /// both angles (the closed-form route).
    Torus,
    /// The desired trajectory q_d(t), t in [0, `duration`], at `samples` equally spaced times
    /// (the control period), the best refined in t.
    Trajectory {
        /// T, s.
        duration: f64,
        /// Number of sampled times, T/dt + 1.
        samples: usize,
    },
    /// A box of the joint space, searched by a Latin-hypercube sample refined by compass search.
    Box {
        /// The box.
        #[serde(flatten)]
        joints: JointBox,
        /// Latin-hypercube points drawn.
        samples: usize,
        /// Seed of the draw (ChaCha8).
        seed: u64,
    },
}

/// The range of one joint in a [`JointBox`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointRange {
    /// Hinge (rad) or slide (m).
    pub kind: JointKind,
    /// Lower end, rad or m.
    pub lo: f64,
    /// Upper end, rad or m; for a whole circle, `lo + 2π`.
    pub hi: f64,
    /// A hinge whose range spans 2π or more: the whole circle, searched as periodic (M and G of a
    /// serial chain are 2π-periodic in every hinge angle).
    pub whole_circle: bool,
}

/// A box of the joint space: one range per joint.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointBox {
    /// The ranges, in joint order.
    pub joints: Vec<JointRange>,
    /// The margin the box was widened by around the trajectory's range, rad or m; `None` for a
    /// box given directly.
    pub margin: Option<f64>,
}

impl JointBox {
    /// The box [`lo`, `hi`] of joints of `kinds`; a hinge range of 2π or more becomes the whole
    /// circle [lo, lo + 2π).
    ///
    /// # Errors
    /// Lengths that differ, or a range that is not finite with lo ≤ hi.
    pub fn new(kinds: &[JointKind], lo: &[f64], hi: &[f64]) -> Result<JointBox, ConditionsError> {
        if lo.len() != kinds.len() || hi.len() != kinds.len() {
            return Err(ConditionsError::BadRegion {
                problem: format!(
                    "{} joint kind(s), {} lower and {} upper end(s): expected one of each per \
                     joint",
                    kinds.len(),
                    lo.len(),
                    hi.len()
                ),
            });
        }
        let joints = kinds
            .iter()
            .zip(lo.iter().zip(hi))
            .enumerate()
            .map(|(j, (&kind, (&lo, &hi)))| {
                if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                    return Err(ConditionsError::BadRegion {
                        problem: format!(
                            "joint {}: range [{lo}, {hi}]: expected finite ends with lo <= hi",
                            j + 1
                        ),
                    });
                }
                let whole_circle = kind == JointKind::Hinge && hi - lo >= 2.0 * PI;
                let hi = if whole_circle { lo + 2.0 * PI } else { hi };
                Ok(JointRange {
                    kind,
                    lo,
                    hi,
                    whole_circle,
                })
            })
            .collect::<Result<_, _>>()?;
        Ok(JointBox {
            joints,
            margin: None,
        })
    }

    /// Each joint's range over `samples` (configurations), widened by `margin` on both sides.
    ///
    /// # Errors
    /// No samples, samples of another length than `kinds`, or a non-finite or negative margin.
    pub fn around(
        kinds: &[JointKind],
        samples: &[DVector<f64>],
        margin: f64,
    ) -> Result<JointBox, ConditionsError> {
        if !(margin.is_finite() && margin >= 0.0) {
            return Err(super::error::bad_option(
                "margin",
                margin,
                super::error::MARGIN_EXPECTED,
            ));
        }
        let n = kinds.len();
        if samples.is_empty() || samples.iter().any(|q| q.len() != n) {
            return Err(ConditionsError::BadRegion {
                problem: format!("the box needs configurations of {n} joints to surround"),
            });
        }
        let lo: Vec<f64> = (0..n)
            .map(|j| samples.iter().map(|q| q[j]).fold(f64::INFINITY, f64::min) - margin)
            .collect();
        let hi: Vec<f64> = (0..n)
            .map(|j| {
                samples
                    .iter()
                    .map(|q| q[j])
                    .fold(f64::NEG_INFINITY, f64::max)
                    + margin
            })
            .collect();
        Ok(JointBox {
            margin: Some(margin),
            ..JointBox::new(kinds, &lo, &hi)?
        })
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }
}

/// Where a search runs: unit coordinates u ∈ [0, 1]^dim mapped to configurations.
pub(super) trait Domain {
    /// Brings `u` back into the domain: clamps an interval, wraps a whole circle.
    fn project(&self, u: &mut [f64]);
    /// The configuration at `u` (already projected).
    fn configuration(&self, u: &[f64], q: &mut DVector<f64>);
    /// The time at `u`, for a domain that is a trajectory.
    fn time(&self, u: &[f64]) -> Option<f64>;
    /// The distance between two points, in unit coordinates (across the seam of a circle).
    fn distance(&self, a: &[f64], b: &[f64]) -> f64;
}

/// q_d(uT), u ∈ [0, 1].
pub(super) struct TrajectoryDomain<'a> {
    pub(super) trajectory: &'a Trajectory,
    pub(super) reference: std::cell::RefCell<Reference>,
}

impl<'a> TrajectoryDomain<'a> {
    pub(super) fn new(trajectory: &'a Trajectory) -> Self {
        TrajectoryDomain {
            trajectory,
            reference: std::cell::RefCell::new(Reference::zeros(trajectory.dof())),
        }
    }
}

impl Domain for TrajectoryDomain<'_> {
    fn project(&self, u: &mut [f64]) {
        u[0] = u[0].clamp(0.0, 1.0);
    }

    fn configuration(&self, u: &[f64], q: &mut DVector<f64>) {
        let mut r = self.reference.borrow_mut();
        self.trajectory
            .at_into(u[0] * self.trajectory.duration(), &mut r);
        q.copy_from(&r.q);
    }

    fn time(&self, u: &[f64]) -> Option<f64> {
        Some(u[0] * self.trajectory.duration())
    }

    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        (a[0] - b[0]).abs()
    }
}

impl Domain for JointBox {
    fn project(&self, u: &mut [f64]) {
        for (x, joint) in u.iter_mut().zip(&self.joints) {
            *x = if joint.whole_circle {
                x.rem_euclid(1.0)
            } else {
                x.clamp(0.0, 1.0)
            };
        }
    }

    fn configuration(&self, u: &[f64], q: &mut DVector<f64>) {
        for (j, joint) in self.joints.iter().enumerate() {
            q[j] = joint.lo + u[j] * (joint.hi - joint.lo);
        }
    }

    fn time(&self, _: &[f64]) -> Option<f64> {
        None
    }

    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        let mut sum = 0.0;
        for ((x, y), joint) in a.iter().zip(b).zip(&self.joints) {
            let mut d = (x - y).abs();
            if joint.whole_circle {
                d = d.min(1.0 - d);
            }
            sum += d * d;
        }
        sum.sqrt()
    }
}

impl JointBox {
    /// The unit coordinates of configuration `q` (inside the box, or on a whole circle).
    pub(super) fn unit(&self, q: &DVector<f64>) -> Vec<f64> {
        let mut u: Vec<f64> = self
            .joints
            .iter()
            .enumerate()
            .map(|(j, joint)| {
                let width = joint.hi - joint.lo;
                if width > 0.0 {
                    (q[j] - joint.lo) / width
                } else {
                    0.0
                }
            })
            .collect();
        self.project(&mut u);
        u
    }

    /// `count` Latin-hypercube points of the unit cube (each coordinate's n-th stratum of width
    /// 1/`count` holds exactly one point, at a uniform place in it), then the box's corners (over
    /// its joints that are not whole circles, which have no ends).
    pub(super) fn sample(&self, count: usize, seed: u64) -> Vec<Vec<f64>> {
        let n = self.dof();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let strata: Vec<Vec<usize>> = (0..n)
            .map(|_| {
                let mut s: Vec<usize> = (0..count).collect();
                s.shuffle(&mut rng);
                s
            })
            .collect();
        let mut points: Vec<Vec<f64>> = (0..count)
            .map(|i| {
                (0..n)
                    .map(|j| (strata[j][i] as f64 + rng.gen::<f64>()) / count as f64)
                    .collect()
            })
            .collect();
        let bounded: Vec<usize> = (0..n).filter(|&j| !self.joints[j].whole_circle).collect();
        for corner in 0..1usize << bounded.len() {
            let mut u = vec![0.0; n];
            for (bit, &j) in bounded.iter().enumerate() {
                u[j] = ((corner >> bit) & 1) as f64;
            }
            points.push(u);
        }
        points
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every stratum of every coordinate holds exactly one point, and the corners follow.
    #[test]
    fn latin_hypercube_fills_every_stratum() {
        let kinds = [JointKind::Hinge, JointKind::Slide, JointKind::Hinge];
        let b = JointBox::new(&kinds, &[0.0, -1.0, 0.0], &[1.0, 1.0, 7.0]).unwrap();
        assert!(b.joints[2].whole_circle && !b.joints[0].whole_circle);
        let points = b.sample(50, 3);
        assert_eq!(points.len(), 50 + 4, "two bounded joints: four corners");
        for j in 0..3 {
            let mut strata: Vec<usize> = points[..50]
                .iter()
                .map(|u| (u[j] * 50.0).floor() as usize)
                .collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..50).collect::<Vec<_>>());
        }
        assert_eq!(b.sample(50, 3), points, "the seed fixes the draw");
    }

    /// A whole circle wraps, an interval clamps, and distances go the short way round.
    #[test]
    fn projection_and_distance() {
        let kinds = [JointKind::Hinge, JointKind::Slide];
        let b = JointBox::new(&kinds, &[0.0, 0.0], &[7.0, 2.0]).unwrap();
        let mut u = [1.25, 1.5];
        b.project(&mut u);
        assert_eq!(u, [0.25, 1.0]);
        assert!((b.distance(&[0.05, 0.0], &[0.95, 0.0]) - 0.1).abs() < 1e-15);
    }
}
