//! The loader copies a MuJoCo model into a chain description, keeps welded bodies, and refuses
//! models that are not a fixed-base serial chain of hinge and slide joints, saying what they have.

use mj_ilc::dynamics::JointKind;
use mj_ilc::mujoco::Model;
use mj_ilc::plant::{chain_description, NotASerialChain};

fn load(body: &str, extra: &str) -> Model {
    let xml = format!(
        r#"<mujoco><compiler angle="radian" inertiafromgeom="false"/>
           <worldbody>{body}</worldbody>{extra}</mujoco>"#
    );
    Model::from_xml_str("test.xml", &xml).unwrap_or_else(|e| panic!("{e}"))
}

const INERTIAL: &str = r#"<inertial pos="0.1 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>"#;

fn link(name: &str, joint: &str, inner: &str) -> String {
    format!(r#"<body name="{name}" pos="0 0 0.2">{joint}{INERTIAL}{inner}</body>"#)
}

const HINGE: &str = r#"<joint type="hinge" axis="0 1 0"/>"#;

fn refusal(body: &str, extra: &str) -> NotASerialChain {
    chain_description(&load(body, extra)).unwrap_err()
}

#[test]
fn free_and_ball_joints_are_refused() {
    let e = refusal(&link("a", "<freejoint/>", ""), "");
    assert!(
        matches!(e, NotASerialChain::MultiDofJoint { kind: "free", .. }),
        "{e}"
    );
    let e = refusal(&link("a", r#"<joint type="ball"/>"#, ""), "");
    assert_eq!(
        e.to_string(),
        "joint 0 (on body 1 \"a\") is a ball joint: expected hinge or slide joints only"
    );
}

#[test]
fn two_joints_on_one_body_are_refused() {
    let joints = format!(r#"{HINGE}<joint type="hinge" axis="1 0 0"/>"#);
    let e = refusal(&link("a", &joints, ""), "");
    assert_eq!(
        e.to_string(),
        "body 1 \"a\" has 2 joints: expected at most one joint per body"
    );
}

#[test]
fn a_branch_is_refused() {
    let inner = link("b", HINGE, "") + &link("c", HINGE, "");
    let e = refusal(&link("a", HINGE, &inner), "");
    let msg = e.to_string();
    assert!(
        matches!(e, NotASerialChain::Branch { body: 3, .. }) && msg.contains("\"a\""),
        "{msg}"
    );
}

#[test]
fn tendons_equalities_references_and_no_joints_are_refused() {
    let joint = |n: &str| format!(r#"<joint name="{n}" type="hinge" axis="0 1 0"/>"#);
    let chain = link("a", &joint("j1"), &link("b", &joint("j2"), ""));
    let tendon = r#"<tendon><fixed name="t"><joint joint="j1" coef="1"/><joint joint="j2" coef="-1"/></fixed></tendon>"#;
    assert!(matches!(
        refusal(&chain, tendon),
        NotASerialChain::Tendons { count: 1 }
    ));
    let equality = r#"<equality><joint joint1="j1" joint2="j2"/></equality>"#;
    assert!(matches!(
        refusal(&chain, equality),
        NotASerialChain::EqualityConstraints { count: 1 }
    ));
    let with_ref = link("a", r#"<joint type="hinge" axis="0 1 0" ref="0.5"/>"#, "");
    let e = refusal(&with_ref, "");
    assert!(
        matches!(e, NotASerialChain::JointReference { reference, .. } if reference == 0.5),
        "{e}"
    );
    assert!(matches!(
        refusal(&link("a", "", ""), ""),
        NotASerialChain::NoJoints
    ));
}

/// The payload plant's welded tip body is kept as a body without a joint, and every number is the
/// one in the file.
#[test]
fn welded_bodies_are_kept_and_numbers_copied() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models/plants/payload.xml");
    let model = Model::from_xml_file(&path).unwrap();
    let d = chain_description(&model).unwrap();
    assert_eq!(d.bodies.len(), 3);
    assert_eq!(d.dof(), 2);
    let payload = &d.bodies[2];
    assert_eq!(payload.name, "payload");
    assert_eq!(payload.parent, Some(1));
    assert!(payload.joint.is_none());
    assert_eq!(payload.mass, 0.2);
    assert_eq!(payload.position, [1.4, 0.0, 0.0]);
    let j = d.bodies[1].joint.as_ref().unwrap();
    assert_eq!(j.kind, JointKind::Hinge);
    assert_eq!(j.axis, [0.0, -1.0, 0.0]);
    assert_eq!(d.gravity, [0.0, 0.0, -9.81]);
}

/// A `fullinertia` comes back from MuJoCo's principal axes (`body_iquat`, `body_inertia`) as the
/// tensor written in the file. MuJoCo's compiler diagonalises it with an iteration (`mju_eig3`)
/// that stops early: what it stores differs from the file by up to ~2e-9 of the largest moment
/// (measured here), so 1e-8 relative. That is MuJoCo's own model, which the rigid-body agreement
/// tests match to rounding; our rotation back adds only ~1e-16.
#[test]
fn full_inertia_is_rotated_back_to_the_body_frame() {
    let body = r#"<body name="a"><joint type="slide" axis="1 0 0" armature="0.3" damping="2"/>
        <inertial pos="0.1 0.2 0.3" mass="2" fullinertia="0.05 0.04 0.02 0.002 -0.001 0.003"/></body>"#;
    let d = chain_description(&load(body, "")).unwrap();
    let want = [
        [0.05, 0.002, -0.001],
        [0.002, 0.04, 0.003],
        [-0.001, 0.003, 0.02],
    ];
    let b = &d.bodies[0];
    for (got, want) in b.inertia.iter().flatten().zip(want.iter().flatten()) {
        assert!((got - want).abs() < 1e-8 * 0.05, "{:?}", b.inertia);
    }
    assert_eq!(b.com, [0.1, 0.2, 0.3]);
    let j = b.joint.as_ref().unwrap();
    assert_eq!(
        (j.kind, j.armature, j.damping),
        (JointKind::Slide, 0.3, 2.0)
    );
}
