//! A periodic desired trajectory: a finite Fourier series per joint, in the form Swevers et al.
//! use for excitation trajectories (the coefficients are those of the velocity).

use std::f64::consts::PI;

/// Most harmonics a series may have (far beyond any excitation trajectory; keeps a sample's
/// cost bounded).
pub const MAX_HARMONICS: usize = 50;

/// A finite Fourier series per joint, with ω_f = 2π·`base_frequency` and harmonics l = 1..L:
///
/// q_j(t) = offset_j + Σ_l [a_jl/(l ω_f) sin(l ω_f t) − b_jl/(l ω_f) cos(l ω_f t)],
/// q̇_j(t) = Σ_l [a_jl cos(l ω_f t) + b_jl sin(l ω_f t)],
/// q̈_j(t) = Σ_l l ω_f [−a_jl sin(l ω_f t) + b_jl cos(l ω_f t)],
///
/// a = `sine`, b = `cosine` (rad/s). It repeats every 1/`base_frequency` s, and starts at
/// q_j(0) = offset_j − Σ_l b_jl/(l ω_f) with q̇_j(0) = Σ_l a_jl.
#[derive(Debug, Clone, PartialEq)]
pub struct FourierSeries {
    base_frequency: f64,
    offset: Vec<f64>,
    sine: Vec<Vec<f64>>,
    cosine: Vec<Vec<f64>>,
}

/// Why coefficients do not make a [`FourierSeries`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FourierError {
    /// The base frequency is not a finite number > 0.
    #[error("base_frequency = {value}: expected a finite frequency > 0 Hz")]
    BaseFrequency {
        /// The frequency given, Hz.
        value: f64,
    },
    /// A list of coefficients has another length than the others.
    #[error("{list}: {got} entries, expected {expected}")]
    Length {
        /// Which list, e.g. `sine[1]`.
        list: String,
        /// The length it must have.
        expected: usize,
        /// The length it has.
        got: usize,
    },
    /// No joints, no harmonics, or more than [`MAX_HARMONICS`].
    #[error("{joints} joint(s) of {harmonics} harmonic(s): expected at least one joint, and 1 to {MAX_HARMONICS} harmonics")]
    Size {
        /// The number of joints (lists in `offset`).
        joints: usize,
        /// The number of harmonics (entries of `sine[0]`).
        harmonics: usize,
    },
    /// A coefficient is not finite.
    #[error("{list} = {value}: expected a finite number")]
    NotFinite {
        /// Which entry, e.g. `cosine[0][2]`.
        list: String,
        /// The value given.
        value: f64,
    },
}

impl FourierSeries {
    /// The series of `base_frequency` (Hz) with `offset` (rad, one per joint) and the `sine` and
    /// `cosine` coefficients a_jl, b_jl (rad/s; one list of L per joint, the same L everywhere).
    ///
    /// # Errors
    /// A frequency that is not finite and > 0, lists of different lengths, no joint, L = 0 or
    /// L > [`MAX_HARMONICS`], or a coefficient that is not finite.
    pub fn new(
        base_frequency: f64,
        offset: Vec<f64>,
        sine: Vec<Vec<f64>>,
        cosine: Vec<Vec<f64>>,
    ) -> Result<Self, FourierError> {
        if !(base_frequency.is_finite() && base_frequency > 0.0) {
            return Err(FourierError::BaseFrequency {
                value: base_frequency,
            });
        }
        let n = offset.len();
        let harmonics = sine.first().map_or(0, Vec::len);
        if n == 0 || harmonics == 0 || harmonics > MAX_HARMONICS {
            return Err(FourierError::Size {
                joints: n,
                harmonics,
            });
        }
        for (name, lists) in [("sine", &sine), ("cosine", &cosine)] {
            let length = |list: String, expected, got| FourierError::Length {
                list,
                expected,
                got,
            };
            if lists.len() != n {
                return Err(length(name.into(), n, lists.len()));
            }
            for (j, list) in lists.iter().enumerate() {
                if list.len() != harmonics {
                    return Err(length(format!("{name}[{j}]"), harmonics, list.len()));
                }
            }
        }
        let lists = [("sine", &sine), ("cosine", &cosine)];
        let entries = lists.iter().flat_map(|(name, lists)| {
            lists.iter().enumerate().flat_map(move |(j, list)| {
                list.iter()
                    .enumerate()
                    .map(move |(l, v)| (format!("{name}[{j}][{l}]"), *v))
            })
        });
        let offsets = offset
            .iter()
            .enumerate()
            .map(|(j, v)| (format!("offset[{j}]"), *v));
        if let Some((list, value)) = offsets.chain(entries).find(|(_, v)| !v.is_finite()) {
            return Err(FourierError::NotFinite { list, value });
        }
        Ok(FourierSeries {
            base_frequency,
            offset,
            sine,
            cosine,
        })
    }

    /// The base frequency f, Hz (the period is 1/f).
    pub fn base_frequency(&self) -> f64 {
        self.base_frequency
    }

    /// The offsets, rad, one per joint.
    pub fn offset(&self) -> &[f64] {
        &self.offset
    }

    /// The sine coefficients a_jl, rad/s: one list of L per joint.
    pub fn sine(&self) -> &[Vec<f64>] {
        &self.sine
    }

    /// The cosine coefficients b_jl, rad/s: one list of L per joint.
    pub fn cosine(&self) -> &[Vec<f64>] {
        &self.cosine
    }

    /// The number of joints n.
    pub fn dof(&self) -> usize {
        self.offset.len()
    }

    /// The number of harmonics L.
    pub fn harmonics(&self) -> usize {
        self.sine[0].len()
    }

    /// q, q̇, q̈ at time `t` (s), written into the first n entries of `q`, `qd`, `qdd`
    /// (rad, rad/s, rad/s²); allocation-free.
    ///
    /// # Panics
    /// A slice shorter than n.
    pub fn eval_into(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let n = self.dof();
        q[..n].copy_from_slice(&self.offset);
        qd[..n].fill(0.0);
        qdd[..n].fill(0.0);
        let w = 2.0 * PI * self.base_frequency;
        for l in 0..self.harmonics() {
            let lw = (l + 1) as f64 * w;
            let (s, c) = (lw * t).sin_cos();
            for j in 0..n {
                let (a, b) = (self.sine[j][l], self.cosine[j][l]);
                q[j] += (a * s - b * c) / lw;
                qd[j] += a * c + b * s;
                qdd[j] += lw * (b * c - a * s);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Two joints of three harmonics, at 0.5 Hz.
    fn series() -> FourierSeries {
        FourierSeries::new(
            0.5,
            vec![0.3, -1.0],
            vec![vec![0.4, -0.2, 0.1], vec![-0.3, 0.25, 0.05]],
            vec![vec![0.1, 0.3, -0.2], vec![0.2, -0.1, 0.15]],
        )
        .unwrap()
    }

    fn at(s: &FourierSeries, t: f64) -> [Vec<f64>; 3] {
        let n = s.dof();
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        s.eval_into(t, &mut q, &mut qd, &mut qdd);
        [q, qd, qdd]
    }

    /// q̇ is a central difference of q, and q̈ of q̇. h = 1e-5 s: the truncation error
    /// h²/6·|q'''| is below 1e-9 for these coefficients (|q'''| ≤ Σ l²ω² |a|, |b| ≈ 20 rad/s³),
    /// rounding about 1e-16/h ≈ 1e-11; 1e-7 relative to the largest value bounds both.
    #[test]
    fn derivatives_match_differences() {
        let s = series();
        let h = 1e-5;
        for t in [0.0, 0.37, 1.1, 2.9, 7.3] {
            let ([qa, qda, _], [qb, qdb, _], [_, qd, qdd]) =
                (at(&s, t - h), at(&s, t + h), at(&s, t));
            let scale_v = qd.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
            let scale_a = qdd.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
            for j in 0..2 {
                let dq = (qb[j] - qa[j]) / (2.0 * h);
                let dqd = (qdb[j] - qda[j]) / (2.0 * h);
                assert!((dq - qd[j]).abs() < 1e-7 * scale_v, "q̇ at t = {t}");
                assert!((dqd - qdd[j]).abs() < 1e-7 * scale_a, "q̈ at t = {t}");
            }
        }
    }

    /// q(t + 1/f) = q(t): the series repeats every period (to rounding of the phase, about
    /// 1e-15 rad × L ω_f / (l ω_f); 1e-12 leaves room).
    #[test]
    fn repeats_every_period() {
        let s = series();
        let period = 1.0 / s.base_frequency();
        for t in [0.0, 0.4, 1.3] {
            let (a, b) = (at(&s, t), at(&s, t + period));
            for k in 0..3 {
                for j in 0..2 {
                    assert!((a[k][j] - b[k][j]).abs() < 1e-12, "{k} {j} at t = {t}");
                }
            }
        }
    }

    /// At t = 0: q_j = offset_j − Σ_l b_jl/(l ω_f), q̇_j = Σ_l a_jl, q̈_j = Σ_l l ω_f b_jl.
    #[test]
    fn starts_where_the_formula_says() {
        let s = series();
        let [q, qd, qdd] = at(&s, 0.0);
        let w = 2.0 * PI * s.base_frequency();
        for j in 0..2 {
            let lw = |l: usize| (l + 1) as f64 * w;
            let b = &s.cosine()[j];
            let q0 = s.offset()[j] - (0..3).map(|l| b[l] / lw(l)).sum::<f64>();
            assert_relative_eq!(q[j], q0, max_relative = 1e-14);
            assert_relative_eq!(qd[j], s.sine()[j].iter().sum::<f64>(), max_relative = 1e-14);
            let qdd0: f64 = (0..3).map(|l| lw(l) * b[l]).sum();
            assert_relative_eq!(qdd[j], qdd0, max_relative = 1e-14);
        }
    }

    /// Each malformed series is refused, naming what is wrong.
    #[test]
    fn malformed_series_are_refused() {
        let ok = || {
            (
                vec![0.0, 0.0],
                vec![vec![1.0], vec![1.0]],
                vec![vec![0.0], vec![0.0]],
            )
        };
        let (o, a, b) = ok();
        assert!(matches!(
            FourierSeries::new(0.0, o, a, b),
            Err(FourierError::BaseFrequency { .. })
        ));
        let (o, _, b) = ok();
        let e = FourierSeries::new(1.0, o, vec![vec![1.0], vec![1.0, 2.0]], b).unwrap_err();
        assert_eq!(e.to_string(), "sine[1]: 2 entries, expected 1");
        let (o, a, _) = ok();
        let e = FourierSeries::new(1.0, o, a, vec![vec![0.0]]).unwrap_err();
        assert_eq!(e.to_string(), "cosine: 1 entries, expected 2");
        let (o, _, b) = ok();
        let e = FourierSeries::new(1.0, o, vec![vec![], vec![]], b).unwrap_err();
        assert!(matches!(e, FourierError::Size { harmonics: 0, .. }));
        let (o, a, _) = ok();
        let e = FourierSeries::new(1.0, o, a, vec![vec![0.0], vec![f64::NAN]]).unwrap_err();
        assert!(e.to_string().starts_with("cosine[1][0] = NaN"), "{e}");
    }
}
