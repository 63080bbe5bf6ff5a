//! The MuJoCo plant: torque through the actuators, the disturbance through `qfrc_applied`; and
//! what MuJoCo offers beside it (its inverse dynamics, its bare stepping loop).

use std::sync::Arc;

use super::arm_check::{ArmError, ModelError};
use super::boundary::{BareLoop, InverseDynamics, Plant, PlantWarning, StepError};
use super::drive::{drive_chain, Drive, DrivenChain};
use crate::mujoco::{Data, Model, MujocoError, Warning};

/// The MuJoCo arm. Holds its [`Model`] through an [`Arc`], so a plant can be stored, boxed and
/// sent to another thread, and many plants share one model.
#[derive(Debug)]
pub struct MujocoPlant {
    data: Data,
    driven: Arc<DrivenChain>,
    /// Clamp the torque of joints driven through `qfrc_applied` at their limits.
    clamp: bool,
    /// The servo of each chain joint, (actuator, gear), for a plant that tracks references.
    servos: Option<Vec<(usize, f64)>>,
    /// The chain's q and q̇, copied out of the state after each step.
    q: Vec<f64>,
    qd: Vec<f64>,
}

impl MujocoPlant {
    /// A plant stepping `model` with every joint driven, which must be an arm
    /// ([`super::check_arm_model`]); its actuators are handed to the controller on a copy of the
    /// model if they need to be.
    ///
    /// # Errors
    /// `model` does not pass [`super::check_arm_model`], or MuJoCo cannot allocate its state.
    pub fn new(model: Arc<Model>) -> Result<Self, ModelError> {
        let driven =
            drive_chain(&model, None, &std::collections::HashMap::new()).map_err(|problems| {
                ModelError::NotAnArm {
                    path: "the model".into(),
                    reason: ArmError { problems },
                }
            })?;
        let model = if driven.make_motor.is_empty() && driven.switch_off.is_empty() {
            model
        } else {
            let mut copy = model.try_clone()?;
            driven.apply(&mut copy);
            Arc::new(copy)
        };
        Ok(Self::of_checked(model, Arc::new(driven), true)?)
    }

    /// A plant stepping `model`, on which `driven` has been applied; `clamp`: the joints driven
    /// through `qfrc_applied` are clamped at their limits.
    pub(super) fn of_checked(
        model: Arc<Model>,
        driven: Arc<DrivenChain>,
        clamp: bool,
    ) -> Result<Self, MujocoError> {
        let n = driven.joints.len();
        let mut plant = MujocoPlant {
            data: Data::try_new(model)?,
            driven,
            clamp,
            servos: None,
            q: vec![0.0; n],
            qd: vec![0.0; n],
        };
        plant.read_state();
        Ok(plant)
    }

    /// A plant stepping `model` as published, its servos `servos` (one per chain joint of
    /// `driven`, (actuator, gear)) tracking the references of [`Plant::step_reference`].
    pub(super) fn with_servos(
        model: Arc<Model>,
        driven: Arc<DrivenChain>,
        servos: Vec<(usize, f64)>,
    ) -> Result<Self, MujocoError> {
        let mut plant = Self::of_checked(model, driven, false)?;
        plant.servos = Some(servos);
        Ok(plant)
    }

    fn read_state(&mut self) {
        let (qpos, qvel) = (self.data.qpos(), self.data.qvel());
        for (k, j) in self.driven.joints.iter().enumerate() {
            self.q[k] = qpos[j.qpos];
            self.qd[k] = qvel[j.dof];
        }
    }

    /// Writes the torque `tau` and the disturbance `d` of the chain's joints into the state.
    fn set_inputs(&mut self, tau: &[f64], d: &[f64]) {
        for (k, j) in self.driven.joints.iter().enumerate() {
            // Eq. (1) puts d on the torque side, τ = M q̈ + C q̇ + G + d, so the arm feels −d.
            match j.drive {
                Drive::Actuator(a) => {
                    self.data.ctrl_mut()[a] = tau[k];
                    self.data.qfrc_applied_mut()[j.dof] = -d[k];
                }
                Drive::Applied => {
                    let tau = match j.limit.range {
                        Some([lo, hi]) if self.clamp => tau[k].clamp(lo, hi),
                        _ => tau[k],
                    };
                    self.data.qfrc_applied_mut()[j.dof] = tau - d[k];
                }
            }
        }
    }

    /// After a step: the chain's state read, and an instability or a non-finite state made
    /// an error.
    fn after_step(&mut self) -> Result<(), StepError> {
        self.read_state();
        if let Some(w) = self.data.warnings().first_instability() {
            return Err(StepError::Unstable {
                simulator: "MuJoCo".into(),
                warning: w.name().into(),
            });
        }
        if self
            .data
            .qpos()
            .iter()
            .chain(self.data.qvel())
            .all(|x| x.is_finite())
        {
            Ok(())
        } else {
            Err(StepError::NonFinite)
        }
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
        self.set_inputs(tau, d);
        self.data.forward().map_err(stopped)?;
        Ok(self.data.qacc())
    }
}

impl Plant for MujocoPlant {
    fn dof(&self) -> usize {
        self.driven.joints.len()
    }

    fn dt(&self) -> f64 {
        self.data.model().timestep()
    }

    fn reset(&mut self, q: &[f64], qd: &[f64]) -> Result<(), StepError> {
        self.data.reset();
        for (k, j) in self.driven.joints.iter().enumerate() {
            self.data.qpos_mut()[j.qpos] = q[k];
            self.data.qvel_mut()[j.dof] = qd[k];
        }
        self.read_state();
        Ok(())
    }

    fn state(&self) -> (&[f64], &[f64]) {
        (&self.q, &self.qd)
    }

    fn takes_references(&self) -> bool {
        self.servos.is_some()
    }

    fn step_reference(&mut self, q_ref: &[f64], d: &[f64]) -> Result<(), StepError> {
        let Some(servos) = &self.servos else {
            return Err(StepError::Simulator {
                simulator: "MuJoCo".into(),
                message: "this plant's servos are switched off: it takes torques".into(),
            });
        };
        for (k, (j, &(a, gear))) in self.driven.joints.iter().zip(servos).enumerate() {
            // A position servo drives its length, gear × q, to its control.
            self.data.ctrl_mut()[a] = gear * q_ref[k];
            self.data.qfrc_applied_mut()[j.dof] = -d[k];
        }
        self.data.step().map_err(stopped)?;
        self.after_step()
    }

    fn step(&mut self, tau: &[f64], d: &[f64]) -> Result<(), StepError> {
        if self.servos.is_some() {
            return Err(StepError::Simulator {
                simulator: "MuJoCo".into(),
                message: "this plant's servos track references: it takes q_ref, not torques".into(),
            });
        }
        self.set_inputs(tau, d);
        self.data.step().map_err(stopped)?;
        self.after_step()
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
    driven: Arc<DrivenChain>,
}

impl MujocoInverse {
    pub(super) fn new(model: Arc<Model>, driven: Arc<DrivenChain>) -> Result<Self, MujocoError> {
        Ok(MujocoInverse {
            data: Data::try_new(model)?,
            driven,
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
        // Joints outside the chain stay where the last reset left them (at rest at qpos0).
        for (k, j) in self.driven.joints.iter().enumerate() {
            self.data.qpos_mut()[j.qpos] = q[k];
            self.data.qvel_mut()[j.dof] = qd[k];
            self.data.qacc_mut()[j.dof] = qdd[k];
        }
        if let Err(e) = self.data.inverse() {
            // Usable again for the next call, which sets all that mj_inverse reads.
            self.data.reset();
            return Err(stopped(e));
        }
        let f = self.data.qfrc_inverse();
        for (k, j) in self.driven.joints.iter().enumerate() {
            out[k] = f[j.dof];
        }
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
