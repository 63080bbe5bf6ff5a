//! From a log's samples to the equations of identification: q, q̇, q̈ and τ at the same
//! instants, with q̈ (which no log holds) from a zero-phase differentiating filter.
//!
//! A log's torque τ_i is held over the step [t_i, t_{i+1}) (the controller's zero-order hold),
//! so each equation is written at the step's midpoint: q and q̇ are the means of samples i and
//! i + 1 and q̈ is their difference over dt. A quadratic Savitzky–Golay window of 2h + 1 steps
//! (Savitzky and Golay 1964) then smooths q, q̇, q̈ and τ alike. It is centred, so it delays
//! nothing (zero phase); it passes polynomials up to the cubic unchanged, so on a smooth
//! trajectory its bias is of the order of (ω h dt)⁴; and it averages white encoder noise over
//! the window. Filtering both sides of τ = Y π with the same filter keeps the equation
//! consistent (the "parallel filtering" of robot identification). The h steps at each end,
//! where the window does not fit, are dropped.

use nalgebra::DMatrix;

/// One log, as identification reads it: n rows, one column per sample at `dt`.
#[derive(Debug, Clone, PartialEq)]
pub struct LogData {
    /// How messages name it (its path).
    pub name: String,
    /// The sampling period, s.
    pub dt: f64,
    /// q, rad (m).
    pub q: DMatrix<f64>,
    /// q̇, rad/s (m/s).
    pub qd: DMatrix<f64>,
    /// The torque applied over each step, N·m (N).
    pub tau: DMatrix<f64>,
}

/// The equations' data: n rows, one column per equation instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Samples {
    /// Time of each instant, s from the log's first sample.
    pub t: Vec<f64>,
    /// q at each instant.
    pub q: DMatrix<f64>,
    /// q̇ at each instant.
    pub qd: DMatrix<f64>,
    /// q̈ at each instant.
    pub qdd: DMatrix<f64>,
    /// τ at each instant.
    pub tau: DMatrix<f64>,
}

impl Samples {
    /// The number of instants.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}

/// The quadratic Savitzky–Golay smoothing weights of half-width `h`, k = −h..=h:
/// w_k = (3(3h² + 3h − 1) − 15k²) / ((2h − 1)(2h + 1)(2h + 3)); they sum to 1. `h = 0` is no
/// smoothing.
pub fn savitzky_golay(h: usize) -> Vec<f64> {
    if h == 0 {
        return vec![1.0];
    }
    let hf = h as f64;
    let den = (2.0 * hf - 1.0) * (2.0 * hf + 1.0) * (2.0 * hf + 3.0);
    (-(h as i64)..=h as i64)
        .map(|k| (3.0 * (3.0 * hf * hf + 3.0 * hf - 1.0) - 15.0 * (k * k) as f64) / den)
        .collect()
}

/// The least number of samples a log needs for a window of half-width `h`: the 2h + 1 steps of
/// one smoothed instant, plus one.
pub fn least_samples(h: usize) -> usize {
    2 * h + 3
}

/// The equations of `log` for a window of half-width `h` steps; `None` if the log is too short
/// ([`least_samples`]).
pub fn samples(log: &LogData, h: usize) -> Option<Samples> {
    let (n, s) = log.q.shape();
    if s < least_samples(h) {
        return None;
    }
    let steps = s - 1;
    let mid =
        |m: &DMatrix<f64>| DMatrix::from_fn(n, steps, |j, i| 0.5 * (m[(j, i)] + m[(j, i + 1)]));
    let q = mid(&log.q);
    let qd = mid(&log.qd);
    let qdd = DMatrix::from_fn(n, steps, |j, i| {
        (log.qd[(j, i + 1)] - log.qd[(j, i)]) / log.dt
    });
    let tau = log.tau.columns(0, steps).into_owned();
    let w = savitzky_golay(h);
    let out = steps - 2 * h;
    let smooth = |m: &DMatrix<f64>| {
        DMatrix::from_fn(n, out, |j, i| {
            w.iter().enumerate().map(|(k, wk)| wk * m[(j, i + k)]).sum()
        })
    };
    Some(Samples {
        t: (0..out)
            .map(|i| (i + h) as f64 * log.dt + 0.5 * log.dt)
            .collect(),
        q: smooth(&q),
        qd: smooth(&qd),
        qdd: smooth(&qdd),
        tau: smooth(&tau),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The weights sum to 1 and reproduce a cubic exactly (the property that bounds the bias):
    /// to round-off, 1e-12 on values of order 1.
    #[test]
    fn weights_keep_cubics() {
        for h in [1, 2, 5, 25] {
            let w = savitzky_golay(h);
            assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12, "h = {h}");
            let cubic = |x: f64| 0.3 + 0.2 * x - 0.05 * x * x + 0.001 * x * x * x;
            let at: f64 = w
                .iter()
                .enumerate()
                .map(|(k, wk)| wk * cubic(k as f64 - h as f64))
                .sum();
            assert!((at - cubic(0.0)).abs() < 1e-12, "h = {h}: {at}");
        }
    }

    /// On q = sin t sampled at 1 ms, the midpoint q̈ after smoothing is −sin at the midpoint
    /// instant to within 1e-6 (the difference quotient's error is dt²/24 of q⃛, ~4e-8; the
    /// window's bias (ω h dt)⁴ ~ 4e-7 for h = 25).
    #[test]
    fn acceleration_of_a_sine() {
        let dt = 1e-3;
        let s = 2001;
        let t = |i: usize| i as f64 * dt;
        let log = LogData {
            name: "sine".into(),
            dt,
            q: DMatrix::from_fn(1, s, |_, i| t(i).sin()),
            qd: DMatrix::from_fn(1, s, |_, i| t(i).cos()),
            tau: DMatrix::zeros(1, s),
        };
        let out = samples(&log, 25).unwrap();
        assert_eq!(out.len(), s - 1 - 50);
        for i in 0..out.len() {
            let ti = out.t[i];
            assert!((out.qdd[(0, i)] + ti.sin()).abs() < 1e-6, "t = {ti}");
            assert!((out.q[(0, i)] - ti.sin()).abs() < 1e-6, "t = {ti}");
        }
        assert!(samples(&log, 1000).is_none());
    }
}
