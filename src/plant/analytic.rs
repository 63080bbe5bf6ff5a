//! The model of section 3 integrated with classical 4th-order Runge-Kutta.

use nalgebra::Vector2;

use super::{Plant, StepError};
use crate::dynamics::ArmParams;

/// An arm whose dynamics are [`ArmParams`], integrated by RK4 at a fixed step with τ and d held.
///
/// MuJoCo's `RK4` integrator uses the same Butcher tableau with the same held inputs, which is why
/// this plant and [`super::MujocoPlant`] agree to rounding when their parameters agree.
#[derive(Debug, Clone)]
pub struct AnalyticPlant {
    params: ArmParams,
    dt: f64,
    q: Vector2<f64>,
    qd: Vector2<f64>,
}

impl AnalyticPlant {
    /// A plant with the given physics and step `dt` (s), at rest at q = 0.
    pub fn new(params: ArmParams, dt: f64) -> Self {
        AnalyticPlant {
            params,
            dt,
            q: Vector2::zeros(),
            qd: Vector2::zeros(),
        }
    }

    fn accel(
        &self,
        q: &Vector2<f64>,
        qd: &Vector2<f64>,
        tau: &Vector2<f64>,
        d: &Vector2<f64>,
    ) -> Vector2<f64> {
        // A singular M is impossible for validated (positive) parameters; NaN makes the step report
        // non-finite rather than panic.
        self.params
            .forward_dynamics(q, qd, tau, d)
            .unwrap_or_else(|| Vector2::repeat(f64::NAN))
    }
}

impl Plant for AnalyticPlant {
    fn reset(&mut self, q: Vector2<f64>, qd: Vector2<f64>) {
        self.q = q;
        self.qd = qd;
    }

    fn state(&self) -> (Vector2<f64>, Vector2<f64>) {
        (self.q, self.qd)
    }

    fn step(&mut self, tau: &Vector2<f64>, d: &Vector2<f64>) -> Result<(), StepError> {
        let h = self.dt;
        let (q0, v0) = (self.q, self.qd);
        let a1 = self.accel(&q0, &v0, tau, d);
        let (q1, v1) = (q0 + v0 * (h / 2.0), v0 + a1 * (h / 2.0));
        let a2 = self.accel(&q1, &v1, tau, d);
        let (q2, v2) = (q0 + v1 * (h / 2.0), v0 + a2 * (h / 2.0));
        let a3 = self.accel(&q2, &v2, tau, d);
        let (q3, v3) = (q0 + v2 * h, v0 + a3 * h);
        let a4 = self.accel(&q3, &v3, tau, d);
        self.q = q0 + (v0 + 2.0 * v1 + 2.0 * v2 + v3) * (h / 6.0);
        self.qd = v0 + (a1 + 2.0 * a2 + 2.0 * a3 + a4) * (h / 6.0);
        if self.q.iter().chain(self.qd.iter()).all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(StepError::NonFinite)
        }
    }

    fn dt(&self) -> f64 {
        self.dt
    }
}
