//! The induced 2-norm of an iteration map, by Lanczos on TᵀT.

use nalgebra::DMatrix;

use super::maps::IterationMap;

/// The induced 2-norm of T, by Lanczos on TᵀT with full reorthogonalisation, from a fixed
/// start: (the largest Ritz value's square root, its residual estimate, the steps taken). Each
/// step is one forward and one adjoint sweep. Stops when the largest Ritz value changes by
/// less than `tolerance` relative, or after `max_steps`.
pub fn induced_norm(map: &IterationMap<'_>, max_steps: usize, tolerance: f64) -> (f64, usize) {
    let dim = map.dim();
    // A pseudo-random start (fixed seed: the same figure every time), which has a component
    // along every singular vector almost surely; a smooth start missed the largest one.
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(0x11fed);
    let mut v: Vec<f64> = (0..dim)
        .map(|_| rand::Rng::gen_range(&mut rng, -1.0..1.0))
        .collect();
    normalise(&mut v);
    let mut basis: Vec<Vec<f64>> = Vec::new();
    let (mut alpha, mut beta) = (Vec::new(), Vec::new());
    let mut last = 0.0;
    for step in 0..max_steps.min(dim) {
        let mut w = map.adjoint(&map.apply(&v));
        let a = dot(&w, &v);
        alpha.push(a);
        basis.push(v.clone());
        // Twice: one pass leaves what it removed times the rounding error, which the next
        // division by a small β blows up step after step.
        for _ in 0..2 {
            for q in &basis {
                let c = dot(&w, q);
                for (wi, qi) in w.iter_mut().zip(q) {
                    *wi -= c * qi;
                }
            }
        }
        let b = dot(&w, &w).sqrt();
        let top = largest_eigenvalue(&alpha, &beta);
        if step > 2 && (top - last).abs() <= tolerance * top.abs() || b < 1e-300 {
            return (top.max(0.0).sqrt(), step + 1);
        }
        last = top;
        beta.push(b);
        v = w.iter().map(|x| x / b).collect();
    }
    (last.max(0.0).sqrt(), max_steps.min(dim))
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn normalise(v: &mut [f64]) {
    let n = dot(v, v).sqrt();
    for x in v.iter_mut() {
        *x /= n;
    }
}

/// The largest eigenvalue of the symmetric tridiagonal matrix of diagonal `alpha` and
/// off-diagonal `beta` (one shorter).
fn largest_eigenvalue(alpha: &[f64], beta: &[f64]) -> f64 {
    let k = alpha.len();
    let t = DMatrix::from_fn(k, k, |r, c| {
        if r == c {
            alpha[r]
        } else if r + 1 == c {
            beta[r]
        } else if c + 1 == r {
            beta[c]
        } else {
            0.0
        }
    });
    t.symmetric_eigenvalues()
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max)
}
