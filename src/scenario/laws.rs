//! Where each law a scenario can name becomes a controller's parts: the feedback form, the
//! feed-forward and the [`LearningLaw`] (each law's own code is one file of
//! [`crate::control::laws`]).

use nalgebra::DVector;

use super::error::InvalidValue;
use super::learning::{Law, NormOptimalSpec};
use super::spec::GainsSpec;
use crate::control::{
    FeedbackForm, FeedbackGains, FeedbackLaw, Feedforward, InverseModelLaw, LearningLaw,
    NoLearning, NormOptimalLaw, NormOptimalWeights, PaperLaw,
};
use crate::dynamics::NominalModel;
use crate::trajectory::Trajectory;

/// What a law makes of the controller: law (16) or the PD loop with its gains, where the
/// feed-forward comes from, and the learning law.
#[derive(Debug)]
pub(super) struct LawParts {
    pub(super) feedback: FeedbackLaw,
    pub(super) feedforward: Feedforward,
    pub(super) law: Box<dyn LearningLaw>,
}

/// The scenario's gains for `n` joints.
struct Gains {
    kv: Vec<f64>,
    kp: Vec<f64>,
    sigma: Vec<f64>,
    eta: Vec<f64>,
}

impl Gains {
    fn resolve(spec: &GainsSpec, n: usize) -> Result<Gains, InvalidValue> {
        let [kv, kp, sigma, eta] = spec.each().map(|(key, g)| g.resolve(key, n));
        Ok(Gains {
            kv: kv?,
            kp: kp?,
            sigma: sigma?,
            eta: eta?,
        })
    }

    fn feedback(&self, form: FeedbackForm) -> FeedbackLaw {
        FeedbackLaw::new(
            form,
            FeedbackGains {
                kv: DVector::from_vec(self.kv.clone()),
                kp: DVector::from_vec(self.kp.clone()),
            },
        )
    }

    fn paper(&self) -> Box<dyn LearningLaw> {
        Box::new(PaperLaw {
            eta: DVector::from_vec(self.eta.clone()),
            sigma: DVector::from_vec(self.sigma.clone()),
        })
    }
}

/// The parts of `law` with `gains` for the controller's `nominal` model along `trajectory`
/// every `dt` s.
///
/// # Errors
/// A gain or weight array that does not fit the model's n; a model the law cannot use.
pub(super) fn law_parts(
    law: &Law,
    gains: &GainsSpec,
    nominal: &dyn NominalModel,
    trajectory: &Trajectory,
    dt: f64,
) -> Result<LawParts, InvalidValue> {
    let g = Gains::resolve(gains, nominal.dof())?;
    let parts = |form, feedforward, law| LawParts {
        feedback: g.feedback(form),
        feedforward,
        law,
    };
    use FeedbackForm::{ModelBased, Pd};
    use Feedforward::{Learned, NominalGravity};
    Ok(match law {
        Law::Paper => parts(ModelBased, Learned, g.paper()),
        Law::Arimoto => parts(Pd, Learned, g.paper()),
        Law::InverseModel { gamma } => {
            let (kv, kp) = (
                DVector::from_vec(g.kv.clone()),
                DVector::from_vec(g.kp.clone()),
            );
            parts(
                ModelBased,
                Learned,
                Box::new(InverseModelLaw::new(*gamma, kv, kp)),
            )
        }
        Law::FeedbackOnly => parts(ModelBased, Learned, Box::new(NoLearning)),
        Law::ComputedTorque => parts(ModelBased, NominalGravity, Box::new(NoLearning)),
        Law::NormOptimal(spec) => {
            let law = norm_optimal(spec, &g, nominal, trajectory, dt)?;
            parts(ModelBased, Learned, Box::new(law))
        }
    })
}

fn norm_optimal(
    spec: &NormOptimalSpec,
    g: &Gains,
    nominal: &dyn NominalModel,
    trajectory: &Trajectory,
    dt: f64,
) -> Result<NormOptimalLaw, InvalidValue> {
    let n = nominal.dof();
    let weights = NormOptimalWeights {
        q: spec.q.resolve("learning.norm_optimal.q", n)?,
        r: spec.r.resolve("learning.norm_optimal.r", n)?,
        s: spec.s.resolve("learning.norm_optimal.s", n)?,
        s_robust: spec.s_robust.resolve("learning.norm_optimal.s_robust", n)?,
        mismatch_limit: spec.mismatch_limit,
    };
    NormOptimalLaw::new(
        g.feedback(FeedbackForm::ModelBased),
        nominal,
        trajectory.clone(),
        dt,
        weights,
    )
    .map_err(|e| InvalidValue {
        key: "learning.law".into(),
        value: "norm_optimal".into(),
        expected: format!("a law other than norm_optimal for this nominal model: {e}"),
    })
}
