//! The norm-optimal learning law: each iteration's correction Δ of d̂ minimises
//! ‖e_k + P_k Δ‖²_Q + ‖Δ‖²_R, where e_k is the last iteration's recorded error and P_k the
//! lifted map from d̂ to e of the nominal closed loop (law (16) with the controller's model, the
//! model's RK4 step), linearised about the trajectory that iteration actually ran (its recorded
//! q, q̇ and the d̂ it used): d̂_{k+1} = d̂_k + Δ, a Gauss–Newton step on the error.
//!
//! Q = diag(q) and R = diag(r) per joint, the same at every sample. The minimiser is the
//! solution of the normal equations (P_kᵀ Q P_k + R) Δ = −P_kᵀ Q e_k over the inputs
//! u_0 … u_{N−1}; it is computed exactly, without forming P_k, by the two sweeps of the
//! equivalent LQ tracking problem ([`minimise`]): O(N n³), a few ms for the paper's arm. (Conjugate
//! gradients on the normal equations with the matrix-free products were tried first: their
//! condition number, (q σ_max² + r)/r with σ the singular values of P_k, is 1e6 and more for
//! the small r that fast learning needs, and 2000 steps left a relative residual of 1e-3.)
//! d̂(t_N) is never applied (its step lies beyond the iteration): its Δ is 0.
//!
//! The law checks its model against the plant at high frequency: it keeps the change of the
//! error its model predicted for the last step, P_k Δ_k, and after the next iteration measures
//! how far the real change departs from it, ‖D²(e_{k+1} − e_k − P_k Δ_k)‖ / ‖D² P_k Δ_k‖
//! ([`high_frequency_mismatch`]; D² the second difference over the samples). That estimates
//! |U − 1| for U the plant's high-frequency response over the model's; a Newton step there
//! multiplies the error by 1 − U, so above 1 it stops converging. The first time the mismatch
//! exceeds `mismatch_limit`, s is raised to `s_robust` for the rest of the run, and
//! [`LearningLaw::trouble`] says so.

use std::sync::Mutex;

use nalgebra::{DMatrix, DVector};

use super::learning::{LearningLaw, Record};
use super::lifted::{LiftedError, LinearLoop, NominalStep, Output};
use super::FeedbackLaw;
use crate::dynamics::NominalModel;
use crate::trajectory::Trajectory;

/// The weights of the norm-optimal cost, per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct NormOptimalWeights {
    /// q_j > 0, weight of joint j's error e_j(t_i)² at every sample, 1/rad².
    pub q: Vec<f64>,
    /// r_j ≥ 0, weight of joint j's change Δ_j(t_i)² at every sample, 1/(N·m)².
    pub r: Vec<f64>,
    /// s_j ≥ 0, weight of the squared step (Δ_j(t_i) − Δ_j(t_{i−1}))² of joint j's change between
    /// consecutive samples, 1/(N·m)²: a penalty that grows with frequency, (2 sin(ω dt/2))² s,
    /// so the law learns slowly only where the model is least trusted.
    pub s: Vec<f64>,
    /// s_j is raised to at least s_robust_j once the measured high-frequency mismatch exceeds
    /// `mismatch_limit` ([`NormOptimalLaw`]), 1/(N·m)².
    pub s_robust: Vec<f64>,
    /// The mismatch above which the law switches to `s_robust`; `None` never switches.
    pub mismatch_limit: Option<f64>,
}

/// What the last solve did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveReport {
    /// Seconds spent linearising.
    pub linearise_seconds: f64,
    /// Seconds spent solving.
    pub solve_seconds: f64,
}

/// One update's solve: Δ over inputs 0 … N−1, sample-major, and its report.
struct Solved {
    delta: Vec<f64>,
    report: SolveReport,
}

/// Why the last update learned nothing.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum NormOptimalError {
    /// The loop could not be linearised about the recorded trajectory.
    #[error("the norm-optimal law could not linearise the loop: {0}")]
    Lifted(#[from] LiftedError),
    /// Some R + BᵀSB of the solve is not positive definite (possible only with r = s = 0).
    #[error(
        "the norm-optimal solve is singular: some R + BᵀSB is not positive definite \
             (learning.norm_optimal.r = 0 on a joint whose input does not reach its error \
             within a step, or a loop linearised about a state far from the reference)"
    )]
    Singular,
}

/// The norm-optimal law. It owns what it needs to linearise the nominal loop: law (16)'s form
/// and gains, a copy of the controller's model, the trajectory and the period.
#[derive(Debug)]
pub struct NormOptimalLaw {
    feedback: FeedbackLaw,
    /// Copied for every worker thread that linearises (a `Mutex` so the factory is `Sync`).
    model: Mutex<Box<dyn NominalModel>>,
    trajectory: Trajectory,
    dt: f64,
    weights: NormOptimalWeights,
    /// Δ per joint and sample, n × (N + 1), N·m.
    delta: DMatrix<f64>,
    last: Result<SolveReport, NormOptimalError>,
    /// Updates so far, and those that failed with the first failure's reason.
    updates: usize,
    failed: usize,
    first_failure: Option<(usize, String)>,
    /// The last record's error (samples 0 … N) and the d̂ it ran with (inputs 0 … N−1),
    /// sample-major.
    last_run: Option<(Vec<f64>, Vec<f64>)>,
    /// The step weight in force, per joint (the scenario's s, raised once the plant's measured
    /// high-frequency response departs from the model's more than the inverse can take).
    s_now: Vec<f64>,
    /// The largest measured high-frequency mismatch so far.
    mismatch: Option<f64>,
    /// When the law switched to s_robust: the updates made before, and the mismatch then.
    switched: Option<(usize, f64)>,
}

impl NormOptimalLaw {
    /// The law for the closed loop of `feedback` with `model` (the controller's, or a copy)
    /// along `trajectory` every `dt` s, with `weights` (n each: q > 0, r ≥ 0, finite — the
    /// scenario checks them). `None` if the model cannot be copied
    /// ([`NominalModel::try_clone_box`]).
    pub fn new(
        feedback: FeedbackLaw,
        model: &dyn NominalModel,
        trajectory: Trajectory,
        dt: f64,
        weights: NormOptimalWeights,
    ) -> Option<Self> {
        let n = model.dof();
        assert!(
            weights.q.len() == n && weights.r.len() == n && weights.s.len() == n,
            "one weight per joint"
        );
        let samples = (trajectory.duration() / dt).round() as usize + 1;
        Some(NormOptimalLaw {
            feedback,
            model: Mutex::new(model.try_clone_box()?),
            trajectory,
            dt,
            delta: DMatrix::zeros(n, samples),
            last: Ok(SolveReport {
                linearise_seconds: 0.0,
                solve_seconds: 0.0,
            }),
            updates: 0,
            failed: 0,
            first_failure: None,
            last_run: None,
            s_now: weights.s.clone(),
            mismatch: None,
            switched: None,
            weights,
        })
    }

    /// What the last update's solve did, or why it learned nothing.
    pub fn last_solve(&self) -> &Result<SolveReport, NormOptimalError> {
        &self.last
    }

    /// The largest high-frequency mismatch measured so far (see `mismatch_limit`), if any
    /// update has followed another.
    pub fn mismatch(&self) -> Option<f64> {
        self.mismatch
    }

    /// The iteration k after whose record the law switched to `s_robust` (its update for
    /// k + 1 on used it), if it has.
    pub fn switched_after(&self) -> Option<usize> {
        self.switched.map(|(updates, _)| updates + 1)
    }

    /// A step of the nominal loop, with its own copies of the model.
    fn make_step(&self) -> Result<NominalStep, LiftedError> {
        let model = self
            .model
            .lock()
            .map_err(|_| LiftedError::Model("a worker panicked while copying the model".into()))?;
        let copy = || {
            model
                .try_clone_box()
                .ok_or_else(|| LiftedError::Model("the nominal model cannot be copied".into()))
        };
        Ok(NominalStep::new(
            self.feedback.clone(),
            copy()?,
            copy()?,
            self.trajectory.clone(),
            self.dt,
        ))
    }

    /// Δ over inputs 0 … N−1 (sample-major) for the record and the d̂ it ran with; first, the
    /// check of the model against the plant on the last change of d̂ (which may have switched s).
    fn solve(&mut self, record: &Record, dhat: &DMatrix<f64>) -> Result<Solved, NormOptimalError> {
        let started = std::time::Instant::now();
        let make = || self.make_step();
        let system = LinearLoop::along_states(&make, &record.q, &record.qd, dhat)?;
        let linearise_seconds = started.elapsed().as_secs_f64();
        let started = std::time::Instant::now();
        let (n, steps) = (system.dof(), system.steps());
        let output = Output::error(n);
        let e: Vec<f64> = (0..=steps)
            .flat_map(|i| record.e.column(i).iter().copied().collect::<Vec<f64>>())
            .collect();
        let u: Vec<f64> = (0..steps)
            .flat_map(|i| dhat.column(i).iter().copied().collect::<Vec<f64>>())
            .collect();
        if let Some((e_before, u_before)) = self.last_run.replace((e.clone(), u.clone())) {
            // The change of d̂ as applied (after any clipping or freezing), its predicted effect,
            // and how far the measured change of the error departs from it.
            let applied: Vec<f64> = u.iter().zip(&u_before).map(|(a, b)| a - b).collect();
            let change = system.apply(&output, &applied);
            let miss: Vec<f64> = (0..e.len())
                .map(|k| e[k] - e_before[k] - change[k])
                .collect();
            self.check(high_frequency_mismatch(&miss, &change, &self.weights.q));
        }
        let cost = Cost {
            q: &self.weights.q,
            r: &self.weights.r,
            s: &self.s_now,
        };
        let delta = minimise(&system, &output, cost, &e).ok_or(NormOptimalError::Singular)?;
        Ok(Solved {
            delta,
            report: SolveReport {
                linearise_seconds,
                solve_seconds: started.elapsed().as_secs_f64(),
            },
        })
    }

    /// Records a measured mismatch, and switches to s_robust the first time it is over the limit.
    fn check(&mut self, ratio: f64) {
        if !ratio.is_finite() {
            return;
        }
        self.mismatch = Some(self.mismatch.map_or(ratio, |m| m.max(ratio)));
        if self.switched.is_none()
            && switch_to_robust(
                &mut self.s_now,
                &self.weights.s_robust,
                self.weights.mismatch_limit,
                ratio,
            )
        {
            self.switched = Some((self.updates, ratio));
        }
    }
}

impl LearningLaw for NormOptimalLaw {
    fn prepare(&mut self, record: &Record, dhat: &DMatrix<f64>, _: &mut dyn NominalModel) {
        self.delta.fill(0.0);
        let n = self.delta.nrows();
        self.last = self.solve(record, dhat).map(|solved| {
            for (k, d) in solved.delta.iter().enumerate() {
                self.delta[(k % n, k / n)] = *d;
            }
            solved.report
        });
        self.updates += 1;
        if let Err(e) = &self.last {
            self.failed += 1;
            if self.first_failure.is_none() {
                self.first_failure = Some((self.updates, e.to_string()));
            }
        }
    }

    fn trouble(&self) -> Option<String> {
        let failed = self.first_failure.as_ref().map(|(k, why)| {
            format!(
                "the norm-optimal update failed after {} of {} iterations (first after k = {k}: \
                 {why}); d̂ was left unchanged then",
                self.failed, self.updates
            )
        });
        let switched =
            self.switched.map(|(k, ratio)| {
                format!(
                "after k = {}, the plant's high-frequency response departed from the model's by \
                 {ratio:.3} (more than learning.norm_optimal.mismatch_limit = {}): a Newton step \
                 would diverge there, so the norm-optimal law weighs the step of its change by \
                 s_robust = {} from then on, and learns high frequencies slowly",
                k + 1,
                self.weights.mismatch_limit.map_or("null".into(), crate::text::number),
                crate::text::number(self.weights.s_robust.iter().copied().fold(0.0, f64::max))
            )
            });
        match (failed, switched) {
            (Some(a), Some(b)) => Some(format!("{a}; {b}")),
            (a, b) => a.or(b),
        }
    }

    fn correction(
        &mut self,
        _: &Record,
        s: usize,
        _: &mut dyn NominalModel,
        out: &mut DVector<f64>,
    ) {
        out.copy_from(&self.delta.column(s));
    }
}

/// The law's switch: if the mismatch `ratio` is over `limit`, raises each s_j to at least
/// s_robust_j and returns `true` (the caller switches once); `false`, leaving s, otherwise or
/// without a limit. The law and its lifted prediction both switch through it.
pub fn switch_to_robust(s: &mut [f64], s_robust: &[f64], limit: Option<f64>, ratio: f64) -> bool {
    if !limit.is_some_and(|limit| ratio > limit) {
        return false;
    }
    for (s, robust) in s.iter_mut().zip(s_robust) {
        *s = s.max(*robust);
    }
    true
}

/// The high-frequency mismatch the law measures after a step Δ: ‖D² miss‖ / ‖D² change‖, with
/// `change` = P Δ the model's predicted change of the error and `miss` what the measured change
/// departs from it, both sample-major over the samples 0 … N (n = `q.len()` joints); NaN if
/// the change has no high-frequency content.
pub fn high_frequency_mismatch(miss: &[f64], change: &[f64], q: &[f64]) -> f64 {
    curvature(miss, q) / curvature(change, q)
}

/// ‖D² x‖ weighted by q, D² the second difference over the samples of each joint (sample-major,
/// n = `q.len()` joints): a norm of x's high-frequency content, (2 sin(ω dt/2))² at ω.
fn curvature(x: &[f64], q: &[f64]) -> f64 {
    let n = q.len();
    let samples = x.len() / n;
    let mut sum = 0.0;
    for i in 1..samples.saturating_sub(1) {
        for j in 0..n {
            let d = x[(i + 1) * n + j] - 2.0 * x[i * n + j] + x[(i - 1) * n + j];
            sum += q[j] * d * d;
        }
    }
    sum.sqrt()
}

/// The weights of the cost [`minimise`] minimises, per joint (n each).
#[derive(Debug, Clone, Copy)]
pub struct Cost<'a> {
    /// q, weight of the squared output at every sample t_1 … t_N.
    pub q: &'a [f64],
    /// r, weight of the squared input Δ_i at every sample.
    pub r: &'a [f64],
    /// s, weight of the squared step Δ_i − Δ_{i−1} between consecutive samples (i ≥ 1).
    pub s: &'a [f64],
}

/// The minimiser over Δ_0 … Δ_{N−1} (sample-major) of
/// Σ_{i=1..N} ‖e_i + y_i‖²_Q + Σ_{i<N} ‖Δ_i‖²_R + Σ_{1≤i<N} ‖Δ_i − Δ_{i−1}‖²_S, y = P Δ the
/// lifted map of `system` to `output` (δx_0 = 0), Q, R, S diagonal per joint ([`Cost`]), `e` the
/// (N + 1)·n errors at t_0 … t_N (e_0 is fixed by the initial state: Δ cannot change it).
///
/// Exactly, by the two sweeps of the equivalent time-varying LQ tracking problem on the state
/// ξ_i = (δx_i, Δ_{i−1}) (3n; the previous input is carried for S's term): backward, the
/// Riccati matrix S_i and affine term s_i of the cost to go V_i(ξ) = ξᵀS_iξ − 2 s_iᵀξ + c_i and
/// the gains Δ_i = −K_i ξ_i + k_i; forward, ξ and Δ. O(N n³), never forming P. `None` if some
/// R + S + BᵀSB is not positive definite (possible only with r = s = 0).
pub fn minimise(
    system: &LinearLoop,
    output: &Output,
    cost: Cost<'_>,
    e: &[f64],
) -> Option<Vec<f64>> {
    let (n, steps) = (system.dof(), system.steps());
    assert_eq!(e.len(), (steps + 1) * n, "one error per joint and sample");
    let m = 3 * n;
    let diag = |w: &[f64]| DMatrix::from_diagonal(&DVector::from_column_slice(w));
    // y_i = C δx_i with C = −[diag(w_q) diag(w_v)], padded with zeros for Δ_{i−1}: n × 3n.
    let c = DMatrix::from_fn(n, m, |row, col| {
        if col == row {
            -output.wq[row]
        } else if col == n + row {
            -output.wv[row]
        } else {
            0.0
        }
    });
    let ctq = c.transpose() * diag(cost.q);
    let s_w = diag(cost.s);
    // Stage i ≥ 1: ξᵀ W ξ + 2 ξᵀ X Δ + Δᵀ (R + S) Δ − 2 (Cᵀ Q e_i)ᵀ... with W = CᵀQC ⊕ S on
    // Δ_{i−1} and X = [0; −S]. Stage 0: Δᵀ R Δ only (there is no Δ_{−1}, and x_0 is fixed).
    let mut w = &ctq * &c;
    w.view_mut((2 * n, 2 * n), (n, n)).copy_from(&s_w);
    let mut x_cross = DMatrix::zeros(m, n);
    x_cross.view_mut((2 * n, 0), (n, n)).copy_from(&(-&s_w));
    let r_first = diag(cost.r);
    let r_later = &r_first + &s_w;
    let stage_s = |i: usize| -(&ctq * DVector::from_column_slice(&e[i * n..(i + 1) * n]));
    // ξ_{i+1} = Ã ξ_i + B̃ Δ_i, Ã = [A 0; 0 0], B̃ = [B; I].
    let augment = |i: usize| {
        let (a, b) = system.step_jacobians(i);
        let mut at = DMatrix::zeros(m, m);
        at.view_mut((0, 0), (2 * n, 2 * n)).copy_from(a);
        let mut bt = DMatrix::zeros(m, n);
        bt.view_mut((0, 0), (2 * n, n)).copy_from(b);
        bt.view_mut((2 * n, 0), (n, n)).fill_with_identity();
        (at, bt)
    };
    let mut big_s = &ctq * &c;
    let mut small_s = stage_s(steps);
    let mut gains = Vec::with_capacity(steps);
    for i in (0..steps).rev() {
        let (a, b) = augment(i);
        let (r, cross) = if i > 0 {
            (&r_later, x_cross.clone())
        } else {
            (&r_first, DMatrix::zeros(m, n))
        };
        let sb = &big_s * &b;
        let g = r + b.transpose() * &sb;
        let chol = nalgebra::Cholesky::new((&g + g.transpose()) * 0.5)?;
        let k = chol.solve(&(sb.transpose() * &a + cross.transpose()));
        let kff = chol.solve(&(b.transpose() * &small_s));
        let next_small = a.transpose() * (&small_s - &sb * &kff) - &cross * &kff;
        // S_i = W + ÃᵀSÃ − (ÃᵀSB̃ + X) K, symmetrised against rounding drift.
        let mut next_big =
            a.transpose() * &big_s * &a - (sb.transpose() * &a).transpose() * &k - &cross * &k;
        next_big = (&next_big + next_big.transpose()) * 0.5;
        if i > 0 {
            big_s = next_big + &w;
            small_s = next_small + stage_s(i);
        } else {
            big_s = next_big;
            small_s = next_small;
        }
        gains.push((k, kff));
    }
    gains.reverse();
    let mut delta: Vec<f64> = Vec::with_capacity(steps * n);
    let mut xi = DVector::<f64>::zeros(m);
    for (i, (k, kff)) in gains.iter().enumerate() {
        let u = kff - k * &xi;
        let (a, b) = augment(i);
        xi = a * &xi + b * &u;
        delta.extend(u.iter());
    }
    delta.iter().all(|d| d.is_finite()).then_some(delta)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{FeedbackForm, Gains};
    use crate::dynamics::ArmParams;

    /// An update that cannot be made (here: a record whose state is not finite, so the loop
    /// cannot be linearised about it) leaves d̂ unchanged and is reported by `trouble`, with the
    /// count and the first reason, rather than learning nothing in silence.
    #[test]
    fn a_failed_update_is_reported_not_silent() {
        let trajectory = Trajectory::new(0.01, &Trajectory::PAPER_START, &Trajectory::PAPER_TRAVEL);
        let weights = NormOptimalWeights {
            q: vec![1.0; 2],
            r: vec![1e-16; 2],
            s: vec![0.0; 2],
            s_robust: vec![1e-9; 2],
            mismatch_limit: Some(1.5),
        };
        let mut law = NormOptimalLaw::new(
            FeedbackLaw::new(FeedbackForm::ModelBased, Gains::paper(2)),
            &ArmParams::PAPER,
            trajectory,
            1e-3,
            weights,
        )
        .unwrap();
        assert_eq!(law.trouble(), None);
        let mut record = Record::new(1e-3, DMatrix::zeros(2, 11));
        record.q.fill(f64::NAN);
        let dhat = DMatrix::zeros(2, 11);
        let mut model = ArmParams::PAPER;
        law.prepare(&record, &dhat, &mut model);
        let mut out = DVector::from_element(2, 7.0);
        law.correction(&record, 3, &mut model, &mut out);
        assert_eq!(
            out.as_slice(),
            &[0.0, 0.0],
            "no change learned from a failed update"
        );
        let said = law.trouble().expect("the failure is reported");
        assert!(said.contains("failed after 1 of 1 iterations"), "{said}");
    }

    /// The two sweeps give the minimiser of the dense normal equations
    /// (PᵀQP + R + DᵀSD) Δ = −PᵀQe, P built column by column from the forward sweep and D the
    /// differences Δ_i − Δ_{i−1}, on 30 steps of the paper's arm with weights per joint. Bound:
    /// every entry within 1e-9 of the largest (measured 6e-13: the dense solve's rounding, its
    /// matrix's entries spanning six decades; the margin covers other BLAS orders).
    #[test]
    fn sweeps_give_the_dense_minimiser() {
        let trajectory = Trajectory::new(0.03, &Trajectory::PAPER_START, &Trajectory::PAPER_TRAVEL);
        let make = || -> Result<NominalStep, LiftedError> {
            Ok(NominalStep::new(
                FeedbackLaw::new(FeedbackForm::ModelBased, Gains::paper(2)),
                Box::new(ArmParams::PAPER),
                Box::new(ArmParams::PAPER),
                trajectory.clone(),
                1e-3,
            ))
        };
        let system = LinearLoop::along_reference(&make, 30).unwrap();
        let (n, steps) = (2, 30);
        let output = Output::error(n);
        let (q, r, sw) = ([1.0, 3.0], [1e-12, 4e-12], [2e-11, 5e-12]);
        let e: Vec<f64> = (0..(steps + 1) * n)
            .map(|k| 1e-4 * ((k as f64) * 0.37).sin())
            .collect();
        let p = DMatrix::from_fn((steps + 1) * n, steps * n, |_, _| 0.0);
        let mut p = p;
        for col in 0..steps * n {
            let mut unit = vec![0.0; steps * n];
            unit[col] = 1.0;
            p.set_column(col, &DVector::from_vec(system.apply(&output, &unit)));
        }
        let wq = DMatrix::from_fn((steps + 1) * n, (steps + 1) * n, |a, b| {
            if a == b && a >= n {
                q[a % n]
            } else {
                0.0
            }
        });
        let wr = DMatrix::from_fn(
            steps * n,
            steps * n,
            |a, b| if a == b { r[a % n] } else { 0.0 },
        );
        let d = DMatrix::from_fn((steps - 1) * n, steps * n, |row, col| {
            let (i, j) = (row / n + 1, row % n);
            if col == i * n + j {
                1.0
            } else if col == (i - 1) * n + j {
                -1.0
            } else {
                0.0
            }
        });
        let ws = DMatrix::from_fn((steps - 1) * n, (steps - 1) * n, |a, b| {
            if a == b {
                sw[a % n]
            } else {
                0.0
            }
        });
        let h = p.transpose() * &wq * &p + wr + d.transpose() * ws * &d;
        let rhs = -(p.transpose() * &wq * DVector::from_column_slice(&e));
        let want = h.lu().solve(&rhs).unwrap();
        let cost = Cost {
            q: &q,
            r: &r,
            s: &sw,
        };
        let got = DVector::from_vec(minimise(&system, &output, cost, &e).unwrap());
        approx::assert_abs_diff_eq!(got, want, epsilon = 1e-9 * want.amax());
    }
}
