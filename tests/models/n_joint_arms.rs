//! The n-joint core on the arms shipped in `models/arms/`: the three-link planar arm and the
//! six-joint UR5e run and converge from their scenario files, against a mismatched plant and
//! against themselves; the analytic RK4 plant with the rigid-body model is the MuJoCo plant to
//! rounding; a free swing keeps its energy; the nominal model can come from a JSON description.

use crate::common;
use std::path::{Path, PathBuf};

use mj_ilc::dynamics::{ChainDescription, NominalModel, RigidBodyModel};
use mj_ilc::experiment::{JointSeries, RunOutcome, Status};
use mj_ilc::plant::{chain_description, load_arm, AnalyticArm, AnalyticPlant, Plant, PlantFactory};
use mj_ilc::scenario::ValidScenario;
use mj_ilc::studies::checked_run;
use nalgebra::DVector;

fn models(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("models")
        .join(rel)
}

fn scenario(name: &str) -> ValidScenario {
    mj_ilc::scenario::Scenario::from_json_file(&models(&format!("scenarios/{name}.json"))).unwrap()
}

fn run(s: &ValidScenario) -> RunOutcome {
    let model = load_arm(s.plant.model.as_deref(), s.dt).unwrap();
    checked_run::run_outcome(s, &model, &mut |_, _| {}).unwrap()
}

/// Each arm's scenario converges over its 20 iterations, on the mismatched plant (a payload the
/// nominal model lacks) and on the exact one: the RMS error ends below half of where it started,
/// falls at every iteration from k = 3 on, and never exceeds 1.5× its k = 1 value. Measured
/// k = 20 / k = 1: planar3 0.29, UR5e 0.31 (payload plants), 0.29 and 0.34 (exact). The planar
/// arm's error rises once, at k = 2 (by 14 % on the payload plant, 25 % on the exact one: its
/// light third link learns with a gain η = 10·M̂33 that overshoots once), which is why the bounds
/// are as stated; the bound of 0.5 leaves room for numerics, not for a law that stopped learning
/// (a non-learning run keeps a ratio of 1).
#[test]
fn arm_scenarios_converge() {
    for name in ["planar3", "planar3_exact", "ur5e", "ur5e_exact"] {
        let o = run(&scenario(name));
        assert_eq!(o.status(), Status::Completed, "{name}");
        let rms: Vec<f64> = o.iterations.iter().map(|s| s.rms_error).collect();
        assert_eq!(rms.len(), 20, "{name}");
        for (k, w) in rms.windows(2).enumerate().skip(1) {
            assert!(w[1] < w[0], "{name}: RMS rose at k = {}: {w:?}", k + 2);
        }
        let peak = rms.iter().copied().fold(0.0, f64::max);
        assert!(
            peak < 1.5 * rms[0],
            "{name}: peak {peak:e}, k = 1 {:e}",
            rms[0]
        );
        let ratio = rms[19] / rms[0];
        assert!(ratio < 0.5, "{name}: k = 20 / k = 1 = {ratio}");
        let n = o.iterations[0].max_abs_error.len();
        assert_eq!(n, if name.starts_with("ur5e") { 6 } else { 3 });
    }
}

/// The controller against the MuJoCo UR5e and against the analytic RK4 plant whose physics are
/// the rigid-body model copied from the same MJCF: both integrate the same ODE with the same
/// tableau and held inputs, and the two dynamics agree to ~1e-14 relative per evaluation
/// (tests/models/rigid_body_agreement.rs), so over 2 × 4001 samples of a stable loop the joint angles
/// agree to rounding. Bound 1e-9 rad; measured below 1e-12 rad. A missing term or a wrong sign
/// in either model moves them at the third digit.
#[test]
fn analytic_rigid_body_plant_is_the_mujoco_plant() {
    let s = scenario("ur5e_exact").with(|s| s.iterations = 2).unwrap();
    let arm = load_arm(s.plant.model.as_deref(), s.dt).unwrap();
    let chain = arm.info().chain.clone().unwrap();
    let analytic = AnalyticArm::from_chain(chain, "ur5e (analytic)", s.dt).unwrap();
    let mut traces: Vec<Vec<JointSeries>> = Vec::new();
    let arms: [&dyn PlantFactory; 2] = [&arm, &analytic];
    for arm in arms {
        let mut qs = Vec::new();
        let o = checked_run::run_outcome(&s, arm, &mut |_, t| qs.push(t.q.clone())).unwrap();
        assert!(o.divergence.is_none());
        traces.push(qs);
    }
    let mut worst = 0.0f64;
    for (a, b) in traces[0].iter().zip(&traces[1]) {
        for (x, y) in a.iter().flatten().zip(b.iter().flatten()) {
            worst = worst.max((x - y).abs());
        }
    }
    assert!(worst < 1e-9, "max |q_mujoco − q_analytic| = {worst:e} rad");
}

/// A free swing (τ = 0, d = 0, no damping) of the analytic RK4 plant conserves the rigid-body
/// model's energy ½q̇ᵀMq̇ + PE up to RK4's own error, which is O(h⁴) over a fixed time: the drift
/// over 3 s must stay below 1e-5 of the largest kinetic energy at h = 1 ms (measured 1.4e-6 on the
/// planar arm, whose light third link whips round; less on the UR5e), and halving h must shrink
/// it by more than 8× (16× for a pure h⁴ error). A wrong C or G term is not an integration error:
/// its drift is of the order of the energy itself and does not shrink with h.
#[test]
fn free_swing_conserves_energy() {
    for arm in ["arms/planar3.xml", "arms/ur5e.xml"] {
        let drift = |h: f64| {
            let loaded = load_arm(Some(&models(arm)), h).unwrap();
            let chain = loaded.info().chain.clone().unwrap();
            let mut energy_model = RigidBodyModel::new(&chain).unwrap();
            let n = energy_model.dof();
            let mut plant = AnalyticPlant::new(Box::new(RigidBodyModel::new(&chain).unwrap()), h);
            let q0: Vec<f64> = (0..n).map(|j| 0.9 - 0.3 * j as f64).collect();
            plant.reset(&q0, &vec![0.0; n]).unwrap();
            let zero = vec![0.0; n];
            let mut energy = |plant: &AnalyticPlant| {
                let (q, qd) = plant.state();
                let (q, qd) = (
                    DVector::from_column_slice(q),
                    DVector::from_column_slice(qd),
                );
                let kinetic = energy_model.kinetic_energy(&q, &qd);
                (kinetic + energy_model.potential_energy(&q), kinetic)
            };
            let (e0, _) = energy(&plant);
            let (mut drift, mut swing) = (0.0f64, 0.0f64);
            for _ in 0..(3.0 / h).round() as usize {
                plant.step(&zero, &zero).unwrap();
                let (e, kinetic) = energy(&plant);
                drift = drift.max((e - e0).abs());
                swing = swing.max(kinetic);
            }
            (drift, swing)
        };
        let (coarse, swing) = drift(1e-3);
        let (fine, _) = drift(5e-4);
        assert!(
            swing > 1.0,
            "{arm}: the arm must actually swing ({swing} J)"
        );
        assert!(
            coarse < 1e-5 * swing,
            "{arm}: energy drift {coarse:e} J of {swing} J"
        );
        assert!(
            coarse > 8.0 * fine,
            "{arm}: drift {coarse:e} J at 1 ms, {fine:e} J at 0.5 ms"
        );
    }
}

/// A chain description saved as JSON, named as `nominal.model`, is the same controller as the
/// MJCF it came from: the run's figures are equal to the bit. (So the controller runs from a
/// JSON file on a machine without MuJoCo's compiler in the loop.)
#[test]
fn json_description_is_the_same_nominal_model() {
    let dir = tempfile::tempdir().unwrap();
    let mjcf = scenario("planar3");
    let nominal_mjcf = mjcf.nominal.model.clone().unwrap();
    let model = mj_ilc::mujoco::Model::from_xml_file(&nominal_mjcf).unwrap();
    let desc: ChainDescription = chain_description(&model).unwrap();
    let json = dir.path().join("planar3_nominal.json");
    std::fs::write(&json, serde_json::to_string_pretty(&desc).unwrap()).unwrap();
    let from_json = mjcf
        .with(|s| {
            s.nominal.model = Some(json);
            s.iterations = 3;
        })
        .unwrap();
    let from_mjcf = mjcf.with(|s| s.iterations = 3).unwrap();
    let (a, b) = (run(&from_mjcf), run(&from_json));
    assert_eq!(a, b);
}

/// Writes `text` as `dir/s.json`, runs it with `--out dir/out`, and asserts an input error (exit
/// 2) that wrote nothing; returns stderr.
fn assert_refused(dir: &Path, text: &str) -> String {
    let file = dir.join("s.json");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let o = common::mj_ilc(
        dir,
        &[
            "--config",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
    );
    let err = common::stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{text}: {err}");
    assert!(!out.exists(), "{text}: wrote its output folder");
    err
}

/// A nominal model whose joints differ from the plant's is refused before anything runs, naming
/// `nominal.model`, the file and both joint lists (exit 2, no output folder).
#[test]
fn nominal_model_with_other_joints_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!(
        r#"{{"plant": {{"model": "{}"}}, "nominal": {{"model": "{}"}},
            "trajectory": {{"start": [0, 0, 0], "travel": [1, 1, 1]}}}}"#,
        models("arms/planar3.xml").display(),
        models("two_link.xml").display()
    );
    let err = assert_refused(dir.path(), &text);
    for needle in [
        "nominal.model",
        "two_link.xml",
        "has 2 joint(s)",
        "the plant has 3",
    ] {
        assert!(err.contains(needle), "stderr should name '{needle}': {err}");
    }

    // Same count, other type: the planar arm's chain with its third hinge made a slide joint.
    let model = mj_ilc::mujoco::Model::from_xml_file(&models("arms/planar3.xml")).unwrap();
    let mut desc = chain_description(&model).unwrap();
    let last = desc
        .bodies
        .iter_mut()
        .rev()
        .find_map(|b| b.joint.as_mut())
        .unwrap();
    last.kind = mj_ilc::dynamics::JointKind::Slide;
    let json = dir.path().join("slide.json");
    std::fs::write(&json, serde_json::to_string(&desc).unwrap()).unwrap();
    let text = format!(
        r#"{{"plant": {{"model": "{}"}}, "nominal": {{"model": "slide.json"}},
            "trajectory": {{"start": [0, 0, 0], "travel": [1, 1, 1]}}}}"#,
        models("arms/planar3.xml").display()
    );
    let err = assert_refused(dir.path(), &text);
    // The first joint that differs, not both lists (a 12-joint list would fill the screen).
    assert!(
        err.contains("joint 3 is slide here and hinge in the plant"),
        "{err}"
    );
}

/// Per-joint arrays of the wrong length name their key and the plant's n.
#[test]
fn wrong_length_arrays_name_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let plant = models("arms/planar3.xml");
    let cases = [
        (r#""gains": {"eta": [1, 2]}"#, "gains.eta"),
        (
            r#""trajectory": {"start": [0, 0], "travel": [1, 1, 1]}"#,
            "trajectory.start",
        ),
        (r#""initial_offset": [0, 0, 0, 0]"#, "initial_offset"),
        (r#""disturbance": {"sines": [[], []]}"#, "disturbance.sines"),
    ];
    for (body, key) in cases {
        let text = if body.contains("trajectory") {
            format!(r#"{{"plant": {{"model": "{}"}}, {body}}}"#, plant.display())
        } else {
            format!(
                r#"{{"plant": {{"model": "{}"}}, {body},
                    "trajectory": {{"start": [0, 0, 0], "travel": [1, 1, 1]}}}}"#,
                plant.display()
            )
        };
        let err = assert_refused(dir.path(), &text);
        assert!(err.contains(key) && err.contains('3'), "{body}: {err}");
        assert!(err.contains("s.json"), "{body}: names the file: {err}");
    }
}

/// The example law written outside the crate builds (cargo test builds examples) and, run
/// through the library on the UR5e, learns: its RMS error falls over 10 iterations.
#[test]
fn custom_law_example_learns() {
    let o = std::process::Command::new(env!("CARGO"))
        .args(["run", "--release", "--quiet", "--example", "custom_law"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let rms: Vec<f64> = text
        .lines()
        .filter_map(|l| {
            l.split("RMS error ")
                .nth(1)?
                .split(' ')
                .next()?
                .parse()
                .ok()
        })
        .collect();
    assert!(rms.len() >= 10, "{text}");
    assert!(rms[rms.len() - 1] < 0.9 * rms[0], "{text}");
    assert!(text.contains("6 joints"), "{text}");
}

/// The smallest arm, one hinge (n = 1): the run writes its files with one column, panel and
/// figure pair per quantity (fig1_q1_k1 … fig4_e1_kN), and per-joint arrays of length 1.
#[test]
fn one_joint_pendulum_runs_and_writes_its_files() {
    let dir = tempfile::tempdir().unwrap();
    let xml = r#"<mujoco><option timestep="0.001" integrator="RK4"><flag contact="disable"/></option>
        <worldbody><body name="l"><joint name="q" type="hinge" axis="0 -1 0"/>
        <inertial pos="0.5 0 0" mass="1" diaginertia="0.01 0.01 0.01"/></body></worldbody>
        <actuator><motor joint="q" gear="1"/></actuator></mujoco>"#;
    std::fs::write(dir.path().join("pendulum.xml"), xml).unwrap();
    let scenario = r#"{"plant": {"model": "pendulum.xml"}, "iterations": 3,
        "trajectory": {"start": [-1.5], "travel": [1]}, "disturbance": {"scale": 0.01}}"#;
    std::fs::write(dir.path().join("s.json"), scenario).unwrap();
    let o = common::mj_ilc(dir.path(), &["--config", "s.json", "--out", "out"]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let out = dir.path().join("out");
    for f in [
        "fig1_q1_k1.png",
        "fig2_q1_kN.svg",
        "fig3_e1_k1.png",
        "fig4_e1_kN.svg",
        "dhat.png",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    assert!(!out.join("fig5_e2_k1.png").exists());
    let s = common::summary(&out);
    assert_eq!(
        s["iterations"][2]["max_abs_error"]
            .as_array()
            .unwrap()
            .len(),
        1
    );
    let csv = std::fs::read_to_string(out.join("trace_kN.csv")).unwrap();
    assert_eq!(csv.lines().next().unwrap().split(',').count(), 1 + 7);
    assert_eq!(csv.lines().count(), 1 + 4001);
}

/// Every subcommand works on the six-joint arm: a short `robustness` over its plants, `compare`
/// and `eta-limit` exit 0 and write their JSON with six-joint figures; `conditions` takes the
/// numerical route (the closed forms are for the two-link model only).
#[test]
fn subcommands_run_on_the_six_joint_arm() {
    let dir = tempfile::tempdir().unwrap();
    let config = models("scenarios/ur5e.json");
    let config = config.to_str().unwrap();
    let plants: Vec<String> = ["ur5e", "ur5e_payload"]
        .iter()
        .map(|p| models(&format!("arms/{p}.xml")).display().to_string())
        .collect();
    let mut robustness = vec!["robustness", "--config", config, "--iterations", "2"];
    robustness.extend(["--no-plots", "--out", "rob", "--plants"]);
    robustness.extend(plants.iter().map(String::as_str));
    let runs: [(&[&str], &str); 3] = [
        (&robustness, "rob/robustness.json"),
        (
            &[
                "compare",
                "--config",
                config,
                "--iterations",
                "2",
                "--no-plots",
                "--out",
                "cmp",
            ],
            "cmp/compare.json",
        ),
        (
            &[
                "eta-limit",
                "--config",
                config,
                "--iterations",
                "2",
                "--leads",
                "1",
            ],
            "results/eta_limit.json",
        ),
    ];
    for (args, file) in runs {
        let mut args = args.to_vec();
        if args[0] == "eta-limit" {
            args.extend([
                "--low",
                "1",
                "--high",
                "10000",
                "--tolerance",
                "1",
                "--out",
                "results",
            ]);
        }
        let o = common::mj_ilc(dir.path(), &args);
        assert!(o.status.success(), "{args:?}: {}", common::stderr(&o));
        let text = std::fs::read_to_string(dir.path().join(file)).unwrap();
        assert!(text.contains("ur5e"), "{file}");
    }
    let rob = std::fs::read_to_string(dir.path().join("rob/robustness.json")).unwrap();
    let rob: serde_json::Value = serde_json::from_str(&rob).unwrap();
    let row = &rob["plants"][0];
    assert_eq!(row["max_abs_error_last"].as_array().unwrap().len(), 6);
    assert_eq!(
        rob["plants"].as_array().unwrap().len(),
        4,
        "2 plants × d on/off"
    );
    let o = common::mj_ilc(dir.path(), &["conditions", "--config", config, "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&common::stdout(&o)).unwrap();
    assert_eq!(v["route"], "numerical");
}
