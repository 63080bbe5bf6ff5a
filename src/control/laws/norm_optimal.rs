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

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::lq::{minimise, Cost};
use crate::control::learning::{Learned, LearningError, LearningLaw, Record, UpdateInput};
use crate::control::{ClosedLoopStep, FeedbackLaw};
use crate::dynamics::{LinearisationError, LtvSystem, NominalModel, Output};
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

/// What the norm-optimal law carries from one update to the next ([`LearningLaw::carried`]):
/// a learning step made from files keeps it in its account, and the next one restores it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NormOptimalCarry {
    /// Updates made so far.
    pub updates: usize,
    /// The step weight s in force, per joint, 1/(N·m)² (the scenario's s, or s_robust once
    /// the law switched).
    pub s_now: Vec<f64>,
    /// The largest high-frequency mismatch measured so far; `null` before the second update.
    pub mismatch: Option<f64>,
    /// When the law switched to s_robust; `null` if it has not.
    pub switched: Option<Switched>,
    /// The last update's record and d̂, against which the next measures the model's
    /// high-frequency mismatch; `null` before the first update.
    pub last_run: Option<LastRun>,
}

/// When the norm-optimal law switched to its robust weight.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Switched {
    /// The update that measured the mismatch (from 1).
    pub update: usize,
    /// The mismatch it measured.
    pub mismatch: f64,
}

/// One update's record error and the d̂ it ran with, sample-major.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LastRun {
    /// e(t_i), i = 0 … N, joint by joint within a sample, rad.
    pub error: Vec<f64>,
    /// d̂(t_i), i = 0 … N − 1, joint by joint within a sample, N·m.
    pub dhat: Vec<f64>,
}

/// What the norm-optimal law was given to restore, and how it differs from what it carries.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("not what the norm-optimal law carries: {0}")]
pub struct CarryMismatch(String);

impl NormOptimalCarry {
    /// Whether this is something a law of `n` joints can take up (and why not).
    fn check(&self, n: usize) -> Result<(), CarryMismatch> {
        let bad = |what: String| Err(CarryMismatch(what));
        if self.s_now.len() != n {
            return bad(format!(
                "s_now has {} entries for {n} joints",
                self.s_now.len()
            ));
        }
        if self.s_now.iter().any(|s| !s.is_finite() || *s < 0.0) {
            return bad("s_now has an entry that is not a finite number ≥ 0".into());
        }
        if self.mismatch.is_some_and(|m| !m.is_finite())
            || self.switched.is_some_and(|s| !s.mismatch.is_finite())
        {
            return bad("a mismatch that is not finite".into());
        }
        if let Some(run) = &self.last_run {
            let (e, u) = (run.error.len(), run.dhat.len());
            if e % n != 0 || e < n || u + n != e {
                return bad(format!(
                    "last_run has {e} errors and {u} d̂ values: expected (N + 1)·{n} and N·{n}"
                ));
            }
            if run.error.iter().chain(&run.dhat).any(|v| !v.is_finite()) {
                return bad("last_run has a value that is not finite".into());
            }
        }
        Ok(())
    }
}

/// Why the last update learned nothing.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum NormOptimalError {
    /// The loop could not be linearised about the recorded trajectory.
    #[error("the norm-optimal law could not linearise the loop: {0}")]
    Lifted(#[from] LinearisationError),
    /// The nominal model cannot be copied, so the loop cannot be linearised on worker threads.
    #[error(
        "the norm-optimal law copies the nominal model to linearise the loop, and this one \
         cannot be copied (NominalModel::try_clone_box)"
    )]
    NotCopyable,
    /// The carried last run is of another horizon than this record.
    #[error(
        "the last run the law carries has {carried} samples; this record has {record} (a \
         learning step restored from another scenario's account?)"
    )]
    Horizon {
        /// Samples (times joints) carried.
        carried: usize,
        /// Samples (times joints) of the record.
        record: usize,
    },
    /// The weights are not one per joint.
    #[error("the norm-optimal weights q, r, s, s_robust have {lengths:?} entries: expected {joints} each")]
    Weights {
        /// The model's n.
        joints: usize,
        /// The weights' lengths, in that order.
        lengths: [usize; 4],
    },
    /// Some R + BᵀSB of the solve is not positive definite in floating point: r (and s) zero,
    /// or so small beside q that they vanish in the sum.
    #[error(
        "the norm-optimal solve is singular: some R + BᵀSB is not positive definite; the \
         smallest r/q over the joints is {r_over_q_} (learning.norm_optimal.r, q): r = 0, or an r \
         too small beside q to count, on a joint whose input does not reach its error within a \
         step, or a loop linearised about a state far from the reference",
        r_over_q_ = crate::format::number(*.r_over_q)
    )]
    Singular {
        /// min over joints of r_j / q_j.
        r_over_q: f64,
    },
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
    /// What the last successful solve took.
    last: Option<SolveReport>,
    /// Updates asked for so far.
    updates: usize,
    /// The last record's error (samples 0 … N) and the d̂ it ran with (inputs 0 … N−1),
    /// sample-major.
    last_run: Option<(Vec<f64>, Vec<f64>)>,
    /// The step weight in force, per joint (the scenario's s, raised once the plant's measured
    /// high-frequency response departs from the model's more than the inverse can take).
    s_now: Vec<f64>,
    /// The largest measured high-frequency mismatch so far.
    mismatch: Option<f64>,
    /// When the law switched to s_robust: the update that measured it (from 1; the record it
    /// measured on is iteration k), and the mismatch then.
    switched: Option<(usize, f64)>,
}

impl NormOptimalLaw {
    /// The law for the closed loop of `feedback` with `model` (the controller's, or a copy)
    /// along `trajectory` every `dt` s, with `weights` (finite; q > 0, the others ≥ 0 — the
    /// scenario checks them).
    ///
    /// # Errors
    /// The model cannot be copied ([`NominalModel::try_clone_box`]), or the weights are not one
    /// per joint.
    pub fn new(
        feedback: FeedbackLaw,
        model: &dyn NominalModel,
        trajectory: Trajectory,
        dt: f64,
        weights: NormOptimalWeights,
    ) -> Result<Self, NormOptimalError> {
        let n = model.dof();
        let lengths = [
            weights.q.len(),
            weights.r.len(),
            weights.s.len(),
            weights.s_robust.len(),
        ];
        if lengths.iter().any(|&l| l != n) {
            return Err(NormOptimalError::Weights { joints: n, lengths });
        }
        let copy = model.try_clone_box().ok_or(NormOptimalError::NotCopyable)?;
        Ok(NormOptimalLaw {
            feedback,
            model: Mutex::new(copy),
            trajectory,
            dt,
            last: None,
            updates: 0,
            last_run: None,
            s_now: weights.s.clone(),
            mismatch: None,
            switched: None,
            weights,
        })
    }

    /// What the last successful update's solve took.
    pub fn last_solve(&self) -> Option<SolveReport> {
        self.last
    }

    /// The largest high-frequency mismatch measured so far (see `mismatch_limit`), if any
    /// update has followed another.
    pub fn mismatch(&self) -> Option<f64> {
        self.mismatch
    }

    /// The iteration k after whose record the law switched to `s_robust` (its update for
    /// k + 1 on used it), if it has.
    pub fn switched_after(&self) -> Option<usize> {
        self.switched.map(|(updates, _)| updates)
    }

    /// A step of the nominal loop, with its own copies of the model.
    fn make_step(&self) -> Result<ClosedLoopStep, LinearisationError> {
        let model = self.model.lock().map_err(|_| {
            LinearisationError::Model("a worker panicked while copying the model".into())
        })?;
        let copy = || {
            model.try_clone_box().ok_or_else(|| {
                LinearisationError::Model("the nominal model cannot be copied".into())
            })
        };
        Ok(ClosedLoopStep::new(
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
        let system = LtvSystem::along_states(&make, &record.q, &record.qd, dhat)?;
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
        if let Some((e_before, _)) = self.last_run.as_ref().filter(|(b, _)| b.len() != e.len()) {
            return Err(NormOptimalError::Horizon {
                carried: e_before.len(),
                record: e.len(),
            });
        }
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
        let r_over_q = self
            .weights
            .r
            .iter()
            .zip(&self.weights.q)
            .map(|(r, q)| r / q)
            .fold(f64::INFINITY, f64::min);
        let delta =
            minimise(&system, &output, cost, &e).ok_or(NormOptimalError::Singular { r_over_q })?;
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
    fn update(
        &mut self,
        input: &UpdateInput<'_>,
        _: &mut dyn NominalModel,
        delta: &mut DMatrix<f64>,
    ) -> Result<Learned, LearningError> {
        self.updates += 1;
        let was_switched = self.switched.is_some();
        let solved = self
            .solve(input.record, input.dhat)
            .map_err(LearningError::new)?;
        delta.fill(0.0);
        let n = delta.nrows();
        for (k, d) in solved.delta.iter().enumerate() {
            delta[(k % n, k / n)] = *d;
        }
        self.last = Some(solved.report);
        let notice = match self.switched {
            Some((k, ratio)) if !was_switched => Some(self.switch_notice(k, ratio)),
            _ => None,
        };
        Ok(Learned { notice })
    }

    fn carried(&self) -> Option<serde_json::Value> {
        let carry = NormOptimalCarry {
            updates: self.updates,
            s_now: self.s_now.clone(),
            mismatch: self.mismatch,
            switched: self
                .switched
                .map(|(update, mismatch)| Switched { update, mismatch }),
            last_run: self.last_run.as_ref().map(|(error, dhat)| LastRun {
                error: error.clone(),
                dhat: dhat.clone(),
            }),
        };
        serde_json::to_value(carry).ok()
    }

    fn restore(&mut self, carried: &serde_json::Value) -> Result<(), LearningError> {
        let carry = NormOptimalCarry::deserialize(carried)
            .map_err(|e| LearningError::new(CarryMismatch(e.to_string())))?;
        carry
            .check(self.weights.q.len())
            .map_err(LearningError::new)?;
        self.updates = carry.updates;
        self.s_now = carry.s_now;
        self.mismatch = carry.mismatch;
        self.switched = carry.switched.map(|s| (s.update, s.mismatch));
        self.last_run = carry.last_run.map(|r| (r.error, r.dhat));
        Ok(())
    }
}

impl NormOptimalLaw {
    /// What the run says of the switch to s_robust, made after `k` updates at `ratio`.
    fn switch_notice(&self, k: usize, ratio: f64) -> String {
        format!(
            "after k = {}, the plant's high-frequency response departed from the model's by \
             {ratio:.3} (more than learning.norm_optimal.mismatch_limit = {}): a Newton step \
             would diverge there, so the norm-optimal law weighs the step of its change by \
             s_robust = {} from then on, and learns high frequencies slowly",
            k,
            self.weights
                .mismatch_limit
                .map_or("null".into(), crate::format::number),
            crate::format::number(self.weights.s_robust.iter().copied().fold(0.0, f64::max))
        )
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{FeedbackForm, FeedbackGains};
    use crate::dynamics::TwoLinkArm;

    /// The default weights for a two-joint arm, its switch at 1.5.
    fn two_joint_weights() -> NormOptimalWeights {
        NormOptimalWeights {
            q: vec![1.0; 2],
            r: vec![1e-16; 2],
            s: vec![0.0; 2],
            s_robust: vec![1e-9; 2],
            mismatch_limit: Some(1.5),
        }
    }

    /// An update that cannot be made (here: a record whose state is not finite, so the loop
    /// cannot be linearised about it) is an error the learner and the run see, not a silent
    /// update that learns nothing.
    #[test]
    fn a_failed_update_is_an_error_not_silence() {
        let trajectory = Trajectory::new(0.01, &Trajectory::PAPER_START, &Trajectory::PAPER_TRAVEL);
        let weights = two_joint_weights();
        let mut law = NormOptimalLaw::new(
            FeedbackLaw::new(FeedbackForm::ModelBased, FeedbackGains::paper(2)),
            &TwoLinkArm::PAPER,
            trajectory,
            1e-3,
            weights,
        )
        .unwrap();
        let mut record = Record::new(1e-3, DMatrix::zeros(2, 11));
        record.q.fill(f64::NAN);
        let dhat = DMatrix::zeros(2, 11);
        let mut delta = DMatrix::from_element(2, 11, 7.0);
        let input = UpdateInput {
            record: &record,
            dhat: &dhat,
        };
        let e = law
            .update(&input, &mut TwoLinkArm::PAPER.clone(), &mut delta)
            .unwrap_err();
        assert!(e.to_string().contains("not finite"), "{e}");
        assert_eq!(law.last_solve(), None);
    }

    /// What the law carries reads back to the same law state; a carry of another arm, a
    /// horizon that does not add up, or a non-finite weight is refused, leaving the law as it
    /// was.
    #[test]
    fn what_the_law_carries_restores_and_a_wrong_carry_is_refused() {
        let weights = two_joint_weights();
        let feedback = FeedbackLaw::new(FeedbackForm::ModelBased, FeedbackGains::paper(2));
        let make = || {
            NormOptimalLaw::new(
                feedback.clone(),
                &TwoLinkArm::PAPER,
                Trajectory::paper(),
                1e-3,
                weights.clone(),
            )
            .unwrap()
        };
        let carry = NormOptimalCarry {
            updates: 4,
            s_now: vec![1e-9, 1e-9],
            mismatch: Some(2.33),
            switched: Some(Switched {
                update: 3,
                mismatch: 2.33,
            }),
            last_run: Some(LastRun {
                error: vec![0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
                dhat: vec![1.0, 2.0, 3.0, 4.0],
            }),
        };
        let value = serde_json::to_value(&carry).unwrap();
        let mut law = make();
        law.restore(&value).unwrap();
        assert_eq!(law.carried().unwrap(), value);
        assert_eq!(law.switched_after(), Some(3));
        let fresh = make().carried().unwrap();
        let refused = |change: &dyn Fn(&mut NormOptimalCarry)| {
            let mut c = carry.clone();
            change(&mut c);
            let mut law = make();
            let e = law.restore(&serde_json::to_value(&c).unwrap()).unwrap_err();
            assert_eq!(law.carried().unwrap(), fresh, "{e}");
            e.to_string()
        };
        assert!(refused(&|c| c.s_now.push(0.0)).contains("3 entries for 2 joints"));
        assert!(refused(&|c| c.s_now[1] = -1.0).contains("≥ 0"));
        assert!(
            refused(&|c| c.last_run.as_mut().unwrap().dhat.pop().map_or((), |_| ()))
                .contains("expected (N + 1)·2 and N·2")
        );
        let e = make()
            .restore(&serde_json::json!({"updates": 1}))
            .unwrap_err();
        assert!(e.to_string().contains("missing field"), "{e}");
    }

    /// Weights of another length than the model's joints are refused when the law is built.
    #[test]
    fn weights_must_be_one_per_joint() {
        let weights = NormOptimalWeights {
            q: vec![1.0; 3],
            r: vec![0.0; 2],
            s: vec![0.0; 2],
            s_robust: vec![0.0; 2],
            mismatch_limit: None,
        };
        let e = NormOptimalLaw::new(
            FeedbackLaw::new(FeedbackForm::ModelBased, FeedbackGains::paper(2)),
            &TwoLinkArm::PAPER,
            Trajectory::paper(),
            1e-3,
            weights,
        )
        .unwrap_err();
        assert!(
            matches!(e, NormOptimalError::Weights { joints: 2, .. }),
            "{e}"
        );
    }
}
