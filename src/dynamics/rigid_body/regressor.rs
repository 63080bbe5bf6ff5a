//! The inverse dynamics as a linear map of the links' inertial parameters: τ = Y(q, q̇, q̈) π,
//! ten parameters per link, the standard form of rigid-body identification (Atkeson, An and
//! Hollerbach 1986; Khalil and Dombre, *Modeling, Identification and Control of Robots*, 2002,
//! ch. 12).
//!
//! A link's parameters are those of its inertia about the link frame's origin, in link-frame
//! axes, with the bodies welded to it included: π_l = (m, h_x, h_y, h_z, Ī_xx, Ī_yy, Ī_zz,
//! Ī_xy, Ī_xz, Ī_yz), where h = m c is the first moment (c the centre of mass) and Ī_ab are
//! the entries of the rotational inertia tensor about the origin (so Ī_xy = −Σ m x y). The
//! spatial inertia is linear in these ten numbers, and so is the Newton–Euler force of a link
//! for given velocity and acceleration: column p of a link's block is the Newton–Euler pass of
//! a link whose inertia is the p-th unit one.

use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, UnitQuaternion, Vector3};

use super::{RigidBodyModel, Vector3 as V3};
use crate::dynamics::spatial::{Force, Inertia, Motion};
use crate::dynamics::JointDescription;

/// Inertial parameters per link.
pub const LINK_PARAMETERS: usize = 10;

/// The names of a link's ten parameters, in order.
pub const LINK_PARAMETER_NAMES: [&str; LINK_PARAMETERS] = [
    "m", "mx", "my", "mz", "Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz",
];

/// A link of the chain as the model holds it: the frames identification writes a model in.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkFrame {
    /// The name of the body that carries the joint.
    pub name: String,
    /// The link frame's origin in the previous link's frame (the world's for the first) at
    /// q = 0, m: welded bodies between two joints folded in.
    pub position: [f64; 3],
    /// Unit quaternion (w, x, y, z) from link to previous-link coordinates at q = 0.
    pub orientation: [f64; 4],
    /// The joint, axis and anchor in the link frame.
    pub joint: JointDescription,
}

/// The unit inertia of parameter `p` (0..10).
fn unit_inertia(p: usize) -> Inertia {
    let mut i = Inertia::ZERO;
    match p {
        0 => i.mass = 1.0,
        1..=3 => i.h[p - 1] = 1.0,
        4..=6 => i.rot[(p - 4, p - 4)] = 1.0,
        _ => {
            let (a, b) = [(0, 1), (0, 2), (1, 2)][p - 7];
            i.rot[(a, b)] = 1.0;
            i.rot[(b, a)] = 1.0;
        }
    }
    i
}

/// π_l of an inertia.
fn inertia_parameters(i: &Inertia) -> [f64; LINK_PARAMETERS] {
    let r = &i.rot;
    [
        i.mass,
        i.h.x,
        i.h.y,
        i.h.z,
        r[(0, 0)],
        r[(1, 1)],
        r[(2, 2)],
        r[(0, 1)],
        r[(0, 2)],
        r[(1, 2)],
    ]
}

impl RigidBodyModel {
    /// Y(q, q̇, q̈) into `out` (n × 10n): link l's parameters are columns 10l..10l+10, in the
    /// order of [`LINK_PARAMETER_NAMES`], gravity included. Armature and damping are not in it
    /// (their columns are q̈_j and q̇_j); `Y π` with [`Self::inertial_parameters`] is
    /// [`Self::inverse_dynamics`] without them.
    ///
    /// # Panics
    /// If a vector is not n long or `out` is not n × 10n.
    pub fn regressor_into(
        &mut self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
        out: &mut DMatrix<f64>,
    ) {
        let n = self.links.len();
        assert_eq!(
            out.shape(),
            (n, LINK_PARAMETERS * n),
            "Y has the wrong shape"
        );
        assert!(
            qd.len() == n && qdd.len() == n,
            "q̇ or q̈ has the wrong length"
        );
        self.update_kinematics(q);
        out.fill(0.0);
        let mut v = Motion::ZERO;
        let mut a = Motion {
            ang: V3::zeros(),
            lin: -self.gravity,
        };
        let mut forces = [Force::ZERO; LINK_PARAMETERS];
        for l in 0..n {
            let link = &self.links[l];
            let x = &self.ws.x[l];
            v = x.apply_motion(&v);
            a = x.apply_motion(&a);
            let vj = link.subspace.scaled(qd[l]);
            v = v.add(&vj);
            a = a
                .add(&v.cross_motion(&vj))
                .add(&link.subspace.scaled(qdd[l]));
            for (p, f) in forces.iter_mut().enumerate() {
                let unit = unit_inertia(p);
                *f = unit
                    .mul_motion(&a)
                    .add(&v.cross_force(&unit.mul_motion(&v)));
            }
            // The force across each joint from l down to the base.
            for i in (0..=l).rev() {
                for (p, f) in forces.iter_mut().enumerate() {
                    out[(i, LINK_PARAMETERS * l + p)] = self.links[i].subspace.dot(f);
                    if i > 0 {
                        *f = self.ws.x[i].apply_transpose_force(f);
                    }
                }
            }
        }
    }

    /// The links' inertial parameters π (10n, link by link, welded bodies included), the
    /// vector [`Self::regressor_into`] multiplies.
    pub fn inertial_parameters(&self) -> DVector<f64> {
        DVector::from_iterator(
            LINK_PARAMETERS * self.links.len(),
            self.links
                .iter()
                .flat_map(|l| inertia_parameters(&l.inertia)),
        )
    }

    /// Each link's frame and joint, base to tip.
    pub fn link_frames(&self) -> Vec<LinkFrame> {
        let bodies = self.desc.bodies.iter().filter(|b| b.joint.is_some());
        self.links
            .iter()
            .zip(bodies)
            .map(|(link, body)| {
                let (axes, origin) = link.fixed.child_pose();
                let q =
                    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(axes));
                let mut joint = body
                    .joint
                    .clone()
                    .unwrap_or_else(|| unreachable_joint(link));
                joint.axis = vec_array(&link.axis);
                joint.anchor = vec_array(&link.anchor);
                LinkFrame {
                    name: body.name.clone(),
                    position: vec_array(&origin),
                    orientation: [q.w, q.i, q.j, q.k],
                    joint,
                }
            })
            .collect()
    }
}

/// A joint description for a link (only reached if bodies and links disagree, which
/// [`RigidBodyModel::new`] rules out).
fn unreachable_joint(link: &super::Link) -> JointDescription {
    JointDescription {
        kind: link.kind,
        axis: vec_array(&link.axis),
        anchor: vec_array(&link.anchor),
        armature: link.armature,
        damping: link.damping,
        torque_range: None,
    }
}

fn vec_array(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Mass, centre of mass (m) and inertia about the centre of mass (kg·m²) of a link's ten
/// parameters; `None` if the mass is not positive.
pub fn link_inertial(pi: &[f64]) -> Option<(f64, [f64; 3], Matrix3<f64>)> {
    let m = pi[0];
    if m.is_nan() || m <= 0.0 {
        return None;
    }
    let c = Vector3::new(pi[1], pi[2], pi[3]) / m;
    let rot = Matrix3::new(
        pi[4], pi[7], pi[8], //
        pi[7], pi[5], pi[9], //
        pi[8], pi[9], pi[6],
    );
    let parallel = Matrix3::identity() * c.norm_squared() - c * c.transpose();
    Some((m, vec_array(&c), rot - parallel * m))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A spatial chain with welded bodies, offsets, armature and damping.
    fn spatial() -> RigidBodyModel {
        RigidBodyModel::new(&super::super::tests::spatial_chain()).unwrap()
    }

    /// Y π is the Newton–Euler inverse dynamics (less armature and damping) at random states:
    /// the same arithmetic regrouped, so agreement to 1e-12 relative (round-off of a few
    /// hundred products) is the check.
    #[test]
    fn regressor_times_parameters_is_inverse_dynamics() {
        let mut model = spatial();
        let n = model.links.len();
        let pi = model.inertial_parameters();
        let mut y = DMatrix::zeros(n, LINK_PARAMETERS * n);
        let mut tau = DVector::zeros(n);
        for s in 0..5 {
            let f = |k: usize| ((s * 7 + k * 3) as f64 * 0.731).sin() * 2.0;
            let q = DVector::from_fn(n, |j, _| f(j));
            let qd = DVector::from_fn(n, |j, _| f(j + n));
            let qdd = DVector::from_fn(n, |j, _| f(j + 2 * n));
            model.regressor_into(&q, &qd, &qdd, &mut y);
            model.inverse_dynamics(&q, &qd, &qdd, &mut tau);
            for j in 0..n {
                let link = &model.links[j];
                tau[j] -= link.armature * qdd[j] + link.damping * qd[j];
            }
            let by_y = &y * &pi;
            let scale = tau.amax().max(1.0);
            assert!(
                (by_y - &tau).amax() <= 1e-12 * scale,
                "sample {s}: {tau} against Yπ"
            );
        }
    }

    /// A link's parameters give back the mass, centre of mass and inertia they were made of.
    #[test]
    fn parameters_round_trip_to_inertial() {
        let com = Vector3::new(0.1, -0.2, 0.3);
        let about_com = Matrix3::new(0.5, 0.01, 0.02, 0.01, 0.4, 0.03, 0.02, 0.03, 0.3);
        let pi = inertia_parameters(&Inertia::from_com(2.0, &com, &about_com));
        let (m, c, i) = link_inertial(&pi).unwrap();
        assert_eq!(m, 2.0);
        assert!((Vector3::from(c) - com).amax() < 1e-15);
        assert!((i - about_com).amax() < 1e-15);
    }
}
