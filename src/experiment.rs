//! The iteration loop: reset, step, record, learn.

use nalgebra::Vector2;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::Serialize;

use crate::control::{Command, DobIlc, FeedbackLaw};
use crate::plant::Plant;
use crate::scenario::{NoiseSpec, Scenario};

/// Figures of one iteration, over the samples t_i = i·dt, i = 0..=N (both ends included).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IterationStats {
    /// Iteration number, from 1.
    pub k: usize,
    /// sqrt(Σ_i (e1² + e2²) / (2(N+1))), rad.
    pub rms_error: f64,
    /// max_i |e_j(t_i)| per joint, rad.
    pub max_abs_error: [f64; 2],
    /// max_i |τ_j(t_i)| per joint, N·m.
    pub max_abs_torque: [f64; 2],
    /// The state went non-finite or MuJoCo flagged an instability in this iteration; the figures
    /// then cover only the samples before it.
    pub diverged: bool,
}

/// Where a run stopped because the simulation diverged.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Divergence {
    /// Iteration, from 1.
    pub k: usize,
    /// Time within the iteration at which it was detected, s.
    pub t: f64,
    /// What was detected.
    pub reason: String,
}

/// Every sample of one iteration.
#[derive(Debug, Clone, Default)]
pub struct Trace {
    /// t_i, s.
    pub t: Vec<f64>,
    /// q_d(t_i), rad.
    pub q_desired: Vec<Vector2<f64>>,
    /// q(t_i), rad.
    pub q: Vec<Vector2<f64>>,
    /// q̇(t_i), rad/s.
    pub qd: Vec<Vector2<f64>>,
    /// e(t_i) = q_d − q of the true q, rad (what the controller saw differs by the measurement
    /// noise, if any).
    pub e: Vec<Vector2<f64>>,
    /// ė(t_i) = q̇_d − q̇ of the true q̇, rad/s.
    pub ed: Vec<Vector2<f64>>,
    /// τ(t_i), N·m (the torque held over [t_i, t_{i+1})).
    pub tau: Vec<Vector2<f64>>,
    /// The feed-forward torque used, d̂_k(t_i), N·m.
    pub dhat: Vec<Vector2<f64>>,
    /// d(t_i), N·m.
    pub d: Vec<Vector2<f64>>,
}

impl Trace {
    fn with_capacity(n: usize) -> Self {
        Trace {
            t: Vec::with_capacity(n),
            q_desired: Vec::with_capacity(n),
            q: Vec::with_capacity(n),
            qd: Vec::with_capacity(n),
            e: Vec::with_capacity(n),
            ed: Vec::with_capacity(n),
            tau: Vec::with_capacity(n),
            dhat: Vec::with_capacity(n),
            d: Vec::with_capacity(n),
        }
    }

    fn clear(&mut self) {
        self.t.clear();
        self.q_desired.clear();
        self.q.clear();
        self.qd.clear();
        self.e.clear();
        self.ed.clear();
        self.tau.clear();
        self.dhat.clear();
        self.d.clear();
    }

    fn push(&mut self, t: f64, q: &Vector2<f64>, qd: &Vector2<f64>, c: &Command, d: &Vector2<f64>) {
        self.t.push(t);
        self.q_desired.push(c.q_desired);
        self.q.push(*q);
        self.qd.push(*qd);
        self.e.push(c.q_desired - q);
        self.ed.push(c.qd_desired - qd);
        self.tau.push(c.tau);
        self.dhat.push(c.dhat);
        self.d.push(*d);
    }

    /// Makes `self` a copy of `other`, reusing `self`'s buffers (no allocation once they are as
    /// long as `other`'s).
    pub fn copy_from(&mut self, other: &Trace) {
        self.t.clone_from(&other.t);
        self.q_desired.clone_from(&other.q_desired);
        self.q.clone_from(&other.q);
        self.qd.clone_from(&other.qd);
        self.e.clone_from(&other.e);
        self.ed.clone_from(&other.ed);
        self.tau.clone_from(&other.tau);
        self.dhat.clone_from(&other.dhat);
        self.d.clone_from(&other.d);
    }

    /// Number of samples recorded.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// `true` if nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The figures of this trace as iteration `k`.
    pub fn stats(&self, k: usize, diverged: bool) -> IterationStats {
        let mut sum_sq = 0.0;
        let mut max_e = [0.0f64; 2];
        let mut max_tau = [0.0f64; 2];
        for (e, tau) in self.e.iter().zip(&self.tau) {
            sum_sq += e.norm_squared();
            for j in 0..2 {
                if e[j].is_finite() {
                    max_e[j] = max_e[j].max(e[j].abs());
                }
                if tau[j].is_finite() {
                    max_tau[j] = max_tau[j].max(tau[j].abs());
                }
            }
        }
        let n = self.len().max(1) as f64;
        let rms = (sum_sq / (2.0 * n)).sqrt();
        IterationStats {
            k,
            rms_error: if rms.is_finite() { rms } else { f64::MAX },
            max_abs_error: max_e,
            max_abs_torque: max_tau,
            diverged,
        }
    }
}

/// The result of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunOutcome {
    /// One entry per iteration run (the last one is the diverged one, if any).
    pub iterations: Vec<IterationStats>,
    /// Where the run diverged, if it did.
    pub divergence: Option<Divergence>,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Every iteration ran and the error never exceeded [`DIVERGING_FACTOR`] times its smallest
    /// earlier value.
    Completed,
    /// Every iteration ran, but at some iteration the RMS error exceeded [`DIVERGING_FACTOR`]
    /// times the smallest one before it (or became non-finite): the learning does not stay
    /// bounded, even if it later recovers.
    Diverging,
    /// The simulation itself diverged and the run stopped.
    Diverged,
}

impl Status {
    /// The name written in `summary.json`.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Completed => "completed",
            Status::Diverging => "diverging",
            Status::Diverged => "diverged",
        }
    }
}

/// A run is [`Status::Diverging`] once its RMS error exceeds this factor times its smallest
/// earlier value.
pub const DIVERGING_FACTOR: f64 = 10.0;

impl RunOutcome {
    /// The iteration with the smallest RMS error, and that error (rad); `None` for no iteration.
    /// A diverged iteration does not count.
    pub fn best(&self) -> Option<(usize, f64)> {
        self.iterations
            .iter()
            .filter(|s| !s.diverged && s.rms_error.is_finite())
            .fold(None, |best: Option<(usize, f64)>, s| match best {
                Some((_, e)) if e <= s.rms_error => best,
                _ => Some((s.k, s.rms_error)),
            })
    }

    /// How the run ended (see [`Status`]).
    pub fn status(&self) -> Status {
        if self.divergence.is_some() {
            Status::Diverged
        } else if self.max_growth() > DIVERGING_FACTOR {
            Status::Diverging
        } else {
            Status::Completed
        }
    }

    /// The largest growth of the RMS error over its smallest value so far,
    /// max_k rms_k / min_{j<k} rms_j (1 if it never grows; infinite if an error is non-finite).
    /// Transient growth counts even if the error later falls again: a learning law that lets
    /// the error grow 30-fold on its way is not one to run on hardware.
    pub fn max_growth(&self) -> f64 {
        let mut low = f64::INFINITY;
        let mut growth = 1.0f64;
        for s in &self.iterations {
            if !s.rms_error.is_finite() || s.rms_error == f64::MAX {
                return f64::INFINITY;
            }
            if low.is_finite() && low > 0.0 {
                growth = growth.max(s.rms_error / low);
            }
            low = low.min(s.rms_error);
        }
        growth
    }
}

/// Gaussian noise on the measured q and q̇, from a seeded generator (reproducible).
struct Noise {
    rng: ChaCha8Rng,
    q: Normal<f64>,
    qd: Normal<f64>,
}

impl Noise {
    fn new(spec: &NoiseSpec) -> Option<Noise> {
        Some(Noise {
            rng: ChaCha8Rng::seed_from_u64(spec.seed?),
            q: Normal::new(0.0, spec.q_std).ok()?,
            qd: Normal::new(0.0, spec.qd_std).ok()?,
        })
    }

    fn measure(&mut self, q: &Vector2<f64>, qd: &Vector2<f64>) -> (Vector2<f64>, Vector2<f64>) {
        let r = &mut self.rng;
        (
            q + Vector2::new(self.q.sample(r), self.q.sample(r)),
            qd + Vector2::new(self.qd.sample(r), self.qd.sample(r)),
        )
    }
}

/// Runs `scenario.iterations` iterations of the DOB-ILC against `plant`. After each iteration
/// `on_iteration` sees its figures and its full trace (which is reused for the next iteration, so
/// memory stays at one trace plus the learned signal whatever the number of iterations).
///
/// The scenario must have passed [`Scenario::validate`], and the plant's step must equal
/// `scenario.dt`.
pub fn run(
    plant: &mut dyn Plant,
    scenario: &Scenario,
    on_iteration: &mut dyn FnMut(&IterationStats, &Trace),
) -> RunOutcome {
    let n = scenario.steps();
    let dt = scenario.dt;
    debug_assert!(
        (plant.dt() - dt).abs() < 1e-15,
        "plant step must equal the control period"
    );
    let trajectory = scenario.trajectory();
    let disturbance = scenario.disturbance();
    let mut controller = DobIlc::new(
        FeedbackLaw::new(scenario.nominal.params(), scenario.gains),
        scenario.learning,
        trajectory,
        dt,
        n + 1,
    );
    let mut noise = scenario.noise.as_ref().and_then(Noise::new);
    let start = trajectory.at(0.0);
    let q0 = start.q + Vector2::from(scenario.initial_offset);

    let mut trace = Trace::with_capacity(n + 1);
    let mut iterations = Vec::with_capacity(scenario.iterations.min(100_000));
    for k in 1..=scenario.iterations {
        trace.clear();
        plant.reset(q0, start.qd);
        let mut divergence = None;
        for i in 0..=n {
            let t = i as f64 * dt;
            let (q, qd) = plant.state();
            let cmd = match &mut noise {
                Some(noise) => {
                    let (qm, qdm) = noise.measure(&q, &qd);
                    controller.command(i, &qm, &qdm)
                }
                None => controller.command(i, &q, &qd),
            };
            let d = disturbance.at(t);
            trace.push(t, &q, &qd, &cmd, &d);
            if !cmd.tau.iter().all(|x| x.is_finite()) {
                divergence = Some(Divergence {
                    k,
                    t,
                    reason: "the controller's torque became non-finite".into(),
                });
                break;
            }
            if i < n {
                if let Err(e) = plant.step(&cmd.tau, &d) {
                    divergence = Some(Divergence {
                        k,
                        t: t + dt,
                        reason: e.to_string(),
                    });
                    break;
                }
            }
        }
        let stats = trace.stats(k, divergence.is_some());
        on_iteration(&stats, &trace);
        iterations.push(stats);
        if divergence.is_some() {
            return RunOutcome {
                iterations,
                divergence,
            };
        }
        controller.end_iteration();
    }
    RunOutcome {
        iterations,
        divergence: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outcome(rms: &[f64], diverged_at: Option<usize>) -> RunOutcome {
        RunOutcome {
            iterations: rms
                .iter()
                .enumerate()
                .map(|(i, &e)| IterationStats {
                    k: i + 1,
                    rms_error: e,
                    max_abs_error: [e; 2],
                    max_abs_torque: [0.0; 2],
                    diverged: diverged_at == Some(i + 1),
                })
                .collect(),
            divergence: diverged_at.map(|k| Divergence {
                k,
                t: 0.5,
                reason: "test".into(),
            }),
        }
    }

    /// best_k is the first smallest RMS error; the run is diverging once an error exceeds 10× the
    /// smallest before it (exactly 10× is not past it), even if it recovers later; diverged when
    /// the simulation stopped.
    #[test]
    fn best_and_status_follow_their_definitions() {
        let o = outcome(&[1.0, 0.5, 0.1, 0.1, 0.9], None);
        assert_eq!(o.best(), Some((3, 0.1)));
        assert_eq!(o.status(), Status::Completed);
        assert!((o.max_growth() - 9.0).abs() < 1e-12);
        assert_eq!(outcome(&[1.0, 0.1, 1.0], None).status(), Status::Completed);
        assert_eq!(outcome(&[1.0, 0.1, 1.01], None).status(), Status::Diverging);
        // Transient growth counts although the last iteration is the best.
        let transient = outcome(&[1.0, 0.1, 2.0, 0.01], None);
        assert_eq!(transient.best(), Some((4, 0.01)));
        assert_eq!(transient.status(), Status::Diverging);
        // An error that only falls is never diverging, however large it started.
        assert_eq!(outcome(&[1e9, 1.0], None).status(), Status::Completed);
        let d = outcome(&[1.0, 0.5, f64::MAX], Some(3));
        assert_eq!(d.status(), Status::Diverged);
        assert_eq!(
            d.best(),
            Some((2, 0.5)),
            "the diverged iteration does not count"
        );
    }

    /// The documented definitions on a hand-made trace of N + 1 = 3 samples:
    /// rms = sqrt(Σ(e1² + e2²)/(2·3)), max|e_j|, max|τ_j|.
    #[test]
    fn stats_follow_the_documented_definitions() {
        let mut tr = Trace::default();
        let es = [(0.0, 0.0), (3e-3, -4e-3), (-1e-3, 2e-3)];
        let taus = [(1.0, -2.0), (-5.0, 0.5), (2.0, 3.0)];
        for (i, (e, tau)) in es.iter().zip(taus).enumerate() {
            let c = Command {
                tau: Vector2::new(tau.0, tau.1),
                e: Vector2::new(e.0, e.1),
                ed: Vector2::zeros(),
                dhat: Vector2::zeros(),
                q_desired: Vector2::new(e.0, e.1),
                qd_desired: Vector2::zeros(),
            };
            tr.push(
                i as f64 * 1e-3,
                &Vector2::zeros(),
                &Vector2::zeros(),
                &c,
                &Vector2::zeros(),
            );
        }
        let s = tr.stats(1, false);
        let want = ((9e-6 + 16e-6 + 1e-6 + 4e-6) / 6.0f64).sqrt();
        approx::assert_relative_eq!(s.rms_error, want, max_relative = 1e-15);
        assert_eq!(s.max_abs_error, [3e-3, 4e-3]);
        assert_eq!(s.max_abs_torque, [5.0, 3.0]);
    }
}
