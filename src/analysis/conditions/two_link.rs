//! The bounding constants of the Theorem for the closed-form two-link arm, each by its definition.

use nalgebra::{Matrix2, Vector2};

use super::gains::Gains;
use super::supremum::{sup_on_torus, sup_periodic};
use crate::dynamics::TwoLinkArm;

/// Degrees of freedom n of the arm.
const DOF: f64 = 2.0;

/// M at joint-2 angle `q2`, rad (M does not depend on q1).
pub(super) fn mass_at(model: &TwoLinkArm, q2: f64) -> Matrix2<f64> {
    model.mass_matrix(&Vector2::new(0.0, q2))
}

/// β1 = inf over q2 of λmin(M(q2)), kg·m².
pub(super) fn beta1(model: &TwoLinkArm, grid: usize) -> f64 {
    -sup_periodic(|q2| -symmetric_eigenvalues(&mass_at(model, q2)).0, grid)
}

/// β2 = sup over q2 of λmax(M(q2)), kg·m².
pub(super) fn beta2(model: &TwoLinkArm, grid: usize) -> f64 {
    sup_periodic(|q2| symmetric_eigenvalues(&mass_at(model, q2)).1, grid)
}

/// inf over q2 of λmin((kv − σ) M(q2)), kg·m²/s.
pub(super) fn lambda_min_m_kv_sigma(model: &TwoLinkArm, gains: &Gains, grid: usize) -> f64 {
    let factor = gains.kv - gains.sigma;
    -sup_periodic(
        |q2| -symmetric_eigenvalues(&(mass_at(model, q2) * factor)).0,
        grid,
    )
}

/// The Christoffel symbol c_ijk = ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k) at joint-2 angle `q2`
/// (indices from 0), kg·m². ∂M/∂q1 = 0 for this arm.
pub(super) fn christoffel(model: &TwoLinkArm, q2: f64, i: usize, j: usize, k: usize) -> f64 {
    let dm = [
        Matrix2::zeros(),
        model.mass_matrix_dq2(&Vector2::new(0.0, q2)),
    ];
    0.5 * (dm[i][(k, j)] + dm[j][(k, i)] - dm[k][(i, j)])
}

/// C_m = n² sup over i, j, k, q of |c_ijk(q)|, kg·m². Each symbol is swept on its own, so that
/// every function refined is smooth at its peak.
pub(super) fn c_m(model: &TwoLinkArm, grid: usize) -> f64 {
    let mut sup: f64 = 0.0;
    for i in 0..2 {
        for j in 0..2 {
            for k in 0..2 {
                sup = sup.max(sup_periodic(
                    |q2| christoffel(model, q2, i, j, k).abs(),
                    grid,
                ));
            }
        }
    }
    DOF * DOF * sup
}

/// g_m = n sup over i, j, q of |∂G_i/∂q_j|, N·m/rad; each entry swept on its own.
pub(super) fn g_m(model: &TwoLinkArm, grid: usize) -> f64 {
    let mut sup: f64 = 0.0;
    for i in 0..2 {
        for j in 0..2 {
            sup = sup.max(sup_on_torus(
                |q1, q2| model.gravity_jacobian(&Vector2::new(q1, q2))[(i, j)].abs(),
                grid,
            ));
        }
    }
    DOF * sup
}

/// l_g = sup over q of ‖G(q)‖, N·m.
pub(super) fn l_g(model: &TwoLinkArm, grid: usize) -> f64 {
    sup_on_torus(|q1, q2| model.gravity(&Vector2::new(q1, q2)).norm(), grid)
}

/// l_m = sup over q2 of ‖∂M/∂q2‖₂, kg·m²/rad.
///
/// This is the Lipschitz constant of M in the spectral norm, exactly. M depends on q2 alone, so
/// M(q) − M(q') = ∫ ∂M/∂q2 ds along the segment from q2' to q2, whence
/// ‖M(q) − M(q')‖ ≤ sup ‖∂M/∂q2‖ |q2 − q2'| ≤ sup ‖∂M/∂q2‖ ‖q − q'‖; and no smaller constant will
/// do, since for q' → q along q2 the ratio ‖M(q) − M(q')‖ / ‖q − q'‖ tends to ‖∂M/∂q2(q)‖.
pub(super) fn l_m(model: &TwoLinkArm, grid: usize) -> f64 {
    sup_periodic(
        |q2| spectral_norm(&model.mass_matrix_dq2(&Vector2::new(0.0, q2))),
        grid,
    )
}

/// The eigenvalues (smaller, larger) of the symmetric part of a 2×2 matrix, in closed form.
pub(super) fn symmetric_eigenvalues(m: &Matrix2<f64>) -> (f64, f64) {
    let mean = 0.5 * (m[(0, 0)] + m[(1, 1)]);
    let off = 0.5 * (m[(0, 1)] + m[(1, 0)]);
    let radius = (0.5 * (m[(0, 0)] - m[(1, 1)])).hypot(off);
    (mean - radius, mean + radius)
}

/// The spectral norm of a symmetric 2×2 matrix: its largest eigenvalue in magnitude.
pub(super) fn spectral_norm(m: &Matrix2<f64>) -> f64 {
    let (lo, hi) = symmetric_eigenvalues(m);
    lo.abs().max(hi.abs())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The closed-form eigenvalues agree with nalgebra's symmetric eigen-solver, to rounding.
    #[test]
    fn closed_form_eigenvalues_match_nalgebra() {
        for m in [
            Matrix2::new(3.38, 1.68, 1.68, 0.98),
            Matrix2::new(-1.4, -0.7, -0.7, 0.0),
            Matrix2::new(2.0, 0.0, 0.0, 2.0),
        ] {
            let (lo, hi) = symmetric_eigenvalues(&m);
            let eig = m.symmetric_eigenvalues();
            assert_relative_eq!(lo, eig.min(), epsilon = 1e-14);
            assert_relative_eq!(hi, eig.max(), epsilon = 1e-14);
        }
    }

    /// Christoffel symbols are symmetric in their first two indices, c_ijk = c_jik.
    #[test]
    fn christoffel_symbols_are_symmetric() {
        let p = TwoLinkArm::PAPER;
        for (i, j, k) in [(0, 1, 0), (0, 1, 1), (0, 0, 1), (1, 1, 0)] {
            assert_eq!(christoffel(&p, 0.9, i, j, k), christoffel(&p, 0.9, j, i, k));
        }
    }
}
