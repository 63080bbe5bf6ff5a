//! One iteration's samples, and the figures computed from them.

use serde::Serialize;
use smallvec::SmallVec;

use crate::control::{Command, Saturation};

/// Per-joint figures of one iteration. Held inline for up to 8 joints, so storing an iteration's
/// figures allocates nothing on the arms this tool ships; longer chains spill to the heap.
pub type JointValues = SmallVec<[f64; 8]>;

/// Per-joint counts of one iteration, held inline like [`JointValues`].
pub type JointCounts = SmallVec<[u32; 8]>;

/// A per-joint signal over samples: sample i is the slice `get(i)` of n values. Stored flat, so a
/// trace of any n is one buffer per signal, reserved once.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct JointSeries {
    n: usize,
    data: Vec<f64>,
}

impl JointSeries {
    /// The series as a matrix: one row per joint, one column per sample.
    pub fn to_matrix(&self) -> nalgebra::DMatrix<f64> {
        nalgebra::DMatrix::from_column_slice(self.n, self.len(), &self.data)
    }

    /// An empty series of `n` joints with room for `samples` samples.
    pub fn with_capacity(n: usize, samples: usize) -> Self {
        JointSeries {
            n,
            data: Vec::with_capacity(n * samples),
        }
    }

    /// The number of joints.
    pub fn joints(&self) -> usize {
        self.n
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.data.len().checked_div(self.n).unwrap_or(0)
    }

    /// `true` if no sample is held.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// Sample `i`, n values.
    pub fn get(&self, i: usize) -> &[f64] {
        &self.data[i * self.n..(i + 1) * self.n]
    }

    /// Every sample in order, flat: sample i is `[i * n .. (i + 1) * n]` (a row-major
    /// samples × n array).
    pub fn as_slice(&self) -> &[f64] {
        &self.data
    }

    /// Every sample in order.
    pub fn iter(&self) -> std::slice::ChunksExact<'_, f64> {
        self.data.chunks_exact(self.n.max(1))
    }

    /// Joint `j` over every sample.
    pub fn joint(&self, j: usize) -> impl Iterator<Item = f64> + '_ {
        self.iter().map(move |s| s[j])
    }

    /// Appends one sample of n values.
    pub fn push(&mut self, sample: &[f64]) {
        debug_assert_eq!(sample.len(), self.n);
        self.data.extend_from_slice(sample);
    }

    /// Appends one sample, the element-wise difference `a − b`.
    fn push_difference(&mut self, a: &[f64], b: &[f64]) {
        self.data.extend(a.iter().zip(b).map(|(a, b)| a - b));
    }

    fn clear(&mut self) {
        self.data.clear();
    }

    /// Empties the series and sets its number of joints, keeping its buffer.
    pub fn reset(&mut self, n: usize) {
        self.n = n;
        self.data.clear();
    }
}

/// Every sample of one iteration.
#[derive(Debug, Clone, Default)]
pub struct Trace {
    /// t_i, s.
    pub t: Vec<f64>,
    /// q_d(t_i), rad.
    pub q_desired: JointSeries,
    /// q(t_i), rad.
    pub q: JointSeries,
    /// q̇(t_i), rad/s.
    pub qd: JointSeries,
    /// e(t_i) = q_d − q of the true q, rad (what the controller saw differs by the measurement
    /// noise, if any).
    pub e: JointSeries,
    /// ė(t_i) = q̇_d − q̇ of the true q̇, rad/s.
    pub ed: JointSeries,
    /// τ(t_i), N·m (the torque held over [t_i, t_{i+1})).
    pub tau: JointSeries,
    /// The torque law (16) asked for at t_i before the controller's saturation, N·m.
    pub demand: JointSeries,
    /// Per joint, the samples at which the controller saturated its torque.
    pub saturated: JointCounts,
    /// The feed-forward torque used, d̂_k(t_i), N·m.
    pub dhat: JointSeries,
    /// d(t_i), N·m.
    pub d: JointSeries,
}

/// Figures of one iteration, over the samples t_i = i·dt, i = 0..=N (both ends included).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IterationStats {
    /// Iteration number, from 1.
    pub k: usize,
    /// sqrt(Σ_i Σ_j e_j(t_i)² / (n(N+1))), rad; infinite if an error was non-finite.
    pub rms_error: f64,
    /// max_i |e_j(t_i)| per joint, rad.
    pub max_abs_error: JointValues,
    /// max_i |τ_j(t_i)| per joint, N·m: the torque sent.
    pub max_abs_torque: JointValues,
    /// max_i of law (16)'s |τ_j(t_i)| before saturation per joint, N·m (= `max_abs_torque`
    /// without limits).
    pub max_abs_demand: JointValues,
    /// Per joint, the samples at which the controller saturated its torque (0 without limits).
    pub saturated_samples: JointCounts,
    /// max_i |d̂_j(t_i)| per joint, N·m: the feed-forward torque used (it grows without bound if
    /// the learning winds up against a limit).
    pub max_abs_dhat: JointValues,
    /// The state went non-finite or MuJoCo flagged an instability in this iteration; the figures
    /// then cover only the samples before it.
    pub diverged: bool,
}

impl Trace {
    /// An empty trace of `n` joints with room for `samples` samples.
    pub fn with_capacity(n: usize, samples: usize) -> Self {
        let s = || JointSeries::with_capacity(n, samples);
        Trace {
            t: Vec::with_capacity(samples),
            q_desired: s(),
            q: s(),
            qd: s(),
            e: s(),
            ed: s(),
            tau: s(),
            demand: s(),
            saturated: SmallVec::from_elem(0, n),
            dhat: s(),
            d: s(),
        }
    }

    /// The number of joints.
    pub fn joints(&self) -> usize {
        self.q.joints()
    }

    pub(crate) fn clear(&mut self) {
        self.t.clear();
        for s in self.series_mut() {
            s.clear();
        }
        let n = self.joints();
        self.saturated.clear();
        self.saturated.resize(n, 0);
    }

    fn series_mut(&mut self) -> [&mut JointSeries; 9] {
        [
            &mut self.q_desired,
            &mut self.q,
            &mut self.qd,
            &mut self.e,
            &mut self.ed,
            &mut self.tau,
            &mut self.demand,
            &mut self.dhat,
            &mut self.d,
        ]
    }

    /// Appends sample t: the true state (`q`, `qd`), the controller's command and d(t).
    pub fn push(&mut self, t: f64, q: &[f64], qd: &[f64], c: &Command, d: &[f64]) {
        self.t.push(t);
        self.q_desired.push(c.q_desired.as_slice());
        self.q.push(q);
        self.qd.push(qd);
        self.e.push_difference(c.q_desired.as_slice(), q);
        self.ed.push_difference(c.qd_desired.as_slice(), qd);
        self.tau.push(c.tau.as_slice());
        self.demand.push(c.demand.as_slice());
        if self.saturated.len() != c.saturation.len() {
            self.saturated.resize(c.saturation.len(), 0);
        }
        for (count, s) in self.saturated.iter_mut().zip(&c.saturation) {
            if *s != Saturation::Inside {
                *count += 1;
            }
        }
        self.dhat.push(c.dhat.as_slice());
        self.d.push(d);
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
        self.demand.clone_from(&other.demand);
        self.saturated.clone_from(&other.saturated);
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
        let n = self.joints();
        let mut sum_sq = 0.0;
        let mut max_e: JointValues = SmallVec::from_elem(0.0, n);
        let mut max_tau: JointValues = SmallVec::from_elem(0.0, n);
        let max_of = |series: &JointSeries| {
            let mut max: JointValues = SmallVec::from_elem(0.0, n);
            for s in series.iter() {
                for j in 0..n {
                    if s[j].is_finite() {
                        max[j] = max[j].max(s[j].abs());
                    }
                }
            }
            max
        };
        let max_demand = max_of(&self.demand);
        let max_dhat = max_of(&self.dhat);
        for (e, tau) in self.e.iter().zip(self.tau.iter()) {
            // Summed per sample first, then over samples: the order the two-joint tool used, so
            // its figures keep their bits.
            let mut sample = 0.0;
            for j in 0..n {
                sample += e[j] * e[j];
                if e[j].is_finite() {
                    max_e[j] = max_e[j].max(e[j].abs());
                }
                if tau[j].is_finite() {
                    max_tau[j] = max_tau[j].max(tau[j].abs());
                }
            }
            sum_sq += sample;
        }
        let samples = self.len().max(1) as f64;
        let rms = (sum_sq / (n as f64 * samples)).sqrt();
        IterationStats {
            k,
            rms_error: if rms.is_finite() { rms } else { f64::INFINITY },
            max_abs_error: max_e,
            max_abs_torque: max_tau,
            max_abs_demand: max_demand,
            saturated_samples: self.saturated.clone(),
            max_abs_dhat: max_dhat,
            diverged,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;

    /// The documented definitions on a hand-made trace of n = 3 joints and N + 1 = 3 samples:
    /// rms = sqrt(ΣΣ e_j² / (3·3)), max|e_j|, max|τ_j|.
    #[test]
    fn stats_follow_the_documented_definitions() {
        let mut tr = Trace::with_capacity(3, 3);
        let es = [[0.0, 0.0, 1e-3], [3e-3, -4e-3, 0.0], [-1e-3, 2e-3, 0.0]];
        let taus = [[1.0, -2.0, 0.0], [-5.0, 0.5, 7.0], [2.0, 3.0, -1.0]];
        let z = [0.0; 3];
        for (i, (e, tau)) in es.iter().zip(taus).enumerate() {
            let mut c = Command::zeros(3);
            c.tau = DVector::from_row_slice(&tau);
            c.q_desired = DVector::from_row_slice(e);
            tr.push(i as f64 * 1e-3, &z, &z, &c, &z);
        }
        let s = tr.stats(1, false);
        let want = ((1e-6 + 9e-6 + 16e-6 + 1e-6 + 4e-6) / 9.0f64).sqrt();
        approx::assert_relative_eq!(s.rms_error, want, max_relative = 1e-15);
        assert_eq!(s.max_abs_error.as_slice(), &[3e-3, 4e-3, 1e-3]);
        assert_eq!(s.max_abs_torque.as_slice(), &[5.0, 3.0, 7.0]);
    }
}
