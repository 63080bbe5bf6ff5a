//! Law (17)'s iteration-domain map on the lifted system, and the one-step rate of any law that
//! inverts the model.

use nalgebra::DMatrix;

use crate::control::ZeroPhaseLowPass;
use crate::dynamics::{LtvSystem, Output};

/// Law (17)'s iteration map: δd̂_{k+1} = T δd̂_k + b with T = (1 − α) I + diag(η) S_ℓ P_z,
/// where P_z is the lifted map to z = ė + σe, S_ℓ the lead (sample i reads z at
/// t_{min(i+ℓ, N)}, as the learner does) and α the forgetting; with a Q-filter F,
/// T = F ((1 − α) I + diag(η) S_ℓ P_z), as the learner filters d̂ after each update.
///
/// Its state: the inputs u_0 … u_{N−1} without a Q-filter. With one, also d̂(t_N): it is never
/// applied, but the filter carries it into the samples before it, so it is part of the state
/// (N + 1 samples; [`Self::dim`]). b ([`Self::offset`]) is zero without forgetting or filter.
#[derive(Debug, Clone)]
pub struct IterationMap<'a> {
    /// The linearised loop.
    pub system: &'a LtvSystem,
    /// z's weights (σ).
    pub z: Output,
    /// η per joint, N·m·s/rad.
    pub eta: Vec<f64>,
    /// The lead ℓ, samples.
    pub lead: usize,
    /// The forgetting α.
    pub forgetting: f64,
    /// The zero-phase Q-filter applied to d̂ after each update, if any.
    pub filter: Option<ZeroPhaseLowPass>,
}

impl IterationMap<'_> {
    /// Samples in the state: N, or N + 1 with a Q-filter.
    pub fn samples(&self) -> usize {
        self.system.steps() + usize::from(self.filter.is_some())
    }

    /// The state's length, n per sample.
    pub fn dim(&self) -> usize {
        self.samples() * self.system.dof()
    }

    /// T v.
    pub fn apply(&self, v: &[f64]) -> Vec<f64> {
        let n = self.system.dof();
        let steps = self.system.steps();
        assert_eq!(
            v.len(),
            self.dim(),
            "one entry per joint and sample of the state"
        );
        let z = self.system.apply(&self.z, &v[..steps * n]);
        let keep = 1.0 - self.forgetting;
        let mut out = vec![0.0; v.len()];
        for i in 0..self.samples() {
            let src = (i + self.lead).min(steps);
            for j in 0..n {
                out[i * n + j] = keep * v[i * n + j] + self.eta[j] * z[src * n + j];
            }
        }
        if let Some(f) = &self.filter {
            f.apply_strided(&mut out, n);
        }
        out
    }

    /// Tᵀ w.
    pub fn adjoint(&self, w: &[f64]) -> Vec<f64> {
        let n = self.system.dof();
        let steps = self.system.steps();
        assert_eq!(
            w.len(),
            self.dim(),
            "one entry per joint and sample of the state"
        );
        let mut w = w.to_vec();
        if let Some(f) = &self.filter {
            f.adjoint_strided(&mut w, n);
        }
        let mut shifted = vec![0.0; (steps + 1) * n];
        for i in 0..self.samples() {
            let src = (i + self.lead).min(steps);
            for j in 0..n {
                shifted[src * n + j] += self.eta[j] * w[i * n + j];
            }
        }
        let back = self.system.adjoint(&self.z, &shifted);
        let keep = 1.0 - self.forgetting;
        let mut out: Vec<f64> = w.iter().map(|w| keep * w).collect();
        for (o, b) in out.iter_mut().zip(&back) {
            *o += b;
        }
        out
    }

    /// b of δd̂_{k+1} = T δd̂_k + b, for `target` the feed-forward that zeroes the linearised
    /// error (d̂_∞ without forgetting or filter; [`Self::dim`] entries): the learner updates d̂,
    /// not δd̂, so d̂ = δd̂ + target gives b = F((1 − α) target) − target. Zero without either.
    pub fn offset(&self, target: &[f64]) -> Vec<f64> {
        assert_eq!(
            target.len(),
            self.dim(),
            "one entry per joint and sample of the state"
        );
        let keep = 1.0 - self.forgetting;
        let mut kept: Vec<f64> = target.iter().map(|t| keep * t).collect();
        if let Some(f) = &self.filter {
            f.apply_strided(&mut kept, self.system.dof());
        }
        kept.iter().zip(target).map(|(k, t)| k - t).collect()
    }

    /// The spectral radius of T, exactly, where T is block lower triangular: for lead 0 (input
    /// i reads z_i, which only earlier inputs move) ρ = 1 − α whatever η; for lead 1 the
    /// diagonal blocks are (1 − α) I + diag(η) ∂z_{i+1}/∂u_i, and ρ is the largest modulus of
    /// their eigenvalues. `None` for longer leads or with a Q-filter, where T is not
    /// triangular.
    pub fn spectral_radius(&self) -> Option<f64> {
        if self.filter.is_some() {
            return None;
        }
        let keep = 1.0 - self.forgetting;
        match self.lead {
            0 => Some(keep.abs()),
            1 => Some(
                self.diagonal_blocks()
                    .iter()
                    .map(|d| {
                        let mut t = d * 1.0;
                        for (j, mut row) in t.row_iter_mut().enumerate() {
                            row *= self.eta[j];
                        }
                        t += DMatrix::identity(d.nrows(), d.nrows()) * keep;
                        t.complex_eigenvalues()
                            .iter()
                            .map(|c| c.norm())
                            .fold(0.0, f64::max)
                    })
                    .fold(0.0, f64::max),
            ),
            _ => None,
        }
    }

    /// ∂z_{i+1}/∂u_i for every step i: −(diag(w_q) B_q,i + diag(w_v) B_v,i).
    fn diagonal_blocks(&self) -> Vec<DMatrix<f64>> {
        let n = self.system.dof();
        (0..self.system.steps())
            .map(|i| {
                let (_, b) = self.system.step_jacobians(i);
                DMatrix::from_fn(n, n, |r, c| {
                    -(self.z.wq[r] * b[(r, c)] + self.z.wv[r] * b[(n + r, c)])
                })
            })
            .collect()
    }

    /// The largest η scale s (η = s·η̂, η̂ this map's η) for which ρ < 1, for lead 1 without
    /// forgetting: each eigenvalue μ of diag(η̂) ∂z_{i+1}/∂u_i gives |1 + s μ| < 1 exactly for
    /// 0 < s < −2 Re μ / |μ|², so the limit is the smallest of these. `None` if some μ has
    /// Re μ ≥ 0 (no s works) or the lead is not 1.
    pub fn rho_limit_scale(&self) -> Option<f64> {
        if self.lead != 1 || self.forgetting != 0.0 || self.filter.is_some() {
            return None;
        }
        let mut limit = f64::INFINITY;
        for d in self.diagonal_blocks() {
            let mut t = d;
            for (j, mut row) in t.row_iter_mut().enumerate() {
                row *= self.eta[j];
            }
            for mu in t.complex_eigenvalues().iter() {
                if mu.re >= 0.0 {
                    return None;
                }
                limit = limit.min(-2.0 * mu.re / mu.norm_sqr());
            }
        }
        Some(limit)
    }
}

/// The rate at which any learning law that inverts the model's one-step response exactly (the
/// inverse-model law with γ = 1, the norm-optimal law as r, s → 0) diverges or converges on a
/// plant: the spectral radius of the limit map on the errors, T = I − P_plant P_model⁻¹. Both
/// lifted maps are block lower triangular with diagonal blocks −B_q,i (the step's response of
/// q(t_{i+1}) to u_i, about dt²/2 M⁻¹), so T is block lower triangular with diagonal blocks
/// I − B_q,i(plant) B_q,i(model)⁻¹, and ρ(T) is the largest eigenvalue modulus among them: one
/// figure per step, returned in order. Above 1 at some step, the limit map diverges whatever the
/// trajectory's content; about 1 − λ for λ the eigenvalues of M_plant⁻¹ M_model, so a model
/// that overstates the inertia more than twofold anywhere on the path makes such a law diverge.
/// `None` at a step where the model's block is singular.
pub fn inverse_step_rates(model: &LtvSystem, plant: &LtvSystem) -> Vec<Option<f64>> {
    assert_eq!(model.dof(), plant.dof(), "the same joints");
    assert_eq!(model.steps(), plant.steps(), "the same horizon");
    let n = model.dof();
    (0..model.steps())
        .map(|i| {
            let bm = model.step_jacobians(i).1.rows(0, n).into_owned();
            let bp = plant.step_jacobians(i).1.rows(0, n).into_owned();
            let inverse = bm.try_inverse()?;
            let t = DMatrix::identity(n, n) - bp * inverse;
            Some(
                t.complex_eigenvalues()
                    .iter()
                    .map(|c| c.norm())
                    .fold(0.0, f64::max),
            )
        })
        .collect()
}
