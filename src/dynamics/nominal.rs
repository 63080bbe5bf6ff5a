//! The [`NominalModel`] trait: M(q), C(q, q̇)q̇ and G(q) of an n-joint arm.

use nalgebra::{DMatrix, DVector};

/// The dynamics τ = M(q) q̈ + C(q, q̇) q̇ + G(q) of an n-joint serial arm, as the controller believes
/// them. Units: rad and N·m for hinge joints, m and N for slide joints.
///
/// Methods write into caller-owned buffers of the right size (n, or n × n) so that the control loop
/// allocates nothing per step; they take `&mut self` so an implementation may keep its own
/// workspace. Inputs have length [`NominalModel::dof`]; a wrong length is a programming error and
/// may panic.
pub trait NominalModel: Send + std::fmt::Debug {
    /// The number of joints n.
    fn dof(&self) -> usize;

    /// The joint-space inertia matrix M(q), n × n, symmetric positive definite.
    fn mass_matrix(&mut self, q: &DVector<f64>, out: &mut DMatrix<f64>);

    /// The Coriolis and centripetal force C(q, q̇) q̇ (plus the model's viscous joint damping, if it
    /// has any), n.
    fn coriolis_force(&mut self, q: &DVector<f64>, qd: &DVector<f64>, out: &mut DVector<f64>);

    /// The gravity force G(q), n.
    fn gravity(&mut self, q: &DVector<f64>, out: &mut DVector<f64>);

    /// The motors' torque limits [lower, upper] per joint (±∞ for a joint without), N·m or N;
    /// `None` if no joint is limited. The default: none.
    fn torque_limits(&self) -> Option<&[[f64; 2]]> {
        None
    }

    /// An independent copy of this model, for a law that runs the nominal loop on worker
    /// threads (the norm-optimal law linearises it every iteration); `None`, the default, for a
    /// model that cannot be copied, which such a law then refuses when it is built.
    fn try_clone_box(&self) -> Option<Box<dyn NominalModel>> {
        None
    }

    /// M(q) v + C(q, q̇) q̇ (with the damping of [`NominalModel::coriolis_force`]), n: the force
    /// that gives acceleration `v` without gravity, which law (16) needs at every step. `mass`
    /// (n × n) and `force` (n) are scratch buffers: this default fills them with M and C q̇; a
    /// model with a faster way (one Newton–Euler pass) may leave them alone.
    fn inertial_force(
        &mut self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        v: &DVector<f64>,
        mass: &mut DMatrix<f64>,
        force: &mut DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        self.mass_matrix(q, mass);
        self.coriolis_force(q, qd, force);
        out.gemv(1.0, mass, v, 0.0);
        for (o, f) in out.iter_mut().zip(force.iter()) {
            *o += f;
        }
    }
}

impl NominalModel for super::TwoLinkArm {
    fn dof(&self) -> usize {
        2
    }

    fn try_clone_box(&self) -> Option<Box<dyn NominalModel>> {
        Some(Box::new(*self))
    }

    fn mass_matrix(&mut self, q: &DVector<f64>, out: &mut DMatrix<f64>) {
        out.copy_from(&super::TwoLinkArm::mass_matrix(self, &two(q)));
    }

    fn coriolis_force(&mut self, q: &DVector<f64>, qd: &DVector<f64>, out: &mut DVector<f64>) {
        let qd2 = two(qd);
        out.copy_from(&(self.coriolis(&two(q), &qd2) * qd2));
    }

    fn gravity(&mut self, q: &DVector<f64>, out: &mut DVector<f64>) {
        out.copy_from(&super::TwoLinkArm::gravity(self, &two(q)));
    }
}

fn two(v: &DVector<f64>) -> nalgebra::Vector2<f64> {
    nalgebra::Vector2::new(v[0], v[1])
}
