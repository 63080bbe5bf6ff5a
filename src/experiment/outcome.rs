//! How a run ended: per-iteration figures, divergence, best iteration and status.

use serde::Serialize;

use super::IterationStats;
use crate::control::{Learned, LearningError};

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

/// The result of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunOutcome {
    /// One entry per iteration run (the last one is the diverged one, if any).
    pub iterations: Vec<IterationStats>,
    /// Where the run diverged, if it did.
    pub divergence: Option<Divergence>,
    /// What the learning law's updates did.
    pub learning: LearningLog,
}

/// What the learning law's updates did over a run: each iteration that ran to its end is
/// followed by one update.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct LearningLog {
    /// Updates asked for.
    pub updates: usize,
    /// Updates that failed (d̂ then left as it was).
    pub failed: usize,
    /// The first failure: the iteration whose record it learned from, and why.
    pub first_failure: Option<(usize, String)>,
    /// What the law said of changes it made to itself: the iteration, and what.
    pub notices: Vec<(usize, String)>,
}

impl LearningLog {
    /// Records the update after iteration `k`.
    pub(crate) fn record(&mut self, k: usize, update: Result<Learned, LearningError>) {
        self.updates += 1;
        match update {
            Ok(Learned {
                notice: Some(notice),
            }) => self.notices.push((k, notice)),
            Ok(_) => {}
            Err(e) => {
                self.failed += 1;
                if self.first_failure.is_none() {
                    self.first_failure = Some((k, e.to_string()));
                }
            }
        }
    }

    /// What a run should say of the updates, in one line; `None` if every update was like the
    /// others.
    pub fn summary(&self) -> Option<String> {
        let failed = self.first_failure.as_ref().map(|(k, why)| {
            format!(
                "the learning law's update failed after {} of {} iterations (first after k = \
                 {k}: {why}); d̂ was left unchanged then",
                self.failed, self.updates
            )
        });
        let said = failed
            .into_iter()
            .chain(self.notices.iter().map(|(_, n)| n.clone()))
            .collect::<Vec<String>>();
        (!said.is_empty()).then(|| said.join("; "))
    }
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
            if !s.rms_error.is_finite() {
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
                    max_abs_error: smallvec::smallvec![e; 2],
                    max_abs_torque: smallvec::smallvec![0.0; 2],
                    max_abs_demand: smallvec::smallvec![0.0; 2],
                    saturated_samples: smallvec::smallvec![0; 2],
                    max_abs_dhat: smallvec::smallvec![0.0; 2],
                    diverged: diverged_at == Some(i + 1),
                })
                .collect(),
            divergence: diverged_at.map(|k| Divergence {
                k,
                t: 0.5,
                reason: "test".into(),
            }),
            learning: LearningLog::default(),
        }
    }

    /// One name per status: the text name is serde's (and so `summary.json`'s).
    #[test]
    fn text_names_are_serde_names() {
        for s in [Status::Completed, Status::Diverging, Status::Diverged] {
            assert_eq!(
                serde_json::to_value(s).unwrap(),
                serde_json::json!(s.as_str())
            );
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
        let d = outcome(&[1.0, 0.5, f64::INFINITY], Some(3));
        assert_eq!(d.status(), Status::Diverged);
        assert_eq!(
            d.best(),
            Some((2, 0.5)),
            "the diverged iteration does not count"
        );
    }
}
