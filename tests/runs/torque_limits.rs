//! Torque limits (assumption A4 made real): MuJoCo clamps the plant's motors at their
//! `ctrlrange`, the controller saturates its own command so the plant gets what the controller
//! recorded, the saturated samples are counted, and the learning law's wind-up against a limit is
//! shown and remedied.

use crate::common;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use common::{mj_ilc, stderr, summary};
use mj_ilc::experiment::{IterationStats, Status};
use mj_ilc::mujoco::Model;
use mj_ilc::plant::{load_arm, MujocoPlant, Plant};
use mj_ilc::scenario::{AntiWindup, PerJoint, Scenario, ValidScenario};
use mj_ilc::studies::checked_run::{self, DhatCheck};

fn models(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("models")
        .join(rel)
}

/// The paper's two-link arm with its motors limited to ±`limit` N·m, as a file in `dir`.
fn limited_two_link(dir: &Path, limit: f64) -> PathBuf {
    let xml = std::fs::read_to_string(models("two_link.xml")).unwrap();
    let limited = xml.replace(
        r#"ctrllimited="false""#,
        &format!(r#"ctrllimited="true" ctrlrange="-{limit} {limit}""#),
    );
    assert_ne!(xml, limited, "the motors' attribute changed");
    let path = dir.join("two_link_limited.xml");
    std::fs::write(&path, limited).unwrap();
    path
}

/// MuJoCo honours a motor's ctrlrange: on the arm limited to ±50 N·m, asking for 1000 N·m moves
/// it exactly as asking for 50 N·m does on the unlimited arm (every state bit equal after 100
/// steps); and `without_actuator_limits` removes the clamp (1000 N·m then moves it further).
#[test]
fn plant_clamps_at_its_ctrlrange() {
    let dir = tempfile::tempdir().unwrap();
    let limited = load_arm(Some(&limited_two_link(dir.path(), 50.0)), 1e-3)
        .unwrap()
        .model()
        .clone();
    let free = load_arm(None, 1e-3).unwrap().model().clone();
    let unclamped = Arc::new(limited.without_actuator_limits().unwrap());
    let run = |model: &Arc<Model>, tau: [f64; 2]| {
        let mut p = MujocoPlant::new(Arc::clone(model)).unwrap();
        p.reset(&[-1.0, 0.5], &[0.0, 0.0]).unwrap();
        for _ in 0..100 {
            p.step(&tau, &[0.0, 0.0]).unwrap();
        }
        let (q, qd) = p.state();
        [q, qd].concat()
    };
    assert_eq!(run(&limited, [1000.0, -1000.0]), run(&free, [50.0, -50.0]));
    assert_eq!(
        run(&unclamped, [1000.0, -1000.0]),
        run(&free, [1000.0, -1000.0])
    );
    assert_ne!(run(&free, [1000.0, -1000.0]), run(&free, [50.0, -50.0]));
}

fn paper_with_limit(tau_max: f64, iterations: usize, anti_windup: AntiWindup) -> ValidScenario {
    let mut s = Scenario {
        iterations,
        ..Scenario::default()
    };
    s.limits.tau_max = Some(PerJoint::One(tau_max));
    s.learning.lead_samples = 1;
    s.learning.qfilter_hz = Some(20.0);
    s.learning.anti_windup = anti_windup;
    s.validate().unwrap()
}

/// The controller saturates its own command: no torque it sends (and so none the plant gets, the
/// plant being unlimited) exceeds the limit, and the saturated samples are exactly those where law
/// (16) asked for more. The paper's run asks for up to 142.3 N·m (measured); at a 138 N·m limit
/// joint 1 is saturated at some samples of every iteration.
#[test]
fn controller_saturates_and_counts_its_saturated_samples() {
    let s = paper_with_limit(138.0, 3, AntiWindup::None);
    let model = load_arm(None, s.dt).unwrap();
    let mut checked = 0;
    let r = checked_run::run_scenario(&s, &model, DhatCheck::Sparse, &mut |stats, trace| {
        for j in 0..2 {
            let mut over = 0;
            for (tau, demand) in trace.tau.joint(j).zip(trace.demand.joint(j)) {
                assert!(tau.abs() <= 138.0, "k = {}: τ{} = {tau}", stats.k, j + 1);
                if demand.abs() > 138.0 {
                    over += 1;
                    assert_eq!(tau.abs(), 138.0);
                } else {
                    assert_eq!(tau, demand, "inside the limits τ is law (16)'s");
                }
            }
            assert_eq!(stats.saturated_samples[j], over);
        }
        assert!(stats.saturated_samples[0] > 0);
        checked += 1;
    })
    .unwrap();
    assert_eq!(checked, 3);
    assert_eq!(r.torque_limits, Some(vec![[-138.0, 138.0]; 2]));
}

fn max_dhat(its: &[IterationStats], k: usize) -> f64 {
    its[k - 1].max_abs_dhat[0]
}

/// Wind-up: the paper's arm at a 138 N·m limit (its run asks for 142.3 N·m, so a few samples per
/// iteration cannot be tracked) with lead 1 and the 20 Hz Q-filter, 100 iterations.
/// - Law (17) as it is keeps integrating z where the torque is clipped: max |d̂1| grows without
///   bound (measured 352.5 N·m at k = 50 and 587.0 at k = 100; 2249 at k = 1000), far
///   past the limit. Asserted: above 3× the limit at k = 100 and still growing by over 30 % from
///   k = 50.
/// - With `clip`, d̂ stays where the feed-forward it adds on the reference is within the limits
///   (measured max |d̂1| = 140.5 N·m from k = 50 on): asserted below 1.1× the limit and the same
///   at k = 50 and 100 to 1 %; its RMS error falls to below a quarter of k = 1's (measured
///   8.71e-3 → 1.72e-3 rad) and every run completes.
#[test]
fn plain_law_winds_up_against_a_limit_and_clip_stops_it() {
    let model = load_arm(None, 1e-3).unwrap();
    let run = |aw| {
        let s = paper_with_limit(138.0, 100, aw);
        checked_run::run_scenario(&s, &model, DhatCheck::Sparse, &mut |_, _| {})
            .unwrap()
            .outcome
    };
    let plain = run(AntiWindup::None);
    let clip = run(AntiWindup::Clip);
    for o in [&plain, &clip] {
        assert_eq!(o.status(), Status::Completed);
    }
    let (p50, p100) = (
        max_dhat(&plain.iterations, 50),
        max_dhat(&plain.iterations, 100),
    );
    assert!(p100 > 3.0 * 138.0, "plain law: max |d̂1| {p100} at k = 100");
    assert!(
        p100 > 1.3 * p50,
        "plain law: {p50} at k = 50, {p100} at k = 100"
    );
    let (c50, c100) = (
        max_dhat(&clip.iterations, 50),
        max_dhat(&clip.iterations, 100),
    );
    assert!(c100 < 1.1 * 138.0, "clip: max |d̂1| {c100}");
    assert!((c100 - c50).abs() < 0.01 * c50, "clip: {c50} → {c100}");
    let rms = |k: usize| clip.iterations[k - 1].rms_error;
    assert!(rms(100) < 0.25 * rms(1), "clip: {} → {}", rms(1), rms(100));
}

/// `freeze` never moves d̂ further into a limit at a saturated sample: with no Q-filter (which
/// would smooth across samples) and no forgetting, d̂1 at every sample where joint 1 was
/// saturated at its upper (lower) limit does not grow (fall) from one iteration to the next.
#[test]
fn freeze_does_not_push_into_the_limit() {
    let mut s = paper_with_limit(138.0, 4, AntiWindup::Freeze).into_inner();
    s.learning.qfilter_hz = None;
    let s = s.validate().unwrap();
    let model = load_arm(None, s.dt).unwrap();
    let mut previous: Option<(Vec<f64>, Vec<f64>, Vec<f64>)> = None;
    let mut frozen = 0;
    checked_run::run_scenario(&s, &model, DhatCheck::Sparse, &mut |_, trace| {
        let dhat: Vec<f64> = trace.dhat.joint(0).collect();
        let tau: Vec<f64> = trace.tau.joint(0).collect();
        let demand: Vec<f64> = trace.demand.joint(0).collect();
        if let Some((d_prev, tau_prev, demand_prev)) = &previous {
            for i in 0..dhat.len() {
                if demand_prev[i] > tau_prev[i] {
                    assert!(
                        dhat[i] <= d_prev[i],
                        "sample {i}: {} → {}",
                        d_prev[i],
                        dhat[i]
                    );
                    frozen += 1;
                } else if demand_prev[i] < tau_prev[i] {
                    assert!(
                        dhat[i] >= d_prev[i],
                        "sample {i}: {} → {}",
                        d_prev[i],
                        dhat[i]
                    );
                    frozen += 1;
                }
            }
        }
        previous = Some((dhat, tau, demand));
    })
    .unwrap();
    assert!(frozen > 100, "saturated samples checked: {frozen}");
}

/// `limits.from_models = false` ignores the models' limits: the UR5e limited to UR's torques, run
/// so, is the same run, to the bit, as the same arm written without limits.
#[test]
fn ignoring_model_limits_is_the_unlimited_arm() {
    let dir = tempfile::tempdir().unwrap();
    let xml = std::fs::read_to_string(models("arms/ur5e.xml")).unwrap();
    let stripped = without_motor_limits(&xml);
    let unlimited = dir.path().join("ur5e_unlimited.xml");
    std::fs::write(&unlimited, stripped).unwrap();
    let base = Scenario::from_json_file(&models("scenarios/ur5e_exact.json")).unwrap();
    let limited = base
        .with(|s| {
            s.iterations = 2;
            s.limits.from_models = false;
        })
        .unwrap();
    let free = base
        .with(|s| {
            s.iterations = 2;
            s.plant.model = Some(unlimited.clone());
        })
        .unwrap();
    let run = |s: &ValidScenario| {
        let model = load_arm(s.plant.model.as_deref(), s.dt).unwrap();
        checked_run::run_scenario(s, &model, DhatCheck::Sparse, &mut |_, _| {}).unwrap()
    };
    let (a, b) = (run(&limited), run(&free));
    assert_eq!(a.outcome, b.outcome);
    assert_eq!(a.torque_limits, None);
}

/// The XML with every motor's `ctrllimited="true" ctrlrange="..."` made unlimited.
fn without_motor_limits(xml: &str) -> String {
    let mut out = String::with_capacity(xml.len());
    let mut rest = xml;
    while let Some(at) = rest.find(r#"ctrllimited="true" ctrlrange=""#) {
        out.push_str(&rest[..at]);
        out.push_str(r#"ctrllimited="false""#);
        let after = &rest[at + r#"ctrllimited="true" ctrlrange=""#.len()..];
        rest = &after[after.find('"').unwrap() + 1..];
    }
    out.push_str(rest);
    assert!(out.contains(r#"ctrllimited="false""#) && !out.contains(r#"ctrllimited="true""#));
    out
}

/// The real arms run from their scenario files with their makers' limits on: the controller takes
/// them from its nominal model, and none of the 20 iterations saturates (peak demand measured: UR5e
/// 89.1 of 150 N·m on joint 2; Panda 36.5 of 87 N·m on joint 2).
#[test]
fn real_arms_run_with_their_limits() {
    for (name, limits) in [
        ("ur5e", vec![150.0, 150.0, 150.0, 28.0, 28.0, 28.0]),
        ("panda", vec![87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]),
    ] {
        let s = Scenario::from_json_file(&models(&format!("scenarios/{name}.json")))
            .unwrap()
            .with(|s| s.iterations = 3)
            .unwrap();
        let model = load_arm(s.plant.model.as_deref(), s.dt).unwrap();
        let r = checked_run::run_scenario(&s, &model, DhatCheck::Sparse, &mut |_, _| {}).unwrap();
        let want: Vec<[f64; 2]> = limits.iter().map(|&l| [-l, l]).collect();
        assert_eq!(r.torque_limits, Some(want), "{name}");
        for it in &r.outcome.iterations {
            assert!(
                it.saturated_samples.iter().all(|&c| c == 0),
                "{name}: {it:?}"
            );
            for (t, l) in it.max_abs_torque.iter().zip(&limits) {
                assert!(t < l, "{name}: {t} vs {l}");
            }
        }
        assert!(r.warnings.is_empty(), "{name}: {:?}", r.warnings);
    }
}

/// A demand far beyond a limit at k = 1 is not an error, but is said on stderr and in
/// summary.json; the saturated samples are in every iteration's entry. The paper's run at a
/// 50 N·m limit: its k = 1 demand is far above 2× the limit on both joints.
#[test]
fn a_demand_far_beyond_the_limits_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = mj_ilc(
        dir.path(),
        &[
            "--tau-max",
            "50",
            "--iterations",
            "2",
            "--no-plots",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    let err = stderr(&o);
    assert!(
        err.contains("warning: k = 1: law (16) asked joint 1"),
        "{err}"
    );
    let s = summary(&out);
    assert_eq!(
        s["torque_limits"],
        serde_json::json!([[-50.0, 50.0], [-50.0, 50.0]])
    );
    let w = &s["warnings"][0];
    assert_eq!(w["kind"], "demand_exceeds_limit");
    assert!(w["factor"].as_f64().unwrap() > 2.0);
    assert!(w["message"].as_str().unwrap().contains("times its limit"));
    for it in s["iterations"].as_array().unwrap() {
        assert_eq!(it["saturated_samples"].as_array().unwrap().len(), 2);
        assert!(it["saturated_samples"][0].as_u64().unwrap() > 0);
    }
}

/// Bad limits and a trajectory outside a joint's range are input errors (exit 2) that name the
/// key or flag; an anti-windup without limits too.
#[test]
fn bad_limits_are_input_errors() {
    let dir = tempfile::tempdir().unwrap();
    let cases: Vec<(Vec<String>, Vec<&str>)> = vec![
        (vec!["--tau-max".into(), "0".into()], vec!["--tau-max"]),
        (vec!["--tau-max".into(), "-5".into()], vec!["--tau-max"]),
        (vec!["--tau-max".into(), "nan".into()], vec!["--tau-max"]),
        (
            vec!["--anti-windup".into(), "clip".into()],
            vec!["learning.anti_windup", "torque limits"],
        ),
    ];
    let files = [
        (
            r#"{"limits": {"tau_max": [100, 100, 100]}}"#,
            vec!["limits.tau_max", "2 numbers"],
        ),
        (
            r#"{"limits": {"tau_max": [100, 0]}}"#,
            vec!["limits.tau_max[1]", "> 0"],
        ),
        (r#"{"limits": {"tau_max": -1}}"#, vec!["limits.tau_max"]),
        (r#"{"limits": {"tau_min": 1}}"#, vec!["tau_min"]),
    ];
    let mut all = cases;
    for (i, (json, needles)) in files.into_iter().enumerate() {
        let p = dir.path().join(format!("l{i}.json"));
        std::fs::write(&p, json).unwrap();
        all.push((vec!["--config".into(), p.display().to_string()], needles));
    }
    // The Panda's joint 4 range is [-3.0718, -0.0698] rad and the scenario starts at -3π/4:
    // another 1 rad of travel leaves it.
    let panda = models("scenarios/panda.json");
    let mut s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&panda).unwrap()).unwrap();
    s["trajectory"]["travel"][3] = serde_json::json!(3.0);
    for key in ["plant", "nominal"] {
        let m = s[key]["model"].as_str().unwrap().to_string();
        s[key]["model"] = serde_json::json!(panda.parent().unwrap().join(m));
    }
    let p = dir.path().join("panda_far.json");
    std::fs::write(&p, s.to_string()).unwrap();
    all.push((
        vec!["--config".into(), p.display().to_string()],
        vec!["trajectory", "q_d4", "range"],
    ));
    for (args, needles) in all {
        let out = dir.path().join("out");
        let mut a: Vec<&str> = args.iter().map(String::as_str).collect();
        a.extend([
            "--iterations",
            "1",
            "--no-plots",
            "--out",
            out.to_str().unwrap(),
        ]);
        let o = mj_ilc(dir.path(), &a);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        for n in needles {
            assert!(err.contains(n), "{args:?}: should name {n}: {err}");
        }
        assert!(!err.contains("panicked"), "{err}");
        assert!(!out.exists(), "{args:?}: output written");
    }
}
