//! What a scenario leaves unsaid, decided from the arm: where the run starts, how far each joint
//! travels, the disturbance and the learning gain η, so that `mj_ilc --model FILE` runs a
//! published arm with nothing else and learns.
//!
//! For an arm of two joints the paper's values stand (the verified special case); for any other:
//! - **start**: the `home` keyframe, else the first keyframe, else the middle of each joint's
//!   range (0 for an unlimited joint), held inside the range;
//! - **travel**: 0.5 rad (0.05 m on a slide joint) towards the side of the range with more room,
//!   at most half of that room;
//!   (neither start nor travel for a `trajectory.fourier`, which is the whole q_d(t));
//! - **disturbance**: on each joint a_j (sin(πt) + ½ sin(2πt)), the paper's shape, with a_j a
//!   fifth of the largest torque the nominal model needs along q_d (so it is felt on every joint,
//!   whatever the arm's size);
//! - **η**: the proportions of M̂_jj at the start, scaled to half ([`ETA_MARGIN`]) of the largest
//!   η whose run the lifted system predicts to fall at every one of [`ETA_HORIZON`] iterations
//!   ([`crate::analysis::lifted::predict::largest_falling_eta`]).

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use super::lifted::predict::{largest_falling_eta, PredictError};
use crate::disturbance::{Disturbance, Sine};
use crate::dynamics::JointKind;
use crate::plant::ArmInfo;
use crate::scenario::{BuildError, InvalidValue, Nominal, PerJoint, Scenario};
use crate::trajectory::Trajectory;

/// The factor on the largest falling η that the default η is.
pub const ETA_MARGIN: f64 = 0.5;

/// The iterations over which the predicted run must fall at every one.
pub const ETA_HORIZON: usize = 100;

/// A hinge's default travel, rad.
const HINGE_TRAVEL: f64 = 0.5;

/// A slide joint's default travel, m.
const SLIDE_TRAVEL: f64 = 0.05;

/// Most joints the default η is searched for: the lifted system of a larger arm costs minutes.
pub const MAX_DEFAULT_JOINTS: usize = 24;

/// The disturbance's amplitude as a share of the largest nominal torque along q_d.
const DISTURBANCE_SHARE: f64 = 0.2;

/// What was decided, and from what.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Filled {
    /// The keys filled in, with where each value came from.
    pub keys: Vec<(String, String)>,
}

/// Why the defaults could not be decided.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DefaultsError {
    /// The nominal model or a value does not fit the arm.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// The lifted analysis could not be made.
    #[error("the default η: {0}")]
    Predict(#[from] PredictError),
    /// The arm has too many joints for the search.
    #[error(
        "the default η is searched for arms of up to {MAX_DEFAULT_JOINTS} joints, this one has \
         {joints}: give gains.eta"
    )]
    TooLarge {
        /// The arm's n.
        joints: usize,
    },
    /// No η in the searched range gives a falling run.
    #[error(
        "the default η: no η from {low} to {high} N·m·s/rad gives a run the lifted system \
         predicts to fall at every iteration; give gains.eta"
    )]
    NoEta {
        /// The range's low end.
        low: f64,
        /// Its high end.
        high: f64,
    },
}

impl From<InvalidValue> for DefaultsError {
    fn from(e: InvalidValue) -> Self {
        DefaultsError::Build(e.into())
    }
}

/// `scenario` with what it leaves unsaid decided for `arm` (module docs). `explicit`: also the
/// paper's values of a two-joint arm written out (for `mj_ilc init`), so that the scenario
/// names every value it runs with.
///
/// # Errors
/// The nominal model cannot be built, or no default η can be found.
pub fn fill(
    scenario: &Scenario,
    arm: &ArmInfo,
    explicit: bool,
) -> Result<(Scenario, Filled), DefaultsError> {
    let mut s = scenario.clone();
    let mut filled = Filled { keys: Vec::new() };
    let n = arm.dof();
    if s.learning.output == crate::scenario::LearningOutput::Reference && s.gains.eta.is_none() {
        s.gains.eta = Some(s.gains.reference_eta());
        filled.keys.push((
            "gains.eta".into(),
            "0.5/σ s per joint: with learning.output \"reference\", each trial takes half the \
             error where the servos track"
                .into(),
        ));
    }
    if n == 2 {
        if s.gains.eta.is_none() {
            s.gains.eta = Some(s.gains.eta().clone());
            filled.keys.push(("gains.eta".into(), "the paper's".into()));
        }
        if explicit {
            paper_explicit(&mut s, &mut filled);
        }
        return Ok((s, filled));
    }
    // A Fourier series is the whole q_d(t): nothing to start from or travel by.
    let rest_to_rest = s.trajectory.fourier.is_none();
    if rest_to_rest && s.trajectory.start.is_none() {
        let (q0, from) = start(arm);
        s.trajectory.start = Some(q0);
        filled.keys.push(("trajectory.start".into(), from));
    }
    if rest_to_rest && s.trajectory.travel.is_none() {
        let start = s.trajectory.start.clone().unwrap_or_default();
        s.trajectory.travel = Some(travel(arm, &start));
        filled.keys.push((
            "trajectory.travel".into(),
            "0.5 rad (0.05 m) towards the roomier side of each range, at most half the room".into(),
        ));
    }
    let nominal = Nominal::resolve(&s.nominal, arm).map_err(BuildError::from)?;
    let mut model = nominal.model().map_err(BuildError::from)?;
    let valid = s.clone().validate()?;
    let trajectory = valid.trajectory(n)?;
    if s.disturbance.sines.is_none() {
        s.disturbance.sines = Some(disturbance(
            model.as_mut(),
            &trajectory,
            valid.dt,
            valid.steps(),
        ));
        filled.keys.push((
            "disturbance.sines".into(),
            "a fifth of the largest nominal torque along q_d, per joint".into(),
        ));
    }
    if s.gains.eta.is_none() && n > MAX_DEFAULT_JOINTS {
        return Err(DefaultsError::TooLarge { joints: n });
    }
    if s.gains.eta.is_none() {
        let mut m = DMatrix::zeros(n, n);
        model.mass_matrix(&trajectory.at(0.0).q, &mut m);
        let shape: Vec<f64> = (0..n)
            .map(|j| m[(j, j)].abs().max(f64::MIN_POSITIVE))
            .collect();
        let top = shape.iter().copied().fold(0.0, f64::max);
        let mut probe = s.clone();
        probe.gains.eta = Some(PerJoint::Each(shape.iter().map(|v| v / top).collect()));
        let probe = probe.validate()?;
        let range = [1e-4 * top, 1e4 * top];
        let eta = largest_falling_eta(&probe, arm, ETA_HORIZON, range, 0.02)?.ok_or(
            DefaultsError::NoEta {
                low: range[0],
                high: range[1],
            },
        )?;
        s.gains.eta = Some(PerJoint::Each(
            shape
                .iter()
                .map(|v| round6(ETA_MARGIN * eta * v / top))
                .collect(),
        ));
        filled.keys.push((
            "gains.eta".into(),
            format!(
                "M̂_jj at the start, scaled to {ETA_MARGIN} × the largest η ({}) whose predicted \
                 run falls at every one of {ETA_HORIZON} iterations",
                crate::format::number(eta)
            ),
        ));
    }
    Ok((s, filled))
}

/// The paper's start, travel (unless the trajectory is a Fourier series) and disturbance
/// written out.
fn paper_explicit(s: &mut Scenario, filled: &mut Filled) {
    let rest_to_rest = s.trajectory.fourier.is_none();
    if rest_to_rest && s.trajectory.start.is_none() {
        s.trajectory.start = Some(Trajectory::PAPER_START.to_vec());
        filled
            .keys
            .push(("trajectory.start".into(), "the paper's".into()));
    }
    if rest_to_rest && s.trajectory.travel.is_none() {
        s.trajectory.travel = Some(Trajectory::PAPER_TRAVEL.to_vec());
        filled
            .keys
            .push(("trajectory.travel".into(), "the paper's".into()));
    }
    if s.disturbance.sines.is_none() {
        s.disturbance.sines = Some(Disturbance::paper(2).joints);
        filled
            .keys
            .push(("disturbance.sines".into(), "the paper's".into()));
    }
}

/// The start: `home`, else the first keyframe, else the middle of each range; inside the range.
fn start(arm: &ArmInfo) -> (Vec<f64>, String) {
    let key = arm
        .keyframes
        .iter()
        .find(|k| k.name == "home")
        .or_else(|| arm.keyframes.first());
    let (q, from) = match key {
        Some(k) => (k.q.clone(), format!("the keyframe '{}'", k.name)),
        None => (
            arm.joints
                .iter()
                .map(|j| j.range.map_or(0.0, |[lo, hi]| 0.5 * (lo + hi)))
                .collect(),
            "the middle of each joint's range".into(),
        ),
    };
    let inside = q
        .iter()
        .zip(&arm.joints)
        .map(|(&q, j)| j.range.map_or(q, |[lo, hi]| q.clamp(lo, hi)))
        .collect();
    (inside, from)
}

/// Each joint's travel from `start`: towards the roomier side, at most half the room.
fn travel(arm: &ArmInfo, start: &[f64]) -> Vec<f64> {
    arm.joints
        .iter()
        .zip(start)
        .map(|(j, &q)| {
            let full = match j.kind {
                JointKind::Slide => SLIDE_TRAVEL,
                JointKind::Hinge => HINGE_TRAVEL,
            };
            match j.range {
                None => full,
                Some([lo, hi]) => {
                    let (up, down) = (hi - q, q - lo);
                    if up >= down {
                        full.min(0.5 * up)
                    } else {
                        -full.min(0.5 * down)
                    }
                }
            }
        })
        .collect()
}

/// a_j (sin(πt) + ½ sin(2πt)) per joint, a_j a fifth of the largest |τ̂_j| along q_d.
fn disturbance(
    model: &mut dyn crate::dynamics::NominalModel,
    trajectory: &Trajectory,
    dt: f64,
    steps: usize,
) -> Vec<Vec<Sine>> {
    let n = model.dof();
    let mut peak = vec![0.0f64; n];
    let (mut mass, mut force) = (DMatrix::zeros(n, n), DVector::zeros(n));
    let (mut inertial, mut gravity) = (DVector::zeros(n), DVector::zeros(n));
    // Every tenth sample is enough for a peak of a smooth motion.
    for i in (0..=steps).step_by(10) {
        let r = trajectory.at(i as f64 * dt);
        model.inertial_force(&r.q, &r.qd, &r.qdd, &mut mass, &mut force, &mut inertial);
        model.gravity(&r.q, &mut gravity);
        for j in 0..n {
            peak[j] = peak[j].max((inertial[j] + gravity[j]).abs());
        }
    }
    peak.iter()
        .map(|&p| {
            let a = round6(DISTURBANCE_SHARE * p);
            vec![
                Sine {
                    amplitude: a,
                    frequency_hz: 0.5,
                    phase: 0.0,
                },
                Sine {
                    amplitude: round6(0.5 * a),
                    frequency_hz: 1.0,
                    phase: 0.0,
                },
            ]
        })
        .collect()
}

/// `x` to six significant digits: a default a reader can copy.
fn round6(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    format!("{x:.5e}").parse().unwrap_or(x)
}
