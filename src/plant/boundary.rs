//! The simulator boundary as types: a [`Plant`] the loop steps, the [`PlantFactory`] a loaded arm
//! is, and what a factory may offer besides plants (inverse dynamics, a bare stepping loop).
//! Nothing here names a simulator: MuJoCo, the analytic RK4 arm and any other plant meet the
//! layers above through these.

use super::ArmInfo;

/// Why a plant step (or reset) failed; the run stops there.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StepError {
    /// The state became non-finite.
    #[error("the state became non-finite")]
    NonFinite,
    /// The simulator stopped with an error of its own (MuJoCo's stack overflowing, say); its
    /// state is lost, so the run cannot go on.
    #[error("{simulator} stopped: {message}")]
    Simulator {
        /// The simulator, e.g. `MuJoCo`.
        simulator: String,
        /// Its message, with a hint where one helps.
        message: String,
    },
    /// The simulator flagged an instability (MuJoCo then resets its state, so the run cannot go
    /// on).
    #[error("{simulator} raised {warning} (the simulation became unstable)")]
    Unstable {
        /// The simulator, e.g. `MuJoCo`.
        simulator: String,
        /// Its name of the warning, e.g. `mjWARN_BADQACC`.
        warning: String,
    },
    /// The plant stopped answering (a plant in another process closed its connection, answered
    /// too late or in a form the tool cannot read, or reported an error). This is not a
    /// divergence: the run failed, and nothing of it is a result.
    #[error("{0}")]
    Lost(#[from] PlantLost),
}

/// A plant that stopped answering: where it was and what happened, in one line.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct PlantLost {
    /// What happened, naming the plant's address and the step, e.g. `plant unix:/tmp/arm.sock
    /// closed the connection at step 312 of iteration 4`.
    pub message: String,
}

/// A warning a plant raised that did not stop it, and how many times.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlantWarning {
    /// The simulator's name of the warning, e.g. `mjWARN_CONTACTFULL`.
    pub name: String,
    /// How many times it was raised since the last reset.
    pub count: u32,
}

impl serde::Serialize for PlantWarning {
    /// As `[name, count]`, the form `summary.json` has always written.
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        (&self.name, self.count).serialize(s)
    }
}

/// An n-joint arm that can be reset, read and stepped. Slices have length [`Plant::dof`]; a
/// wrong length is a programming error and may panic.
///
/// The torque τ and the disturbance d of Eq. (1) are held constant over one step (a zero-order
/// hold at the control period), so any two plants can be compared sample for sample.
pub trait Plant: Send {
    /// The number of joints n.
    fn dof(&self) -> usize;

    /// The step, s.
    fn dt(&self) -> f64;

    /// Puts the arm at joint positions `q` (rad, or m for slide joints) and velocities `qd`, at
    /// time 0, and clears its warnings.
    ///
    /// # Errors
    /// The plant cannot be put there (a state it refuses); the run stops.
    fn reset(&mut self, q: &[f64], qd: &[f64]) -> Result<(), StepError>;

    /// Joint positions (rad) and velocities (rad/s).
    fn state(&self) -> (&[f64], &[f64]);

    /// Advances by one step with actuator torque `tau` (N·m) and the disturbance `d` of Eq. (1)
    /// (N·m, felt by the arm as −d), both held over the step.
    ///
    /// # Errors
    /// The state became non-finite, or the simulator flagged an instability; the run stops.
    fn step(&mut self, tau: &[f64], d: &[f64]) -> Result<(), StepError>;

    /// Advances by one step with the position reference `q_ref` (rad, or m) for the arm's own
    /// servos to track, and the disturbance `d` (N·m, felt as −d), both held over the step: a
    /// plant made with [`PlantOptions::servos`].
    ///
    /// # Errors
    /// As [`Plant::step`]; a plant without servos refuses every reference.
    fn step_reference(&mut self, q_ref: &[f64], d: &[f64]) -> Result<(), StepError> {
        let _ = (q_ref, d);
        Err(StepError::Simulator {
            simulator: "the plant".into(),
            message: "it takes torques, not position references (made without servos)".into(),
        })
    }

    /// Whether the plant's own servos track references ([`Plant::step_reference`]) rather
    /// than taking torques.
    fn takes_references(&self) -> bool {
        false
    }

    /// Warnings the plant raised since the last reset that did not stop it.
    fn warnings(&self) -> Vec<PlantWarning> {
        Vec::new()
    }
}

/// How a plant is built from its arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlantOptions {
    /// The arm's motors clamp at their torque limits ([`super::TorqueLimit`]); `false` is the
    /// same arm with unlimited motors (the paper's).
    pub motor_limits: bool,
    /// The arm's own position servos are left on, as published, and track the reference the
    /// controller sends ([`Plant::step_reference`]); `false`: the controller's torque drives
    /// the joints.
    pub servos: bool,
}

impl Default for PlantOptions {
    fn default() -> Self {
        PlantOptions {
            motor_limits: true,
            servos: false,
        }
    }
}

/// The generalised force that gives an acceleration: the plant's own inverse dynamics, which
/// the d̂ check measures the learned torque against.
pub trait InverseDynamics: Send {
    /// The force, N·m (N on a slide joint), that gives `qdd` at (`q`, `qd`) with no
    /// disturbance: M q̈ + C q̇ + G plus the plant's passive and friction forces, into `out`.
    ///
    /// # Errors
    /// The simulator stopped with an error of its own.
    fn force(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        out: &mut [f64],
    ) -> Result<(), StepError>;
}

/// The simulator stepping alone, for benchmarks: what one step costs with no controller.
pub trait BareLoop: Send {
    /// `iterations` resets, each followed by `steps` steps with zero inputs, nothing read back.
    fn run(&mut self, iterations: usize, steps: usize);
}

/// Why a plant, or something a factory offers, could not be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlantError {
    /// The plant does not offer it.
    #[error("{arm}: the plant does not offer {capability}")]
    Unsupported {
        /// The arm's name.
        arm: String,
        /// What was asked for, e.g. `inverse dynamics`.
        capability: &'static str,
    },
    /// The plant is not the arm the scenario describes: a plant in another process that
    /// answers with another number of joints or protocol, or refuses the arm.
    #[error("{arm}: {what}")]
    Mismatch {
        /// The arm's name (a socket plant's address).
        arm: String,
        /// How it differs.
        what: String,
    },
    /// The plant could not be reached, or stopped answering before the run began.
    #[error("{0}")]
    Lost(#[from] PlantLost),
    /// The simulator could not make it (e.g. out of memory).
    #[error("{arm}: {source}")]
    Simulator {
        /// The arm's name.
        arm: String,
        /// The simulator's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}

/// A loaded arm: its plain-data description, and plants made from it (as many as the runs
/// need, on any thread). Loading an arm is done once; every study, analysis and sweep then takes
/// the factory, so each runs on any plant.
pub trait PlantFactory: Send + Sync + std::fmt::Debug {
    /// What the arm is: joints, ranges, limits, chain, keyframes, provenance.
    fn info(&self) -> &ArmInfo;

    /// A new plant at rest.
    ///
    /// # Errors
    /// The simulator could not make it.
    fn plant(&self, options: PlantOptions) -> Result<Box<dyn Plant>, PlantError>;

    /// The plant's own inverse dynamics, if it offers them.
    ///
    /// # Errors
    /// [`PlantError::Unsupported`] for a plant without them; the simulator could not make them.
    fn inverse_dynamics(&self) -> Result<Box<dyn InverseDynamics>, PlantError> {
        Err(self.unsupported("inverse dynamics"))
    }

    /// The simulator stepping alone, if it can be measured so.
    ///
    /// # Errors
    /// [`PlantError::Unsupported`] for a plant without one.
    fn bare_loop(&self) -> Result<Box<dyn BareLoop>, PlantError> {
        Err(self.unsupported("a bare stepping loop"))
    }

    /// The compiled MuJoCo model, for what only MuJoCo can do with it (draw the arm); `None` for
    /// a plant that is not MuJoCo's.
    fn mujoco_model(&self) -> Option<&std::sync::Arc<crate::mujoco::Model>> {
        None
    }

    /// The simulator's whole configuration for the chain's `q`: the other joints (a gripper's)
    /// at their reference pose. `None` where `q` is the whole configuration already.
    fn whole_configuration(&self, q: &[f64]) -> Option<Vec<f64>> {
        let _ = q;
        None
    }

    /// The error of a capability this plant does not offer.
    fn unsupported(&self, capability: &'static str) -> PlantError {
        PlantError::Unsupported {
            arm: self.info().name.clone(),
            capability,
        }
    }
}
