//! Classical 4th-order Runge–Kutta on any [`NominalModel`], with the inputs held over the step.

use nalgebra::{Cholesky, DMatrix, DVector};

use super::NominalModel;

/// One RK4 step of q̈ = M⁻¹(τ − C q̇ − G − d) with τ and d held over the step, on a workspace
/// sized once for n joints, so stepping allocates nothing.
///
/// MuJoCo's `RK4` integrator uses the same Butcher tableau with the same held inputs, which is why
/// an arm stepped by this and one stepped by MuJoCo agree to rounding when their parameters agree.
#[derive(Debug, Clone)]
pub struct Rk4 {
    mass: DMatrix<f64>,
    force: DVector<f64>,
    gravity: DVector<f64>,
    stage_q: DVector<f64>,
    stage_v: DVector<f64>,
    v: [DVector<f64>; 4],
    a: [DVector<f64>; 4],
}

impl Rk4 {
    /// The workspace for `n` joints.
    pub fn new(n: usize) -> Self {
        let z = || DVector::zeros(n);
        Rk4 {
            mass: DMatrix::zeros(n, n),
            force: z(),
            gravity: z(),
            stage_q: z(),
            stage_v: z(),
            v: [z(), z(), z(), z()],
            a: [z(), z(), z(), z()],
        }
    }

    /// Advances (`q`, `qd`) by `h` s of `model`'s dynamics with actuator torque `tau` and the
    /// disturbance `d` of Eq. (1) (felt as −d), both held. Returns `false` if the new state is
    /// not finite (a singular M, possible only for non-physical parameters, gives NaN).
    pub fn step(
        &mut self,
        model: &mut dyn NominalModel,
        q: &mut DVector<f64>,
        qd: &mut DVector<f64>,
        tau: &[f64],
        d: &[f64],
        h: f64,
    ) -> bool {
        // Stage k is evaluated at q0 + c_k h v_{k-1}, v0 + c_k h a_{k-1} with c = (0, ½, ½, 1);
        // v_k is that stage's velocity, a_k its acceleration.
        let c = [0.0, h / 2.0, h / 2.0, h];
        for (k, ck) in c.into_iter().enumerate() {
            if k == 0 {
                self.stage_q.copy_from(q);
                self.stage_v.copy_from(qd);
            } else {
                for j in 0..q.len() {
                    self.stage_q[j] = q[j] + self.v[k - 1][j] * ck;
                    self.stage_v[j] = qd[j] + self.a[k - 1][j] * ck;
                }
            }
            self.v[k].copy_from(&self.stage_v);
            self.accel(model, k, tau, d);
        }
        for j in 0..q.len() {
            q[j] +=
                (self.v[0][j] + 2.0 * self.v[1][j] + 2.0 * self.v[2][j] + self.v[3][j]) * (h / 6.0);
            qd[j] +=
                (self.a[0][j] + 2.0 * self.a[1][j] + 2.0 * self.a[2][j] + self.a[3][j]) * (h / 6.0);
        }
        q.iter().chain(qd.iter()).all(|x| x.is_finite())
    }

    /// q̈ at (`stage_q`, `stage_v`) into `a[stage]`.
    fn accel(&mut self, model: &mut dyn NominalModel, stage: usize, tau: &[f64], d: &[f64]) {
        model.coriolis_force(&self.stage_q, &self.stage_v, &mut self.force);
        model.gravity(&self.stage_q, &mut self.gravity);
        model.mass_matrix(&self.stage_q, &mut self.mass);
        let a = &mut self.a[stage];
        for j in 0..a.len() {
            a[j] = tau[j] - self.force[j] - self.gravity[j] - d[j];
        }
        // Cholesky::new factors in place; the storage is handed back afterwards, so nothing
        // allocates.
        let mass = std::mem::replace(&mut self.mass, DMatrix::zeros(0, 0));
        match Cholesky::new(mass) {
            Some(chol) => {
                chol.solve_mut(a);
                self.mass = chol.unpack_dirty();
            }
            None => {
                a.fill(f64::NAN);
                let n = a.len();
                self.mass = DMatrix::zeros(n, n);
            }
        }
    }
}
