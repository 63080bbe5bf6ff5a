//! The analytic model of the planar two-link arm of section 4: M(q), C(q, q̇), G(q).
//!
//! Pure mathematics on nalgebra's fixed-size types; it knows nothing of the simulator, so that the
//! simulator can be checked against it and a controller can hold a model that differs from the plant.
//!
//! Angles follow the paper: q1 from the horizontal, counter-clockwise, gravity pulling down
//! (q1 = -π/2 hangs straight down); q2 is link 2 relative to link 1.
//!
//! The paper's arm has point masses at the link tips. The model here is the general rigid two-link
//! arm, each link with its mass at a distance `com` from its joint and a rotational inertia `inertia`
//! about its centre of mass (perpendicular to the plane of motion); the paper's arm is `com = l`,
//! `inertia = 0`. C is the Christoffel form, C12 = -m2 l1 lc2 sin(q2)(q̇1 + q̇2), which satisfies
//! property P3 (the paper misprints C12; the project's reading notes on the paper say so).

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

/// Physical parameters of the two-link arm, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TwoLinkArm {
    /// Mass of link 1, kg.
    pub m1: f64,
    /// Mass of link 2, kg.
    pub m2: f64,
    /// Length of link 1 (joint 1 to joint 2), m.
    pub l1: f64,
    /// Length of link 2, m.
    pub l2: f64,
    /// Gravitational acceleration, m/s².
    pub g: f64,
    /// Distance of each link's centre of mass from its joint, m; the paper's point masses sit at
    /// the tips, `[l1, l2]`.
    pub com: [f64; 2],
    /// Rotational inertia of each link about its centre of mass, about the joint axis, kg·m².
    pub inertia: [f64; 2],
}

impl TwoLinkArm {
    /// The arm of section 4: m1 = m2 = 0.5 kg, l1 = 1.0 m, l2 = 1.4 m, g = 9.81 m/s², point masses
    /// at the tips.
    pub const PAPER: TwoLinkArm = TwoLinkArm::point_masses(0.5, 0.5, 1.0, 1.4, 9.81);

    /// Point masses at the link tips, as in the paper.
    pub const fn point_masses(m1: f64, m2: f64, l1: f64, l2: f64, g: f64) -> Self {
        TwoLinkArm {
            m1,
            m2,
            l1,
            l2,
            g,
            com: [l1, l2],
            inertia: [0.0, 0.0],
        }
    }

    /// The same arm with rotational inertia `inertia` (kg·m²) added about each link's centre of mass.
    pub fn with_inertia(self, inertia: [f64; 2]) -> Self {
        TwoLinkArm { inertia, ..self }
    }

    /// Coefficient m2 l1 lc2 shared by the configuration-dependent terms, kg·m².
    fn coupling(&self) -> f64 {
        self.m2 * self.l1 * self.com[1]
    }

    /// Inertia matrix M(q), kg·m².
    pub fn mass_matrix(&self, q: &Vector2<f64>) -> Matrix2<f64> {
        let [lc1, lc2] = self.com;
        let [i1, i2] = self.inertia;
        let h = self.coupling() * q[1].cos();
        let m22 = self.m2 * lc2 * lc2 + i2;
        let m12 = m22 + h;
        let m11 = self.m1 * lc1 * lc1 + i1 + self.m2 * self.l1 * self.l1 + m22 + 2.0 * h;
        Matrix2::new(m11, m12, m12, m22)
    }

    /// Centripetal-Coriolis matrix C(q, q̇) in Christoffel form, kg·m²/s.
    pub fn coriolis(&self, q: &Vector2<f64>, qd: &Vector2<f64>) -> Matrix2<f64> {
        let h = self.coupling() * q[1].sin();
        Matrix2::new(-h * qd[1], -h * (qd[0] + qd[1]), h * qd[0], 0.0)
    }

    /// Gravity torque G(q), N·m.
    pub fn gravity(&self, q: &Vector2<f64>) -> Vector2<f64> {
        let g2 = self.m2 * self.com[1] * self.g * (q[0] + q[1]).cos();
        let g1 = (self.m1 * self.com[0] + self.m2 * self.l1) * self.g * q[0].cos() + g2;
        Vector2::new(g1, g2)
    }

    /// ∂G/∂q, entry (i, j) = ∂G_i/∂q_j, N·m/rad: the derivative of [`TwoLinkArm::gravity`].
    pub(crate) fn gravity_jacobian(&self, q: &Vector2<f64>) -> Matrix2<f64> {
        let outer = self.m2 * self.com[1] * self.g * (q[0] + q[1]).sin();
        let inner = (self.m1 * self.com[0] + self.m2 * self.l1) * self.g * q[0].sin();
        Matrix2::new(-inner - outer, -outer, -outer, -outer)
    }

    /// ∂M/∂q2 (M does not depend on q1), kg·m².
    pub(crate) fn mass_matrix_dq2(&self, q: &Vector2<f64>) -> Matrix2<f64> {
        let dh = -self.coupling() * q[1].sin();
        Matrix2::new(2.0 * dh, dh, dh, 0.0)
    }

    /// Joint accelerations q̈ = M⁻¹(τ − C q̇ − G − d) of Eq. (1), rad/s². `None` if M is singular
    /// (only for non-physical parameters).
    pub fn forward_dynamics(
        &self,
        q: &Vector2<f64>,
        qd: &Vector2<f64>,
        tau: &Vector2<f64>,
        d: &Vector2<f64>,
    ) -> Option<Vector2<f64>> {
        let rhs = tau - self.coriolis(q, qd) * qd - self.gravity(q) - d;
        self.mass_matrix(q).cholesky().map(|c| c.solve(&rhs))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    /// The closed-form ∂G/∂q agrees with central differences of the model's own G. h = 1e-6 rad
    /// gives truncation ~h²·|G'''| ~ 1e-11 and rounding ~1e-16·|G|/h ~ 1e-9 N·m/rad; 1e-7 is
    /// above both and far below an error in any term (~1–17 N·m/rad).
    #[test]
    fn gravity_jacobian_matches_differences() {
        let p = TwoLinkArm::PAPER.with_inertia([0.01, 0.02]);
        let h = 1e-6;
        for &(q1, q2) in &[(0.3, -1.2), (-2.0, 0.7), (1.9, 3.0), (0.0, 0.0)] {
            let q = Vector2::new(q1, q2);
            let jac = p.gravity_jacobian(&q);
            for j in 0..2 {
                let mut e = Vector2::zeros();
                e[j] = h;
                let fd = (p.gravity(&(q + e)) - p.gravity(&(q - e))) / (2.0 * h);
                for i in 0..2 {
                    assert!(
                        (fd[i] - jac[(i, j)]).abs() < 1e-7,
                        "∂G_{i}/∂q_{j} at {q:?}: {} vs {}",
                        jac[(i, j)],
                        fd[i]
                    );
                }
            }
        }
    }

    fn angle() -> impl Strategy<Value = f64> {
        -10.0f64..10.0
    }
    fn rate() -> impl Strategy<Value = f64> {
        -20.0f64..20.0
    }

    proptest! {
        /// P1: M is symmetric positive definite. Symmetry is exact by construction; positive
        /// definiteness is checked through both eigenvalues of the 2×2 matrix.
        #[test]
        fn mass_matrix_is_symmetric_positive_definite(q1 in angle(), q2 in angle()) {
            let m = TwoLinkArm::PAPER.mass_matrix(&Vector2::new(q1, q2));
            prop_assert_eq!(m[(0, 1)], m[(1, 0)]);
            let eig = m.symmetric_eigenvalues();
            prop_assert!(eig.min() > 0.0, "eigenvalues {eig:?}");
        }

        /// C(q, 0) = 0 exactly: every term of C carries a velocity factor.
        #[test]
        fn coriolis_vanishes_at_rest(q1 in angle(), q2 in angle()) {
            let c = TwoLinkArm::PAPER.coriolis(&Vector2::new(q1, q2), &Vector2::zeros());
            prop_assert_eq!(c, Matrix2::zeros());
        }

        /// P3: Ṁ − 2C is skew-symmetric, with Ṁ = (∂M/∂q) q̇ taken by central differences along the
        /// motion. The step h = 1e-6 s gives a truncation error O(h²)·|M'''| ~ 1e-11 and a rounding
        /// error ~ 1e-16·|M|/h ~ 1e-9 kg·m²/s, so 1e-7 absolute (against entries up to ~100) is tight
        /// yet safely above both.
        #[test]
        fn mdot_minus_2c_is_skew_symmetric(q1 in angle(), q2 in angle(), v1 in rate(), v2 in rate()) {
            let p = TwoLinkArm::PAPER.with_inertia([0.01, 0.02]);
            let q = Vector2::new(q1, q2);
            let qd = Vector2::new(v1, v2);
            let h = 1e-6;
            let mdot = (p.mass_matrix(&(q + qd * h)) - p.mass_matrix(&(q - qd * h))) / (2.0 * h);
            let n = mdot - 2.0 * p.coriolis(&q, &qd);
            let sym = n + n.transpose();
            prop_assert!(sym.amax() < 1e-7, "Ṁ − 2C + (Ṁ − 2C)ᵀ = {sym}");
        }

        /// The closed-form ∂M/∂q2 agrees with a central difference (same error budget as above).
        #[test]
        fn mass_matrix_derivative_matches_difference(q1 in angle(), q2 in angle()) {
            let p = TwoLinkArm::PAPER;
            let q = Vector2::new(q1, q2);
            let h = 1e-6;
            let fd = (p.mass_matrix(&(q + Vector2::new(0.0, h))) - p.mass_matrix(&(q - Vector2::new(0.0, h)))) / (2.0 * h);
            prop_assert!((fd - p.mass_matrix_dq2(&q)).amax() < 1e-8);
        }
    }

    /// Hanging straight down (q1 = -π/2, q2 = 0) the gravity torque vanishes; horizontal and
    /// stretched out (q = 0) it is the full moment of both masses: (m1 l1 + m2 (l1 + l2)) g.
    #[test]
    fn gravity_at_reference_poses() {
        let p = TwoLinkArm::PAPER;
        let down = p.gravity(&Vector2::new(-std::f64::consts::FRAC_PI_2, 0.0));
        assert!(down.amax() < 1e-14, "{down}");
        let flat = p.gravity(&Vector2::zeros());
        assert_relative_eq!(
            flat[0],
            (0.5 * 1.0 + 0.5 * 2.4) * 9.81,
            max_relative = 1e-15
        );
        assert_relative_eq!(flat[1], 0.5 * 1.4 * 9.81, max_relative = 1e-15);
    }

    /// The printed M of section 4, term by term, at q2 = 0.7.
    #[test]
    fn mass_matrix_matches_paper_formula() {
        let (m1, m2, l1, l2) = (0.5, 0.5, 1.0, 1.4);
        let q2: f64 = 0.7;
        let m = TwoLinkArm::PAPER.mass_matrix(&Vector2::new(0.3, q2));
        let m11 = m2 * l2 * l2 + 2.0 * m2 * l1 * l2 * q2.cos() + (m1 + m2) * l1 * l1;
        let m12 = m2 * l2 * l2 + m2 * l1 * l2 * q2.cos();
        assert_relative_eq!(m[(0, 0)], m11, max_relative = 1e-15);
        assert_relative_eq!(m[(0, 1)], m12, max_relative = 1e-15);
        assert_relative_eq!(m[(1, 1)], m2 * l2 * l2, max_relative = 1e-15);
    }
}
