//! The nominal model from data: the base parameters of a chain by weighted least squares on
//! logs of q, q̇ and τ, with their standard errors, and a physically consistent model that
//! fits them (docs/guide/identification.md).
//!
//! The pipeline: [`samples`] turns each log into equations at the steps' midpoints (q̈ from a
//! zero-phase differentiating filter); [`structure`] finds which combinations of the 13
//! parameters per joint any motion determines; [`identify`] solves for them, each joint's
//! equations divided by that joint's RMS torque so that every joint counts in proportion to
//! its own torque; [`consistent`] finds a real body that fits them; [`fit`] measures a
//! parameter vector against a log. Pure mathematics on the nominal model's kinematics: nothing
//! here knows the simulator.

pub mod consistent;
pub mod excitation;
pub mod mjcf;
pub mod samples;
pub mod structure;

use nalgebra::{DMatrix, DVector};

pub use consistent::Consistent;
pub use samples::{LogData, Samples};
pub use structure::{BaseParameters, PER_JOINT};

use crate::dynamics::{RigidBodyModel, LINK_PARAMETERS};

/// A base parameter the data leave undetermined: its part outside the span of the others is
/// below this fraction of its column's norm (the least-squares estimate would amplify the
/// torque's error by more than its inverse).
pub const DATA_TOLERANCE: f64 = 1e-6;

/// Instants stacked before the least-squares problem is compressed again.
const BLOCK: usize = 256;

/// Why identification cannot go on.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IdentifyError {
    /// A log is shorter than the filter's window.
    #[error("{log}: {samples} samples; the differentiating filter's window of {window} s needs at least {least}")]
    TooShort {
        /// The log.
        log: String,
        /// Its samples.
        samples: usize,
        /// The window, s.
        window: f64,
        /// The least number of samples.
        least: usize,
    },
    /// Fewer equations than base parameters.
    #[error("{equations} equations from the logs for {parameters} base parameters: the logs are too short to identify the model; log a longer motion")]
    TooFewEquations {
        /// n × instants.
        equations: usize,
        /// r.
        parameters: usize,
    },
    /// A joint's torque is zero throughout the logs.
    #[error("joint {joint}: its torque is zero in every log, so nothing of it can be identified")]
    NoTorque {
        /// The joint.
        joint: String,
    },
    /// The logs do not excite some base parameters.
    #[error("the logs' motion cannot see {} of the {parameters} base parameters (condition number {condition:.3e}): {}; excite the arm more widely (mj_ilc excite)", unseen.len(), unseen.join("; "))]
    Unseen {
        /// What each unseen base parameter stands for.
        unseen: Vec<String>,
        /// r.
        parameters: usize,
        /// The condition number of the base regressor with unit columns.
        condition: f64,
    },
}

/// What identification found.
#[derive(Debug, Clone, PartialEq)]
pub struct Identification {
    /// The base parameters' structure.
    pub base: BaseParameters,
    /// What each base parameter stands for.
    pub expressions: Vec<String>,
    /// The least-squares estimate β̂ (r).
    pub estimate: DVector<f64>,
    /// β̂'s standard errors (r).
    pub std_error: DVector<f64>,
    /// The base regressor's condition number, its columns scaled to unit norm.
    pub condition_number: f64,
    /// Equations used (n × instants).
    pub equations: usize,
    /// Each joint's RMS torque over the logs, by which its equations are divided, N·m.
    pub joint_weights: Vec<f64>,
    /// The nominal file's full parameters (13n, friction 0).
    pub nominal: DVector<f64>,
    /// The physically consistent model.
    pub consistent: Consistent,
    /// T π of the consistent model: its base parameters (r).
    pub consistent_base: DVector<f64>,
}

/// Each log's equations for a window of `window` s.
///
/// # Errors
/// [`IdentifyError::TooShort`].
pub fn equations(logs: &[LogData], window: f64) -> Result<Vec<Samples>, IdentifyError> {
    logs.iter()
        .map(|log| {
            let h = half_width(window, log.dt);
            samples::samples(log, h).ok_or_else(|| IdentifyError::TooShort {
                log: log.name.clone(),
                samples: log.q.ncols(),
                window,
                least: samples::least_samples(h),
            })
        })
        .collect()
}

/// The window's half-width in steps of `dt`.
pub fn half_width(window: f64, dt: f64) -> usize {
    (0.5 * window / dt).round() as usize
}

/// The torques `parameters` (13n) predict at every instant of `samples` (n × instants).
pub fn predict(
    model: &mut RigidBodyModel,
    parameters: &DVector<f64>,
    samples: &Samples,
) -> DMatrix<f64> {
    let n = samples.q.nrows();
    let mut out = DMatrix::zeros(n, samples.len());
    let (mut inertial, mut row) = (
        DMatrix::zeros(n, LINK_PARAMETERS * n),
        DMatrix::zeros(n, PER_JOINT * n),
    );
    for i in 0..samples.len() {
        let (q, qd, qdd) = instant(samples, i);
        structure::regressor_row(model, &q, &qd, &qdd, &mut inertial, &mut row);
        out.set_column(i, &(&row * parameters));
    }
    out
}

fn instant(s: &Samples, i: usize) -> (DVector<f64>, DVector<f64>, DVector<f64>) {
    (
        s.q.column(i).into_owned(),
        s.qd.column(i).into_owned(),
        s.qdd.column(i).into_owned(),
    )
}

/// How well predicted torques match: per joint and over all.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// RMS of τ − τ̂ per joint, N·m.
    pub rms: Vec<f64>,
    /// That, in % of the joint's RMS torque.
    pub percent: Vec<f64>,
    /// RMS of τ − τ̂ over every joint and instant, in % of the RMS torque over them.
    pub overall_percent: f64,
}

/// The fit of `predicted` to `measured` (both n × instants).
pub fn fit(measured: &DMatrix<f64>, predicted: &DMatrix<f64>) -> Fit {
    let n = measured.nrows();
    let count = measured.ncols().max(1) as f64;
    let err = measured - predicted;
    let rms: Vec<f64> = (0..n)
        .map(|j| (err.row(j).norm_squared() / count).sqrt())
        .collect();
    let size: Vec<f64> = (0..n)
        .map(|j| (measured.row(j).norm_squared() / count).sqrt())
        .collect();
    Fit {
        percent: rms.iter().zip(&size).map(|(e, s)| 100.0 * e / s).collect(),
        overall_percent: 100.0 * err.norm() / measured.norm(),
        rms,
    }
}

/// Identifies the base parameters of `model`'s structure from `samples` (of one or more logs),
/// and a consistent model near `model`'s own parameters; `joints` names the joints for
/// messages.
///
/// # Errors
/// [`IdentifyError::NoTorque`], [`IdentifyError::TooFewEquations`] or
/// [`IdentifyError::Unseen`].
pub fn identify(
    model: &mut RigidBodyModel,
    samples: &[Samples],
    joints: &[String],
) -> Result<Identification, IdentifyError> {
    let n = joints.len();
    let instants: usize = samples.iter().map(Samples::len).sum();
    let weights: Vec<f64> = (0..n)
        .map(|j| {
            let sq: f64 = samples.iter().map(|s| s.tau.row(j).norm_squared()).sum();
            (sq / instants.max(1) as f64).sqrt()
        })
        .collect();
    if let Some(j) = weights.iter().position(|w| *w == 0.0 || !w.is_finite()) {
        return Err(IdentifyError::NoTorque {
            joint: joints[j].clone(),
        });
    }
    let base = structure::base_parameters(model);
    let links: Vec<String> = model.link_frames().into_iter().map(|f| f.name).collect();
    let expressions: Vec<String> = (0..base.len())
        .map(|i| structure::base_expression(&base, &links, i))
        .collect();
    let r = base.len();
    let equations = n * instants;
    if equations <= r {
        return Err(IdentifyError::TooFewEquations {
            equations,
            parameters: r,
        });
    }
    let aug = compressed(model, samples, &base, &weights);
    let r_b = aug.view((0, 0), (r, r)).into_owned();
    let z = aug.view((0, r), (r, 1)).column(0).into_owned();
    let residual = aug[(r, r)].abs();
    let norms = DVector::from_fn(r, |c, _| r_b.column(c).norm());
    // A column the data leave at zero stays zero (and is unseen) rather than 0/0.
    let unit = DMatrix::from_fn(r, r, |i, c| {
        if norms[c] > 0.0 {
            r_b[(i, c)] / norms[c]
        } else {
            0.0
        }
    });
    let condition = if unit.iter().all(|v| v.is_finite()) {
        let singular = unit.singular_values();
        if singular.min() > 0.0 {
            singular.max() / singular.min()
        } else {
            f64::INFINITY
        }
    } else {
        f64::INFINITY
    };
    let seen = structure::independent_columns(&unit, DATA_TOLERANCE);
    if seen.len() < r {
        return Err(IdentifyError::Unseen {
            unseen: (0..r)
                .filter(|c| !seen.contains(c))
                .map(|c| expressions[c].clone())
                .collect(),
            parameters: r,
            condition,
        });
    }
    let inverse = r_b
        .clone()
        .try_inverse()
        .unwrap_or_else(|| DMatrix::zeros(r, r));
    let estimate = &inverse * &z;
    let sigma = residual / ((equations - r) as f64).sqrt();
    let std_error = DVector::from_fn(r, |i, _| sigma * inverse.row(i).norm());
    let nominal = structure::full_parameters(model, &vec![0.0; n]);
    let consistent = consistent::consistent(&(&r_b * &base.map), &z, &nominal);
    let consistent_base = &base.map * &consistent.parameters;
    Ok(Identification {
        base,
        expressions,
        estimate,
        std_error,
        condition_number: condition,
        equations,
        joint_weights: weights,
        nominal,
        consistent,
        consistent_base,
    })
}

/// The R factor (r + 1 square) of the weighted base regressor with the torque beside it,
/// [W_b | τ] = Q R, built a block of instants at a time.
fn compressed(
    model: &mut RigidBodyModel,
    samples: &[Samples],
    base: &BaseParameters,
    weights: &[f64],
) -> DMatrix<f64> {
    let n = weights.len();
    let r = base.len();
    let mut acc = DMatrix::<f64>::zeros(0, r + 1);
    let mut block: Vec<f64> = Vec::with_capacity(BLOCK * n * (r + 1));
    let (mut inertial, mut row) = (
        DMatrix::zeros(n, LINK_PARAMETERS * n),
        DMatrix::zeros(n, PER_JOINT * n),
    );
    let flush = |acc: &mut DMatrix<f64>, block: &mut Vec<f64>| {
        if block.is_empty() {
            return;
        }
        let rows = block.len() / (r + 1);
        let new = DMatrix::from_row_slice(rows, r + 1, block);
        let stacked = DMatrix::from_fn(acc.nrows() + rows, r + 1, |i, c| {
            if i < acc.nrows() {
                acc[(i, c)]
            } else {
                new[(i - acc.nrows(), c)]
            }
        });
        *acc = stacked.qr().r();
        block.clear();
    };
    for s in samples {
        for i in 0..s.len() {
            let (q, qd, qdd) = instant(s, i);
            structure::regressor_row(model, &q, &qd, &qdd, &mut inertial, &mut row);
            for j in 0..n {
                block.extend(base.kept.iter().map(|&c| row[(j, c)] / weights[j]));
                block.push(s.tau[(j, i)] / weights[j]);
            }
            if block.len() >= BLOCK * n * (r + 1) {
                flush(&mut acc, &mut block);
            }
        }
    }
    flush(&mut acc, &mut block);
    // Fewer rows than r + 1 cannot happen here (equations > r), but pad for safety.
    DMatrix::from_fn(r + 1, r + 1, |i, c| {
        if i < acc.nrows() {
            acc[(i, c)]
        } else {
            0.0
        }
    })
}
