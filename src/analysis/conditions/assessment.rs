//! The Theorem's four conditions for one set of bounding constants and the scenario's gains.

use std::f64::consts::SQRT_2;

use serde::Serialize;

use super::gains::Gains;

/// The bounding constants of the Theorem.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Constants {
    /// β1: lower bound of M's eigenvalues over the region's configurations, kg·m².
    pub beta1: f64,
    /// β2: upper bound of M's eigenvalues (= ‖M‖) over the region's configurations, kg·m².
    pub beta2: f64,
    /// C_m: bound of P4, ‖C(q, q̇)‖ ≤ C_m ‖q̇‖; here n² sup |c_ijk|, kg·m² (per rad).
    pub c_m: f64,
    /// g_m: Lipschitz bound of G (P5); here n sup |∂G_i/∂q_j|, N·m/rad.
    pub g_m: f64,
    /// l_g: bound of ‖G(q)‖ (P5), N·m.
    pub l_g: f64,
    /// l_m: Lipschitz constant of M (P2) in the spectral norm, kg·m²/rad.
    pub l_m: f64,
    /// l_d: bound of ‖d(t)‖ over the run (A2), N·m.
    pub l_d: f64,
    /// V_m: bound of ‖q̇‖ (A1), rad/s.
    pub v_m: f64,
    /// l_u: bound of ‖u‖ (A4), N·m.
    pub l_u: f64,
}

impl Constants {
    /// The constants section 4 states: g_m = 89.5, C_m = 1.4, l_g = 17 (printed "l_j"), V_m = 10,
    /// l_u = 100, β1 = 1, β2 = 5.6 (in the units of the fields), with `l_m` (kg·m²/rad) and `l_d`
    /// (N·m), which the paper does not state.
    pub fn paper(l_m: f64, l_d: f64) -> Constants {
        Constants {
            beta1: 1.0,
            beta2: 5.6,
            c_m: 1.4,
            g_m: 89.5,
            l_g: 17.0,
            l_m,
            l_d,
            v_m: 10.0,
            l_u: 100.0,
        }
    }

    /// ψ = g_m + β2 β1² l_m (l_u + l_d + l_g), exactly as the Theorem prints it.
    ///
    /// Note: Lemma 1 bounds ‖M⁻¹(q') − M⁻¹(q)‖ by l_m β1⁻² ‖q' − q‖, and the terms of (36) that ψ
    /// collects are bounded through it, so the derivation gives β1⁻², which is also what makes the
    /// two terms of ψ the same unit (N·m/rad). β1² is kept because this module checks the Theorem
    /// as stated. With the paper's β1 = 1 the two readings coincide.
    pub fn psi(&self) -> f64 {
        self.g_m
            + self.beta2 * self.beta1 * self.beta1 * self.l_m * (self.l_u + self.l_d + self.l_g)
    }
}

/// One of the Theorem's conditions, lhs ≥ rhs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Condition {
    /// Its number in the Theorem, 1 to 4.
    pub number: u8,
    /// The condition as printed, e.g. `σ² ≥ (2ψ + 4 C_m V_m K_vM)/β1`.
    pub label: String,
    /// The left-hand side, in the condition's own unit (as printed, the two sides of conditions 1
    /// and 3 are not dimensionally consistent; see [`Constants::psi`]).
    pub lhs: f64,
    /// The right-hand side, same unit.
    pub rhs: f64,
    /// lhs − rhs; non-negative when the condition holds.
    pub margin: f64,
    /// lhs ≥ rhs.
    pub holds: bool,
}

impl Condition {
    fn new(number: u8, label: &str, lhs: f64, rhs: f64) -> Condition {
        Condition {
            number,
            label: label.to_string(),
            lhs,
            rhs,
            margin: lhs - rhs,
            holds: lhs >= rhs,
        }
    }
}

/// The Theorem's conditions for one set of constants and the scenario's gains.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Assessment {
    /// The bounding constants.
    pub constants: Constants,
    /// ψ as printed in the Theorem ([`Constants::psi`]); its two terms differ in unit.
    pub psi: f64,
    /// K_vM = ‖Kv‖ = |kv| for Kv = kv I, 1/s.
    pub k_vm: f64,
    /// λmax(η), N·m·s/rad: η for η = η I, the largest η_j for η = diag(η_j).
    pub lambda_max_eta: f64,
    /// λmin(M(Kv − σI)), kg·m²/s. With Kv = kv I, M(Kv − σI) = (kv − σ) M(q) is symmetric; it
    /// depends on q, and the proof needs a bound valid along the whole motion, so this is its
    /// infimum over the region's configurations, (kv − σ) β1 when kv ≥ σ and (kv − σ) β2
    /// otherwise. The closed-form route takes it by its own sweep of q2, the numerical route from
    /// its β1 and β2; in the paper column it is that same expression with the paper's β1 and β2,
    /// the only knowledge of M the paper gives.
    pub lambda_min_m_kv_sigma: f64,
    /// Conditions 1 to 4 of the Theorem.
    pub conditions: [Condition; 4],
    /// Whether all four hold (then the Theorem guarantees convergence).
    pub all_hold: bool,
}

impl Assessment {
    /// Evaluates the four conditions for `constants`, `gains` and the given
    /// λmin(M(Kv − σI)) (kg·m²/s).
    pub fn new(constants: Constants, gains: &Gains, lambda_min_m_kv_sigma: f64) -> Assessment {
        let c = &constants;
        let psi = c.psi();
        let k_vm = gains.kv.abs();
        let sigma = gains.sigma;
        let eta = gains.lambda_max_eta();
        let lam = lambda_min_m_kv_sigma;
        let cv = c.c_m * c.v_m;
        let conditions = [
            Condition::new(
                1,
                "σ² ≥ (2ψ + 4 C_m V_m K_vM)/β1",
                sigma * sigma,
                (2.0 * psi + 4.0 * cv * k_vm) / c.beta1,
            ),
            Condition::new(2, "σ ≥ 6 C_m V_m/β1", sigma, 6.0 * cv / c.beta1),
            Condition::new(
                3,
                "σ(λmin(M(Kv − σI)) − 2 C_m V_m) ≥ √2 ψ",
                sigma * (lam - 2.0 * cv),
                SQRT_2 * psi,
            ),
            Condition::new(
                4,
                "λmin(M(Kv − σI)) ≥ 2√2 C_m V_m + λmax(η)",
                lam,
                2.0 * SQRT_2 * cv + eta,
            ),
        ];
        let all_hold = conditions.iter().all(|c| c.holds);
        Assessment {
            constants,
            psi,
            k_vm,
            lambda_max_eta: eta,
            lambda_min_m_kv_sigma,
            conditions,
            all_hold,
        }
    }
}
