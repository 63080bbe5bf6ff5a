//! The norm-optimal law's solve: the minimiser of a quadratic cost of the output and input of a
//! linear time-varying system, by the two sweeps of the equivalent LQ tracking problem.

use nalgebra::{DMatrix, DVector};

use crate::dynamics::{LtvSystem, Output};

/// The weights of the cost [`minimise`] minimises, per joint (n each).
#[derive(Debug, Clone, Copy)]
pub struct Cost<'a> {
    /// q, weight of the squared output at every sample t_1 … t_N.
    pub q: &'a [f64],
    /// r, weight of the squared input Δ_i at every sample.
    pub r: &'a [f64],
    /// s, weight of the squared step Δ_i − Δ_{i−1} between consecutive samples (i ≥ 1).
    pub s: &'a [f64],
}

/// The minimiser over Δ_0 … Δ_{N−1} (sample-major) of
/// Σ_{i=1..N} ‖e_i + y_i‖²_Q + Σ_{i<N} ‖Δ_i‖²_R + Σ_{1≤i<N} ‖Δ_i − Δ_{i−1}‖²_S, y = P Δ the
/// lifted map of `system` to `output` (δx_0 = 0), Q, R, S diagonal per joint ([`Cost`]), `e` the
/// (N + 1)·n errors at t_0 … t_N (e_0 is fixed by the initial state: Δ cannot change it).
///
/// Exactly, by the two sweeps of the equivalent time-varying LQ tracking problem on the state
/// ξ_i = (δx_i, Δ_{i−1}) (3n; the previous input is carried for S's term): backward, the
/// Riccati matrix S_i and affine term s_i of the cost to go V_i(ξ) = ξᵀS_iξ − 2 s_iᵀξ + c_i and
/// the gains Δ_i = −K_i ξ_i + k_i; forward, ξ and Δ. O(N n³), never forming P. `None` if some
/// R + S + BᵀSB is not positive definite (possible only with r = s = 0).
pub fn minimise(
    system: &LtvSystem,
    output: &Output,
    cost: Cost<'_>,
    e: &[f64],
) -> Option<Vec<f64>> {
    let (n, steps) = (system.dof(), system.steps());
    assert_eq!(e.len(), (steps + 1) * n, "one error per joint and sample");
    let m = 3 * n;
    let diag = |w: &[f64]| DMatrix::from_diagonal(&DVector::from_column_slice(w));
    // y_i = C δx_i with C = −[diag(w_q) diag(w_v)], padded with zeros for Δ_{i−1}: n × 3n.
    let c = DMatrix::from_fn(n, m, |row, col| {
        if col == row {
            -output.wq[row]
        } else if col == n + row {
            -output.wv[row]
        } else {
            0.0
        }
    });
    let ctq = c.transpose() * diag(cost.q);
    let s_w = diag(cost.s);
    // Stage i ≥ 1: ξᵀ W ξ + 2 ξᵀ X Δ + Δᵀ (R + S) Δ − 2 (Cᵀ Q e_i)ᵀ... with W = CᵀQC ⊕ S on
    // Δ_{i−1} and X = [0; −S]. Stage 0: Δᵀ R Δ only (there is no Δ_{−1}, and x_0 is fixed).
    let mut w = &ctq * &c;
    w.view_mut((2 * n, 2 * n), (n, n)).copy_from(&s_w);
    let mut x_cross = DMatrix::zeros(m, n);
    x_cross.view_mut((2 * n, 0), (n, n)).copy_from(&(-&s_w));
    let r_first = diag(cost.r);
    let r_later = &r_first + &s_w;
    let stage_s = |i: usize| -(&ctq * DVector::from_column_slice(&e[i * n..(i + 1) * n]));
    // ξ_{i+1} = Ã ξ_i + B̃ Δ_i, Ã = [A 0; 0 0], B̃ = [B; I].
    let augment = |i: usize| {
        let (a, b) = system.step_jacobians(i);
        let mut at = DMatrix::zeros(m, m);
        at.view_mut((0, 0), (2 * n, 2 * n)).copy_from(a);
        let mut bt = DMatrix::zeros(m, n);
        bt.view_mut((0, 0), (2 * n, n)).copy_from(b);
        bt.view_mut((2 * n, 0), (n, n)).fill_with_identity();
        (at, bt)
    };
    let mut big_s = &ctq * &c;
    let mut small_s = stage_s(steps);
    let mut gains = Vec::with_capacity(steps);
    for i in (0..steps).rev() {
        let (a, b) = augment(i);
        let (r, cross) = if i > 0 {
            (&r_later, x_cross.clone())
        } else {
            (&r_first, DMatrix::zeros(m, n))
        };
        let sb = &big_s * &b;
        let g = r + b.transpose() * &sb;
        let chol = nalgebra::Cholesky::new((&g + g.transpose()) * 0.5)?;
        let k = chol.solve(&(sb.transpose() * &a + cross.transpose()));
        let kff = chol.solve(&(b.transpose() * &small_s));
        let next_small = a.transpose() * (&small_s - &sb * &kff) - &cross * &kff;
        // S_i = W + ÃᵀSÃ − (ÃᵀSB̃ + X) K, symmetrised against rounding drift.
        let mut next_big =
            a.transpose() * &big_s * &a - (sb.transpose() * &a).transpose() * &k - &cross * &k;
        next_big = (&next_big + next_big.transpose()) * 0.5;
        if i > 0 {
            big_s = next_big + &w;
            small_s = next_small + stage_s(i);
        } else {
            big_s = next_big;
            small_s = next_small;
        }
        gains.push((k, kff));
    }
    gains.reverse();
    let mut delta: Vec<f64> = Vec::with_capacity(steps * n);
    let mut xi = DVector::<f64>::zeros(m);
    for (i, (k, kff)) in gains.iter().enumerate() {
        let u = kff - k * &xi;
        let (a, b) = augment(i);
        xi = a * &xi + b * &u;
        delta.extend(u.iter());
    }
    delta.iter().all(|d| d.is_finite()).then_some(delta)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{ClosedLoopStep, FeedbackForm, FeedbackGains, FeedbackLaw};
    use crate::dynamics::{LinearisationError, TwoLinkArm};
    use crate::trajectory::Trajectory;

    /// The two sweeps give the minimiser of the dense normal equations
    /// (PᵀQP + R + DᵀSD) Δ = −PᵀQe, P built column by column from the forward sweep and D the
    /// differences Δ_i − Δ_{i−1}, on 30 steps of the paper's arm with weights per joint. Bound:
    /// every entry within 1e-9 of the largest (measured 6e-13: the dense solve's rounding, its
    /// matrix's entries spanning six decades; the margin covers other BLAS orders).
    #[test]
    fn sweeps_give_the_dense_minimiser() {
        let trajectory = Trajectory::new(0.03, &Trajectory::PAPER_START, &Trajectory::PAPER_TRAVEL);
        let make = || -> Result<ClosedLoopStep, LinearisationError> {
            Ok(ClosedLoopStep::new(
                FeedbackLaw::new(FeedbackForm::ModelBased, FeedbackGains::paper(2)),
                Box::new(TwoLinkArm::PAPER),
                Box::new(TwoLinkArm::PAPER),
                trajectory.clone(),
                1e-3,
            ))
        };
        // Linearised at the reference points (the law linearises along recorded states; any
        // point serves the comparison).
        let system = LtvSystem::linearise(&make, 30, &|step, i| step.reference_point(i)).unwrap();
        let (n, steps) = (2, 30);
        let output = Output::error(n);
        let (q, r, sw) = ([1.0, 3.0], [1e-12, 4e-12], [2e-11, 5e-12]);
        let e: Vec<f64> = (0..(steps + 1) * n)
            .map(|k| 1e-4 * ((k as f64) * 0.37).sin())
            .collect();
        let p = DMatrix::from_fn((steps + 1) * n, steps * n, |_, _| 0.0);
        let mut p = p;
        for col in 0..steps * n {
            let mut unit = vec![0.0; steps * n];
            unit[col] = 1.0;
            p.set_column(col, &DVector::from_vec(system.apply(&output, &unit)));
        }
        let wq = DMatrix::from_fn((steps + 1) * n, (steps + 1) * n, |a, b| {
            if a == b && a >= n {
                q[a % n]
            } else {
                0.0
            }
        });
        let wr = DMatrix::from_fn(
            steps * n,
            steps * n,
            |a, b| if a == b { r[a % n] } else { 0.0 },
        );
        let d = DMatrix::from_fn((steps - 1) * n, steps * n, |row, col| {
            let (i, j) = (row / n + 1, row % n);
            if col == i * n + j {
                1.0
            } else if col == (i - 1) * n + j {
                -1.0
            } else {
                0.0
            }
        });
        let ws = DMatrix::from_fn((steps - 1) * n, (steps - 1) * n, |a, b| {
            if a == b {
                sw[a % n]
            } else {
                0.0
            }
        });
        let h = p.transpose() * &wq * &p + wr + d.transpose() * ws * &d;
        let rhs = -(p.transpose() * &wq * DVector::from_column_slice(&e));
        let want = h.lu().solve(&rhs).unwrap();
        let cost = Cost {
            q: &q,
            r: &r,
            s: &sw,
        };
        let got = DVector::from_vec(minimise(&system, &output, cost, &e).unwrap());
        approx::assert_abs_diff_eq!(got, want, epsilon = 1e-9 * want.amax());
    }
}
