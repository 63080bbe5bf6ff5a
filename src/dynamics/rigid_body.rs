//! The rigid-body model of a serial chain: M(q) by the composite-rigid-body algorithm and
//! C(q, q̇)q̇, G(q) by recursive Newton–Euler (Featherstone, *Rigid Body Dynamics Algorithms*,
//! 2008, tables 6.2 and 5.1), with spatial vectors in body frames.
//!
//! Welded bodies are fused, once, into the body whose joint moves them (or into the world), so the
//! algorithms run over the n jointed links only. The link transforms are computed once per q and
//! reused while q is unchanged, so M(q), C(q, q̇)q̇ and G(q) at the same q cost one set of sines
//! and cosines; so are the composite inertias, which give G(q) almost free after M(q). Every
//! workspace is sized in [`RigidBodyModel::new`]; no method allocates.

use nalgebra::{DMatrix, DVector, Matrix3, Quaternion, UnitQuaternion, Vector3};

use super::chain::{ChainDescription, ChainError, JointKind};
use super::spatial::{Force, Inertia, Motion, Transform};
use super::NominalModel;

/// Why forward dynamics has no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// M(q) is not positive definite (only for a chain with massless links and no armature).
    #[error(
        "the mass matrix is not positive definite: pivot {pivot} at joint {joint} (expected > 0; \
         a massless link without armature?)"
    )]
    MassMatrixNotPositiveDefinite {
        /// The joint at which the Cholesky factorisation failed.
        joint: usize,
        /// The pivot found there, kg·m² or kg.
        pivot: f64,
    },
}

/// One jointed link, with every welded body it carries fused in.
#[derive(Debug, Clone)]
struct Link {
    /// From the previous link's frame (the world for link 0) to this link's frame at q = 0.
    fixed: Transform,
    kind: JointKind,
    /// Unit joint axis in the link frame.
    axis: Vector3<f64>,
    /// Hinge anchor in the link frame, m.
    anchor: Vector3<f64>,
    /// axis× and (axis×)², for Rodrigues' formula.
    cross: Matrix3<f64>,
    cross_squared: Matrix3<f64>,
    /// Motion subspace S: the link's spatial velocity per unit q̇, in the link frame.
    subspace: Motion,
    /// The link's inertia and that of its welded bodies, in the link frame.
    inertia: Inertia,
    armature: f64,
    damping: f64,
}

/// Buffers sized once; `kin_q` is the q the transforms `x` belong to.
#[derive(Debug, Clone)]
struct Workspace {
    kin_q: Vec<f64>,
    kin_valid: bool,
    /// `composite` belongs to `kin_q`.
    composite_valid: bool,
    /// Previous link → link i at `kin_q`.
    x: Vec<Transform>,
    f: Vec<Force>,
    composite: Vec<Inertia>,
    /// M and then its Cholesky factor, for forward dynamics.
    factor: DMatrix<f64>,
    rhs: DVector<f64>,
}

/// A nominal model of a fixed-base serial chain with hinge and slide joints, from a
/// [`ChainDescription`]. Pure Rust: it never calls the simulator.
///
/// τ = M(q) q̈ + C(q, q̇) q̇ + G(q) + D q̇, with D the diagonal of the joints' viscous damping and
/// each joint's armature on M's diagonal. Units: rad, N·m for hinges; m, N for slides.
#[derive(Debug, Clone)]
pub struct RigidBodyModel {
    desc: ChainDescription,
    links: Vec<Link>,
    /// World gravity, m/s².
    gravity: Vector3<f64>,
    /// −Σ m g·p_com of the bodies welded to the world, J (a constant of the potential energy).
    fixed_potential: f64,
    /// The joints' torque limits (±∞ where a joint has none), if any joint has some.
    torque_limits: Option<Vec<[f64; 2]>>,
    ws: Workspace,
}

fn rotation(quat_wxyz: &[f64; 4]) -> Matrix3<f64> {
    let [w, x, y, z] = *quat_wxyz;
    UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z))
        .to_rotation_matrix()
        .into_inner()
}

fn vec3(v: &[f64; 3]) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

impl RigidBodyModel {
    /// Builds the model of a chain: validates it, fuses welded bodies into their links and sizes
    /// every workspace.
    ///
    /// # Errors
    /// What [`ChainDescription::validate`] finds.
    pub fn new(desc: &ChainDescription) -> Result<Self, ChainError> {
        desc.validate()?;
        let mut links: Vec<Link> = Vec::with_capacity(desc.dof());
        // For every body: the link it moves with (None = the world) and the transform from that
        // link's frame to the body's frame.
        let mut frames: Vec<(Option<usize>, Transform)> = Vec::with_capacity(desc.bodies.len());
        let mut world_static = Inertia::ZERO;
        for b in &desc.bodies {
            let local = Transform::from_pose(&rotation(&b.orientation), &vec3(&b.position));
            let (parent_link, to_parent) = match b.parent {
                None => (None, Transform::IDENTITY),
                Some(p) => frames[p],
            };
            let to_body = to_parent.then(&local);
            let own = Inertia::from_com(
                b.mass,
                &vec3(&b.com),
                &Matrix3::from_fn(|r, c| 0.5 * (b.inertia[r][c] + b.inertia[c][r])),
            );
            match &b.joint {
                Some(j) => {
                    let axis = vec3(&j.axis).normalize();
                    let anchor = vec3(&j.anchor);
                    let subspace = match j.kind {
                        JointKind::Hinge => Motion {
                            ang: axis,
                            lin: anchor.cross(&axis),
                        },
                        JointKind::Slide => Motion {
                            ang: Vector3::zeros(),
                            lin: axis,
                        },
                    };
                    frames.push((Some(links.len()), Transform::IDENTITY));
                    links.push(Link {
                        fixed: to_body,
                        kind: j.kind,
                        axis,
                        anchor,
                        cross: axis.cross_matrix(),
                        cross_squared: axis.cross_matrix() * axis.cross_matrix(),
                        subspace,
                        inertia: own,
                        armature: j.armature,
                        damping: j.damping,
                    });
                }
                None => {
                    frames.push((parent_link, to_body));
                    let fused = to_body.transpose_inertia(&own);
                    match parent_link {
                        Some(k) => links[k].inertia = links[k].inertia.add(&fused),
                        None => world_static = world_static.add(&fused),
                    }
                }
            }
        }
        let gravity = vec3(&desc.gravity);
        let n = links.len();
        let ranges: Vec<Option<[f64; 2]>> = desc
            .bodies
            .iter()
            .filter_map(|b| b.joint.as_ref().map(|j| j.torque_range))
            .collect();
        let torque_limits = ranges.iter().any(Option::is_some).then(|| {
            ranges
                .iter()
                .map(|r| r.unwrap_or([f64::NEG_INFINITY, f64::INFINITY]))
                .collect()
        });
        Ok(RigidBodyModel {
            desc: desc.clone(),
            links,
            gravity,
            fixed_potential: -gravity.dot(&world_static.h),
            torque_limits,
            ws: Workspace {
                kin_q: vec![0.0; n],
                kin_valid: false,
                composite_valid: false,
                x: vec![Transform::IDENTITY; n],
                f: vec![Force::ZERO; n],
                composite: vec![Inertia::ZERO; n],
                factor: DMatrix::zeros(n, n),
                rhs: DVector::zeros(n),
            },
        })
    }

    /// The description the model was built from.
    pub fn description(&self) -> &ChainDescription {
        &self.desc
    }

    /// The bias force C(q, q̇) q̇ + G(q), without damping: what MuJoCo calls `qfrc_bias`. N·m or N.
    pub fn bias_force(&mut self, q: &DVector<f64>, qd: &DVector<f64>, out: &mut DVector<f64>) {
        self.check_len(q, out);
        self.update_kinematics(q);
        self.newton_euler(Some(qd), None, true, out);
    }

    /// The joint forces τ = M(q) q̈ + C(q, q̇) q̇ + G(q) + D q̇ that produce the accelerations `qdd`
    /// (rad/s² or m/s²), N·m or N.
    pub fn inverse_dynamics(
        &mut self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        self.check_len(q, out);
        self.update_kinematics(q);
        self.newton_euler(Some(qd), Some(qdd), true, out);
        self.add_damping(qd, out);
        // The rotor inertia is no body's, so the Newton–Euler pass cannot see it.
        for (i, link) in self.links.iter().enumerate() {
            out[i] += link.armature * qdd[i];
        }
    }

    /// The accelerations q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − G(q) − D q̇) under joint forces `tau`
    /// (N·m or N), rad/s² or m/s², by a Cholesky factorisation of M kept in the workspace.
    ///
    /// # Errors
    /// [`DynamicsError::MassMatrixNotPositiveDefinite`] if M(q) cannot be factorised; `out` is then
    /// unspecified.
    pub fn forward_dynamics(
        &mut self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        tau: &DVector<f64>,
        out: &mut DVector<f64>,
    ) -> Result<(), DynamicsError> {
        self.check_len(q, out);
        let mut factor = std::mem::take(&mut self.ws.factor);
        let mut rhs = std::mem::take(&mut self.ws.rhs);
        self.mass_matrix_into(q, &mut factor);
        self.newton_euler(Some(qd), None, true, &mut rhs);
        self.add_damping(qd, &mut rhs);
        for (r, t) in rhs.iter_mut().zip(tau.iter()) {
            *r = t - *r;
        }
        let result = cholesky_in_place(&mut factor);
        if result.is_ok() {
            cholesky_solve(&factor, &rhs, out);
        }
        self.ws.factor = factor;
        self.ws.rhs = rhs;
        result
    }

    /// The kinetic energy ½ q̇ᵀ M(q) q̇, J: the links' and the joints' armature (rotors'), summed
    /// body by body from the spatial velocities, without forming M.
    pub fn kinetic_energy(&mut self, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
        assert_eq!(q.len(), self.links.len(), "q has the wrong length");
        self.update_kinematics(q);
        let mut energy = 0.0;
        let mut v = Motion::ZERO;
        for (i, link) in self.links.iter().enumerate() {
            v = self.ws.x[i]
                .apply_motion(&v)
                .add(&link.subspace.scaled(qd[i]));
            energy +=
                0.5 * v.dot(&link.inertia.mul_motion(&v)) + 0.5 * link.armature * qd[i] * qd[i];
        }
        energy
    }

    /// The potential energy in gravity, −Σ m g · p_com over every body (world-welded ones
    /// included, as a constant), J; zero at the world origin.
    pub fn potential_energy(&mut self, q: &DVector<f64>) -> f64 {
        assert_eq!(q.len(), self.links.len(), "q has the wrong length");
        self.update_kinematics(q);
        let mut energy = self.fixed_potential;
        let mut world = Transform::IDENTITY;
        for (i, link) in self.links.iter().enumerate() {
            world = world.then(&self.ws.x[i]);
            let (axes, origin) = world.child_pose();
            // m p_com in world coordinates: m p + R h.
            let moment = origin * link.inertia.mass + axes * link.inertia.h;
            energy -= self.gravity.dot(&moment);
        }
        energy
    }

    fn check_len(&self, q: &DVector<f64>, out: &DVector<f64>) {
        assert_eq!(q.len(), self.links.len(), "q has the wrong length");
        assert_eq!(out.len(), self.links.len(), "out has the wrong length");
    }

    /// Sets the link transforms for `q`, unless they already belong to it.
    fn update_kinematics(&mut self, q: &DVector<f64>) {
        if self.ws.kin_valid && self.ws.kin_q.as_slice() == q.as_slice() {
            return;
        }
        for (i, link) in self.links.iter().enumerate() {
            let joint = match link.kind {
                JointKind::Hinge => {
                    // Rodrigues: R = 1 + sin q K + (1 − cos q) K², K = axis×, and E = Rᵀ flips
                    // the sign of the antisymmetric K.
                    let (s, c) = q[i].sin_cos();
                    let e = Matrix3::identity() - link.cross * s + link.cross_squared * (1.0 - c);
                    // The anchor stays put: origin + R anchor = anchor.
                    Transform {
                        rot: e,
                        trans: link.anchor - e.tr_mul(&link.anchor),
                    }
                }
                JointKind::Slide => Transform {
                    rot: Matrix3::identity(),
                    trans: link.axis * q[i],
                },
            };
            self.ws.x[i] = link.fixed.then(&joint);
        }
        self.ws.kin_q.copy_from_slice(q.as_slice());
        self.ws.kin_valid = true;
        self.ws.composite_valid = false;
    }

    /// Recursive Newton–Euler over the current transforms: the joint forces for velocities `qd`
    /// and accelerations `qdd` (zero where `None`), in gravity if `with_gravity`; no damping.
    fn newton_euler(
        &mut self,
        qd: Option<&DVector<f64>>,
        qdd: Option<&DVector<f64>>,
        with_gravity: bool,
        out: &mut DVector<f64>,
    ) {
        let n = self.links.len();
        if let Some(qd) = qd {
            assert_eq!(qd.len(), n, "qd has the wrong length");
        }
        if let Some(qdd) = qdd {
            assert_eq!(qdd.len(), n, "qdd has the wrong length");
        }
        let ws = &mut self.ws;
        // Gravity enters as an upward acceleration of the base (Featherstone §5.3).
        let mut v_prev = Motion::ZERO;
        let mut a_prev = Motion {
            ang: Vector3::zeros(),
            lin: if with_gravity {
                -self.gravity
            } else {
                Vector3::zeros()
            },
        };
        for (i, link) in self.links.iter().enumerate() {
            let x = &ws.x[i];
            let mut v = x.apply_motion(&v_prev);
            let mut a = x.apply_motion(&a_prev);
            if let Some(qd) = qd {
                let vj = link.subspace.scaled(qd[i]);
                v = v.add(&vj);
                a = a.add(&v.cross_motion(&vj));
            }
            if let Some(qdd) = qdd {
                a = a.add(&link.subspace.scaled(qdd[i]));
            }
            let inertia = &link.inertia;
            ws.f[i] = inertia
                .mul_motion(&a)
                .add(&v.cross_force(&inertia.mul_motion(&v)));
            v_prev = v;
            a_prev = a;
        }
        for i in (0..n).rev() {
            out[i] = self.links[i].subspace.dot(&ws.f[i]);
            if i > 0 {
                let to_parent = ws.x[i].apply_transpose_force(&ws.f[i]);
                ws.f[i - 1] = ws.f[i - 1].add(&to_parent);
            }
        }
    }

    fn add_damping(&self, qd: &DVector<f64>, out: &mut DVector<f64>) {
        for (i, link) in self.links.iter().enumerate() {
            out[i] += link.damping * qd[i];
        }
    }

    /// The inertia of each link with everything downstream of it (Featherstone's I^c), for the
    /// current transforms, unless already computed for them.
    fn update_composites(&mut self) {
        let ws = &mut self.ws;
        if ws.composite_valid {
            return;
        }
        for (c, link) in ws.composite.iter_mut().zip(&self.links) {
            *c = link.inertia;
        }
        for i in (1..self.links.len()).rev() {
            let moved = ws.x[i].transpose_inertia(&ws.composite[i]);
            ws.composite[i - 1] = ws.composite[i - 1].add(&moved);
        }
        ws.composite_valid = true;
    }

    /// G(q) from the composite inertias: at rest the only acceleration is the base's −g, the same
    /// spatial vector in every frame, so the force across joint i is I^c_i (X_0→i (−g)) and
    /// G_i = S_iᵀ I^c_i a_i. The composites are shared with M(q), so after M, G costs n products.
    fn gravity_from_composites(&mut self, q: &DVector<f64>, out: &mut DVector<f64>) {
        self.update_kinematics(q);
        self.update_composites();
        let mut a = Motion {
            ang: Vector3::zeros(),
            lin: -self.gravity,
        };
        for (i, link) in self.links.iter().enumerate() {
            a = self.ws.x[i].apply_motion(&a);
            out[i] = link.subspace.dot(&self.ws.composite[i].mul_motion(&a));
        }
    }

    /// The composite-rigid-body algorithm, armature included.
    fn mass_matrix_into(&mut self, q: &DVector<f64>, out: &mut DMatrix<f64>) {
        let n = self.links.len();
        assert_eq!(q.len(), n, "q has the wrong length");
        assert_eq!(out.shape(), (n, n), "M has the wrong shape");
        self.update_kinematics(q);
        self.update_composites();
        let ws = &self.ws;
        for i in 0..n {
            let s = &self.links[i].subspace;
            let mut f = ws.composite[i].mul_motion(s);
            out[(i, i)] = s.dot(&f) + self.links[i].armature;
            for j in (0..i).rev() {
                f = ws.x[j + 1].apply_transpose_force(&f);
                let mij = self.links[j].subspace.dot(&f);
                out[(i, j)] = mij;
                out[(j, i)] = mij;
            }
        }
    }
}

/// Overwrites the lower triangle of the symmetric `m` with L, m = L Lᵀ.
fn cholesky_in_place(m: &mut DMatrix<f64>) -> Result<(), DynamicsError> {
    let n = m.nrows();
    for j in 0..n {
        let mut d = m[(j, j)];
        for k in 0..j {
            d -= m[(j, k)] * m[(j, k)];
        }
        if d.is_nan() || d <= 0.0 {
            return Err(DynamicsError::MassMatrixNotPositiveDefinite { joint: j, pivot: d });
        }
        let l = d.sqrt();
        m[(j, j)] = l;
        for i in j + 1..n {
            let mut s = m[(i, j)];
            for k in 0..j {
                s -= m[(i, k)] * m[(j, k)];
            }
            m[(i, j)] = s / l;
        }
    }
    Ok(())
}

/// Solves L Lᵀ x = b with the factor of [`cholesky_in_place`].
fn cholesky_solve(l: &DMatrix<f64>, b: &DVector<f64>, x: &mut DVector<f64>) {
    let n = l.nrows();
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * x[k];
        }
        x[i] = s / l[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = x[i];
        for k in i + 1..n {
            s -= l[(k, i)] * x[k];
        }
        x[i] = s / l[(i, i)];
    }
}

impl NominalModel for RigidBodyModel {
    fn dof(&self) -> usize {
        self.links.len()
    }

    fn torque_limits(&self) -> Option<&[[f64; 2]]> {
        self.torque_limits.as_deref()
    }

    fn try_clone_box(&self) -> Option<Box<dyn NominalModel>> {
        Some(Box::new(self.clone()))
    }

    fn mass_matrix(&mut self, q: &DVector<f64>, out: &mut DMatrix<f64>) {
        self.mass_matrix_into(q, out);
    }

    fn coriolis_force(&mut self, q: &DVector<f64>, qd: &DVector<f64>, out: &mut DVector<f64>) {
        self.check_len(q, out);
        self.update_kinematics(q);
        self.newton_euler(Some(qd), None, false, out);
        self.add_damping(qd, out);
    }

    fn gravity(&mut self, q: &DVector<f64>, out: &mut DVector<f64>) {
        self.check_len(q, out);
        self.gravity_from_composites(q, out);
    }

    /// One Newton–Euler pass with q̈ = v and no gravity (about half the cost of the composite-
    /// rigid-body M, a product and a second pass); armature and damping as in M and C q̇.
    fn inertial_force(
        &mut self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        v: &DVector<f64>,
        _mass: &mut DMatrix<f64>,
        _force: &mut DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        self.check_len(q, out);
        self.update_kinematics(q);
        self.newton_euler(Some(qd), Some(v), false, out);
        for (i, link) in self.links.iter().enumerate() {
            out[i] += link.armature * v[i];
        }
        self.add_damping(qd, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::chain::{BodyDescription, JointDescription};
    use crate::dynamics::ArmParams;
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
    fn two_link_chain(p: &ArmParams) -> ChainDescription {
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
        let full =
            |a: f64, b: f64, c: f64, d: f64, e: f64, f: f64| [[a, d, e], [d, b, f], [e, f, c]];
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
            for p in [ArmParams::PAPER, ArmParams::PAPER.with_inertia([i1, i2])] {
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
        let mut d = two_link_chain(&ArmParams::PAPER);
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
}
