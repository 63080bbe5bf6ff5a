//! The lifted system: one iteration of the sampled-data closed loop (law (16) with the
//! controller's nominal model, the torque held over each 1 ms step, the plant's RK4 step),
//! linearised along the reference in the nominal model, as a map from the feed-forward d̂(t_i)
//! to the errors over the whole iteration; and the iteration-domain map of law (17) built on it.
//!
//! The state is x_i = (q(t_i), q̇(t_i)), 2n values; sample i's input u_i = d̂(t_i) is held with
//! the rest of law (16)'s torque over [t_i, t_{i+1}). One step of the closed loop is
//! x_{i+1} = F_i(x_i, u_i), and its Jacobians A_i = ∂F_i/∂x and B_i = ∂F_i/∂u, taken by central
//! differences of the very code that runs ([`FeedbackLaw::torque`], [`AnalyticPlant`]'s RK4 step)
//! at the reference x_d(t_i) with u_i = Ĝ(q_d(t_i)) (the feed-forward the nominal arm converges
//! to: there the step maps x_d(t_i) to x_d(t_{i+1}) up to RK4's error), are all that is stored:
//! N blocks of 2n × 3n, never the N·n × N·n lifted matrix. A product with it is one forward
//! sweep δx_{i+1} = A_i δx_i + B_i δu_i; with its transpose, one backward (adjoint) sweep.
//!
//! Outputs are signals of the errors, δy_i = −(w_q ∘ δq_i + w_v ∘ δq̇_i) (e = q_d − q, so an
//! increase of q is a decrease of e): e itself (w_q = 1, w_v = 0) or law (17)'s z = ė + σe
//! (w_q = σ, w_v = 1). The input at the last sample, t_N, is never applied within the iteration
//! (its step lies beyond it), so the lifted maps act on the inputs u_0 … u_{N−1}.

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

use crate::control::{FeedbackInput, FeedbackLaw, ZeroPhaseLowPass};
use crate::dynamics::NominalModel;
use crate::plant::{AnalyticPlant, Plant};
use crate::trajectory::{Reference, Trajectory};

/// Relative size of the finite-difference steps of the Jacobians: central differences have an
/// error of order h², and the rounding of the step function about ε/h; 1e-5 balances the two
/// near 1e-10 relative on the arms here (checked against a dense finite-difference lifted
/// matrix in the tests).
const FD_STEP: f64 = 1e-5;

/// A_i (2n × 2n) and B_i (2n × n) of one step.
type StepJacobians = (DMatrix<f64>, DMatrix<f64>);

/// Where step i is linearised: (x_i, u_i).
type PointAt<'a> = dyn Fn(&mut NominalStep, usize) -> (Vec<f64>, Vec<f64>) + Sync + 'a;

/// Why the loop cannot be linearised.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LiftedError {
    /// The nominal model's step gave a non-finite state near the reference.
    #[error("the nominal closed loop is not finite near the reference at sample {sample}")]
    NonFinite {
        /// The sample.
        sample: usize,
    },
    /// The nominal model could not be built for a worker.
    #[error("the nominal model: {0}")]
    Model(String),
}

/// One step of the nominal closed loop at sample i: law (16) with feed-forward u, then the RK4
/// plant of the nominal model with the torque held, no disturbance (it enters as τ − d, so the
/// Jacobians do not depend on it once u is taken as the converged feed-forward).
pub struct NominalStep {
    feedback: FeedbackLaw,
    model: Box<dyn NominalModel>,
    plant: AnalyticPlant,
    trajectory: Trajectory,
    dt: f64,
    reference: Reference,
    q: DVector<f64>,
    qd: DVector<f64>,
    e: DVector<f64>,
    ed: DVector<f64>,
    u: DVector<f64>,
    tau: DVector<f64>,
    zero: Vec<f64>,
}

impl std::fmt::Debug for NominalStep {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NominalStep")
            .field("dof", &self.q.len())
            .field("dt", &self.dt)
            .finish_non_exhaustive()
    }
}

impl NominalStep {
    /// The step of `feedback` (law (16)'s form and gains) with the nominal `model` as the
    /// controller's model and `plant_model` (a second instance of it) as the plant's, along
    /// `trajectory`, every `dt` s.
    pub fn new(
        feedback: FeedbackLaw,
        model: Box<dyn NominalModel>,
        plant_model: Box<dyn NominalModel>,
        trajectory: Trajectory,
        dt: f64,
    ) -> Self {
        let n = model.dof();
        let z = || DVector::zeros(n);
        NominalStep {
            feedback,
            model,
            plant: AnalyticPlant::new(plant_model, dt),
            trajectory,
            dt,
            reference: Reference::zeros(n),
            q: z(),
            qd: z(),
            e: z(),
            ed: z(),
            u: z(),
            tau: z(),
            zero: vec![0.0; n],
        }
    }

    /// The number of joints n.
    pub fn dof(&self) -> usize {
        self.q.len()
    }

    /// x_d(t_i) = (q_d, q̇_d) and the converged feed-forward Ĝ(q_d(t_i)) of the nominal arm.
    pub fn reference_point(&mut self, i: usize) -> (Vec<f64>, Vec<f64>) {
        self.trajectory
            .at_into(i as f64 * self.dt, &mut self.reference);
        let mut x = self.reference.q.as_slice().to_vec();
        x.extend_from_slice(self.reference.qd.as_slice());
        let mut g = DVector::zeros(self.dof());
        self.model.gravity(&self.reference.q, &mut g);
        (x, g.as_slice().to_vec())
    }

    /// x_{i+1} = F_i(x, u) into `out` (2n); `false` if it is not finite.
    pub fn step(&mut self, i: usize, x: &[f64], u: &[f64], out: &mut [f64]) -> bool {
        let n = self.dof();
        self.trajectory
            .at_into(i as f64 * self.dt, &mut self.reference);
        self.q.copy_from_slice(&x[..n]);
        self.qd.copy_from_slice(&x[n..]);
        self.u.copy_from_slice(u);
        for j in 0..n {
            self.e[j] = self.reference.q[j] - self.q[j];
            self.ed[j] = self.reference.qd[j] - self.qd[j];
        }
        let input = FeedbackInput {
            qdd_desired: &self.reference.qdd,
            q: &self.q,
            qd: &self.qd,
            e: &self.e,
            ed: &self.ed,
        };
        self.feedback
            .torque(&input, self.model.as_mut(), &self.u, &mut self.tau);
        self.plant.reset(&x[..n], &x[n..]);
        if self.plant.step(self.tau.as_slice(), &self.zero).is_err() {
            return false;
        }
        let (q, qd) = self.plant.state();
        out[..n].copy_from_slice(q);
        out[n..].copy_from_slice(qd);
        true
    }
}

/// The closed loop of one iteration linearised along the reference: for each step i < N, A_i
/// (2n × 2n) and B_i (2n × n).
#[derive(Debug, Clone)]
pub struct LinearLoop {
    n: usize,
    a: Vec<DMatrix<f64>>,
    b: Vec<DMatrix<f64>>,
}

/// Which error signal an output is: δy = −(w_q ∘ δq + w_v ∘ δq̇), per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// Weight of the position error, per joint.
    pub wq: Vec<f64>,
    /// Weight of the velocity error, per joint.
    pub wv: Vec<f64>,
}

impl Output {
    /// e = q_d − q.
    pub fn error(n: usize) -> Output {
        Output {
            wq: vec![1.0; n],
            wv: vec![0.0; n],
        }
    }

    /// Law (17)'s z = ė + σ e.
    pub fn z(sigma: &[f64]) -> Output {
        Output {
            wq: sigma.to_vec(),
            wv: vec![1.0; sigma.len()],
        }
    }
}

impl LinearLoop {
    /// Linearises the steps of `make()` (one per worker thread) at samples 0..`steps` along the
    /// reference: the nominal loop is flown once from x_d(0) with the converged feed-forward
    /// u_i = Ĝ(q_d(t_i)) (it follows the reference up to RK4's error with the torque held), and
    /// each step's Jacobians are taken at the state it reached, in parallel. So P is the
    /// derivative of exactly the loop that is simulated.
    ///
    /// # Errors
    /// The nominal loop is not finite, or a model cannot be built.
    pub fn along_reference(
        make: &(dyn Fn() -> Result<NominalStep, LiftedError> + Sync),
        steps: usize,
    ) -> Result<LinearLoop, LiftedError> {
        let mut first = make()?;
        let n = first.dof();
        let (mut x, _) = first.reference_point(0);
        let mut points = Vec::with_capacity(steps);
        let mut next = vec![0.0; 2 * n];
        for i in 0..steps {
            let (_, u) = first.reference_point(i);
            if !first.step(i, &x, &u, &mut next) {
                return Err(LiftedError::NonFinite { sample: i });
            }
            points.push((std::mem::replace(&mut x, next.clone()), u));
        }
        Self::along(make, steps, &|_, i| points[i].clone())
    }

    /// Linearises the steps of `make()` (one per worker thread) at the states and inputs of a
    /// recorded iteration, in parallel: step i at x_i = (`q` column i, `qd` column i) with
    /// u_i = `u` column i, for i = 0 … N − 1 where N + 1 is the number of columns (all three
    /// n × (N + 1): rad, rad/s, N·m). Away from the reference the step does not map x_i to
    /// x_{i+1} and need not: the Jacobians are what a change of the inputs does about the
    /// trajectory that was actually run.
    ///
    /// # Errors
    /// A step is not finite near the recorded state.
    pub fn along_states(
        make: &(dyn Fn() -> Result<NominalStep, LiftedError> + Sync),
        q: &DMatrix<f64>,
        qd: &DMatrix<f64>,
        u: &DMatrix<f64>,
    ) -> Result<LinearLoop, LiftedError> {
        assert!(
            q.shape() == qd.shape() && q.shape() == u.shape(),
            "q, q̇ and u: one column per sample each"
        );
        let steps = q.ncols().saturating_sub(1);
        Self::along(make, steps, &|_, i| {
            let mut x = q.column(i).as_slice().to_vec();
            x.extend_from_slice(qd.column(i).as_slice());
            (x, u.column(i).as_slice().to_vec())
        })
    }

    /// The Jacobians of steps 0..`steps` at the points `at` gives, in parallel.
    fn along(
        make: &(dyn Fn() -> Result<NominalStep, LiftedError> + Sync),
        steps: usize,
        at: &PointAt<'_>,
    ) -> Result<LinearLoop, LiftedError> {
        let n = make()?.dof();
        let blocks: Result<Vec<StepJacobians>, LiftedError> = (0..steps)
            .into_par_iter()
            .map_init(make, |step, i| {
                let step = step.as_mut().map_err(|e| e.clone())?;
                let (x, u) = at(step, i);
                jacobians(step, i, &x, &u)
            })
            .collect();
        let (a, b) = blocks?.into_iter().unzip();
        Ok(LinearLoop { n, a, b })
    }

    /// The number of joints n.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// N, the steps of the iteration: inputs u_0 … u_{N−1}, outputs at t_0 … t_N.
    pub fn steps(&self) -> usize {
        self.a.len()
    }

    /// A_i and B_i.
    pub fn step_jacobians(&self, i: usize) -> (&DMatrix<f64>, &DMatrix<f64>) {
        (&self.a[i], &self.b[i])
    }

    /// δy = P δu: `du` holds N·n inputs (sample-major: u_i is `du[i n..(i+1) n]`), the result
    /// (N + 1)·n outputs at t_0 … t_N (δy_0 = 0: the initial state does not depend on d̂).
    pub fn apply(&self, output: &Output, du: &[f64]) -> Vec<f64> {
        let (n, steps) = (self.n, self.steps());
        assert_eq!(du.len(), steps * n, "one input per joint and step");
        let mut y = vec![0.0; (steps + 1) * n];
        let mut x = DVector::<f64>::zeros(2 * n);
        let mut next = DVector::<f64>::zeros(2 * n);
        for i in 0..steps {
            let u = nalgebra::DVectorView::from_slice(&du[i * n..(i + 1) * n], n);
            next.gemv(1.0, &self.a[i], &x, 0.0);
            next.gemv(1.0, &self.b[i], &u, 1.0);
            std::mem::swap(&mut x, &mut next);
            let yi = &mut y[(i + 1) * n..(i + 2) * n];
            for j in 0..n {
                yi[j] = -(output.wq[j] * x[j] + output.wv[j] * x[n + j]);
            }
        }
        y
    }

    /// δu = Pᵀ δy, the adjoint of [`LinearLoop::apply`]: `dy` holds (N + 1)·n outputs, the
    /// result N·n inputs. One backward sweep: λ_N = Cᵀ y_N, (Pᵀy)_i = B_iᵀ λ_{i+1},
    /// λ_i = A_iᵀ λ_{i+1} + Cᵀ y_i.
    pub fn adjoint(&self, output: &Output, dy: &[f64]) -> Vec<f64> {
        let (n, steps) = (self.n, self.steps());
        assert_eq!(dy.len(), (steps + 1) * n, "one output per joint and sample");
        let mut du = vec![0.0; steps * n];
        let mut lambda = DVector::<f64>::zeros(2 * n);
        let mut prev = DVector::<f64>::zeros(2 * n);
        let add_output = |lambda: &mut DVector<f64>, i: usize| {
            for j in 0..n {
                let y = dy[i * n + j];
                lambda[j] -= output.wq[j] * y;
                lambda[n + j] -= output.wv[j] * y;
            }
        };
        add_output(&mut lambda, steps);
        for i in (0..steps).rev() {
            let mut ui = nalgebra::DVectorViewMut::from_slice(&mut du[i * n..(i + 1) * n], n);
            ui.gemv_tr(1.0, &self.b[i], &lambda, 0.0);
            prev.gemv_tr(1.0, &self.a[i], &lambda, 0.0);
            std::mem::swap(&mut lambda, &mut prev);
            if i > 0 {
                add_output(&mut lambda, i);
            }
        }
        du
    }
}

/// A_i and B_i of `step` at (x, u) by central differences, each column's step scaled to its
/// coordinate (at least 1).
fn jacobians(
    step: &mut NominalStep,
    i: usize,
    x: &[f64],
    u: &[f64],
) -> Result<StepJacobians, LiftedError> {
    let n = step.dof();
    let (mut a, mut b) = (DMatrix::zeros(2 * n, 2 * n), DMatrix::zeros(2 * n, n));
    let (mut plus, mut minus) = (vec![0.0; 2 * n], vec![0.0; 2 * n]);
    let (mut xp, mut up) = (x.to_vec(), u.to_vec());
    let failed = LiftedError::NonFinite { sample: i };
    for c in 0..3 * n {
        let (v, on_x) = if c < 2 * n {
            (x[c], true)
        } else {
            (u[c - 2 * n], false)
        };
        let h = FD_STEP * v.abs().max(1.0);
        for (sign, out) in [(1.0, &mut plus), (-1.0, &mut minus)] {
            if on_x {
                xp[c] = v + sign * h;
            } else {
                up[c - 2 * n] = v + sign * h;
            }
            if !step.step(i, &xp, &up, out) {
                return Err(failed.clone());
            }
        }
        if on_x {
            xp[c] = v;
        } else {
            up[c - 2 * n] = v;
        }
        let column = plus.iter().zip(&minus).map(|(p, m)| (p - m) / (2.0 * h));
        let target = if on_x {
            a.column_mut(c)
        } else {
            b.column_mut(c - 2 * n)
        };
        for (t, v) in target.into_iter().zip(column) {
            *t = v;
        }
    }
    Ok((a, b))
}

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
    pub system: &'a LinearLoop,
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
                let b = &self.system.b[i];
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
pub fn inverse_step_rates(model: &LinearLoop, plant: &LinearLoop) -> Vec<Option<f64>> {
    assert_eq!(model.dof(), plant.dof(), "the same joints");
    assert_eq!(model.steps(), plant.steps(), "the same horizon");
    let n = model.dof();
    (0..model.steps())
        .map(|i| {
            let bm = model.b[i].rows(0, n).into_owned();
            let bp = plant.b[i].rows(0, n).into_owned();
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

/// The induced 2-norm of T, by Lanczos on TᵀT with full reorthogonalisation, from a fixed
/// start: (the largest Ritz value's square root, its residual estimate, the steps taken). Each
/// step is one forward and one adjoint sweep. Stops when the largest Ritz value changes by
/// less than `tolerance` relative, or after `max_steps`.
pub fn induced_norm(map: &IterationMap<'_>, max_steps: usize, tolerance: f64) -> (f64, usize) {
    let dim = map.dim();
    // A pseudo-random start (fixed seed: the same figure every time), which has a component
    // along every singular vector almost surely; a smooth start missed the largest one.
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(0x11fed);
    let mut v: Vec<f64> = (0..dim)
        .map(|_| rand::Rng::gen_range(&mut rng, -1.0..1.0))
        .collect();
    normalise(&mut v);
    let mut basis: Vec<Vec<f64>> = Vec::new();
    let (mut alpha, mut beta) = (Vec::new(), Vec::new());
    let mut last = 0.0;
    for step in 0..max_steps.min(dim) {
        let mut w = map.adjoint(&map.apply(&v));
        let a = dot(&w, &v);
        alpha.push(a);
        basis.push(v.clone());
        // Twice: one pass leaves what it removed times the rounding error, which the next
        // division by a small β blows up step after step.
        for _ in 0..2 {
            for q in &basis {
                let c = dot(&w, q);
                for (wi, qi) in w.iter_mut().zip(q) {
                    *wi -= c * qi;
                }
            }
        }
        let b = dot(&w, &w).sqrt();
        let top = largest_eigenvalue(&alpha, &beta);
        if step > 2 && (top - last).abs() <= tolerance * top.abs() || b < 1e-300 {
            return (top.max(0.0).sqrt(), step + 1);
        }
        last = top;
        beta.push(b);
        v = w.iter().map(|x| x / b).collect();
    }
    (last.max(0.0).sqrt(), max_steps.min(dim))
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn normalise(v: &mut [f64]) {
    let n = dot(v, v).sqrt();
    for x in v.iter_mut() {
        *x /= n;
    }
}

/// The largest eigenvalue of the symmetric tridiagonal matrix of diagonal `alpha` and
/// off-diagonal `beta` (one shorter).
fn largest_eigenvalue(alpha: &[f64], beta: &[f64]) -> f64 {
    let k = alpha.len();
    let t = DMatrix::from_fn(k, k, |r, c| {
        if r == c {
            alpha[r]
        } else if r + 1 == c {
            beta[r]
        } else if c + 1 == r {
            beta[c]
        } else {
            0.0
        }
    });
    t.symmetric_eigenvalues()
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The output over the whole iteration of a nonlinear run with feed-forward `du` added to the
/// converged one, minus that of the run without: a column of P by finite differences when `du`
/// is a small impulse. For tests and checks: it runs the loop N times.
pub fn simulate_outputs(
    step: &mut NominalStep,
    output: &Output,
    steps: usize,
    du: &[f64],
) -> Vec<f64> {
    let n = step.dof();
    let run = |step: &mut NominalStep, extra: Option<&[f64]>| -> Vec<f64> {
        let (mut x, _) = step.reference_point(0);
        let mut y = vec![0.0; (steps + 1) * n];
        let mut next = vec![0.0; 2 * n];
        let (xd0, _) = step.reference_point(0);
        let record = |y: &mut [f64], i: usize, x: &[f64], xd: &[f64]| {
            for j in 0..n {
                y[i * n + j] =
                    output.wq[j] * (xd[j] - x[j]) + output.wv[j] * (xd[n + j] - x[n + j]);
            }
        };
        record(&mut y, 0, &x, &xd0);
        for i in 0..steps {
            let (_, mut u) = step.reference_point(i);
            if let Some(extra) = extra {
                for j in 0..n {
                    u[j] += extra[i * n + j];
                }
            }
            assert!(step.step(i, &x, &u, &mut next), "finite near the reference");
            x.copy_from_slice(&next);
            let (xd, _) = step.reference_point(i + 1);
            record(&mut y, i + 1, &x, &xd);
        }
        y
    };
    let base = run(step, None);
    let moved = run(step, Some(du));
    moved.iter().zip(&base).map(|(a, b)| a - b).collect()
}
