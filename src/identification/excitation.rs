//! An excitation for identification: a periodic Fourier series per joint (Swevers, Ganseman,
//! Tükel, De Schutter and Van Brussel, "Optimal robot excitation and identification", IEEE
//! TRA 1997) chosen for the condition number of the base regressor along it, inside the joint
//! ranges and the velocity and torque limits.
//!
//! Each candidate starts and ends at rest (Σ_l a_jl = 0 makes q̇(0) = 0, Σ_l l b_jl = 0 makes
//! q̈(0) = 0) about the middle of each joint's range, and is scaled, joint by joint and then as a
//! whole, until it stays within [`RANGE_SHARE`] of each range, the velocity limit and
//! [`TORQUE_SHARE`] of each motor's limit (the nominal model's torque along it). The search:
//! the best of [`CANDIDATES`] random series, then a (1+1) evolution strategy with Rechenberg's
//! one-fifth rule for [`REFINE_STEPS`] steps, all from one seed, so the same options give the
//! same excitation. The criterion is the condition number of the base regressor at
//! [`CRITERION_SAMPLES`] instants of a period, each joint's rows divided by its RMS nominal
//! torque and every column scaled to unit norm (the measure `identify` reports).

use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};

use super::structure::{base_parameters, regressor_row, BaseParameters, PER_JOINT};
use crate::dynamics::{RigidBodyModel, LINK_PARAMETERS};
use crate::trajectory::FourierSeries;

/// Random series tried before the refinement.
pub const CANDIDATES: usize = 48;
/// Steps of the refinement.
pub const REFINE_STEPS: usize = 400;
/// Instants of a period the criterion is computed at.
pub const CRITERION_SAMPLES: usize = 160;
/// The share of each joint's range (about its middle) the motion may use.
pub const RANGE_SHARE: f64 = 0.8;
/// The share of each motor's torque limit the nominal model's torque may reach.
pub const TORQUE_SHARE: f64 = 0.8;
/// How far an unlimited joint may move either way from its middle, rad (m).
pub const UNLIMITED_EXCURSION: f64 = std::f64::consts::FRAC_PI_2;

/// What the excitation must respect, per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// The joint ranges, if limited.
    pub ranges: Vec<Option<[f64; 2]>>,
    /// The largest |q̇|, rad/s (m/s).
    pub velocity: Vec<f64>,
    /// The motors' torque ranges, if limited.
    pub torque: Vec<Option<[f64; 2]>>,
}

/// The excitation's options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Harmonics L.
    pub harmonics: usize,
    /// Base frequency, Hz.
    pub base_frequency: f64,
    /// The search's seed.
    pub seed: u64,
}

/// What the search found.
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    /// The series.
    pub series: FourierSeries,
    /// Its criterion.
    pub condition_number: f64,
    /// The best random candidate's criterion, before the refinement.
    pub first_condition_number: f64,
    /// Per joint: the largest |q − middle|, |q̇| and |τ| (nominal model) along it.
    pub peaks: Vec<[f64; 3]>,
}

/// Why no excitation can be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExcitationError {
    /// No candidate fits the limits.
    #[error("no Fourier series of {harmonics} harmonics at {base_frequency} Hz fits the arm's limits; lower the base frequency or raise the velocity limit")]
    Infeasible {
        /// L.
        harmonics: usize,
        /// f, Hz.
        base_frequency: f64,
    },
}

fn middle(range: Option<[f64; 2]>) -> f64 {
    range.map_or(0.0, |[lo, hi]| 0.5 * (lo + hi))
}

fn half_width(range: Option<[f64; 2]>) -> f64 {
    range.map_or(UNLIMITED_EXCURSION, |[lo, hi]| {
        RANGE_SHARE * 0.5 * (hi - lo)
    })
}

/// The series of coefficients `c` (per joint: L sine then L cosine), made to start at rest.
fn series(c: &[f64], n: usize, o: &Options, limits: &Limits) -> FourierSeries {
    let l = o.harmonics;
    let mut sine = vec![vec![0.0; l]; n];
    let mut cosine = vec![vec![0.0; l]; n];
    let k2: f64 = (1..=l).map(|k| (k * k) as f64).sum();
    for j in 0..n {
        let a = &c[2 * l * j..2 * l * j + l];
        let b = &c[2 * l * j + l..2 * l * (j + 1)];
        let mean = a.iter().sum::<f64>() / l as f64;
        let lb: f64 = b.iter().enumerate().map(|(k, v)| (k + 1) as f64 * v).sum();
        for k in 0..l {
            sine[j][k] = a[k] - mean;
            cosine[j][k] = b[k] - (k + 1) as f64 * lb / k2;
        }
    }
    let offset = (0..n).map(|j| middle(limits.ranges[j])).collect();
    // A single harmonic cannot both start at rest and move: L = 1 keeps its coefficients.
    if l == 1 {
        for j in 0..n {
            sine[j][0] = c[2 * j];
            cosine[j][0] = c[2 * j + 1];
        }
    }
    FourierSeries::new(o.base_frequency, offset, sine, cosine).expect("finite coefficients")
}

/// The samples of one period: q, q̇, q̈ per instant.
fn along(s: &FourierSeries) -> Vec<[DVector<f64>; 3]> {
    let n = s.dof();
    let period = 1.0 / s.base_frequency();
    (0..CRITERION_SAMPLES)
        .map(|i| {
            let t = period * i as f64 / CRITERION_SAMPLES as f64;
            let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            s.eval_into(t, &mut q, &mut qd, &mut qdd);
            [
                DVector::from_vec(q),
                DVector::from_vec(qd),
                DVector::from_vec(qdd),
            ]
        })
        .collect()
}

/// Scales the coefficients `c` so the series fits `limits`; `None` if it cannot move at all.
fn fit_limits(
    c: &mut [f64],
    model: &mut RigidBodyModel,
    o: &Options,
    limits: &Limits,
) -> Option<FourierSeries> {
    let n = limits.ranges.len();
    let l = o.harmonics;
    let s = series(c, n, o, limits);
    let states = along(&s);
    for j in 0..n {
        let dq = states
            .iter()
            .map(|x| (x[0][j] - s.offset()[j]).abs())
            .fold(0.0, f64::max);
        let v = states.iter().map(|x| x[1][j].abs()).fold(0.0, f64::max);
        if dq == 0.0 || v == 0.0 {
            return None;
        }
        let k = (half_width(limits.ranges[j]) / dq).min(limits.velocity[j] / v);
        c[2 * l * j..2 * l * (j + 1)]
            .iter_mut()
            .for_each(|x| *x *= k);
    }
    // The torque: scale the whole motion down (τ falls at least linearly with it, gravity
    // aside) until it fits, a few times.
    for _ in 0..20 {
        let s = series(c, n, o, limits);
        let worst = torque_excess(model, &s, limits);
        if worst <= 1.0 {
            return Some(s);
        }
        c.iter_mut().for_each(|x| *x *= 0.9);
    }
    None
}

/// The largest |τ_j| / (TORQUE_SHARE × limit) along `s`.
fn torque_excess(model: &mut RigidBodyModel, s: &FourierSeries, limits: &Limits) -> f64 {
    let n = limits.ranges.len();
    let mut tau = DVector::zeros(n);
    let mut worst: f64 = 0.0;
    for [q, qd, qdd] in along(s) {
        model.inverse_dynamics(&q, &qd, &qdd, &mut tau);
        for j in 0..n {
            if let Some([lo, hi]) = limits.torque[j] {
                let bound = TORQUE_SHARE * if tau[j] < 0.0 { -lo } else { hi };
                worst = worst.max(tau[j].abs() / bound);
            }
        }
    }
    worst
}

/// The criterion along `s`: the condition number of the weighted base regressor with unit
/// columns.
pub fn criterion(model: &mut RigidBodyModel, base: &BaseParameters, s: &FourierSeries) -> f64 {
    let n = s.dof();
    let states = along(s);
    let (mut inertial, mut row) = (
        DMatrix::zeros(n, LINK_PARAMETERS * n),
        DMatrix::zeros(n, PER_JOINT * n),
    );
    let mut tau = DVector::zeros(n);
    let mut sq = vec![0.0; n];
    for [q, qd, qdd] in &states {
        model.inverse_dynamics(q, qd, qdd, &mut tau);
        for j in 0..n {
            sq[j] += tau[j] * tau[j];
        }
    }
    let weights: Vec<f64> = sq
        .iter()
        .map(|s| (s / states.len() as f64).sqrt().max(1e-9))
        .collect();
    let r = base.len();
    let mut w = DMatrix::zeros(n * states.len(), r);
    for (i, [q, qd, qdd]) in states.iter().enumerate() {
        regressor_row(model, q, qd, qdd, &mut inertial, &mut row);
        for j in 0..n {
            for (c, &k) in base.kept.iter().enumerate() {
                w[(n * i + j, c)] = row[(j, k)] / weights[j];
            }
        }
    }
    for mut col in w.column_iter_mut() {
        let norm = col.norm();
        if norm > 0.0 {
            col /= norm;
        }
    }
    let sv = w.singular_values();
    let (max, min) = (sv.max(), sv.min());
    if min > 0.0 {
        max / min
    } else {
        f64::INFINITY
    }
}

/// The excitation of `model` within `limits`.
///
/// # Errors
/// [`ExcitationError::Infeasible`] if no random series fits the limits.
pub fn excite(
    model: &mut RigidBodyModel,
    limits: &Limits,
    o: &Options,
) -> Result<Excitation, ExcitationError> {
    let n = limits.ranges.len();
    let dim = 2 * o.harmonics * n;
    let base = base_parameters(model);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(o.seed);
    let mut best: Option<(Vec<f64>, FourierSeries, f64)> = None;
    for _ in 0..CANDIDATES {
        let mut c: Vec<f64> = (0..dim).map(|_| rng.gen_range(-1.0..1.0)).collect();
        if let Some(s) = fit_limits(&mut c, model, o, limits) {
            let k = criterion(model, &base, &s);
            if best.as_ref().is_none_or(|b| k < b.2) {
                best = Some((c, s, k));
            }
        }
    }
    let Some((mut c, mut s, mut k)) = best else {
        return Err(ExcitationError::Infeasible {
            harmonics: o.harmonics,
            base_frequency: o.base_frequency,
        });
    };
    let first = k;
    let mut sigma = 0.3;
    for _ in 0..REFINE_STEPS {
        let scale = c.iter().map(|x| x.abs()).fold(0.0, f64::max).max(1e-12);
        let mut trial: Vec<f64> = c
            .iter()
            .map(|x| x + sigma * scale * rng.gen_range(-1.0..1.0))
            .collect();
        let better = fit_limits(&mut trial, model, o, limits)
            .map(|ts| (criterion(model, &base, &ts), ts))
            .filter(|(tk, _)| *tk < k);
        match better {
            Some((tk, ts)) => {
                (c, s, k) = (trial, ts, tk);
                sigma *= 1.5;
            }
            None => sigma *= 1.5f64.powf(-0.25),
        }
        sigma = sigma.clamp(1e-4, 1.0);
    }
    let peaks = peaks(model, &s);
    Ok(Excitation {
        series: s,
        condition_number: k,
        first_condition_number: first,
        peaks,
    })
}

/// Per joint: the largest |q − offset|, |q̇| and nominal |τ| along `s`.
fn peaks(model: &mut RigidBodyModel, s: &FourierSeries) -> Vec<[f64; 3]> {
    let n = s.dof();
    let mut out = vec![[0.0f64; 3]; n];
    let mut tau = DVector::zeros(n);
    for [q, qd, qdd] in along(s) {
        model.inverse_dynamics(&q, &qd, &qdd, &mut tau);
        for j in 0..n {
            let p = &mut out[j];
            p[0] = p[0].max((q[j] - s.offset()[j]).abs());
            p[1] = p[1].max(qd[j].abs());
            p[2] = p[2].max(tau[j].abs());
        }
    }
    out
}
