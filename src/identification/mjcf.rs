//! The identified model as an MJCF file: the nominal chain's frames and joints with the
//! identified inertials, armature, damping and frictionloss, loadable by MuJoCo 2.2 and later.
//!
//! The file holds the chain alone: one body per joint, each placed in the previous one as the
//! nominal model places it at q = 0 (bodies welded between two joints folded into the link
//! they ride on, and their mass into its inertial), an explicit `<inertial>` with
//! `fullinertia` (so no geometry contributes: `inertiafromgeom="false"`), and a torque motor
//! per joint with the nominal's limits. Every number is written in the shortest digits that
//! read back to the same f64.

use std::fmt::Write as _;

use nalgebra::DVector;

use super::structure::PER_JOINT;
use crate::dynamics::{link_inertial, JointKind, LinkFrame, LINK_PARAMETERS};

/// A joint as the file names and limits it.
#[derive(Debug, Clone, PartialEq)]
pub struct JointLimits {
    /// Its name.
    pub name: String,
    /// Its range, rad (m), if limited.
    pub range: Option<[f64; 2]>,
    /// Its motor's torque range, N·m (N), if limited.
    pub torque: Option<[f64; 2]>,
}

fn num(v: f64) -> String {
    ryu::Buffer::new().format(v).to_string()
}

fn nums(v: &[f64]) -> String {
    v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(" ")
}

/// The MJCF text of the chain `frames` with the full parameters `parameters` (13 per joint,
/// physically consistent), gravity `gravity` and timestep `dt`; `source` is said in the
/// header comment. `None` if a link's mass is not positive.
pub fn identified_mjcf(
    frames: &[LinkFrame],
    parameters: &DVector<f64>,
    joints: &[JointLimits],
    gravity: [f64; 3],
    dt: f64,
    source: &str,
) -> Option<String> {
    let mut out = String::new();
    let _ = writeln!(out, "<mujoco model=\"identified\">");
    let _ = writeln!(
        out,
        "  <!-- Identified by mj_ilc identify from {}: the nominal chain with the identified\n       inertials, armature, damping and frictionloss. -->",
        source.replace("--", "- -")
    );
    let _ = writeln!(
        out,
        "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n  <option timestep=\"{}\" integrator=\"RK4\" gravity=\"{}\">\n    <flag contact=\"disable\"/>\n  </option>\n  <worldbody>",
        num(dt),
        nums(&gravity)
    );
    for (l, (frame, joint)) in frames.iter().zip(joints).enumerate() {
        let pi = &parameters.as_slice()[PER_JOINT * l..PER_JOINT * (l + 1)];
        let (m, c, i) = link_inertial(&pi[..LINK_PARAMETERS])?;
        let pad = "  ".repeat(l + 2);
        let _ = writeln!(
            out,
            "{pad}<body name=\"{}\" pos=\"{}\" quat=\"{}\">",
            frame.name,
            nums(&frame.position),
            nums(&frame.orientation)
        );
        let kind = match frame.joint.kind {
            JointKind::Hinge => "hinge",
            JointKind::Slide => "slide",
        };
        let range = joint.range.map_or_else(
            || " limited=\"false\"".to_string(),
            |r| format!(" limited=\"true\" range=\"{}\"", nums(&r)),
        );
        let _ = writeln!(
            out,
            "{pad}  <joint name=\"{}\" type=\"{kind}\" axis=\"{}\" pos=\"{}\"{range} armature=\"{}\" damping=\"{}\" frictionloss=\"{}\"/>",
            joint.name,
            nums(&frame.joint.axis),
            nums(&frame.joint.anchor),
            num(pi[10]),
            num(pi[11]),
            num(pi[12])
        );
        let _ = writeln!(
            out,
            "{pad}  <inertial pos=\"{}\" mass=\"{}\" fullinertia=\"{}\"/>",
            nums(&c),
            num(m),
            nums(&[
                i[(0, 0)],
                i[(1, 1)],
                i[(2, 2)],
                i[(0, 1)],
                i[(0, 2)],
                i[(1, 2)]
            ])
        );
    }
    for l in (0..frames.len()).rev() {
        let _ = writeln!(out, "{}</body>", "  ".repeat(l + 2));
    }
    let _ = writeln!(out, "  </worldbody>\n  <actuator>");
    for joint in joints {
        let limit = joint.torque.map_or_else(
            || " ctrllimited=\"false\"".to_string(),
            |r| format!(" ctrllimited=\"true\" ctrlrange=\"{}\"", nums(&r)),
        );
        let _ = writeln!(
            out,
            "    <motor name=\"{}_motor\" joint=\"{}\" gear=\"1\"{limit}/>",
            joint.name, joint.name
        );
    }
    let _ = writeln!(out, "  </actuator>\n</mujoco>");
    Some(out)
}
