//! The plain description of a fixed-base serial chain of rigid bodies with hinge and slide joints:
//! the numbers a [`RigidBodyModel`](super::RigidBodyModel) is built from, readable from and
//! writable to JSON.
//!
//! The conventions are MuJoCo's, so that a model compiled by MuJoCo copies into it number for number:
//! quaternions are (w, x, y, z); a body's frame is placed in its parent's frame by `position` and
//! `orientation` at q = 0; a hinge turns the body about `axis` through `anchor`, a slide moves it
//! along `axis`, both given in the body's own frame.
//!
//! Unit quaternions and axes: a norm within [`UNIT_TOLERANCE`] of 1 is accepted (and the model
//! normalises it); anything further from 1 is refused rather than silently rescaled, because it
//! usually means a wrong number rather than rounding.

use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, SymmetricEigen};
use serde::{Deserialize, Serialize};

/// Largest chain description file read, bytes: a description is a few kB per body; the bound
/// keeps a wrong path (a log, a device) from being read without end.
pub const MAX_CHAIN_BYTES: u64 = 16 << 20;

/// How far from 1 the norm of a quaternion or joint axis may be (absolute): rounding in a file
/// written with 9 or more significant digits stays below it.
pub const UNIT_TOLERANCE: f64 = 1e-9;

/// Relative tolerance for an inertia tensor's symmetry, positive semi-definiteness and triangle
/// inequality, against its largest entry: round-off of a rotated diagonal tensor is ~1e-16 of it.
pub const INERTIA_TOLERANCE: f64 = 1e-9;

/// A fixed-base serial chain: gravity and the bodies, parents before children.
///
/// Joints are numbered in body order: joint j is the joint of the j-th body that has one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChainDescription {
    /// Gravitational acceleration in the world frame, m/s² (e.g. `[0, 0, -9.81]`).
    pub gravity: [f64; 3],
    /// The bodies; a body's parent comes before it.
    pub bodies: Vec<BodyDescription>,
}

/// One rigid body and the joint (if any) that connects it to its parent.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyDescription {
    /// A name for messages.
    pub name: String,
    /// Index in `bodies` of the parent, which must come earlier; `None` = the fixed world.
    pub parent: Option<usize>,
    /// The body frame's origin in the parent frame at q = 0, m (MuJoCo `body_pos`).
    pub position: [f64; 3],
    /// Unit quaternion (w, x, y, z) of the parent → body rotation at q = 0: it turns parent axes
    /// into body axes, i.e. maps body coordinates to parent coordinates (MuJoCo `body_quat`).
    pub orientation: [f64; 4],
    /// The joint to the parent; `None` = welded to the parent.
    pub joint: Option<JointDescription>,
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the body frame, m.
    pub com: [f64; 3],
    /// Inertia tensor about the centre of mass, in body-frame axes, kg·m² (full and symmetric).
    pub inertia: [[f64; 3]; 3],
}

/// A one-degree-of-freedom joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointDescription {
    /// Hinge (revolute, q in rad) or slide (prismatic, q in m).
    pub kind: JointKind,
    /// Unit axis in the body frame (rotation axis, right-handed, or direction of travel).
    pub axis: [f64; 3],
    /// A point on a hinge's axis in the body frame, m (MuJoCo `jnt_pos`); unused by a slide.
    pub anchor: [f64; 3],
    /// Rotor inertia reflected to the joint, added to M's diagonal: kg·m² (hinge) or kg (slide).
    #[serde(default)]
    pub armature: f64,
    /// Viscous damping coefficient: the joint feels −damping · q̇; N·m·s/rad (hinge) or N·s/m
    /// (slide).
    #[serde(default)]
    pub damping: f64,
    /// The motor's torque limits [lower, upper], N·m (hinge) or N (slide), with
    /// lower < 0 < upper; absent = unlimited.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_range: Option<[f64; 2]>,
}

/// The kind of a one-degree-of-freedom joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointKind {
    /// Revolute: rotation about the axis through the anchor, rad.
    Hinge,
    /// Prismatic: translation along the axis, m.
    Slide,
}

/// What is wrong with a chain description, and where.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ChainError {
    /// The file cannot be read.
    #[error("{path}: cannot read the chain description: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not JSON of the expected shape.
    #[error("{path}: {key}: {message}")]
    Json {
        /// The file.
        path: PathBuf,
        /// Where in the document, e.g. `bodies[2].joint.kind` (`.` for the whole document).
        key: String,
        /// The parser's message.
        message: String,
    },
    /// The description read from `path` is not valid.
    #[error("{path}: {problem}")]
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong with its content.
        problem: Box<ChainError>,
    },
    /// A gravity component is not finite.
    #[error("gravity[{index}]: {value_} is not allowed: expected a finite number, m/s²", value_ = crate::format::number(*.value))]
    Gravity {
        /// Component 0, 1 or 2.
        index: usize,
        /// The value found.
        value: f64,
    },
    /// A number of a body is outside its allowed range (or not finite).
    #[error("bodies[{body}] ({name:?}).{field}: {value_} is not allowed: expected {expected}", value_ = crate::format::number(*.value))]
    OutOfRange {
        /// Index of the body.
        body: usize,
        /// Its name.
        name: String,
        /// The field, e.g. `mass` or `joint.axis[2]`.
        field: String,
        /// The value found.
        value: f64,
        /// What is allowed, e.g. `a finite number >= 0`.
        expected: &'static str,
    },
    /// A parent index does not refer to an earlier body.
    #[error(
        "bodies[{body}] ({name:?}).parent: {parent} is not allowed: expected the index of an \
         earlier body (0..{body}) or null for the world"
    )]
    ParentNotEarlier {
        /// Index of the body.
        body: usize,
        /// Its name.
        name: String,
        /// The parent index found.
        parent: usize,
    },
    /// A quaternion or axis is not of unit length.
    #[error(
        "bodies[{body}] ({name:?}).{field}: length {norm_} is not allowed: expected a unit vector \
         (length 1 within {UNIT_TOLERANCE:e})", norm_ = crate::format::number(*.norm))]
    NotUnit {
        /// Index of the body.
        body: usize,
        /// Its name.
        name: String,
        /// `orientation` or `joint.axis`.
        field: &'static str,
        /// Its Euclidean length.
        norm: f64,
    },
    /// An inertia tensor is not symmetric.
    #[error(
        "bodies[{body}] ({name:?}).inertia: [{row}][{col}] = {value_} but [{col}][{row}] = \
         {transposed_}: expected a symmetric tensor", value_ = crate::format::number(*.value), transposed_ = crate::format::number(*.transposed))]
    InertiaNotSymmetric {
        /// Index of the body.
        body: usize,
        /// Its name.
        name: String,
        /// Row of the first mismatch.
        row: usize,
        /// Column of the first mismatch.
        col: usize,
        /// `inertia[row][col]`, kg·m².
        value: f64,
        /// `inertia[col][row]`, kg·m².
        transposed: f64,
    },
    /// An inertia tensor has principal moments that no rigid body has: a negative one, or one
    /// larger than the sum of the other two.
    #[error(
        "bodies[{body}] ({name:?}).inertia: principal moments {principal:?} kg·m² are not \
         allowed: expected all >= 0 and each at most the sum of the other two"
    )]
    InertiaNotPhysical {
        /// Index of the body.
        body: usize,
        /// Its name.
        name: String,
        /// The eigenvalues of the tensor, ascending, kg·m².
        principal: [f64; 3],
    },
    /// No body has a joint.
    #[error("the chain has no joint: expected at least one body with a hinge or slide joint")]
    NoJoints,
    /// A joint does not hang off the previous joint's body (or its welded descendants), so the
    /// joints form a tree, not a chain.
    #[error(
        "bodies[{body}] ({name:?}) is joint {joint} but moves with {moves_with}, not with joint \
         {previous}'s body: expected a serial chain (each joint downstream of the previous one)"
    )]
    Branch {
        /// Index of the body.
        body: usize,
        /// Its name.
        name: String,
        /// Its joint number.
        joint: usize,
        /// What its parent moves with: `the world` or `bodies[k] ("name")`.
        moves_with: String,
        /// That body's index k (`None` for the world).
        moves_with_body: Option<usize>,
        /// joint − 1.
        previous: usize,
    },
}

impl ChainDescription {
    /// Reads and validates a JSON description.
    ///
    /// # Errors
    /// [`ChainError::Io`] if the file cannot be read, [`ChainError::Json`] if it is not a
    /// description, [`ChainError::File`] if the description is not valid (see
    /// [`ChainDescription::validate`]).
    pub fn from_json_file(path: &Path) -> Result<Self, ChainError> {
        let text = crate::files::read_text_bounded(path, MAX_CHAIN_BYTES, "a chain description")
            .map_err(|source| ChainError::Io {
                path: path.to_path_buf(),
                source,
            })?;
        let json_error = |key: String, message: String| ChainError::Json {
            path: path.to_path_buf(),
            key,
            message,
        };
        let mut de = serde_json::Deserializer::from_str(&text);
        let desc: ChainDescription = serde_path_to_error::deserialize(&mut de)
            .map_err(|e| json_error(e.path().to_string(), e.into_inner().to_string()))?;
        de.end()
            .map_err(|e| json_error(".".into(), e.to_string()))?;
        desc.validate().map_err(|problem| ChainError::File {
            path: path.to_path_buf(),
            problem: Box::new(problem),
        })?;
        Ok(desc)
    }

    /// The number of joints (bodies with a joint).
    pub fn dof(&self) -> usize {
        self.bodies.iter().filter(|b| b.joint.is_some()).count()
    }

    /// Checks that every number is finite and physical, that parents come first, and that the
    /// joints form one serial chain (welded bodies may hang anywhere).
    ///
    /// # Errors
    /// The first problem found, naming the body, the field, the value and what is allowed.
    pub fn validate(&self) -> Result<(), ChainError> {
        for (index, &value) in self.gravity.iter().enumerate() {
            if !value.is_finite() {
                return Err(ChainError::Gravity { index, value });
            }
        }
        for (i, b) in self.bodies.iter().enumerate() {
            b.validate(i)?;
        }
        // The body (index) whose motion each body shares: itself if it has a joint, else its
        // parent's; None for bodies welded to the world.
        let mut moves_with: Vec<Option<usize>> = Vec::with_capacity(self.bodies.len());
        let mut last_joint_body: Option<usize> = None;
        let mut joint = 0;
        for (i, b) in self.bodies.iter().enumerate() {
            let parent_moves_with = b.parent.and_then(|p| moves_with[p]);
            if b.joint.is_some() {
                if parent_moves_with != last_joint_body {
                    return Err(ChainError::Branch {
                        body: i,
                        name: b.name.clone(),
                        joint,
                        moves_with: match parent_moves_with {
                            None => "the world".into(),
                            Some(k) => format!("bodies[{k}] ({:?})", self.bodies[k].name),
                        },
                        moves_with_body: parent_moves_with,
                        previous: joint.saturating_sub(1),
                    });
                }
                last_joint_body = Some(i);
                joint += 1;
                moves_with.push(Some(i));
            } else {
                moves_with.push(parent_moves_with);
            }
        }
        if joint == 0 {
            return Err(ChainError::NoJoints);
        }
        Ok(())
    }
}

impl BodyDescription {
    fn validate(&self, i: usize) -> Result<(), ChainError> {
        let out_of_range = |field: String, value: f64, expected: &'static str| {
            Err(ChainError::OutOfRange {
                body: i,
                name: self.name.clone(),
                field,
                value,
                expected,
            })
        };
        const FINITE: &str = "a finite number";
        const NON_NEGATIVE: &str = "a finite number >= 0";
        if let Some(p) = self.parent {
            if p >= i {
                return Err(ChainError::ParentNotEarlier {
                    body: i,
                    name: self.name.clone(),
                    parent: p,
                });
            }
        }
        let mut finite: Vec<(String, f64)> = Vec::new();
        let mut push = |field: &str, values: &[f64]| {
            for (k, &v) in values.iter().enumerate() {
                finite.push((format!("{field}[{k}]"), v));
            }
        };
        push("position", &self.position);
        push("orientation", &self.orientation);
        push("com", &self.com);
        for (r, row) in self.inertia.iter().enumerate() {
            push(&format!("inertia[{r}]"), row);
        }
        if let Some(j) = &self.joint {
            push("joint.axis", &j.axis);
            push("joint.anchor", &j.anchor);
        }
        for (field, value) in finite {
            if !value.is_finite() {
                return out_of_range(field, value, FINITE);
            }
        }
        if !(self.mass.is_finite() && self.mass >= 0.0) {
            return out_of_range("mass".into(), self.mass, NON_NEGATIVE);
        }
        let unit = |field: &'static str, v: &[f64]| {
            let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            if (norm - 1.0).abs() > UNIT_TOLERANCE {
                return Err(ChainError::NotUnit {
                    body: i,
                    name: self.name.clone(),
                    field,
                    norm,
                });
            }
            Ok(())
        };
        unit("orientation", &self.orientation)?;
        if let Some(j) = &self.joint {
            unit("joint.axis", &j.axis)?;
            if !(j.armature.is_finite() && j.armature >= 0.0) {
                return out_of_range("joint.armature".into(), j.armature, NON_NEGATIVE);
            }
            if !(j.damping.is_finite() && j.damping >= 0.0) {
                return out_of_range("joint.damping".into(), j.damping, NON_NEGATIVE);
            }
            if let Some([lower, upper]) = j.torque_range {
                const SIGN: &str = "finite limits with lower < 0 < upper";
                if !(lower.is_finite() && lower < 0.0) {
                    return out_of_range("joint.torque_range[0]".into(), lower, SIGN);
                }
                if !(upper.is_finite() && upper > 0.0) {
                    return out_of_range("joint.torque_range[1]".into(), upper, SIGN);
                }
            }
        }
        self.validate_inertia(i)
    }

    fn validate_inertia(&self, i: usize) -> Result<(), ChainError> {
        let t = self.inertia;
        let scale = t.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
        let tol = INERTIA_TOLERANCE * scale;
        for (row, col) in [(0, 1), (0, 2), (1, 2)] {
            if (t[row][col] - t[col][row]).abs() > tol {
                return Err(ChainError::InertiaNotSymmetric {
                    body: i,
                    name: self.name.clone(),
                    row,
                    col,
                    value: t[row][col],
                    transposed: t[col][row],
                });
            }
        }
        let m = Matrix3::from_fn(|r, c| t[r][c]);
        let mut e = SymmetricEigen::new(m).eigenvalues;
        e.as_mut_slice().sort_by(f64::total_cmp);
        let [a, b, c] = [e[0], e[1], e[2]];
        if a < -tol || a + b < c - tol {
            return Err(ChainError::InertiaNotPhysical {
                body: i,
                name: self.name.clone(),
                principal: [a, b, c],
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn link(name: &str, parent: Option<usize>) -> BodyDescription {
        BodyDescription {
            name: name.into(),
            parent,
            position: [1.0, 0.0, 0.0],
            orientation: [1.0, 0.0, 0.0, 0.0],
            joint: Some(JointDescription {
                kind: JointKind::Hinge,
                axis: [0.0, 0.0, 1.0],
                anchor: [0.0; 3],
                armature: 0.0,
                torque_range: None,
                damping: 0.0,
            }),
            mass: 1.0,
            com: [0.5, 0.0, 0.0],
            inertia: [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.02]],
        }
    }

    fn two_links() -> ChainDescription {
        ChainDescription {
            gravity: [0.0, 0.0, -9.81],
            bodies: vec![link("a", None), link("b", Some(0))],
        }
    }

    /// A motor's torque range must hold zero strictly inside and be finite; the error names the
    /// body and the entry.
    #[test]
    fn torque_ranges_must_bracket_zero() {
        let mut c = two_links();
        c.bodies[1].joint.as_mut().unwrap().torque_range = Some([-87.0, 87.0]);
        c.validate().unwrap();
        for (range, field) in [
            ([0.0, 1.0], "joint.torque_range[0]"),
            ([-1.0, -0.5], "joint.torque_range[1]"),
            ([f64::NEG_INFINITY, 1.0], "joint.torque_range[0]"),
        ] {
            c.bodies[1].joint.as_mut().unwrap().torque_range = Some(range);
            match c.validate().unwrap_err() {
                ChainError::OutOfRange { body, field: f, .. } => {
                    assert_eq!((body, f.as_str()), (1, field), "{range:?}");
                }
                other => panic!("{range:?}: {other:?}"),
            }
        }
    }

    #[test]
    fn valid_chain_passes() {
        two_links().validate().unwrap();
        assert_eq!(two_links().dof(), 2);
    }

    /// Serialising and parsing gives back the same description, bit for bit (serde_json writes the
    /// shortest representation that parses back to the same f64).
    #[test]
    fn json_round_trip_is_exact() {
        let mut d = two_links();
        d.bodies[1].position = [0.1, std::f64::consts::PI, -1e-300];
        d.bodies[1].joint.as_mut().unwrap().kind = JointKind::Slide;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("chain.json");
        std::fs::write(&path, serde_json::to_string_pretty(&d).unwrap()).unwrap();
        assert!(std::fs::read_to_string(&path)
            .unwrap()
            .contains("\"slide\""));
        assert_eq!(ChainDescription::from_json_file(&path).unwrap(), d);
    }

    fn message(d: &ChainDescription) -> String {
        d.validate().unwrap_err().to_string()
    }

    #[test]
    fn negative_mass_is_named() {
        let mut d = two_links();
        d.bodies[1].mass = -1.0;
        assert_eq!(
            message(&d),
            "bodies[1] (\"b\").mass: -1 is not allowed: expected a finite number >= 0"
        );
    }

    #[test]
    fn bad_descriptions_are_refused_with_where_and_what() {
        type Edit = Box<dyn Fn(&mut ChainDescription)>;
        let cases: Vec<(Edit, &str)> = vec![
            (Box::new(|d| d.bodies[1].parent = Some(1)), "parent: 1"),
            (Box::new(|d| d.bodies[0].com[2] = f64::NAN), "com[2]: NaN"),
            (
                Box::new(|d| d.gravity[1] = f64::INFINITY),
                "gravity[1]: inf",
            ),
            (
                Box::new(|d| d.bodies[0].orientation = [1.0, 0.1, 0.0, 0.0]),
                "orientation: length 1.00498",
            ),
            (
                Box::new(|d| d.bodies[1].joint.as_mut().unwrap().axis = [0.0; 3]),
                "joint.axis: length 0",
            ),
            (
                Box::new(|d| d.bodies[1].joint.as_mut().unwrap().damping = -0.5),
                "joint.damping: -0.5",
            ),
            (
                Box::new(|d| d.bodies[0].inertia[0][1] = 0.001),
                "inertia: [0][1] = 0.001 but [1][0] = 0",
            ),
            (
                Box::new(|d| d.bodies[0].inertia[0][0] = -0.01),
                "inertia: principal moments",
            ),
            (
                Box::new(|d| d.bodies[0].inertia[0][0] = 0.05),
                "each at most the sum",
            ),
            (
                Box::new(|d| {
                    d.bodies.iter_mut().for_each(|b| b.joint = None);
                }),
                "the chain has no joint",
            ),
            (
                Box::new(|d| d.bodies.push(link("c", Some(0)))),
                "bodies[2] (\"c\") is joint 2 but moves with bodies[0] (\"a\")",
            ),
            (
                Box::new(|d| d.bodies[1].parent = None),
                "bodies[1] (\"b\") is joint 1 but moves with the world",
            ),
        ];
        for (edit, want) in cases {
            let mut d = two_links();
            edit(&mut d);
            let got = message(&d);
            assert!(got.contains(want), "{got:?} should contain {want:?}");
        }
    }

    /// A welded body between two joints, and welded bodies branching off, are still one chain.
    #[test]
    fn welded_bodies_may_branch() {
        let mut d = two_links();
        let mut welded = link("w", Some(0));
        welded.joint = None;
        d.bodies.insert(1, welded.clone());
        d.bodies[2].parent = Some(1);
        welded.parent = Some(2);
        d.bodies.push(welded.clone());
        d.bodies.push(welded);
        d.validate().unwrap();
        assert_eq!(d.dof(), 2);
    }

    #[test]
    fn file_errors_name_the_file_and_key() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.json");
        let mut v = serde_json::to_value(two_links()).unwrap();
        v["bodies"][1]["joint"]["kind"] = "ball".into();
        std::fs::write(&path, v.to_string()).unwrap();
        let msg = ChainDescription::from_json_file(&path)
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("bad.json") && msg.contains("bodies[1].joint.kind"),
            "{msg}"
        );
        v["bodies"][1]["joint"]["kind"] = "hinge".into();
        v["bodies"][1]["mass"] = (-2.0).into();
        std::fs::write(&path, v.to_string()).unwrap();
        let msg = ChainDescription::from_json_file(&path)
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("bad.json: bodies[1] (\"b\").mass: -2"),
            "{msg}"
        );
        v["bodies"][1]["extra"] = 1.into();
        std::fs::write(&path, v.to_string()).unwrap();
        let msg = ChainDescription::from_json_file(&path)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("unknown field `extra`"), "{msg}");
        let missing = dir.path().join("missing.json");
        let msg = ChainDescription::from_json_file(&missing)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("missing.json: cannot read"), "{msg}");
    }
}
