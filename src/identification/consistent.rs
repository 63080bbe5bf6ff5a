//! A physically consistent model from the base parameters: the fit of least squares, kept to
//! parameters a real body can have.
//!
//! A link's ten parameters belong to some mass distribution exactly when its pseudo-inertia
//! J = [Σ h; hᵀ m] is positive definite, Σ = ½ tr(Ī) 1 − Ī the second moment of mass
//! (Wensing, Kim and Slotine, "Linear matrix inequalities for physically consistent inertial
//! parameter identification", IEEE RA-L 2017): then the mass is positive and the inertia about
//! the centre of mass is positive definite and meets the triangle inequalities. J is written
//! as L Lᵀ + δ 1 with L a full 4 × 4 matrix whose 16 entries are the unknowns, so every value
//! of them is a consistent link kept [`MARGIN`] inside the set, and every such link is reached,
//! a point mass on the boundary included. A full factor rather than a triangular one (the
//! Cholesky form of Rucker and Wensing, RA-L 2022) spares the solve the stationary points a
//! triangular factor has where a diagonal entry is 0 (for a convex function of L Lᵀ with L
//! square, a local minimum is a global one: Journée, Bach, Absil and Sepulchre, SIAM J. Optim.
//! 2010), at the price of six redundant unknowns, which Levenberg–Marquardt's damping handles.
//! (A point-mass payload is such a truth on the boundary.) Armature, damping and friction are
//! kept ≥ 0 by projection (a bound unknown the fit pushes below 0 leaves the step).
//!
//! The solve is Levenberg–Marquardt on ‖R T π − z‖² + ε Σ cᵢ² (πᵢ − π_nom,i)², where R and z
//! compress the weighted least-squares problem of the base parameters (‖W_b β − τ‖² =
//! ‖R β − z‖² + const), T maps the full parameters to the base ones, and the small pull
//! (ε = [`PRIOR_WEIGHT`], cᵢ the norm of parameter i's column) towards the nominal file's
//! parameters decides what the data cannot: the split of each base parameter among the
//! parameters it regroups.

use nalgebra::{DMatrix, DVector, Matrix4};

use super::structure::PER_JOINT;
use crate::dynamics::LINK_PARAMETERS;

/// ε, the weight of the pull towards the nominal parameters against the fit: it moves an
/// identifiable combination by about this fraction.
pub const PRIOR_WEIGHT: f64 = 1e-6;

/// The least curvature Marquardt's damping scales with, as a fraction of the largest.
const FLOOR: f64 = 1e-10;

/// Largest number of Levenberg–Marquardt steps.
pub const MAX_STEPS: usize = 5000;

/// The consistent solve's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct Consistent {
    /// The full parameters, 13 per joint.
    pub parameters: DVector<f64>,
    /// Steps taken.
    pub steps: usize,
    /// The fit's part of the cost, ‖R T π − z‖².
    pub misfit: f64,
    /// The whole cost, the pull included.
    pub cost: f64,
}

/// The pseudo-inertia of a link's ten parameters.
fn pseudo_inertia(pi: &[f64]) -> Matrix4<f64> {
    let (ixx, iyy, izz) = (pi[4], pi[5], pi[6]);
    let (sxx, syy, szz) = (
        0.5 * (-ixx + iyy + izz),
        0.5 * (ixx - iyy + izz),
        0.5 * (ixx + iyy - izz),
    );
    let (sxy, sxz, syz) = (-pi[7], -pi[8], -pi[9]);
    Matrix4::new(
        sxx, sxy, sxz, pi[1], //
        sxy, syy, syz, pi[2], //
        sxz, syz, szz, pi[3], //
        pi[1], pi[2], pi[3], pi[0],
    )
}

/// A link's ten parameters of a pseudo-inertia (linear in `j`).
fn link_parameters(j: &Matrix4<f64>) -> [f64; LINK_PARAMETERS] {
    let (sxx, syy, szz) = (j[(0, 0)], j[(1, 1)], j[(2, 2)]);
    [
        j[(3, 3)],
        j[(0, 3)],
        j[(1, 3)],
        j[(2, 3)],
        syy + szz,
        sxx + szz,
        sxx + syy,
        -j[(0, 1)],
        -j[(0, 2)],
        -j[(1, 2)],
    ]
}

/// Unknowns per joint: the 16 entries of its link's factor L (row by row), then armature,
/// damping and friction.
const UNKNOWNS: usize = 16 + 3;

/// The margin δ of a link (J = L Lᵀ + δ 1): [`MARGIN`] of the trace of its nominal
/// pseudo-inertia.
fn margin(pi: &[f64]) -> f64 {
    MARGIN * pseudo_inertia(pi).trace().abs().max(1e-12)
}

/// A link's factor: the Cholesky factor of its pseudo-inertia less the margin `delta`, the
/// pseudo-inertia moved inside by [`START_MARGIN`] of its trace if that is not definite.
fn start_factor(pi: &[f64], delta: f64) -> Matrix4<f64> {
    let j = pseudo_inertia(pi) - Matrix4::identity() * delta;
    let scale = j.trace().abs().max(1e-12);
    j.cholesky()
        .or_else(|| (j + Matrix4::identity() * (START_MARGIN * scale)).cholesky())
        .map_or_else(|| Matrix4::identity() * scale.sqrt(), |c| c.l())
}

/// How far a nominal link that is not strictly consistent (a point mass) is moved inside, as a
/// fraction of its pseudo-inertia's trace.
pub const START_MARGIN: f64 = 1e-9;

/// How far inside the consistent set every link is kept: J ⪰ δ 1 with δ this fraction of the
/// trace of the nominal link's J. Then the inertia about the centre of mass has eigenvalues of
/// at least 2δ and meets the triangle inequalities by 2δ, far above the round-off of writing
/// it out (~1e-16 of J) and MuJoCo's own minimum (1e-15), and far below any physical inertia.
pub const MARGIN: f64 = 1e-9;

/// π (13 per joint) of the unknowns `x` (19 per joint) with each link's margin `deltas`, and
/// dπ/dx into `jac` (13n × 19n) if given.
fn parameters_of(
    x: &DVector<f64>,
    deltas: &[f64],
    mut jac: Option<&mut DMatrix<f64>>,
) -> DVector<f64> {
    let n = deltas.len();
    let mut pi = DVector::zeros(PER_JOINT * n);
    if let Some(j) = jac.as_deref_mut() {
        j.fill(0.0);
    }
    for (l, delta) in deltas.iter().enumerate() {
        let (b, u) = (PER_JOINT * l, UNKNOWNS * l);
        let lf = Matrix4::from_row_slice(&x.as_slice()[u..u + 16]);
        let own = link_parameters(&(lf * lf.transpose() + Matrix4::identity() * *delta));
        pi.as_mut_slice()[b..b + LINK_PARAMETERS].copy_from_slice(&own);
        for k in 0..3 {
            pi[b + LINK_PARAMETERS + k] = x[u + 16 + k];
        }
        let Some(j) = jac.as_deref_mut() else {
            continue;
        };
        for k in 0..16 {
            let mut dl = Matrix4::zeros();
            dl[(k / 4, k % 4)] = 1.0;
            let dj = dl * lf.transpose() + lf * dl.transpose();
            for (row, v) in link_parameters(&dj).iter().enumerate() {
                j[(b + row, u + k)] = *v;
            }
        }
        for k in 0..3 {
            j[(b + LINK_PARAMETERS + k, u + 16 + k)] = 1.0;
        }
    }
    pi
}

/// Whether unknown `k` is one kept ≥ 0 (armature, damping, friction).
fn bounded(k: usize) -> bool {
    k % UNKNOWNS >= 16
}

/// The problem of [`consistent`]: the compressed fit, the pull and the margins.
struct Problem<'a> {
    r_t: &'a DMatrix<f64>,
    z: &'a DVector<f64>,
    nominal: &'a DVector<f64>,
    /// √ε cᵢ per parameter.
    prior: DVector<f64>,
    /// δ per link.
    deltas: Vec<f64>,
}

impl Problem<'_> {
    fn joints(&self) -> usize {
        self.deltas.len()
    }

    /// The unknowns of the parameters `pi`.
    fn unknowns_of(&self, pi: &DVector<f64>) -> DVector<f64> {
        let mut x = DVector::zeros(UNKNOWNS * self.joints());
        for (l, delta) in self.deltas.iter().enumerate() {
            let b = PER_JOINT * l;
            let f = start_factor(&pi.as_slice()[b..b + LINK_PARAMETERS], *delta);
            for k in 0..16 {
                x[UNKNOWNS * l + k] = f[(k / 4, k % 4)];
            }
            for k in 0..3 {
                x[UNKNOWNS * l + 16 + k] = pi[b + LINK_PARAMETERS + k].max(0.0);
            }
        }
        x
    }

    /// The fit's residual, then the pull's.
    fn residual(&self, pi: &DVector<f64>) -> DVector<f64> {
        let (rows, p) = (self.r_t.nrows(), pi.len());
        let mut f = DVector::zeros(rows + p);
        f.rows_mut(0, rows).copy_from(&(self.r_t * pi - self.z));
        f.rows_mut(rows, p)
            .copy_from(&self.prior.component_mul(&(pi - self.nominal)));
        f
    }

    /// The step's system (GᵀG + μ D, Gᵀf) at the unknowns `x` with dπ/dx `dpi`.
    fn system(
        &self,
        x: &DVector<f64>,
        dpi: &DMatrix<f64>,
        f: &DVector<f64>,
        mu: f64,
    ) -> (DMatrix<f64>, DVector<f64>) {
        let (rows, p, m) = (self.r_t.nrows(), self.nominal.len(), x.len());
        let mut g = DMatrix::zeros(rows + p, m);
        g.rows_mut(0, rows).copy_from(&(self.r_t * dpi));
        for i in 0..p {
            for c in 0..m {
                g[(rows + i, c)] = self.prior[i] * dpi[(i, c)];
            }
        }
        let mut gtf = g.transpose() * f;
        // A bound unknown the fit would push below 0 stays there: its column leaves the step.
        for k in 0..m {
            if bounded(k) && x[k] <= 0.0 && gtf[k] > 0.0 {
                g.column_mut(k).fill(0.0);
                gtf[k] = 0.0;
            }
        }
        let gtg = g.transpose() * &g;
        let mut a = gtg.clone();
        // Marquardt's scaling, floored at FLOOR of the largest curvature: an unknown the fit
        // barely feels would otherwise be stepped without bound (a unit for one out of the step).
        let floor = FLOOR * (0..m).map(|i| gtg[(i, i)]).fold(0.0, f64::max);
        for i in 0..m {
            a[(i, i)] += mu * gtg[(i, i)].max(floor) + if gtg[(i, i)] == 0.0 { 1.0 } else { 0.0 };
        }
        (a, gtf)
    }

    /// Levenberg–Marquardt from the nominal parameters; with `canonicalise`, each factor is
    /// brought back to its Cholesky form after every step.
    fn descend(&self, canonicalise: bool) -> Consistent {
        let (n, rows) = (self.joints(), self.r_t.nrows());
        let mut x = self.unknowns_of(self.nominal);
        let mut dpi = DMatrix::zeros(self.nominal.len(), x.len());
        let mut pi = parameters_of(&x, &self.deltas, Some(&mut dpi));
        let mut f = self.residual(&pi);
        let mut cost = f.norm_squared();
        let (mut mu, mut steps, mut quiet) = (1e-3, 0, 0);
        while steps < MAX_STEPS && quiet < 8 {
            steps += 1;
            let (a, gtf) = self.system(&x, &dpi, &f, mu);
            let Some(chol) = a.cholesky() else {
                mu *= 10.0;
                continue;
            };
            let mut trial = &x - chol.solve(&gtf);
            for k in (0..trial.len()).filter(|k| bounded(*k)) {
                trial[k] = trial[k].max(0.0);
            }
            let trial_f = self.residual(&parameters_of(&trial, &self.deltas, None));
            let trial_cost = trial_f.norm_squared();
            if trial_cost.is_finite() && trial_cost < cost {
                quiet = if cost - trial_cost <= 1e-10 * cost {
                    quiet + 1
                } else {
                    0
                };
                x = trial;
                if canonicalise {
                    canonical(&mut x, n);
                }
                pi = parameters_of(&x, &self.deltas, Some(&mut dpi));
                (f, cost) = (trial_f, trial_cost);
                mu = (mu / 3.0).max(1e-12);
            } else {
                mu *= 4.0;
                if mu > 1e12 {
                    break;
                }
            }
        }
        Consistent {
            misfit: f.rows(0, rows).norm_squared(),
            cost,
            parameters: pi,
            steps,
        }
    }
}

/// The consistent parameters nearest the fit `r_t π ≈ z` (`r_t` = R T, r × p), pulled towards
/// `nominal` (p) as the module says.
pub fn consistent(r_t: &DMatrix<f64>, z: &DVector<f64>, nominal: &DVector<f64>) -> Consistent {
    let p = nominal.len();
    let norms: Vec<f64> = (0..p).map(|c| r_t.column(c).norm()).collect();
    let seen: Vec<f64> = norms.iter().copied().filter(|v| *v > 0.0).collect();
    let fill = seen.iter().sum::<f64>() / seen.len().max(1) as f64;
    let prior = DVector::from_iterator(
        p,
        norms
            .iter()
            .map(|c| PRIOR_WEIGHT.sqrt() * if *c > 0.0 { *c } else { fill.max(1.0) }),
    );
    let deltas = (0..p / PER_JOINT)
        .map(|l| margin(&nominal.as_slice()[PER_JOINT * l..PER_JOINT * l + LINK_PARAMETERS]))
        .collect();
    let problem = Problem {
        r_t,
        z,
        nominal,
        prior,
        deltas,
    };
    // Twice from the same start, the better kept: with the factors free, which reaches a truth
    // on the boundary (a point mass) but crawls where the best consistent model sits on it
    // only for want of a better one (a friction the model cannot express); and with each
    // factor brought back to the Cholesky one after every step, which is the other way round.
    let (free, cholesky) = (problem.descend(false), problem.descend(true));
    let steps = free.steps + cholesky.steps;
    let mut best = if cholesky.cost < free.cost {
        cholesky
    } else {
        free
    };
    best.steps = steps;
    best
}

/// Each link's factor replaced by the Cholesky factor of L Lᵀ: the same parameters, with the
/// factor's six redundant directions (L Q for any rotation Q) brought back to one place.
fn canonical(x: &mut DVector<f64>, n: usize) {
    for l in 0..n {
        let u = UNKNOWNS * l;
        let lf = Matrix4::from_row_slice(&x.as_slice()[u..u + 16]);
        if let Some(c) = (lf * lf.transpose()).cholesky() {
            let c = c.l();
            for k in 0..16 {
                x[u + k] = c[(k / 4, k % 4)];
            }
        }
    }
}

/// Whether a link's ten parameters are physically consistent: its pseudo-inertia positive
/// definite.
pub fn is_consistent(pi: &[f64]) -> bool {
    pseudo_inertia(pi).cholesky().is_some()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pseudo-inertia and the ten parameters are one linear map and its inverse.
    #[test]
    fn pseudo_inertia_round_trips() {
        let pi = [2.0, 0.2, -0.4, 0.6, 0.9, 0.8, 0.7, 0.01, -0.02, 0.03];
        let back = link_parameters(&pseudo_inertia(&pi));
        for (a, b) in pi.iter().zip(back) {
            assert!((a - b).abs() < 1e-15);
        }
    }

    /// dπ/dx against central differences of π(x): agreement to 1e-6 relative (the
    /// differences' own error at step 1e-6 is ~1e-10).
    #[test]
    fn jacobian_matches_differences() {
        let x = DVector::from_fn(UNKNOWNS, |i, _| 0.3 * (i as f64 + 1.0).sin());
        let mut jac = DMatrix::zeros(PER_JOINT, UNKNOWNS);
        parameters_of(&x, &[0.01], Some(&mut jac));
        for c in 0..UNKNOWNS {
            let h = 1e-6;
            let (mut up, mut down) = (x.clone(), x.clone());
            up[c] += h;
            down[c] -= h;
            let d = (parameters_of(&up, &[0.01], None) - parameters_of(&down, &[0.01], None))
                / (2.0 * h);
            let scale = d.amax().max(1.0);
            assert!((d - jac.column(c)).amax() < 1e-6 * scale, "column {c}");
        }
    }

    /// A point mass on an axis is on the boundary (singular J); a body violating the triangle
    /// inequality is outside; a uniform box is inside.
    #[test]
    fn consistency_of_three_bodies() {
        let box_ = [1.0, 0.0, 0.0, 0.0, 0.5, 0.4, 0.3, 0.0, 0.0, 0.0];
        assert!(is_consistent(&box_));
        let triangle = [1.0, 0.0, 0.0, 0.0, 0.1, 0.1, 0.5, 0.0, 0.0, 0.0];
        assert!(!is_consistent(&triangle));
        let negative = [-1.0, 0.0, 0.0, 0.0, 0.5, 0.4, 0.3, 0.0, 0.0, 0.0];
        assert!(!is_consistent(&negative));
    }
}
