//! The pure-Rust rigid-body model against MuJoCo's own computation of the same arms: M(q) against
//! `mj_fullM`, C q̇ + G against `qfrc_bias` after `mj_forward`, G alone against `qfrc_bias` at
//! q̇ = 0, and (for the arms written here, which have no springs, friction loss or limits) inverse
//! dynamics against `mj_inverse`. Every arm model under `models/` that the loader accepts is
//! checked, plus arms written below to exercise what the shipped models do not.
//!
//! Tolerance: 1e-10 of the largest entry's magnitude of MuJoCo's result. Both sides are exact
//! recursive formulas of the same rigid-body physics in double precision (MuJoCo in the world
//! frame at the subtree centres of mass, ours in body frames), so they differ only by rounding:
//! ~1e-16 per operation over a few hundred operations for six joints. Relative to the largest
//! entry, because small entries (a distal coupling term, a gravity torque near zero) carry the
//! absolute rounding of the large ones; 1e-10 still sees any term worth 1e-10 of the largest, far
//! below any armature, offset or inertia in these arms.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use mj_ilc::dynamics::{ChainDescription, NominalModel, RigidBodyModel};
use mj_ilc::mujoco::{Data, JointKind, Model};
use mj_ilc::plant::chain_description;
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const REL: f64 = 1e-10;
const STATES: usize = 200;

/// A planar three-link arm in the x–z plane: links along x, hinges about y, centres of mass
/// mid-link, an off-diagonal inertia through a rotated inertial frame.
const PLANAR3: &str = r#"
<mujoco model="planar3">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 0 -9.81"><flag contact="disable"/></option>
  <worldbody>
    <body name="l1" pos="0 0 0">
      <joint name="j1" type="hinge" axis="0 1 0"/>
      <inertial pos="0.25 0 0" mass="1.2" diaginertia="0.001 0.03 0.03"/>
      <body name="l2" pos="0.5 0 0">
        <joint name="j2" type="hinge" axis="0 1 0"/>
        <inertial pos="0.2 0 0.01" quat="0.9 0 0.3 0" mass="0.8" diaginertia="0.0008 0.012 0.012"/>
        <body name="l3" pos="0.4 0 0">
          <joint name="j3" type="hinge" axis="0 1 0"/>
          <inertial pos="0.15 0 0" mass="0.5" diaginertia="0.0005 0.004 0.004"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
"#;

/// A six-joint spatial arm: non-parallel axes, anchors off the body origins, a slide joint, full
/// inertia tensors (`fullinertia`), armature and damping, body frames turned by `euler`,
/// `axisangle` and `quat`, a welded base, a welded bracket between joints 2 and 3 and a welded
/// payload at the tip.
const SPATIAL6: &str = r#"
<mujoco model="spatial6">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0.3 -0.2 -9.81"><flag contact="disable"/></option>
  <worldbody>
    <body name="base" pos="0.1 0 0.2" euler="0.1 0.2 0.3">
      <inertial pos="0 0 0.05" mass="3" diaginertia="0.1 0.1 0.1"/>
      <body name="l1" pos="0 0 0.3">
        <joint name="j1" type="hinge" axis="0 0 1" armature="0.02" damping="0.5"/>
        <inertial pos="0.01 0.02 0.15" mass="2" fullinertia="0.05 0.04 0.02 0.002 -0.001 0.003"/>
        <body name="l2" pos="0.05 0 0.3" axisangle="1 0.2 0 1.2">
          <joint name="j2" type="hinge" pos="0 0.02 -0.03" axis="0 1 0.2" armature="0.01" damping="0.3"/>
          <inertial pos="0.2 0 0.01" mass="1.5" fullinertia="0.01 0.06 0.06 0.001 0 -0.002"/>
          <body name="bracket" pos="0.4 0.01 0" euler="0 0.5 0.3">
            <inertial pos="0.02 0 0" mass="0.4" fullinertia="0.002 0.003 0.003 0.0005 0 0"/>
            <body name="l3" pos="0.05 0 0">
              <joint name="j3" type="slide" axis="1 0.1 0" armature="0.1" damping="2"/>
              <inertial pos="0.1 0 0" mass="1" fullinertia="0.004 0.01 0.01 0 0 0.001"/>
              <body name="l4" pos="0.2 0 0" quat="0.8 0 0 0.6">
                <joint name="j4" type="hinge" pos="0.01 0 0" axis="1 0 0" armature="0.005"/>
                <inertial pos="0 0.05 0.02" mass="0.8" fullinertia="0.003 0.002 0.003 0 0.0005 0"/>
                <body name="l5" pos="0 0.1 0.05" euler="0.4 -0.3 1.0">
                  <joint name="j5" type="hinge" axis="0.3 0.3 0.9" damping="0.1"/>
                  <inertial pos="0.03 0 0.04" mass="0.5" fullinertia="0.001 0.0012 0.0008 0.0001 0 0.0002"/>
                  <body name="l6" pos="0 0 0.08">
                    <joint name="j6" type="hinge" pos="0 0 0.01" axis="0 0 1" armature="0.001"/>
                    <inertial pos="0 0 0.02" mass="0.3" fullinertia="0.0004 0.0004 0.0002 0 0 0"/>
                    <body name="payload" pos="0 0 0.05" axisangle="0.3 0.5 0.1 0.7">
                      <inertial pos="0.01 0 0.02" mass="0.7" fullinertia="0.002 0.001 0.002 0 0 0.0003"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
"#;

fn own_arms() -> Vec<(String, Arc<Model>)> {
    [("planar3.xml", PLANAR3), ("spatial6.xml", SPATIAL6)]
        .into_iter()
        .map(|(name, xml)| {
            let model = Arc::new(Model::from_xml_str(name, xml).unwrap_or_else(|e| panic!("{e}")));
            (name.to_string(), model)
        })
        .collect()
}

/// `models/*.xml`, `models/plants/*.xml` and `models/arms/*.xml` (if that folder exists).
fn model_files() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let mut files = Vec::new();
    for dir in [root.clone(), root.join("plants"), root.join("arms")] {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.extension().is_some_and(|x| x == "xml") {
                files.push(p);
            }
        }
    }
    files.sort();
    files
}

/// Largest |got − want| over the largest |want|.
fn rel_err(got: &[f64], want: &[f64]) -> f64 {
    let scale = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let diff = got
        .iter()
        .zip(want)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    diff / scale.max(f64::MIN_POSITIVE)
}

/// Worst relative errors over the random states.
#[derive(Debug, Default)]
struct Worst {
    mass: f64,
    bias: f64,
    gravity: f64,
    inverse: Option<f64>,
}

/// Random states: hinge angles over two turns, slide positions within ±0.3 m, velocities up to
/// 5 rad/s (m/s), accelerations up to 20.
fn check_arm(name: &str, model: &Arc<Model>, check_inverse: bool, seed: u64) -> Worst {
    let desc = chain_description(model).unwrap_or_else(|e| panic!("{name}: {e}"));
    let mut rb = RigidBodyModel::new(&desc).unwrap_or_else(|e| panic!("{name}: {e}"));
    let n = rb.dof();
    assert_eq!(n, model.nv(), "{name}: one dof per joint");
    let kinds = model.joint_kinds();
    let mut data = Data::try_new(Arc::clone(model)).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut q, mut qd, mut qdd) = (DVector::zeros(n), DVector::zeros(n), DVector::zeros(n));
    let mut m = DMatrix::zeros(n, n);
    let mut mj_m = vec![0.0; n * n];
    let (mut out, zero) = (DVector::zeros(n), DVector::zeros(n));
    let mut worst = Worst::default();
    let mut worst_inverse = 0.0f64;
    for _ in 0..STATES {
        for i in 0..n {
            q[i] = match kinds[i] {
                JointKind::Slide => rng.gen_range(-0.3..0.3),
                _ => rng.gen_range(-2.0 * std::f64::consts::PI..2.0 * std::f64::consts::PI),
            };
            qd[i] = rng.gen_range(-5.0..5.0);
            qdd[i] = rng.gen_range(-20.0..20.0);
        }
        data.reset();
        data.qpos_mut().copy_from_slice(q.as_slice());
        data.qvel_mut().copy_from_slice(qd.as_slice());
        data.forward().unwrap();

        data.full_mass_matrix(&mut mj_m);
        rb.mass_matrix(&q, &mut m);
        // mj_fullM is row-major, nalgebra column-major; M is symmetric, but compare the transpose
        // so that an asymmetry would show.
        let e = rel_err(m.transpose().as_slice(), &mj_m);
        assert!(e <= REL, "{name}: M at q = {q}: relative error {e:e}");
        worst.mass = worst.mass.max(e);

        rb.bias_force(&q, &qd, &mut out);
        let e = rel_err(out.as_slice(), data.qfrc_bias());
        assert!(
            e <= REL,
            "{name}: C q̇ + G at q = {q}, q̇ = {qd}: relative error {e:e}"
        );
        worst.bias = worst.bias.max(e);

        if check_inverse {
            data.qacc_mut().copy_from_slice(qdd.as_slice());
            data.inverse().unwrap();
            rb.inverse_dynamics(&q, &qd, &qdd, &mut out);
            let e = rel_err(out.as_slice(), data.qfrc_inverse());
            assert!(
                e <= REL,
                "{name}: inverse dynamics at q = {q}: relative error {e:e}"
            );
            worst_inverse = worst_inverse.max(e);
        }

        data.qvel_mut().copy_from_slice(zero.as_slice());
        data.forward().unwrap();
        rb.gravity(&q, &mut out);
        let e = rel_err(out.as_slice(), data.qfrc_bias());
        assert!(e <= REL, "{name}: G at q = {q}: relative error {e:e}");
        worst.gravity = worst.gravity.max(e);
    }
    worst.inverse = check_inverse.then_some(worst_inverse);
    eprintln!("{name}: {n} joints, worst relative errors over {STATES} states: {worst:?}");
    worst
}

#[test]
fn own_arms_agree_with_mujoco() {
    for (k, (name, model)) in own_arms().iter().enumerate() {
        check_arm(name, model, true, 10 + k as u64);
    }
}

/// Every arm file under models/ that is a serial chain; the shipped two-link arm must be one.
#[test]
fn model_files_agree_with_mujoco() {
    let mut checked = Vec::new();
    for (k, path) in model_files().iter().enumerate() {
        let model = Arc::new(Model::from_xml_file(path).unwrap_or_else(|e| panic!("{e}")));
        if let Err(e) = chain_description(&model) {
            eprintln!("{}: skipped, not a serial chain: {e}", path.display());
            continue;
        }
        check_arm(&path.display().to_string(), &model, false, 100 + k as u64);
        checked.push(path.file_name().unwrap().to_string_lossy().into_owned());
    }
    assert!(
        checked.iter().any(|f| f == "two_link.xml") && checked.iter().any(|f| f == "payload.xml"),
        "checked {checked:?}"
    );
}

/// description → JSON file → `from_json_file` → model: the same M bit for bit, because serde_json
/// writes every f64 in a form that parses back to the same bits.
#[test]
fn json_round_trip_gives_bit_identical_mass_matrix() {
    let (_, model) = own_arms().pop().unwrap();
    let desc = chain_description(&model).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("spatial6.json");
    std::fs::write(&path, serde_json::to_string_pretty(&desc).unwrap()).unwrap();
    let back = ChainDescription::from_json_file(&path).unwrap();
    assert_eq!(back, desc);
    let (mut a, mut b) = (
        RigidBodyModel::new(&desc).unwrap(),
        RigidBodyModel::new(&back).unwrap(),
    );
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (mut ma, mut mb) = (DMatrix::zeros(6, 6), DMatrix::zeros(6, 6));
    for _ in 0..20 {
        let q = DVector::from_fn(6, |_, _| rng.gen_range(-3.0..3.0));
        a.mass_matrix(&q, &mut ma);
        b.mass_matrix(&q, &mut mb);
        let bits = |m: &DMatrix<f64>| m.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&ma), bits(&mb));
    }
}

/// The check is sharp: dropping the smallest armature (0.001 kg·m² on joint 6) or the welded
/// bracket's inertia tensor (~0.003 kg·m²) from the copied description puts M outside the
/// tolerance, so agreement above means these terms are modelled, not merely small.
#[test]
fn mass_matrix_check_sees_small_terms() {
    let (_, model) = own_arms().pop().unwrap();
    let mut data = Data::try_new(Arc::clone(&model)).unwrap();
    let q = DVector::from_vec(vec![0.3, -0.7, 0.1, 1.1, -0.4, 2.0]);
    data.qpos_mut().copy_from_slice(q.as_slice());
    data.forward().unwrap();
    let mut mj_m = vec![0.0; 36];
    data.full_mass_matrix(&mut mj_m);
    let desc = chain_description(&model).unwrap();
    type Edit = fn(&mut ChainDescription);
    let edits: [(&str, Edit); 2] = [
        ("armature of joint 6", |d| {
            d.bodies[7].joint.as_mut().unwrap().armature = 0.0
        }),
        ("bracket inertia", |d| d.bodies[3].inertia = [[0.0; 3]; 3]),
    ];
    for (what, edit) in edits {
        let mut d = desc.clone();
        edit(&mut d);
        let mut m = DMatrix::zeros(6, 6);
        RigidBodyModel::new(&d).unwrap().mass_matrix(&q, &mut m);
        let e = rel_err(m.transpose().as_slice(), &mj_m);
        assert!(
            e > REL,
            "without the {what}: relative error {e:e} should exceed {REL:e}"
        );
    }
}
