//! The controller's nominal model: what law (16) and the learning laws know of the arm.
//!
//! Pure mathematics on nalgebra; nothing here knows the simulator, so the simulator can be checked
//! against it and a controller can hold a model that differs from the plant (or run without MuJoCo
//! at all). Two implementations of [`NominalModel`]: the paper's closed-form two-link arm
//! ([`TwoLinkArm`], the verified special case) and a rigid-body model of any serial chain
//! ([`RigidBodyModel`], from a [`ChainDescription`]). Beside them, the numerics every layer above
//! shares: the RK4 step of a model ([`Rk4`]) and the linearisation of any step map along a
//! trajectory ([`LtvSystem`]).

mod chain;
mod linearised;
mod nominal;
mod rigid_body;
mod rk4;
mod spatial;
mod two_link;

pub use chain::{
    BodyDescription, ChainDescription, ChainError, JointDescription, JointKind, INERTIA_TOLERANCE,
    MAX_CHAIN_BYTES, UNIT_TOLERANCE,
};
pub use linearised::{LinearisationError, LtvSystem, Output, PointAt, StepMap};
pub use nominal::NominalModel;
pub use rigid_body::{
    link_inertial, DynamicsError, LinkFrame, RigidBodyModel, LINK_PARAMETERS, LINK_PARAMETER_NAMES,
};
pub use rk4::Rk4;
pub use two_link::TwoLinkArm;
