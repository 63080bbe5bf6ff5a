//! The numerical route: the configuration-dependent constants of any [`NominalModel`] (β1, β2,
//! C_m, g_m, l_g, l_m) as extremes over a region, each by the paper's definition.
//!
//! Every quantity is evaluated at sampled points of the region (the trajectory's control samples,
//! or a Latin hypercube of the box with its corners), and for each constant the
//! eight best samples that lie apart are refined by compass search in the region's
//! unit coordinates down to a step of 1e-11. A constant that is a maximum over components
//! (C_m over the Christoffel symbols, g_m over the entries of ∂G/∂q) refines, from each start, the
//! component that is largest there, a smooth function at its peak.
//!
//! The refinement reaches a local extreme to rounding; whether it is the global one depends on a
//! sample falling in its basin. Along the trajectory (one dimension, sampled every control
//! period) that is certain for any smooth model; in a box of n joints the Latin hypercube's
//! spacing is ~N^(−1/n) of each range, so the search is a lower estimate of each supremum
//! (an upper one of β1) whose reliability is measured, not guaranteed: see docs/theory/conditions.md for the
//! spread over seeds and sample counts.

use nalgebra::DVector;
use serde::Serialize;

use super::error::ConditionsError;
use super::local::{Local, Probe, Quantity};
use super::region::{Domain, JointBox, TrajectoryDomain};
use super::supremum::{compass_search, distinct_best};
use crate::dynamics::NominalModel;
use crate::trajectory::Trajectory;

/// The best distinct samples refined for each constant; more than one guards against two peaks
/// of nearly equal height, of which the sample may rank the lower one first.
const REFINED_STARTS: usize = 8;

/// A constant and where it is attained.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Extreme {
    /// The constant, in its unit.
    pub value: f64,
    /// The configuration attaining it, rad or m per joint.
    pub q: Vec<f64>,
    /// For a constant along the trajectory, the time t with q = q_d(t), s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t: Option<f64>,
}

/// The configuration-dependent constants over one region, each with where it is attained.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConfigurationConstants {
    /// β1 = inf λmin(M(q)), kg·m².
    pub beta1: Extreme,
    /// β2 = sup λmax(M(q)), kg·m².
    pub beta2: Extreme,
    /// C_m = n² sup |c_ijk(q)|, kg·m².
    pub c_m: Extreme,
    /// g_m = n sup |∂G_i/∂q_j(q)|, N·m/rad.
    pub g_m: Extreme,
    /// l_g = sup ‖G(q)‖, N·m.
    pub l_g: Extreme,
    /// l_m = sup over q and unit u of ‖(∂M/∂q)(q)·u‖₂, kg·m²/rad: over a box (convex) the
    /// Lipschitz constant of M there in the spectral norm; along a trajectory the largest local
    /// Lipschitz constant at its points, which bounds ‖M(q') − M(q)‖/‖q' − q‖ only for q, q' near
    /// it.
    pub l_m: Extreme,
}

/// A sampled point in unit coordinates and every quantity there.
struct Sampled {
    u: Vec<f64>,
    local: Local,
}

/// The constants of `model` along `trajectory`, sampled at `steps` + 1 equally spaced times over
/// [0, T] and refined in t.
///
/// # Errors
/// A trajectory of another n than the model's, or a model whose M, G or derivatives are not
/// finite somewhere on it.
pub fn along_trajectory(
    model: &mut dyn NominalModel,
    trajectory: &Trajectory,
    steps: usize,
) -> Result<ConfigurationConstants, ConditionsError> {
    check_dof("the trajectory", model.dof(), trajectory.dof())?;
    let mut probe = Probe::new(model);
    let domain = TrajectoryDomain::new(trajectory);
    let sampled = trajectory_samples(&mut probe, &domain, steps)?;
    Ok(refine_trajectory(&mut probe, &domain, &sampled, steps))
}

/// The constants of `model` over `region`, from `samples` Latin-hypercube points drawn with
/// `seed`, and the box's corners, refined.
///
/// # Errors
/// A box of another n than the model's, or a model whose M, G or derivatives are not finite
/// somewhere in it.
pub fn over_box(
    model: &mut dyn NominalModel,
    region: &JointBox,
    samples: usize,
    seed: u64,
) -> Result<ConfigurationConstants, ConditionsError> {
    check_dof("the box", model.dof(), region.dof())?;
    let mut probe = Probe::new(model);
    let sampled = box_samples(&mut probe, region, samples, seed)?;
    Ok(refine_box(&mut probe, region, sampled, samples))
}

/// Both regions, sharing the work: the trajectory's samples are also starting points in the box
/// (which contains them), so the box's constants are never less extreme than the trajectory's.
///
/// # Errors
/// As [`along_trajectory`] and [`over_box`].
pub(super) fn trajectory_and_box(
    model: &mut dyn NominalModel,
    trajectory: &Trajectory,
    steps: usize,
    region: &JointBox,
    samples: usize,
    seed: u64,
) -> Result<(ConfigurationConstants, ConfigurationConstants), ConditionsError> {
    check_dof("the trajectory", model.dof(), trajectory.dof())?;
    check_dof("the box", model.dof(), region.dof())?;
    let mut probe = Probe::new(model);
    let domain = TrajectoryDomain::new(trajectory);
    let on_path = trajectory_samples(&mut probe, &domain, steps)?;
    let along = refine_trajectory(&mut probe, &domain, &on_path, steps);
    let mut in_box = box_samples(&mut probe, region, samples, seed)?;
    let mut q = DVector::zeros(region.dof());
    for s in on_path {
        domain.configuration(&s.u, &mut q);
        in_box.push(Sampled {
            u: region.unit(&q),
            local: s.local,
        });
    }
    Ok((along, refine_box(&mut probe, region, in_box, samples)))
}

fn check_dof(what: &'static str, model: usize, region: usize) -> Result<(), ConditionsError> {
    if model == region {
        Ok(())
    } else {
        Err(ConditionsError::DofMismatch {
            what,
            expected: model,
            got: region,
        })
    }
}

/// Every quantity at each of `points` (unit coordinates of `domain`).
fn evaluate(
    probe: &mut Probe<'_>,
    domain: &dyn Domain,
    points: Vec<Vec<f64>>,
) -> Result<Vec<Sampled>, ConditionsError> {
    let mut q = DVector::zeros(probe.dof());
    points
        .into_iter()
        .map(|u| {
            domain.configuration(&u, &mut q);
            let local = probe.local(&q);
            if local.is_finite() {
                Ok(Sampled { u, local })
            } else {
                Err(ConditionsError::NotFinite {
                    q: q.iter().copied().collect(),
                })
            }
        })
        .collect()
}

fn trajectory_samples(
    probe: &mut Probe<'_>,
    domain: &TrajectoryDomain<'_>,
    steps: usize,
) -> Result<Vec<Sampled>, ConditionsError> {
    let steps = steps.max(1);
    let points = (0..=steps).map(|i| vec![i as f64 / steps as f64]).collect();
    evaluate(probe, domain, points)
}

fn box_samples(
    probe: &mut Probe<'_>,
    region: &JointBox,
    samples: usize,
    seed: u64,
) -> Result<Vec<Sampled>, ConditionsError> {
    evaluate(probe, region, region.sample(samples, seed))
}

/// Along the trajectory the samples are ordered in t: the starts are the best local maxima.
fn refine_trajectory(
    probe: &mut Probe<'_>,
    domain: &TrajectoryDomain<'_>,
    sampled: &[Sampled],
    steps: usize,
) -> ConfigurationConstants {
    let spacing = 1.0 / steps.max(1) as f64;
    refine(probe, domain, sampled, spacing, true)
}

/// In the box the starts are the best samples at least a sample spacing ~N^(−1/n) apart.
fn refine_box(
    probe: &mut Probe<'_>,
    region: &JointBox,
    sampled: Vec<Sampled>,
    samples: usize,
) -> ConfigurationConstants {
    let spacing = (samples as f64).powf(-1.0 / region.dof() as f64);
    refine(probe, region, &sampled, spacing, false)
}

/// Each constant from the best of its refined starts. `ordered`: the samples are a chain in the
/// domain's one coordinate (the trajectory), and only its local maxima start a refinement;
/// otherwise starts are kept `spacing` apart. The first step is `spacing`.
fn refine(
    probe: &mut Probe<'_>,
    domain: &dyn Domain,
    sampled: &[Sampled],
    spacing: f64,
    ordered: bool,
) -> ConfigurationConstants {
    let n = probe.dof() as f64;
    let mut extreme = |quantity: Quantity, scale: f64| {
        let mut values: Vec<f64> = sampled.iter().map(|s| s.local.value(quantity)).collect();
        if ordered {
            let peak = |i: usize| {
                (i == 0 || values[i] >= values[i - 1])
                    && (i + 1 == values.len() || values[i] >= values[i + 1])
            };
            let peaks: Vec<bool> = (0..values.len()).map(peak).collect();
            for (v, p) in values.iter_mut().zip(peaks) {
                if !p {
                    *v = f64::NEG_INFINITY;
                }
            }
        }
        let separation = if ordered { 0.0 } else { spacing };
        let starts = distinct_best(&values, REFINED_STARTS, separation, |a, b| {
            domain.distance(&sampled[a].u, &sampled[b].u)
        });
        let mut q = DVector::zeros(probe.dof());
        let mut best = (f64::NEG_INFINITY, sampled[starts[0]].u.clone());
        for i in starts {
            let component = sampled[i].local.component_of(quantity);
            let mut f = |u: &[f64]| {
                domain.configuration(u, &mut q);
                probe.value(component, &q)
            };
            let project = |u: &mut [f64]| domain.project(u);
            let found = compass_search(&mut f, &project, sampled[i].u.clone(), values[i], spacing);
            if found.0 > best.0 {
                best = found;
            }
        }
        domain.configuration(&best.1, &mut q);
        Extreme {
            value: scale * best.0,
            q: q.iter().copied().collect(),
            t: domain.time(&best.1),
        }
    };
    ConfigurationConstants {
        beta1: extreme(Quantity::NegLambdaMin, -1.0),
        beta2: extreme(Quantity::LambdaMax, 1.0),
        c_m: extreme(Quantity::Christoffel([0; 3]), n * n),
        g_m: extreme(Quantity::GravityJacobian([0; 2]), n),
        l_g: extreme(Quantity::GravityNorm, 1.0),
        l_m: extreme(Quantity::Lipschitz, 1.0),
    }
}
