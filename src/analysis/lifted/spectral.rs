//! The spectral radius of a matrix-free linear map by Arnoldi's method, with an error bound, or
//! the verdict that it cannot be had.
//!
//! A map far from normal (law (17)'s lifted map without a Q-filter is block triangular and
//! Toeplitz-like) has eigenvalues that no floating-point method finds: a dense QR eigensolver
//! on the paper's map at η = 100, lead 1, N = 300 returns 3.55 where the exact ρ is 0.975, and
//! Arnoldi's Ritz values wander near the same pseudospectrum. So the estimate is accepted only
//! with a bound: Arnoldi runs on the map and on its adjoint, the largest-modulus Ritz value θ of
//! each is taken with its Ritz vectors x (right) and y (left), and
//! |λ − θ| ≤ κ · max(‖Tx − θx‖, ‖Tᵀy − θy‖), κ = ‖x‖‖y‖ / |yᵀx| the eigenvalue's condition
//! number, to first order; and θ's modulus must have stopped moving between two examinations
//! (growing Krylov dimensions). The caller decides what bound it can use: to three digits for a
//! figure, or below |1 − θ| to say on which side of 1 ρ lies. Neither check can prove that no
//! eigenvalue of larger modulus lies outside the Krylov space; a fixed pseudo-random start makes
//! that unlikely.

use nalgebra::{Complex, DMatrix, DVector};

/// Krylov dimension at the first examination of the Ritz values (then half as much again each
/// time).
const FIRST_CHECK: usize = 20;

/// The largest relative bound at which an estimate is used at all ([`RadiusEstimate::usable`]).
/// Above it the bound itself is not trusted: it is first-order, and on a map as far from
/// normal as a Jordan block it fails (the unit test's triangular Toeplitz map: θ = 2.48 with a
/// bound of 1.03, where ρ = 0.5).
pub const USABLE: f64 = 1e-3;

/// An estimate of ρ: the largest Ritz modulus θ and the first-order bound on its distance to an
/// eigenvalue of the map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadiusEstimate {
    /// θ, ρ's estimate.
    pub rho: f64,
    /// The first-order bound on |λ − θ| (see the module docs).
    pub bound: f64,
    /// Whether θ's modulus moved by no more than this bound (plus 1e-12 relative) since the last
    /// examination: a guard against a largest eigenvalue not yet in the Krylov space.
    pub stable: bool,
    /// Products with the map (and as many with its adjoint).
    pub steps: usize,
}

impl RadiusEstimate {
    /// θ's modulus has stopped moving and its bound is below [`USABLE`] (relative to max(1, θ)):
    /// ρ = θ ± bound.
    pub fn usable(&self) -> bool {
        self.stable && self.bound <= USABLE * self.rho.max(1.0)
    }
}

/// A Krylov basis of one map, with its Hessenberg matrix.
struct Krylov {
    basis: Vec<Vec<f64>>,
    /// (m + 1) × m, column j the coefficients of map(v_j).
    h: Vec<Vec<f64>>,
    /// An invariant subspace was found: the Ritz values are exact.
    exhausted: bool,
}

impl Krylov {
    fn new(start: Vec<f64>) -> Self {
        Krylov {
            basis: vec![start],
            h: Vec::new(),
            exhausted: false,
        }
    }

    fn steps(&self) -> usize {
        self.h.len()
    }

    /// Extends the basis to `m` vectors (modified Gram–Schmidt, twice).
    fn extend(&mut self, map: &(dyn Fn(&[f64]) -> Vec<f64> + Sync), m: usize) {
        while self.steps() < m && !self.exhausted {
            let j = self.steps();
            let mut w = map(&self.basis[j]);
            let mut column = vec![0.0; j + 2];
            for _ in 0..2 {
                for (i, v) in self.basis.iter().enumerate() {
                    let c = dot(&w, v);
                    column[i] += c;
                    for (wi, vi) in w.iter_mut().zip(v) {
                        *wi -= c * vi;
                    }
                }
            }
            let norm = dot(&w, &w).sqrt();
            column[j + 1] = norm;
            self.h.push(column);
            if norm
                <= 1e-14
                    * self.h[j][..=j]
                        .iter()
                        .map(|x| x.abs())
                        .fold(1e-300, f64::max)
            {
                self.exhausted = true;
            } else {
                self.basis.push(w.into_iter().map(|x| x / norm).collect());
            }
        }
    }

    /// The square Hessenberg matrix H_m.
    fn square(&self) -> DMatrix<f64> {
        let m = self.steps();
        DMatrix::from_fn(m, m, |r, c| self.h[c].get(r).copied().unwrap_or(0.0))
    }

    /// The Ritz pair for the Ritz value nearest `target` (or of largest modulus): θ, the Ritz
    /// vector x = V s (complex, ‖s‖ = 1) and its residual ‖map(x) − θx‖ = h_{m+1,m} |s_m|.
    fn ritz(&self, target: Option<Complex<f64>>) -> Option<(Complex<f64>, Vec<Complex<f64>>, f64)> {
        let m = self.steps();
        let hm = self.square();
        let values = hm.clone().complex_eigenvalues();
        let theta = match target {
            Some(t) => values
                .iter()
                .copied()
                .min_by(|a, b| (a - t).norm().total_cmp(&(b - t).norm()))?,
            None => values
                .iter()
                .copied()
                .max_by(|a, b| a.norm().total_cmp(&b.norm()))?,
        };
        let s = eigenvector(&hm, theta)?;
        let beta = if self.exhausted {
            0.0
        } else {
            self.h[m - 1][m]
        };
        let residual = beta * s[m - 1].norm();
        let dim = self.basis[0].len();
        let mut x = vec![Complex::new(0.0, 0.0); dim];
        for (sj, v) in s.iter().zip(&self.basis) {
            for (xi, vi) in x.iter_mut().zip(v) {
                *xi += sj * *vi;
            }
        }
        Some((theta, x, residual))
    }
}

/// A unit eigenvector of `h` for its eigenvalue `theta`, by inverse iteration (two solves
/// with a shift a hair off θ, so that the factorisation is not exactly singular).
fn eigenvector(h: &DMatrix<f64>, theta: Complex<f64>) -> Option<DVector<Complex<f64>>> {
    let m = h.nrows();
    let shift = theta + Complex::new(1e-10 * theta.norm().max(1e-300), 0.0);
    let a = DMatrix::from_fn(m, m, |r, c| {
        Complex::new(h[(r, c)], 0.0)
            - if r == c {
                shift
            } else {
                Complex::new(0.0, 0.0)
            }
    });
    let lu = a.lu();
    let mut s = DVector::from_element(m, Complex::new(1.0, 0.0));
    for _ in 0..3 {
        s = lu.solve(&s)?;
        let norm = s.norm();
        if !norm.is_finite() || norm == 0.0 {
            return None;
        }
        s /= Complex::new(norm, 0.0);
    }
    Some(s)
}

/// ρ of the map `apply` (its transpose `adjoint`) on vectors of length `dim`, by Arnoldi on
/// each (the two in parallel): the Ritz values are examined at Krylov dimensions 20, 30, 45, … up to `max_steps`, and
/// the first estimate for which `done` is true is returned, else the last one (`None` if none
/// could be formed: every Ritz pair degenerate).
pub fn spectral_radius(
    apply: &(dyn Fn(&[f64]) -> Vec<f64> + Sync),
    adjoint: &(dyn Fn(&[f64]) -> Vec<f64> + Sync),
    dim: usize,
    max_steps: usize,
    done: &dyn Fn(&RadiusEstimate) -> bool,
) -> Option<RadiusEstimate> {
    let start = pseudo_random_unit(dim);
    let mut right = Krylov::new(start.clone());
    let mut left = Krylov::new(start);
    let max_steps = max_steps.min(dim).max(1);
    let mut m = FIRST_CHECK.min(max_steps);
    let mut last: Option<RadiusEstimate> = None;
    loop {
        rayon::join(|| right.extend(apply, m), || left.extend(adjoint, m));
        if let Some((rho, bound)) = bounded_ritz(&right, &left) {
            let stable = right.exhausted
                || last.is_some_and(|p| (p.rho - rho).abs() <= bound + 1e-12 * rho.max(1.0));
            let estimate = RadiusEstimate {
                rho,
                bound,
                stable,
                steps: right.steps(),
            };
            if done(&estimate) {
                return Some(estimate);
            }
            last = Some(estimate);
        }
        if m >= max_steps || (right.exhausted && left.exhausted) {
            return last;
        }
        m = (m + m / 2).min(max_steps);
    }
}

/// The largest Ritz modulus of `right` and the first-order bound on its distance to an
/// eigenvalue, from the matching Ritz pair of `left` (the adjoint's).
fn bounded_ritz(right: &Krylov, left: &Krylov) -> Option<(f64, f64)> {
    let (theta, x, res_x) = right.ritz(None)?;
    // Tᵀ has the same eigenvalues; its eigenvector z for λ gives the left one, yᴴ = zᵀ.
    let (phi, z, res_z) = left.ritz(Some(theta))?;
    let norm = |v: &[Complex<f64>]| v.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt();
    let overlap: Complex<f64> = z.iter().zip(&x).map(|(a, b)| a * b).sum();
    let kappa = norm(&x) * norm(&z) / overlap.norm();
    let bound = (kappa * res_x.max(res_z)).max((theta - phi).norm());
    bound.is_finite().then_some((theta.norm(), bound))
}

/// A fixed pseudo-random unit vector (the same figure every time; a component along every
/// eigenvector almost surely).
fn pseudo_random_unit(dim: usize) -> Vec<f64> {
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(0xa27);
    let mut v: Vec<f64> = (0..dim)
        .map(|_| rand::Rng::gen_range(&mut rng, -1.0..1.0))
        .collect();
    let n = dot(&v, &v).sqrt();
    for x in &mut v {
        *x /= n;
    }
    v
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn times(a: &DMatrix<f64>, v: &[f64]) -> Vec<f64> {
        (a * DVector::from_column_slice(v)).as_slice().to_vec()
    }

    fn precise(e: &RadiusEstimate) -> bool {
        e.stable && e.bound <= 1e-8
    }

    /// A well-conditioned map with a known spectrum: a rotation-scaled pair (modulus 0.9) and
    /// real eigenvalues below it, behind a fixed random similarity: found to 1e-8 within its
    /// bound.
    #[test]
    fn a_known_spectrum_is_found_within_its_bound() {
        let n = 60;
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(7);
        let s = DMatrix::from_fn(n, n, |r, c| {
            f64::from(u8::from(r == c)) + 0.1 * rand::Rng::gen_range(&mut rng, -1.0..1.0)
        });
        let mut d = DMatrix::zeros(n, n);
        let (c, sn) = (0.9 * 0.6, 0.9 * 0.8);
        d[(0, 0)] = c;
        d[(0, 1)] = -sn;
        d[(1, 0)] = sn;
        d[(1, 1)] = c;
        for i in 2..n {
            d[(i, i)] = 0.8 * (i as f64 / n as f64) - 0.3;
        }
        let a = &s * d * s.clone().try_inverse().unwrap();
        let at = a.transpose();
        let (apply, adjoint) = (|v: &[f64]| times(&a, v), |v: &[f64]| times(&at, v));
        let e = spectral_radius(&apply, &adjoint, n, 60, &precise).unwrap();
        assert!(precise(&e), "{e:?}");
        assert!((e.rho - 0.9).abs() <= 1e-8, "{e:?}");
    }

    /// A Jordan-like triangular Toeplitz map (ρ = 0.5 exactly; its pseudospectra reach past 2):
    /// Arnoldi ends on θ = 2.48 with a first-order bound of 1.03, which does not even cover its
    /// error; the estimate is not usable, so θ is never taken for ρ.
    #[test]
    fn a_map_far_from_normal_is_not_usable() {
        let n = 200;
        let a = DMatrix::from_fn(n, n, |r, c| match r.checked_sub(c) {
            Some(0) => 0.5,
            Some(1) => 2.0,
            _ => 0.0,
        });
        let at = a.transpose();
        let (apply, adjoint) = (|v: &[f64]| times(&a, v), |v: &[f64]| times(&at, v));
        let e = spectral_radius(&apply, &adjoint, n, 100, &RadiusEstimate::usable).unwrap();
        assert!(!e.usable(), "{e:?}");
        assert!((e.rho - 0.5).abs() > 0.1, "{e:?}");
    }
}
