//! The Theorem's four sufficient conditions, with the bounding constants of section 4 as the paper
//! states them and as its own definitions give them for the scenario.
//!
//! Each constant is computed by its definition in the paper, from the controller's nominal model
//! ([`Scenario::nominal`](crate::scenario::Scenario::nominal)), the scenario's disturbance and its trajectory:
//!
//! | constant | definition | unit |
//! |---|---|---|
//! | β1 | inf over q of λmin(M(q)) (P1; the proof uses λmin(M) = β1) | kg·m² |
//! | β2 | sup over q of λmax(M(q)) = sup ‖M(q)‖ (P1) | kg·m² |
//! | C_m | n² sup over i, j, k, q of \|c_ijk(q)\|, Christoffel symbols (section 4) | kg·m² |
//! | g_m | n sup over i, j, q of \|∂G_i/∂q_j\| (section 4) | N·m/rad |
//! | l_g | sup over q of ‖G(q)‖ (P5) | N·m |
//! | l_m | the Lipschitz constant of M (P2) | kg·m²/rad |
//! | l_d | sup over t in [0, T] of ‖d(t)‖ (A2) | N·m |
//! | V_m | the bound on ‖q̇‖ (A1): sup ‖q̇_d(t)‖ over [0, T], or as given | rad/s |
//! | l_u | the bound on ‖u‖ (A4), as given | N·m |
//!
//! Norms are the paper's (2) and (3): Euclidean for vectors, spectral (largest singular value) for
//! matrices. Units are for hinge joints; a slide joint's entries are in kg, N and m instead.
//!
//! Two routes compute the configuration-dependent constants (β1 to l_m):
//!
//! - **Closed form** ([`assess`]), for the paper's two-link model ([`TwoLinkArm`]) over every
//!   configuration (the torus [0, 2π)², M being 2π-periodic in q2 and G in q1 and q2), from the
//!   model's own ∂M/∂q2 and ∂G/∂q: a sweep over a grid, then a pattern search from each of the
//!   best grid-local maxima, which halves its step down to ~1e-11 of the domain. For the smooth
//!   functions here that is accurate to rounding (~1e-15 relative), not merely to the grid.
//! - **Numerical** ([`assess_model`], [`numerical`]), for any [`NominalModel`]: the derivatives
//!   of M and G by five-point differences (~1e-12 relative), over two regions, the desired
//!   trajectory q_d(t) and a box of the joint space around it ([`JointBox`]); see [`numerical`]
//!   for the search and its accuracy. The conditions are assessed over the box (the Theorem
//!   applies its bounds at q_k(t), which is near q_d(t) but not on it), and along the trajectory
//!   for comparison.
//!
//! [`assess_for_plant`] picks the route the controller's model takes: the closed form where the
//! scenario gives the controller the paper's two-link model, the numerical route otherwise.
//!
//! [`NominalModel`]: crate::dynamics::NominalModel

use std::f64::consts::SQRT_2;

use nalgebra::DVector;
use serde::Serialize;

use crate::dynamics::{JointKind, NominalModel, TwoLinkArm};
use crate::plant::ArmInfo;
use crate::scenario::Nominal;

mod assessment;
mod error;
mod gains;
mod local;
pub mod numerical;
mod region;
mod supremum;
mod two_link;

pub use assessment::{Assessment, Condition, Constants};
pub use gains::Gains;
pub use numerical::{ConfigurationConstants, Extreme};
pub use region::{JointBox, JointRange, Region};

pub use error::ConditionsError;

use crate::scenario::{InvalidValue, ValidScenario};
use error::{bad_option, MARGIN_EXPECTED};
use supremum::sup_on_interval;
use two_link::{beta1, beta2, c_m, g_m, l_g, l_m, lambda_min_m_kv_sigma};

/// Smallest accepted [`Options::grid`]: fewer points than this may not resolve the peaks.
pub const MIN_GRID: usize = 16;

/// Largest accepted [`Options::grid`]; the torus sweeps cost grid² evaluations.
pub const MAX_GRID: usize = 4096;

/// Smallest accepted [`Options::samples`].
pub const MIN_SAMPLES: usize = 16;

/// Largest accepted [`Options::samples`]; each costs ~4n evaluations of M and G, and more.
pub const MAX_SAMPLES: usize = 1 << 20;

/// Most joints the numerical route takes. Its cost per configuration grows as n⁴ and faster
/// (the Lipschitz constant of M is an ascent over n derivative matrices, each step a symmetric
/// eigendecomposition): about 0.2 ms for the six-joint UR5e, 20 ms for a 12-joint chain on this
/// project's 2-core test machine, so a default assessment of a 12-joint arm (8 097 configurations)
/// takes a minute or two, and of 90 joints would take days.
pub const MAX_NUMERICAL_JOINTS: usize = 12;

/// Most work the numerical route takes, in configurations × n⁴: the default assessment (the
/// paper's 4 001 trajectory samples and 4 096 box points) of a [`MAX_NUMERICAL_JOINTS`]-joint arm.
pub const MAX_NUMERICAL_WORK: f64 = 8097.0 * 20736.0;

/// Refuses, before any work, an assessment the numerical route cannot finish in minutes.
fn check_numerical_size(
    n: usize,
    trajectory: usize,
    samples: usize,
) -> Result<(), ConditionsError> {
    let evaluations = trajectory + samples;
    let work = evaluations as f64 * (n as f64).powi(4);
    let advice = if n > MAX_NUMERICAL_JOINTS {
        format!("it takes arms of up to {MAX_NUMERICAL_JOINTS} joints")
    } else if work > MAX_NUMERICAL_WORK {
        let room = (MAX_NUMERICAL_WORK / (n as f64).powi(4)) as usize;
        format!(
            "at most about {room} configurations for {n} joints: fewer --samples, or a scenario \
             with fewer control samples (a shorter trajectory.duration or a longer dt)"
        )
    } else {
        return Ok(());
    };
    Err(ConditionsError::TooLarge {
        joints: n,
        evaluations,
        trajectory,
        samples,
        advice,
    })
}

/// What the assessment needs beyond the scenario.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// l_m for the paper column, kg·m²/rad (the paper does not state it). Default: the value for
    /// the paper's own arm by definition, m2 l1 l2 (1 + √2) = 0.7 (1 + √2) ≈ 1.690 kg·m²/rad, so
    /// that the paper column differs from the computed one only in what the paper states.
    pub l_m_paper: f64,
    /// l_d for the paper column, N·m (the paper does not state it). Default: the value for the
    /// paper's disturbance by definition, sup ‖d(t)‖ = √2 · 75√3 = 75√6 ≈ 183.7 N·m.
    pub l_d_paper: f64,
    /// V_m for the computed column, rad/s; `None` takes sup ‖q̇_d(t)‖ over the run from the
    /// trajectory (the plant's velocity is not known before it runs).
    pub v_m: Option<f64>,
    /// l_u for the computed column, N·m; the paper's 100 N·m by default.
    pub l_u: f64,
    /// Closed-form route: points per 2π of each configuration sweep (the torus sweeps take grid²
    /// points); from [`MIN_GRID`] to [`MAX_GRID`], 360 (1°) by default.
    pub grid: usize,
    /// Numerical route: the box is each joint's range over q_d(t) widened by this much on both
    /// sides, in the joint's unit (rad for a hinge, m for a slide); 0.1 by default. A hinge range
    /// that reaches 2π is the whole circle.
    pub margin: f64,
    /// Numerical route: Latin-hypercube points of the box; from [`MIN_SAMPLES`] to
    /// [`MAX_SAMPLES`], 4096 by default.
    pub samples: usize,
    /// Numerical route: seed of the Latin hypercube (ChaCha8), 1 by default.
    pub seed: u64,
}

impl Default for Options {
    fn default() -> Self {
        let paper = TwoLinkArm::PAPER;
        Options {
            l_m_paper: paper.m2 * paper.l1 * paper.l2 * (1.0 + SQRT_2),
            l_d_paper: 75.0 * 6f64.sqrt(),
            v_m: None,
            l_u: 100.0,
            grid: 360,
            margin: 0.1,
            samples: 4096,
            seed: 1,
        }
    }
}

impl Options {
    /// Checks every option; the error names the first that is out of range, and the range.
    ///
    /// # Errors
    /// The first option out of range.
    pub fn validate(&self) -> Result<(), ConditionsError> {
        let non_negative = [
            ("l_m_paper", self.l_m_paper),
            ("l_d_paper", self.l_d_paper),
            ("l_u", self.l_u),
        ];
        for (option, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad_option(option, v, "a finite number >= 0"));
            }
        }
        if let Some(v) = self.v_m {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad_option("v_m", v, "a finite number >= 0 (rad/s)"));
            }
        }
        if !(MIN_GRID..=MAX_GRID).contains(&self.grid) {
            return Err(bad_option(
                "grid",
                self.grid,
                &format!("a whole number from {MIN_GRID} to {MAX_GRID}"),
            ));
        }
        if !(self.margin.is_finite() && self.margin >= 0.0) {
            return Err(bad_option("margin", self.margin, MARGIN_EXPECTED));
        }
        if !(MIN_SAMPLES..=MAX_SAMPLES).contains(&self.samples) {
            return Err(bad_option(
                "samples",
                self.samples,
                &format!("a whole number from {MIN_SAMPLES} to {MAX_SAMPLES}"),
            ));
        }
        Ok(())
    }

    fn v_m_source(&self) -> VmSource {
        if self.v_m.is_some() {
            VmSource::Given
        } else {
            VmSource::Trajectory
        }
    }
}

/// Where the computed V_m came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum VmSource {
    /// sup ‖q̇_d(t)‖ over the run.
    Trajectory,
    /// [`Options::v_m`].
    Given,
}

/// How the configuration-dependent constants were computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Route {
    /// The paper's two-link model in closed form, over the torus ([`assess`]).
    ClosedForm,
    /// Any nominal model, by differences and search ([`assess_model`]).
    Numerical,
}

/// What the numerical route adds: the conditions along the trajectory, and where each extreme is.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NumericalDetail {
    /// The conditions with the configuration constants taken along q_d(t) only (l_d, V_m, l_u
    /// as in the computed column).
    pub along_trajectory: Assessment,
    /// The trajectory's region ([`Region::Trajectory`]).
    pub trajectory_region: Region,
    /// The configuration constants over the box, with where each is attained.
    pub box_extremes: ConfigurationConstants,
    /// The same along q_d(t), with the time of each.
    pub trajectory_extremes: ConfigurationConstants,
    /// The step of the five-point differences of M and G, rad or m.
    pub difference_step: f64,
}

/// The assessment: the paper's stated constants (for its own arm) and the computed ones, for the
/// scenario's gains.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConditionsReport {
    /// How the computed column's configuration constants were found.
    pub route: Route,
    /// With the constants of section 4 (l_m and l_d from [`Options`]); they exist for the paper's
    /// own arm only, so only the closed-form route has this column.
    pub paper: Option<Assessment>,
    /// With the constants computed by definition from the scenario, over `region`: the verdict.
    pub computed: Assessment,
    /// The configurations the computed column's β1 to l_m were taken over (l_d and V_m are over
    /// t in [0, T]).
    pub region: Region,
    /// The numerical route's other column and extremes.
    pub numerical: Option<NumericalDetail>,
    /// The scenario's gains, used in every column.
    pub gains: Gains,
    /// Where the computed column's V_m came from.
    pub v_m_source: VmSource,
}

/// Computes both columns for `scenario` by the closed-form route: the paper's two-link model
/// over the torus.
///
/// # Errors
/// An invalid option, a nominal model other than the closed form, or per-joint kv or σ.
///
/// ```
/// use mj_ilc::analysis::conditions::{assess, Options};
/// use mj_ilc::scenario::ValidScenario;
///
/// let options = Options { grid: 36, ..Options::default() };
/// let report = assess(&ValidScenario::default(), &options)?;
/// // The paper's own gains do not meet its Theorem's condition 4 (see docs/theory/conditions.md).
/// assert!(!report.paper.unwrap().conditions[3].holds);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn assess(
    scenario: &ValidScenario,
    options: &Options,
) -> Result<ConditionsReport, ConditionsError> {
    options.validate()?;
    if scenario.nominal.model.is_some() {
        return Err(ConditionsError::NotTwoLink {
            reason: "the closed-form constants are those of the paper's two-link model; this \
                     scenario names a rigid-body nominal model (nominal.model): use \
                     assess_model or assess_for_plant"
                .into(),
        });
    }
    let gains = Gains::of(scenario, 2)?;
    let paper_constants = Constants::paper(options.l_m_paper, options.l_d_paper);
    let paper_lambda = lambda_from_betas(&gains, &paper_constants);
    let paper = Assessment::new(paper_constants, &gains, paper_lambda);

    let model = scenario.nominal.params();
    let computed_constants = computed_constants(&model, scenario, options)?;
    let computed_lambda = lambda_min_m_kv_sigma(&model, &gains, options.grid);
    let computed = Assessment::new(computed_constants, &gains, computed_lambda);

    Ok(ConditionsReport {
        route: Route::ClosedForm,
        paper: Some(paper),
        computed,
        region: Region::Torus,
        numerical: None,
        gains,
        v_m_source: options.v_m_source(),
    })
}

/// Computes the conditions for `scenario` by the numerical route, for any nominal `model` whose
/// joints are of `kinds`: the configuration constants over the box of q_d(t)'s range widened by
/// [`Options::margin`] (the computed column) and along q_d(t) (in [`NumericalDetail`]).
///
/// # Errors
/// An invalid option; `kinds` of another length than the model's n; per-joint kv or σ, or a
/// per-joint value or the trajectory not fitting n; a model that is not finite in the region.
///
/// ```
/// use mj_ilc::analysis::conditions::{assess_model, Options};
/// use mj_ilc::dynamics::{TwoLinkArm, JointKind};
/// use mj_ilc::scenario::ValidScenario;
///
/// let mut model = TwoLinkArm::PAPER;
/// let options = Options { samples: 256, ..Options::default() };
/// let kinds = [JointKind::Hinge; 2];
/// let report = assess_model(&ValidScenario::default(), &mut model, &kinds, &options)?;
/// // On the paper's arm, β1 lies at q2 = 0, which the trajectory passes at t = 0.
/// let beta1 = report.computed.constants.beta1;
/// assert!((beta1 - 0.115442).abs() < 1e-6);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn assess_model(
    scenario: &ValidScenario,
    model: &mut dyn NominalModel,
    kinds: &[JointKind],
    options: &Options,
) -> Result<ConditionsReport, ConditionsError> {
    options.validate()?;
    let n = model.dof();
    if kinds.len() != n {
        return Err(ConditionsError::DofMismatch {
            what: "the list of joint kinds",
            expected: n,
            got: kinds.len(),
        });
    }
    let steps = scenario.steps().max(1);
    check_numerical_size(n, steps + 1, options.samples)?;
    let gains = Gains::of(scenario, n)?;
    let trajectory = scenario.trajectory(n)?;
    let duration = trajectory.duration();
    let path: Vec<DVector<f64>> = (0..=steps)
        .map(|i| trajectory.at(duration * i as f64 / steps as f64).q)
        .collect();
    let joints = JointBox::around(kinds, &path, options.margin)?;
    let (along, boxed) = numerical::trajectory_and_box(
        model,
        &trajectory,
        steps,
        &joints,
        options.samples,
        options.seed,
    )?;
    let (l_d, v_m) = time_constants(scenario, n, options)?;
    let assessment = |c: &ConfigurationConstants| {
        let constants = Constants {
            beta1: c.beta1.value,
            beta2: c.beta2.value,
            c_m: c.c_m.value,
            g_m: c.g_m.value,
            l_g: c.l_g.value,
            l_m: c.l_m.value,
            l_d,
            v_m,
            l_u: options.l_u,
        };
        Assessment::new(constants, &gains, lambda_from_betas(&gains, &constants))
    };
    let computed = assessment(&boxed);
    let along_trajectory = assessment(&along);
    Ok(ConditionsReport {
        route: Route::Numerical,
        paper: None,
        computed,
        region: Region::Box {
            joints,
            samples: options.samples,
            seed: options.seed,
        },
        numerical: Some(NumericalDetail {
            along_trajectory,
            trajectory_region: Region::Trajectory {
                duration,
                samples: steps + 1,
            },
            box_extremes: boxed,
            trajectory_extremes: along,
            difference_step: local::STEP,
        }),
        gains,
        v_m_source: options.v_m_source(),
    })
}

/// The conditions for `scenario` run on `arm`, by the route of the controller's model: the
/// closed form where the scenario gives the controller the paper's two-link model (as
/// [`Nominal::resolve`] decides), else the numerical route on that model.
///
/// # Errors
/// As [`assess`] or [`assess_model`]; a nominal model that cannot be built.
pub fn assess_for_plant(
    scenario: &ValidScenario,
    arm: &ArmInfo,
    options: &Options,
) -> Result<ConditionsReport, ConditionsError> {
    options.validate()?;
    let nominal = Nominal::resolve(&scenario.nominal, arm)?;
    if let Nominal::ClosedForm(_) = nominal {
        return assess(scenario, options);
    }
    let mut model = nominal.model()?;
    assess_model(scenario, model.as_mut(), &arm.joint_kinds(), options)
}

/// λmin(M(Kv − σI)) = λmin((kv − σ) M) over a region whose M has eigenvalues in [β1, β2].
fn lambda_from_betas(gains: &Gains, constants: &Constants) -> f64 {
    let kv_minus_sigma = gains.kv - gains.sigma;
    kv_minus_sigma
        * if kv_minus_sigma >= 0.0 {
            constants.beta1
        } else {
            constants.beta2
        }
}

/// l_d = sup ‖d(t)‖ and V_m (sup ‖q̇_d(t)‖, or as given) over [0, T] at the control period,
/// refined.
fn time_constants(
    scenario: &ValidScenario,
    n: usize,
    options: &Options,
) -> Result<(f64, f64), InvalidValue> {
    let samples = scenario.steps();
    let duration = scenario.trajectory.duration;
    let trajectory = scenario.trajectory(n)?;
    let disturbance = scenario.disturbance(n)?;
    let norm = |v: Vec<f64>| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let l_d = sup_on_interval(|t| norm(disturbance.at(t)), duration, samples);
    let v_m = options
        .v_m
        .unwrap_or_else(|| sup_on_interval(|t| trajectory.at(t).qd.norm(), duration, samples));
    Ok((l_d, v_m))
}

/// The constants of `model` (the controller's), the scenario's disturbance and trajectory, by the
/// paper's definitions.
fn computed_constants(
    model: &TwoLinkArm,
    scenario: &ValidScenario,
    options: &Options,
) -> Result<Constants, InvalidValue> {
    let n = options.grid;
    let (l_d, v_m) = time_constants(scenario, 2, options)?;
    Ok(Constants {
        beta1: beta1(model, n),
        beta2: beta2(model, n),
        c_m: c_m(model, n),
        g_m: g_m(model, n),
        l_g: l_g(model, n),
        l_m: l_m(model, n),
        l_d,
        v_m,
        l_u: options.l_u,
    })
}
