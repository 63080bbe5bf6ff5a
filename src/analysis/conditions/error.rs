//! Why the conditions cannot be assessed.

use crate::scenario::{InvalidValue, NominalError};

/// What a margin may be, for messages.
pub(super) const MARGIN_EXPECTED: &str = "a finite number >= 0 (rad for hinges, m for slides)";

/// Why the conditions cannot be assessed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ConditionsError {
    /// An option is out of range.
    #[error("option {option} = {value}: expected {expected}")]
    BadOption {
        /// The option's name, as the field of [`super::Options`], e.g. `l_m_paper`.
        option: &'static str,
        /// The offending value, as given.
        value: String,
        /// What is allowed.
        expected: String,
    },
    /// The scenario is invalid.
    #[error("scenario: {0}")]
    BadScenario(#[from] InvalidValue),
    /// [`super::assess`] computes the closed form of the paper's two-link model only.
    #[error("conditions: {reason}")]
    NotTwoLink {
        /// What the scenario has instead.
        reason: String,
    },
    /// kv or σ is given per joint: the Theorem takes Kv = kv I and a scalar σ (see [`super::Gains`]).
    #[error(
        "conditions: {key} = {values:?}: the Theorem takes Kv = kv·I and a scalar σ, expected \
         one number (η may be per joint: λmax(η) is its largest entry)"
    )]
    PerJointGain {
        /// The gain's key, `gains.kv` or `gains.sigma`.
        key: &'static str,
        /// Its values, one per joint.
        values: Vec<f64>,
    },
    /// The controller's nominal model could not be built.
    #[error(transparent)]
    Nominal(#[from] NominalError),
    /// A region that is not a box of finite ranges.
    #[error("conditions: region: {problem}")]
    BadRegion {
        /// What is wrong.
        problem: String,
    },
    /// A piece has another number of joints than the model.
    #[error("conditions: {what} has {got} joint(s), the nominal model {expected}")]
    DofMismatch {
        /// The piece, e.g. `the box`.
        what: &'static str,
        /// The model's n.
        expected: usize,
        /// The piece's n.
        got: usize,
    },
    /// The numerical route would take far too long for this arm and trajectory; refused before
    /// any work.
    #[error(
        "conditions: the numerical route for {joints} joints over {evaluations} configurations \
         ({trajectory} samples of q_d(t) and {samples} of the box) is beyond what it can do in \
         minutes: {advice}"
    )]
    TooLarge {
        /// The model's n.
        joints: usize,
        /// Configurations it would evaluate.
        evaluations: usize,
        /// Of them, the trajectory's samples.
        trajectory: usize,
        /// Of them, the box's Latin-hypercube points.
        samples: usize,
        /// What the user can do.
        advice: String,
    },
    /// The nominal model gives a non-finite M, G or derivative.
    #[error(
        "conditions: the nominal model's M, G or their derivatives are not finite at q = {q:?}"
    )]
    NotFinite {
        /// The configuration, rad or m per joint.
        q: Vec<f64>,
    },
}

/// An option out of range.
pub(super) fn bad_option(
    option: &'static str,
    value: impl ToString,
    expected: &str,
) -> ConditionsError {
    ConditionsError::BadOption {
        option,
        value: value.to_string(),
        expected: expected.to_string(),
    }
}
