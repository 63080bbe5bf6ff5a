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
        "the mass matrix is not positive definite: pivot {pivot_} at joint {joint} (expected > 0; \
         a massless link without armature?)", pivot_ = crate::format::number(*.pivot))]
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

mod regressor;
#[cfg(test)]
mod tests;

pub use regressor::{link_inertial, LinkFrame, LINK_PARAMETERS, LINK_PARAMETER_NAMES};
