//! The Q-filter: a zero-phase low-pass on the learned signal, applied between iterations.
//!
//! A second-order Butterworth section (bilinear transform with the cutoff pre-warped) is run
//! forward over the iteration's samples and then backward, so its phase cancels and it adds no
//! lag; the combined magnitude is the Butterworth one squared (−6 dB at the cutoff). Each pass
//! starts in the steady state of its first sample, so a signal that is constant near an end
//! passes unchanged instead of ringing in from zero.

use nalgebra::DMatrix;

/// A zero-phase (forward-backward) second-order Butterworth low-pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZeroPhaseLowPass {
    b0: f64,
    b1: f64,
    b2: f64,
    a1: f64,
    a2: f64,
}

impl ZeroPhaseLowPass {
    /// A filter with cutoff `cutoff_hz` for samples spaced `dt` s; needs
    /// 0 < `cutoff_hz` < 1/(2 dt) (checked by the scenario).
    pub fn new(cutoff_hz: f64, dt: f64) -> Self {
        let k = (std::f64::consts::PI * cutoff_hz * dt).tan();
        let sqrt2 = std::f64::consts::SQRT_2;
        let norm = 1.0 / (1.0 + sqrt2 * k + k * k);
        let b0 = k * k * norm;
        ZeroPhaseLowPass {
            b0,
            b1: 2.0 * b0,
            b2: b0,
            a1: 2.0 * (k * k - 1.0) * norm,
            a2: (1.0 - sqrt2 * k + k * k) * norm,
        }
    }

    /// Filters each row (joint) of `signal` (one column per sample) in place, forward then
    /// backward.
    pub fn apply(&self, signal: &mut DMatrix<f64>) {
        for mut row in signal.row_iter_mut() {
            self.pass(row.iter_mut());
            self.pass(row.iter_mut().rev());
        }
    }

    /// Filters each joint of `signal`, sample-major with `stride` joints (sample i of joint j at
    /// `i * stride + j`), in place: the same operator as [`Self::apply`].
    pub fn apply_strided(&self, signal: &mut [f64], stride: usize) {
        for j in 0..stride {
            self.pass(signal.iter_mut().skip(j).step_by(stride));
            self.pass(signal.iter_mut().skip(j).step_by(stride).rev());
        }
    }

    /// The adjoint (transpose) of [`Self::apply_strided`], in place: ⟨F x, y⟩ = ⟨x, Fᵀ y⟩. Not F
    /// itself: the steady-state starts make F not symmetric at the ends.
    pub fn adjoint_strided(&self, signal: &mut [f64], stride: usize) {
        for j in 0..stride {
            // F = B A (A forward, B backward); Fᵀ = Aᵀ Bᵀ.
            self.adjoint_pass(signal.iter_mut().skip(j).step_by(stride).rev());
            self.adjoint_pass(signal.iter_mut().skip(j).step_by(stride));
        }
    }

    /// The adjoint of [`Self::pass`] over the same samples (in the order the pass takes them):
    /// reverse mode through the recursion, from the last sample to the first, whose steady-state
    /// start then adds its share.
    fn adjoint_pass<'a>(&self, samples: impl DoubleEndedIterator<Item = &'a mut f64>) {
        let (mut z1, mut z2) = (0.0, 0.0);
        let mut first = None;
        for x in samples.rev() {
            let y = *x - self.a1 * z1 - self.a2 * z2;
            *x = self.b0 * y + self.b1 * z1 + self.b2 * z2;
            z2 = z1;
            z1 = y;
            first = Some(x);
        }
        if let Some(x) = first {
            *x += (1.0 - self.b0) * z1 + (self.b2 - self.a2) * z2;
        }
    }

    /// One causal pass (transposed direct form II), starting in the steady state of the first
    /// sample: z1 = (1 − b0)x₀, z2 = (b2 − a2)x₀ make y = x₀ for a constant input.
    fn pass<'a>(&self, samples: impl Iterator<Item = &'a mut f64>) {
        let mut samples = samples.peekable();
        let Some(first) = samples.peek().map(|x| **x) else {
            return;
        };
        let mut z1 = first * (1.0 - self.b0);
        let mut z2 = first * (self.b2 - self.a2);
        for x in samples {
            let input = *x;
            let y = input * self.b0 + z1;
            z1 = input * self.b1 - y * self.a1 + z2;
            z2 = input * self.b2 - y * self.a2;
            *x = y;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(f_hz: f64, dt: f64, n: usize) -> DMatrix<f64> {
        DMatrix::from_fn(2, n, |j, i| {
            let s = (2.0 * std::f64::consts::PI * f_hz * i as f64 * dt).sin();
            if j == 0 {
                s
            } else {
                -s
            }
        })
    }

    fn peak(x: &[f64]) -> f64 {
        x.iter().map(|v| v.abs()).fold(0.0, f64::max)
    }

    /// The strided filter is the matrix one, and its adjoint the transpose: ⟨F x, y⟩ = ⟨x, Fᵀ y⟩
    /// on 3 joints × 500 samples of pseudo-random data, to 1e-12 relative (rounding of sums of
    /// 1500 terms of size 1).
    #[test]
    fn strided_filter_matches_and_its_adjoint_is_the_transpose() {
        let f = ZeroPhaseLowPass::new(20.0, 1e-3);
        let (n, len) = (3, 500);
        let data = |seed: f64| -> Vec<f64> {
            (0..n * len)
                .map(|k| ((k as f64 + seed) * 0.7137).sin() + 0.3 * ((k as f64) * seed).cos())
                .collect()
        };
        let (x, y) = (data(1.3), data(2.9));
        let mut fx = x.clone();
        f.apply_strided(&mut fx, n);
        let mut matrix = DMatrix::from_fn(n, len, |j, i| x[i * n + j]);
        f.apply(&mut matrix);
        for i in 0..len {
            for j in 0..n {
                assert_eq!(fx[i * n + j], matrix[(j, i)]);
            }
        }
        let mut fty = y.clone();
        f.adjoint_strided(&mut fty, n);
        let dot = |a: &[f64], b: &[f64]| -> f64 { a.iter().zip(b).map(|(p, q)| p * q).sum() };
        let (left, right) = (dot(&fx, &y), dot(&x, &fty));
        assert!(
            (left - right).abs() <= 1e-12 * left.abs().max(1.0),
            "{left} vs {right}"
        );
    }

    /// A constant passes exactly (the steady-state start): 1e-12, rounding over 4001 samples.
    #[test]
    fn constant_passes_unchanged() {
        let f = ZeroPhaseLowPass::new(5.0, 1e-3);
        let mut x = DMatrix::from_fn(2, 4001, |j, _| if j == 0 { 3.0 } else { -2.0 });
        f.apply(&mut x);
        assert!(x
            .column_iter()
            .all(|v| (v[0] - 3.0).abs() < 1e-12 && (v[1] + 2.0).abs() < 1e-12));
    }

    /// The combined gain is |H|² of the Butterworth: 1/(1 + (f/fc)⁴) with the bilinear warping,
    /// 0.5 at the cutoff; far below it passes, far above it is removed. Measured in the middle of
    /// a long record, away from the ends; 1e-3 covers the leftover end transient.
    #[test]
    fn gain_is_butterworth_squared_and_phase_is_zero() {
        let (dt, fc) = (1e-3, 10.0);
        let f = ZeroPhaseLowPass::new(fc, dt);
        for freq in [1.0, 10.0, 100.0] {
            let n = 20_001;
            let mut x = sine(freq, dt, n);
            let orig = x.clone();
            f.apply(&mut x);
            let row: Vec<f64> = x.row(0).iter().copied().collect();
            let orig: Vec<f64> = orig.row(0).iter().copied().collect();
            let mid = &row[5000..15000];
            let gain = peak(mid);
            let warped = |f: f64| (std::f64::consts::PI * f * dt).tan();
            let ratio = warped(freq) / warped(fc);
            let exact = 1.0 / (1.0 + ratio.powi(4));
            assert!(
                (gain - exact).abs() < 1e-3,
                "{freq} Hz: gain {gain}, want {exact}"
            );
            if freq == fc {
                assert!((exact - 0.5).abs() < 1e-15);
            }
            // Zero phase: the output is the input scaled, sample by sample.
            for (y, x0) in mid.iter().zip(&orig[5000..15000]) {
                assert!((y - exact * x0).abs() < 1e-3);
            }
        }
    }
}
