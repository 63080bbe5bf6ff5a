//! A linear time-varying system: a discrete-time step map x_{i+1} = F_i(x_i, u_i) of an n-joint
//! arm (state x = (q, q̇), 2n values; input u, n values) linearised along a trajectory,
//! δx_{i+1} = A_i δx_i + B_i δu_i.
//!
//! The Jacobians A_i = ∂F_i/∂x (2n × 2n) and B_i = ∂F_i/∂u (2n × n) are taken by central
//! differences of the very step function that runs, at the points of the trajectory, in
//! parallel; they are all that is stored, never the N·n × N·n lifted matrix. A product with the
//! lifted map from the inputs to an output y_i = −(w_q ∘ δq_i + w_v ∘ δq̇_i) is one forward sweep;
//! with its transpose, one backward (adjoint) sweep.

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

/// Relative size of the finite-difference steps of the Jacobians: central differences have an
/// error of order h², and the rounding of the step function about ε/h; 1e-5 balances the two
/// near 1e-10 relative on the arms here (checked against a dense finite-difference lifted
/// matrix in the tests).
const FD_STEP: f64 = 1e-5;

/// A_i (2n × 2n) and B_i (2n × n) of one step.
type StepJacobians = (DMatrix<f64>, DMatrix<f64>);

/// A step map of an n-joint arm: x_{i+1} = F_i(x, u), x = (q, q̇).
pub trait StepMap: Send {
    /// The number of joints n.
    fn dof(&self) -> usize;

    /// F_i(`x`, `u`) into `out` (2n); `false` if it is not finite.
    fn step(&mut self, i: usize, x: &[f64], u: &[f64], out: &mut [f64]) -> bool;
}

/// Why a step map cannot be linearised.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LinearisationError {
    /// The step gave a non-finite state near the trajectory.
    #[error("the closed loop is not finite near the trajectory at sample {sample}")]
    NonFinite {
        /// The sample.
        sample: usize,
    },
    /// A worker's copy of the step map could not be made.
    #[error("the nominal model: {0}")]
    Model(String),
}

/// Which signal an output is: δy = −(w_q ∘ δq + w_v ∘ δq̇), per joint (for an error e = q_d − q
/// an increase of q is a decrease of e).
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// Weight of the position, per joint.
    pub wq: Vec<f64>,
    /// Weight of the velocity, per joint.
    pub wv: Vec<f64>,
}

impl Output {
    /// The position error e = q_d − q.
    pub fn error(n: usize) -> Output {
        Output {
            wq: vec![1.0; n],
            wv: vec![0.0; n],
        }
    }

    /// Law (17)'s z = ė + σ e.
    pub fn z(sigma: &[f64]) -> Output {
        Output {
            wq: sigma.to_vec(),
            wv: vec![1.0; sigma.len()],
        }
    }
}

/// Where step i is linearised: (x_i, u_i).
pub type PointAt<'a, M> = dyn Fn(&mut M, usize) -> (Vec<f64>, Vec<f64>) + Sync + 'a;

/// A step map linearised along a trajectory: for each step i < N, A_i and B_i.
#[derive(Debug, Clone)]
pub struct LtvSystem {
    n: usize,
    a: Vec<DMatrix<f64>>,
    b: Vec<DMatrix<f64>>,
}

impl LtvSystem {
    /// The Jacobians of steps 0..`steps` of `make()`'s map (one copy per worker thread) at the
    /// points `at` gives, in parallel.
    ///
    /// # Errors
    /// A copy of the map cannot be made, or a step is not finite near its point.
    pub fn linearise<M: StepMap>(
        make: &(dyn Fn() -> Result<M, LinearisationError> + Sync),
        steps: usize,
        at: &PointAt<'_, M>,
    ) -> Result<LtvSystem, LinearisationError> {
        let n = make()?.dof();
        let blocks: Result<Vec<StepJacobians>, LinearisationError> = (0..steps)
            .into_par_iter()
            .map_init(make, |step, i| {
                let step = step.as_mut().map_err(|e| e.clone())?;
                let (x, u) = at(step, i);
                jacobians(step, i, &x, &u)
            })
            .collect();
        let (a, b) = blocks?.into_iter().unzip();
        Ok(LtvSystem { n, a, b })
    }

    /// Linearises `make()`'s map at the states and inputs of a recorded iteration: step i at
    /// x_i = (`q` column i, `qd` column i) with u_i = `u` column i, for i = 0 … N − 1 where
    /// N + 1 is the number of columns (all three n × (N + 1): rad, rad/s, N·m). Away from a
    /// trajectory of the map the step does not map x_i to x_{i+1} and need not: the Jacobians
    /// are what a change of the inputs does about the trajectory that was actually run.
    ///
    /// # Errors
    /// As [`LtvSystem::linearise`]; `q`, `qd` and `u` not of one shape.
    pub fn along_states<M: StepMap>(
        make: &(dyn Fn() -> Result<M, LinearisationError> + Sync),
        q: &DMatrix<f64>,
        qd: &DMatrix<f64>,
        u: &DMatrix<f64>,
    ) -> Result<LtvSystem, LinearisationError> {
        if !(q.shape() == qd.shape() && q.shape() == u.shape()) {
            return Err(LinearisationError::Model(format!(
                "q {:?}, q̇ {:?} and u {:?}: expected one column per sample each",
                q.shape(),
                qd.shape(),
                u.shape()
            )));
        }
        let steps = q.ncols().saturating_sub(1);
        Self::linearise(make, steps, &|_, i| {
            let mut x = q.column(i).as_slice().to_vec();
            x.extend_from_slice(qd.column(i).as_slice());
            (x, u.column(i).as_slice().to_vec())
        })
    }

    /// The number of joints n.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// N, the steps: inputs u_0 … u_{N−1}, outputs at t_0 … t_N.
    pub fn steps(&self) -> usize {
        self.a.len()
    }

    /// A_i and B_i.
    pub fn step_jacobians(&self, i: usize) -> (&DMatrix<f64>, &DMatrix<f64>) {
        (&self.a[i], &self.b[i])
    }

    /// δy = P δu: `du` holds N·n inputs (sample-major: u_i is `du[i n..(i+1) n]`), the result
    /// (N + 1)·n outputs at t_0 … t_N (δy_0 = 0: the initial state does not depend on u).
    pub fn apply(&self, output: &Output, du: &[f64]) -> Vec<f64> {
        let (n, steps) = (self.n, self.steps());
        assert_eq!(du.len(), steps * n, "one input per joint and step");
        let mut y = vec![0.0; (steps + 1) * n];
        let mut x = DVector::<f64>::zeros(2 * n);
        let mut next = DVector::<f64>::zeros(2 * n);
        for i in 0..steps {
            let u = nalgebra::DVectorView::from_slice(&du[i * n..(i + 1) * n], n);
            next.gemv(1.0, &self.a[i], &x, 0.0);
            next.gemv(1.0, &self.b[i], &u, 1.0);
            std::mem::swap(&mut x, &mut next);
            let yi = &mut y[(i + 1) * n..(i + 2) * n];
            for j in 0..n {
                yi[j] = -(output.wq[j] * x[j] + output.wv[j] * x[n + j]);
            }
        }
        y
    }

    /// δu = Pᵀ δy, the adjoint of [`LtvSystem::apply`]: `dy` holds (N + 1)·n outputs, the
    /// result N·n inputs. One backward sweep: λ_N = Cᵀ y_N, (Pᵀy)_i = B_iᵀ λ_{i+1},
    /// λ_i = A_iᵀ λ_{i+1} + Cᵀ y_i.
    pub fn adjoint(&self, output: &Output, dy: &[f64]) -> Vec<f64> {
        let (n, steps) = (self.n, self.steps());
        assert_eq!(dy.len(), (steps + 1) * n, "one output per joint and sample");
        let mut du = vec![0.0; steps * n];
        let mut lambda = DVector::<f64>::zeros(2 * n);
        let mut prev = DVector::<f64>::zeros(2 * n);
        let add_output = |lambda: &mut DVector<f64>, i: usize| {
            for j in 0..n {
                let y = dy[i * n + j];
                lambda[j] -= output.wq[j] * y;
                lambda[n + j] -= output.wv[j] * y;
            }
        };
        add_output(&mut lambda, steps);
        for i in (0..steps).rev() {
            let mut ui = nalgebra::DVectorViewMut::from_slice(&mut du[i * n..(i + 1) * n], n);
            ui.gemv_tr(1.0, &self.b[i], &lambda, 0.0);
            prev.gemv_tr(1.0, &self.a[i], &lambda, 0.0);
            std::mem::swap(&mut lambda, &mut prev);
            if i > 0 {
                add_output(&mut lambda, i);
            }
        }
        du
    }
}

/// A_i and B_i of `step` at (x, u) by central differences, each column's step scaled to its
/// coordinate (at least 1).
fn jacobians<M: StepMap>(
    step: &mut M,
    i: usize,
    x: &[f64],
    u: &[f64],
) -> Result<StepJacobians, LinearisationError> {
    let n = step.dof();
    let (mut a, mut b) = (DMatrix::zeros(2 * n, 2 * n), DMatrix::zeros(2 * n, n));
    let (mut plus, mut minus) = (vec![0.0; 2 * n], vec![0.0; 2 * n]);
    let (mut xp, mut up) = (x.to_vec(), u.to_vec());
    let failed = LinearisationError::NonFinite { sample: i };
    for c in 0..3 * n {
        let (v, on_x) = if c < 2 * n {
            (x[c], true)
        } else {
            (u[c - 2 * n], false)
        };
        let h = FD_STEP * v.abs().max(1.0);
        for (sign, out) in [(1.0, &mut plus), (-1.0, &mut minus)] {
            if on_x {
                xp[c] = v + sign * h;
            } else {
                up[c - 2 * n] = v + sign * h;
            }
            if !step.step(i, &xp, &up, out) {
                return Err(failed.clone());
            }
        }
        if on_x {
            xp[c] = v;
        } else {
            up[c - 2 * n] = v;
        }
        let column = plus.iter().zip(&minus).map(|(p, m)| (p - m) / (2.0 * h));
        let target = if on_x {
            a.column_mut(c)
        } else {
            b.column_mut(c - 2 * n)
        };
        for (t, v) in target.into_iter().zip(column) {
            *t = v;
        }
    }
    Ok((a, b))
}
