//! The rigid-body model against closed forms and against itself (energy, symmetry).

use super::*;
use crate::dynamics::chain::{BodyDescription, JointDescription};
use crate::dynamics::TwoLinkArm;
use nalgebra::{Matrix2, Vector2};
use proptest::prelude::*;

// One positional argument per field of BodyDescription, so that each test body reads as a row.
#[allow(clippy::too_many_arguments)]
fn body(
    name: &str,
    parent: Option<usize>,
    position: [f64; 3],
    orientation: [f64; 4],
    joint: Option<(JointKind, [f64; 3], [f64; 3])>,
    mass: f64,
    com: [f64; 3],
    inertia: [[f64; 3]; 3],
) -> BodyDescription {
    let norm = orientation.iter().map(|x| x * x).sum::<f64>().sqrt();
    BodyDescription {
        name: name.into(),
        parent,
        position,
        orientation: orientation.map(|x| x / norm),
        joint: joint.map(|(kind, axis, anchor)| {
            let n = axis.iter().map(|x| x * x).sum::<f64>().sqrt();
            JointDescription {
                kind,
                axis: axis.map(|x| x / n),
                anchor,
                armature: 0.0,
                damping: 0.0,
                torque_range: None,
            }
        }),
        mass,
        com,
        inertia,
    }
}

/// The paper's two-link arm (angles from the horizontal, hinge axis −y, x–z plane, gravity −z).
fn two_link_chain(p: &TwoLinkArm) -> ChainDescription {
    let diag = |i: f64| [[i, 0.0, 0.0], [0.0, i, 0.0], [0.0, 0.0, i]];
    let hinge = Some((JointKind::Hinge, [0.0, -1.0, 0.0], [0.0; 3]));
    ChainDescription {
        gravity: [0.0, 0.0, -p.g],
        bodies: vec![
            body(
                "link1",
                None,
                [0.0; 3],
                [1.0, 0.0, 0.0, 0.0],
                hinge,
                p.m1,
                [p.com[0], 0.0, 0.0],
                diag(p.inertia[0]),
            ),
            body(
                "link2",
                Some(0),
                [p.l1, 0.0, 0.0],
                [1.0, 0.0, 0.0, 0.0],
                hinge,
                p.m2,
                [p.com[1], 0.0, 0.0],
                diag(p.inertia[1]),
            ),
        ],
    }
}

/// A 6-joint spatial chain exercising every feature: skew axes, anchors off the origin, a
/// slide, rotated body frames, full inertia tensors, a welded body mid-chain and one at the tip,
/// a welded base, armature and damping.
pub(crate) fn spatial_chain() -> ChainDescription {
    let full = |a: f64, b: f64, c: f64, d: f64, e: f64, f: f64| [[a, d, e], [d, b, f], [e, f, c]];
    let hinge = |axis: [f64; 3], anchor: [f64; 3]| Some((JointKind::Hinge, axis, anchor));
    let mut d = ChainDescription {
        gravity: [0.3, -0.2, -9.81],
        bodies: vec![
            body(
                "base",
                None,
                [0.1, 0.0, 0.2],
                [0.9, 0.1, 0.0, 0.3],
                None,
                3.0,
                [0.0, 0.0, 0.05],
                full(0.1, 0.1, 0.1, 0.0, 0.0, 0.0),
            ),
            body(
                "l1",
                Some(0),
                [0.0, 0.0, 0.3],
                [1.0, 0.0, 0.0, 0.0],
                hinge([0.0, 0.0, 1.0], [0.0; 3]),
                2.0,
                [0.01, 0.02, 0.15],
                full(0.05, 0.04, 0.02, 0.002, -0.001, 0.003),
            ),
            body(
                "l2",
                Some(1),
                [0.05, 0.0, 0.3],
                [0.7, 0.7, 0.1, 0.0],
                hinge([0.0, 1.0, 0.2], [0.0, 0.02, -0.03]),
                1.5,
                [0.2, 0.0, 0.01],
                full(0.01, 0.06, 0.06, 0.001, 0.0, -0.002),
            ),
            body(
                "bracket",
                Some(2),
                [0.4, 0.01, 0.0],
                [0.9, 0.0, 0.3, 0.2],
                None,
                0.4,
                [0.02, 0.0, 0.0],
                full(0.002, 0.003, 0.003, 0.0005, 0.0, 0.0),
            ),
            body(
                "l3",
                Some(3),
                [0.05, 0.0, 0.0],
                [1.0, 0.0, 0.0, 0.0],
                Some((JointKind::Slide, [1.0, 0.1, 0.0], [0.0; 3])),
                1.0,
                [0.1, 0.0, 0.0],
                full(0.004, 0.01, 0.01, 0.0, 0.0, 0.001),
            ),
            body(
                "l4",
                Some(4),
                [0.2, 0.0, 0.0],
                [0.8, 0.0, 0.0, 0.6],
                hinge([1.0, 0.0, 0.0], [0.01, 0.0, 0.0]),
                0.8,
                [0.0, 0.05, 0.02],
                full(0.003, 0.002, 0.003, 0.0, 0.0005, 0.0),
            ),
            body(
                "l5",
                Some(5),
                [0.0, 0.1, 0.05],
                [0.6, 0.0, 0.8, 0.0],
                hinge([0.3, 0.3, 0.9], [0.0; 3]),
                0.5,
                [0.03, 0.0, 0.04],
                full(0.001, 0.0012, 0.0008, 0.0001, 0.0, 0.0002),
            ),
            body(
                "l6",
                Some(6),
                [0.0, 0.0, 0.08],
                [1.0, 0.0, 0.0, 0.0],
                hinge([0.0, 0.0, 1.0], [0.0, 0.0, 0.01]),
                0.3,
                [0.0, 0.0, 0.02],
                full(0.0004, 0.0004, 0.0002, 0.0, 0.0, 0.0),
            ),
            body(
                "payload",
                Some(7),
                [0.0, 0.0, 0.05],
                [0.9, 0.3, 0.3, 0.1],
                None,
                0.7,
                [0.01, 0.0, 0.02],
                full(0.002, 0.001, 0.002, 0.0, 0.0, 0.0003),
            ),
        ],
    };
    for (k, b) in d
        .bodies
        .iter_mut()
        .filter_map(|b| b.joint.as_mut())
        .enumerate()
    {
        b.armature = 0.01 * k as f64;
        b.damping = 0.1 + 0.05 * k as f64;
    }
    d
}

fn model(d: &ChainDescription) -> RigidBodyModel {
    RigidBodyModel::new(d).expect("test chain is valid")
}

fn mass(m: &mut RigidBodyModel, q: &DVector<f64>) -> DMatrix<f64> {
    let n = m.dof();
    let mut out = DMatrix::zeros(n, n);
    m.mass_matrix(q, &mut out);
    out
}

/// C q̇ without damping: the bias force less gravity.
fn coriolis_only(m: &mut RigidBodyModel, q: &DVector<f64>, qd: &DVector<f64>) -> DVector<f64> {
    let n = m.dof();
    let (mut b, mut g) = (DVector::zeros(n), DVector::zeros(n));
    m.bias_force(q, qd, &mut b);
    m.gravity(q, &mut g);
    b - g
}

fn state(n: usize) -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
    (
        proptest::collection::vec(-3.0f64..3.0, n),
        proptest::collection::vec(-5.0f64..5.0, n),
    )
}

fn rel_err(got: &[f64], want: &[f64]) -> f64 {
    let scale = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let diff = got
        .iter()
        .zip(want)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    diff / scale.max(f64::MIN_POSITIVE)
}

proptest! {
    /// The closed-form two-link arm and the rigid-body algorithms are different formulas for
    /// the same physics, so they agree to rounding: entries are sums of a few O(1) products,
    /// ~1e-16 relative each; 1e-12 of the largest entry leaves room and catches any wrong term.
    #[test]
    fn agrees_with_closed_form_two_link(
        q1 in -7.0f64..7.0, q2 in -7.0f64..7.0, v1 in -10.0f64..10.0, v2 in -10.0f64..10.0,
        i1 in 0.0f64..0.2, i2 in 0.0f64..0.2,
    ) {
        for p in [TwoLinkArm::PAPER, TwoLinkArm::PAPER.with_inertia([i1, i2])] {
            let mut m = model(&two_link_chain(&p));
            let (q, qd) = (DVector::from_vec(vec![q1, q2]), DVector::from_vec(vec![v1, v2]));
            let (q2v, qd2v) = (Vector2::new(q1, q2), Vector2::new(v1, v2));
            let mm = mass(&mut m, &q);
            let want: Matrix2<f64> = p.mass_matrix(&q2v);
            prop_assert!(rel_err(mm.as_slice(), want.as_slice()) < 1e-12, "M {mm} vs {want}");
            let mut c = DVector::zeros(2);
            m.coriolis_force(&q, &qd, &mut c);
            let want_c = p.coriolis(&q2v, &qd2v) * qd2v;
            prop_assert!(rel_err(c.as_slice(), want_c.as_slice()) < 1e-12, "Cq̇ {c} vs {want_c}");
            let mut g = DVector::zeros(2);
            NominalModel::gravity(&mut m, &q, &mut g);
            let want_g = p.gravity(&q2v);
            prop_assert!(rel_err(g.as_slice(), want_g.as_slice()) < 1e-12, "G {g} vs {want_g}");
        }
    }

    /// The one-pass M v + C q̇ of law (16) equals the composite-rigid-body M times v plus the
    /// Newton–Euler C q̇ (two algorithms, so this checks each against the other); armature and
    /// damping included. 1e-12 relative to the largest entry: a few hundred roundings.
    #[test]
    fn inertial_force_is_m_v_plus_coriolis((q, qd) in state(6), v in proptest::collection::vec(-20.0f64..20.0, 6)) {
        let mut desc = spatial_chain();
        for b in desc.bodies.iter_mut() {
            if let Some(j) = b.joint.as_mut() {
                j.armature = 0.01;
                j.damping = 0.3;
            }
        }
        let mut m = model(&desc);
        let (q, qd, v) = (DVector::from_vec(q), DVector::from_vec(qd), DVector::from_vec(v));
        let (mut mm, mut f, mut fast) = (DMatrix::zeros(6, 6), DVector::zeros(6), DVector::zeros(6));
        m.inertial_force(&q, &qd, &v, &mut mm, &mut f, &mut fast);
        let mut c = DVector::zeros(6);
        m.coriolis_force(&q, &qd, &mut c);
        let want = mass(&mut m, &q) * &v + c;
        prop_assert!(rel_err(fast.as_slice(), want.as_slice()) < 1e-12, "{fast} vs {want}");
    }

    /// P1: M is symmetric (exactly: the CRBA writes both triangles from one number) and positive
    /// definite (its Cholesky factorisation succeeds with every pivot > 0).
    #[test]
    fn mass_matrix_is_symmetric_positive_definite((q, _) in state(6)) {
        let mut m = model(&spatial_chain());
        let mm = mass(&mut m, &DVector::from_vec(q));
        prop_assert_eq!(&mm, &mm.transpose());
        prop_assert!(mm.clone().cholesky().is_some(), "M = {mm}");
    }

    /// P3 in energy form, q̇ᵀ Ṁ q̇ = 2 q̇ᵀ C q̇, with Ṁ by central differences along q̇. h = 1e-6
    /// gives truncation ~h²|M'''||q̇|³ ~ 1e-10 and rounding ~1e-16|M|/h ~ 1e-10; 1e-6 relative
    /// to |q̇|²·max|M| is above both and far below a wrong Coriolis term.
    #[test]
    fn energy_identity_holds((q, qd) in state(6)) {
        let mut m = model(&spatial_chain());
        let (q, qd) = (DVector::from_vec(q), DVector::from_vec(qd));
        let h = 1e-6;
        let mdot = (mass(&mut m, &(&q + &qd * h)) - mass(&mut m, &(&q - &qd * h))) / (2.0 * h);
        let lhs = qd.dot(&(&mdot * &qd));
        let rhs = 2.0 * qd.dot(&coriolis_only(&mut m, &q, &qd));
        let scale = qd.norm_squared() * mass(&mut m, &q).amax();
        prop_assert!((lhs - rhs).abs() < 1e-6 * scale, "q̇ᵀṀq̇ = {lhs}, 2q̇ᵀCq̇ = {rhs}");
    }

    /// The Christoffel C built from central differences of M reproduces the RNEA's C q̇, and
    /// Ṁ − 2C is skew-symmetric. Same difference budget as above: 1e-6 relative.
    #[test]
    fn christoffel_coriolis_matches_and_mdot_minus_2c_is_skew((q, qd) in state(6)) {
        let mut m = model(&spatial_chain());
        let n = 6;
        let (q, qd) = (DVector::from_vec(q), DVector::from_vec(qd));
        let h = 1e-6;
        let dm: Vec<DMatrix<f64>> = (0..n)
            .map(|k| {
                let mut e = DVector::zeros(n);
                e[k] = h;
                (mass(&mut m, &(&q + &e)) - mass(&mut m, &(&q - &e))) / (2.0 * h)
            })
            .collect();
        let c = DMatrix::from_fn(n, n, |i, j| {
            (0..n).map(|k| 0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)]) * qd[k]).sum::<f64>()
        });
        let mdot = (0..n).fold(DMatrix::zeros(n, n), |acc, k| acc + &dm[k] * qd[k]);
        let scale = qd.amax() * mass(&mut m, &q).amax();
        let cqd = coriolis_only(&mut m, &q, &qd);
        prop_assert!((&c * &qd - &cqd).amax() < 1e-6 * scale * qd.amax(), "{} vs {cqd}", &c * &qd);
        let s = &mdot - &c * 2.0;
        prop_assert!((&s + s.transpose()).amax() < 1e-6 * scale);
    }

    /// G = ∂PE/∂q by central differences. h = 1e-6: truncation ~h²|PE'''| ~ 1e-11 and rounding
    /// ~1e-16|PE|/h ~ 1e-9 N·m; 1e-7 relative to max|G| (~10 N·m) is above both.
    #[test]
    fn gravity_is_gradient_of_potential((q, _) in state(6)) {
        let mut m = model(&spatial_chain());
        let q = DVector::from_vec(q);
        let mut g = DVector::zeros(6);
        NominalModel::gravity(&mut m, &q, &mut g);
        let h = 1e-6;
        for k in 0..6 {
            let mut e = DVector::zeros(6);
            e[k] = h;
            let fd = (m.potential_energy(&(&q + &e)) - m.potential_energy(&(&q - &e))) / (2.0 * h);
            prop_assert!((fd - g[k]).abs() < 1e-7 * g.amax().max(1.0), "∂PE/∂q{k} = {fd}, G = {}", g[k]);
        }
    }

    /// Inverse dynamics undoes forward dynamics. The round trip goes through a Cholesky solve of
    /// M with condition number ~1e3 here, so τ comes back to ~1e3 · 1e-16 relative; 1e-11.
    #[test]
    fn inverse_dynamics_undoes_forward_dynamics((q, qd) in state(6), tau in proptest::collection::vec(-20.0f64..20.0, 6)) {
        let mut m = model(&spatial_chain());
        let (q, qd, tau) = (DVector::from_vec(q), DVector::from_vec(qd), DVector::from_vec(tau));
        let mut qdd = DVector::zeros(6);
        m.forward_dynamics(&q, &qd, &tau, &mut qdd).unwrap();
        let mut back = DVector::zeros(6);
        m.inverse_dynamics(&q, &qd, &qdd, &mut back);
        prop_assert!((&back - &tau).amax() < 1e-11 * tau.amax().max(1.0), "{back} vs {tau}");
    }

    /// The kinetic energy summed over bodies equals ½ q̇ᵀ M q̇ from the CRBA: two computations
    /// of one number, a few dozen O(1) operations each. Their rounding is relative to the size
    /// of the terms, ½|q̇|² max|M|, not to the energy, which cancellation between joints moving
    /// against each other can make far smaller (a seed in CI found 2e-13 of the energy): 1e-13
    /// of the terms' scale.
    #[test]
    fn kinetic_energy_is_half_qd_m_qd((q, qd) in state(6)) {
        let mut m = model(&spatial_chain());
        let (q, qd) = (DVector::from_vec(q), DVector::from_vec(qd));
        let mm = mass(&mut m, &q);
        let want = 0.5 * qd.dot(&(&mm * &qd));
        let got = m.kinetic_energy(&q, &qd);
        let scale = 0.5 * qd.norm_squared() * mm.amax();
        prop_assert!((got - want).abs() < 1e-13 * scale.max(1e-300), "{got} vs {want}");
    }
}

/// The transforms and composite inertias are cached per q: alternating between two
/// configurations gives the same numbers as fresh models (bit for bit: the same operations on
/// the same inputs).
#[test]
fn kinematics_cache_follows_q() {
    let d = spatial_chain();
    let mut shared = model(&d);
    let qa = DVector::from_vec(vec![0.1, -0.4, 0.05, 1.0, 2.0, -3.0]);
    let qb = DVector::from_vec(vec![-1.1, 0.7, -0.02, 0.3, 0.0, 1.5]);
    let qd = DVector::from_element(6, 0.7);
    for q in [&qa, &qb, &qa, &qb] {
        let mut fresh = model(&d);
        assert_eq!(mass(&mut shared, q), mass(&mut fresh, q));
        let (mut c1, mut c2) = (DVector::zeros(6), DVector::zeros(6));
        shared.coriolis_force(q, &qd, &mut c1);
        let mut fresh = model(&d);
        fresh.coriolis_force(q, &qd, &mut c2);
        assert_eq!(c1, c2);
        // G after M reuses M's composite inertias; a fresh model builds them for G alone.
        shared.gravity(q, &mut c1);
        model(&d).gravity(q, &mut c2);
        assert_eq!(c1, c2);
    }
}

/// Damping appears in C q̇ (as D q̇) and not in the bias force: exactly, the two differ by the
/// product damping · q̇ added last.
#[test]
fn damping_is_in_coriolis_force_not_in_bias() {
    let mut m = model(&spatial_chain());
    let q = DVector::from_vec(vec![0.3, 0.2, 0.1, -0.4, 0.5, 0.6]);
    let qd = DVector::from_vec(vec![1.0, -2.0, 0.5, 0.3, -0.7, 1.1]);
    let mut c = DVector::zeros(6);
    m.coriolis_force(&q, &qd, &mut c);
    let without = coriolis_only(&mut m, &q, &qd);
    let damping: Vec<f64> = spatial_chain()
        .bodies
        .iter()
        .filter_map(|b| b.joint.as_ref().map(|j| j.damping))
        .collect();
    for i in 0..6 {
        // 1e-12: `without` is bias − gravity, a difference of O(10) numbers.
        assert!((c[i] - without[i] - damping[i] * qd[i]).abs() < 1e-12);
    }
}

/// A massless tip link without armature makes M singular; forward dynamics says so.
#[test]
fn singular_mass_matrix_is_reported() {
    let mut d = two_link_chain(&TwoLinkArm::PAPER);
    d.bodies[1].mass = 0.0;
    let mut m = model(&d);
    let z = DVector::zeros(2);
    let mut out = DVector::zeros(2);
    let err = m.forward_dynamics(&z, &z, &z, &mut out).unwrap_err();
    assert!(matches!(
        err,
        DynamicsError::MassMatrixNotPositiveDefinite { joint: 1, .. }
    ));
}
