//! An arm whose physics is a [`NominalModel`], integrated with classical 4th-order Runge–Kutta:
//! [`AnalyticPlant`], and [`AnalyticArm`], the factory that makes it a plant like any other (no
//! simulator involved).

use nalgebra::{DMatrix, DVector};

use super::arm_info::{ArmInfo, DriveKind, JointInfo, LimitSource, Simulator, TorqueLimit};
use super::boundary::{InverseDynamics, Plant, PlantError, PlantFactory, PlantOptions, StepError};
use crate::dynamics::TwoLinkArm;
use crate::dynamics::{ChainDescription, ChainError, JointKind, NominalModel, RigidBodyModel, Rk4};

/// An arm whose dynamics are a [`NominalModel`], q̈ = M⁻¹(τ − C q̇ − G − d), integrated by
/// [`Rk4`] at a fixed step with τ and d held. Its motors do not clamp. Every buffer is sized once,
/// so stepping allocates nothing.
#[derive(Debug)]
pub struct AnalyticPlant {
    model: Box<dyn NominalModel>,
    dt: f64,
    q: DVector<f64>,
    qd: DVector<f64>,
    rk4: Rk4,
}

impl AnalyticPlant {
    /// A plant with the physics of `model` and step `dt` (s), at rest at q = 0.
    pub fn new(model: Box<dyn NominalModel>, dt: f64) -> Self {
        let n = model.dof();
        AnalyticPlant {
            model,
            dt,
            q: DVector::zeros(n),
            qd: DVector::zeros(n),
            rk4: Rk4::new(n),
        }
    }
}

impl Plant for AnalyticPlant {
    fn dof(&self) -> usize {
        self.q.len()
    }

    fn dt(&self) -> f64 {
        self.dt
    }

    fn reset(&mut self, q: &[f64], qd: &[f64]) -> Result<(), StepError> {
        self.q.copy_from_slice(q);
        self.qd.copy_from_slice(qd);
        Ok(())
    }

    fn state(&self) -> (&[f64], &[f64]) {
        (self.q.as_slice(), self.qd.as_slice())
    }

    fn step(&mut self, tau: &[f64], d: &[f64]) -> Result<(), StepError> {
        let finite = self.rk4.step(
            self.model.as_mut(),
            &mut self.q,
            &mut self.qd,
            tau,
            d,
            self.dt,
        );
        if finite {
            Ok(())
        } else {
            Err(StepError::NonFinite)
        }
    }
}

/// An analytic arm as a plant factory: each plant an [`AnalyticPlant`] with its own copy of the
/// model, and the model's own inverse dynamics for the d̂ check.
#[derive(Debug)]
pub struct AnalyticArm {
    /// The physics; copied for each plant ([`NominalModel::try_clone_box`]).
    model: std::sync::Mutex<Box<dyn NominalModel>>,
    info: ArmInfo,
}

/// The simulator an analytic arm names.
fn analytic_simulator() -> Simulator {
    Simulator {
        name: "mj_ilc RK4".into(),
        version: env!("CARGO_PKG_VERSION").into(),
    }
}

impl AnalyticArm {
    /// The paper's closed-form two-link arm `arm` (or any of its variants) with step `dt`, s:
    /// two hinges `q1`, `q2`, unlimited, no chain description (the scenario's nominal model is
    /// then the closed form).
    pub fn two_link(arm: TwoLinkArm, dt: f64) -> AnalyticArm {
        let joint = |name: &str| JointInfo {
            name: name.into(),
            kind: JointKind::Hinge,
            range: None,
            torque_limit: TorqueLimit {
                range: None,
                source: LimitSource::None,
            },
            drive: DriveKind::Direct,
            actuators: Vec::new(),
        };
        AnalyticArm {
            model: std::sync::Mutex::new(Box::new(arm)),
            info: ArmInfo {
                name: format!(
                    "analytic:two_link(m1 = {}, m2 = {}, l1 = {}, l2 = {})",
                    arm.m1, arm.m2, arm.l1, arm.l2
                ),
                sha256: None,
                selection: None,
                simulator: analytic_simulator(),
                dt,
                joints: vec![joint("q1"), joint("q2")],
                chain: None,
                keyframes: Vec::new(),
                load_warning: None,
            },
        }
    }

    /// The rigid-body model of `chain` (named `name`) with step `dt`, s. Its motors do not clamp;
    /// the chain's torque ranges are reported as its limits for the controller to take.
    ///
    /// # Errors
    /// The chain is not a valid description.
    pub fn from_chain(
        chain: ChainDescription,
        name: &str,
        dt: f64,
    ) -> Result<AnalyticArm, ChainError> {
        let model = RigidBodyModel::new(&chain)?;
        let joints = chain
            .bodies
            .iter()
            .filter_map(|b| b.joint.as_ref())
            .enumerate()
            .map(|(j, joint)| JointInfo {
                name: format!("{} joint {}", name, j + 1),
                kind: joint.kind,
                range: None,
                torque_limit: TorqueLimit {
                    range: joint.torque_range,
                    source: if joint.torque_range.is_some() {
                        LimitSource::Description
                    } else {
                        LimitSource::None
                    },
                },
                drive: DriveKind::Direct,
                actuators: Vec::new(),
            })
            .collect();
        Ok(AnalyticArm {
            model: std::sync::Mutex::new(Box::new(model)),
            info: ArmInfo {
                name: name.into(),
                sha256: None,
                selection: None,
                simulator: analytic_simulator(),
                dt,
                joints,
                chain: Some(chain),
                keyframes: Vec::new(),
                load_warning: None,
            },
        })
    }

    /// An independent copy of the model.
    fn copy(&self) -> Result<Box<dyn NominalModel>, PlantError> {
        self.model
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .try_clone_box()
            .ok_or_else(|| self.unsupported("copies of its model"))
    }
}

impl PlantFactory for AnalyticArm {
    fn info(&self) -> &ArmInfo {
        &self.info
    }

    fn plant(&self, options: PlantOptions) -> Result<Box<dyn Plant>, PlantError> {
        if options.servos {
            return Err(self.unsupported("position servos (learning.output \"reference\")"));
        }
        Ok(Box::new(AnalyticPlant::new(self.copy()?, self.info.dt)))
    }

    fn inverse_dynamics(&self) -> Result<Box<dyn InverseDynamics>, PlantError> {
        let model = self.copy()?;
        let n = model.dof();
        Ok(Box::new(ModelInverse {
            model,
            q: DVector::zeros(n),
            qd: DVector::zeros(n),
            qdd: DVector::zeros(n),
            mass: DMatrix::zeros(n, n),
            force: DVector::zeros(n),
            inertial: DVector::zeros(n),
            gravity: DVector::zeros(n),
        }))
    }
}

/// A model's inverse dynamics: M q̈ + C q̇ + G.
#[derive(Debug)]
struct ModelInverse {
    model: Box<dyn NominalModel>,
    q: DVector<f64>,
    qd: DVector<f64>,
    qdd: DVector<f64>,
    mass: DMatrix<f64>,
    force: DVector<f64>,
    inertial: DVector<f64>,
    gravity: DVector<f64>,
}

impl InverseDynamics for ModelInverse {
    fn force(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        out: &mut [f64],
    ) -> Result<(), StepError> {
        self.q.copy_from_slice(q);
        self.qd.copy_from_slice(qd);
        self.qdd.copy_from_slice(qdd);
        self.model.inertial_force(
            &self.q,
            &self.qd,
            &self.qdd,
            &mut self.mass,
            &mut self.force,
            &mut self.inertial,
        );
        self.model.gravity(&self.q, &mut self.gravity);
        for (j, o) in out.iter_mut().enumerate() {
            *o = self.inertial[j] + self.gravity[j];
        }
        Ok(())
    }
}
