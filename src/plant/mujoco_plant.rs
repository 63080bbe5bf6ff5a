//! The MuJoCo plant: torque through the actuators, the disturbance through `qfrc_applied`; and
//! what MuJoCo offers beside it (its inverse dynamics, its bare stepping loop).

use std::sync::Arc;

use super::arm_check::{check_arm_model, ModelError};
use super::boundary::{BareLoop, InverseDynamics, Plant, PlantWarning, StepError};
use crate::mujoco::{Data, Model, MujocoError, Warning};

/// The MuJoCo arm. Holds its [`Model`] through an [`Arc`], so a plant can be stored, boxed and
/// sent to another thread, and many plants share one model.
#[derive(Debug)]
pub struct MujocoPlant {
    data: Data,
}

impl MujocoPlant {
    /// A plant stepping `model`, which must be an arm ([`check_arm_model`]).
    ///
    /// # Errors
    /// `model` does not pass [`check_arm_model`], or MuJoCo cannot allocate its state.
    pub fn new(model: Arc<Model>) -> Result<Self, ModelError> {
        check_arm_model(&model).map_err(|reason| ModelError::NotAnArm {
            path: "the model".into(),
            reason,
        })?;
        Ok(Self::of_checked(model)?)
    }

    /// A plant stepping `model`, which the caller has checked.
    pub(super) fn of_checked(model: Arc<Model>) -> Result<Self, MujocoError> {
        Ok(MujocoPlant {
            data: Data::try_new(model)?,
        })
    }

    /// The MuJoCo state, for checks that need more than q and q̇.
    pub fn data(&self) -> &Data {
        &self.data
    }

    /// MuJoCo's q̈ at the current state for torque `tau` and disturbance `d` (N·m), by `mj_forward`
    /// without stepping, rad/s².
    ///
    /// # Errors
    /// MuJoCo stopped with an error; the plant must be reset before it is used again.
    pub fn forward_acceleration(&mut self, tau: &[f64], d: &[f64]) -> Result<&[f64], StepError> {
        self.data.ctrl_mut().copy_from_slice(tau);
        self.set_disturbance(d);
        self.data.forward().map_err(stopped)?;
        Ok(self.data.qacc())
    }

    fn set_disturbance(&mut self, d: &[f64]) {
        // Eq. (1) puts d on the torque side, τ = M q̈ + C q̇ + G + d, so the arm feels −d.
        for (applied, d) in self.data.qfrc_applied_mut().iter_mut().zip(d) {
            *applied = -d;
        }
    }
}

impl Plant for MujocoPlant {
    fn dof(&self) -> usize {
        self.data.model().nv()
    }

    fn dt(&self) -> f64 {
        self.data.model().timestep()
    }

    fn reset(&mut self, q: &[f64], qd: &[f64]) -> Result<(), StepError> {
        self.data.reset();
        self.data.qpos_mut().copy_from_slice(q);
        self.data.qvel_mut().copy_from_slice(qd);
        Ok(())
    }

    fn state(&self) -> (&[f64], &[f64]) {
        (self.data.qpos(), self.data.qvel())
    }

    fn step(&mut self, tau: &[f64], d: &[f64]) -> Result<(), StepError> {
        self.data.ctrl_mut().copy_from_slice(tau);
        self.set_disturbance(d);
        self.data.step().map_err(stopped)?;
        if let Some(w) = self.data.warnings().first_instability() {
            return Err(StepError::Unstable {
                simulator: "MuJoCo".into(),
                warning: w.name().into(),
            });
        }
        let (q, qd) = self.state();
        if q.iter().chain(qd).all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(StepError::NonFinite)
        }
    }

    fn warnings(&self) -> Vec<PlantWarning> {
        Warning::ALL
            .iter()
            .zip(self.data.warnings().0)
            .filter(|(_, n)| *n > 0)
            .map(|(w, count)| PlantWarning {
                name: w.name().into(),
                count,
            })
            .collect()
    }
}

/// MuJoCo's inverse dynamics (`mj_inverse`), with a state of its own.
#[derive(Debug)]
pub(super) struct MujocoInverse {
    data: Data,
}

impl MujocoInverse {
    pub(super) fn new(model: Arc<Model>) -> Result<Self, MujocoError> {
        Ok(MujocoInverse {
            data: Data::try_new(model)?,
        })
    }
}

impl InverseDynamics for MujocoInverse {
    fn force(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        out: &mut [f64],
    ) -> Result<(), StepError> {
        self.data.qpos_mut().copy_from_slice(q);
        self.data.qvel_mut().copy_from_slice(qd);
        self.data.qacc_mut().copy_from_slice(qdd);
        if let Err(e) = self.data.inverse() {
            // Usable again for the next call, which sets all that mj_inverse reads.
            self.data.reset();
            return Err(stopped(e));
        }
        out.copy_from_slice(self.data.qfrc_inverse());
        Ok(())
    }
}

/// `mj_step` on the model with the inputs the loop writes (ctrl and qfrc_applied) set once and
/// nothing read back: what MuJoCo alone costs.
#[derive(Debug)]
pub(super) struct MujocoBareLoop {
    data: Data,
}

impl MujocoBareLoop {
    pub(super) fn new(model: Arc<Model>) -> Result<Self, MujocoError> {
        Ok(MujocoBareLoop {
            data: Data::try_new(model)?,
        })
    }
}

impl BareLoop for MujocoBareLoop {
    fn run(&mut self, iterations: usize, steps: usize) {
        for _ in 0..iterations {
            self.data.reset();
            self.data.ctrl_mut().fill(0.0);
            self.data.qfrc_applied_mut().fill(0.0);
            for _ in 0..steps {
                if self.data.step().is_err() {
                    // The co-simulation on this model fails too, and says why.
                    return;
                }
            }
        }
        std::hint::black_box(self.data.qpos());
    }
}

/// MuJoCo's error `e` in a step, as the plant layer says it.
fn stopped(e: MujocoError) -> StepError {
    let message = match e {
        MujocoError::Engine { .. } => e
            .to_string()
            .trim_start_matches("MuJoCo stopped: ")
            .to_string(),
        other => other.to_string(),
    };
    StepError::Simulator {
        simulator: "MuJoCo".into(),
        message,
    }
}
