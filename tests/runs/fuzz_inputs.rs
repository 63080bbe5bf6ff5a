//! Property tests over what a user hands the program: random JSON through the scenario reader and
//! random MJCF arms through MuJoCo's compiler and the arm check. Whatever the input, the answer is
//! a value or a typed error: never a panic. Case counts are fixed (and the seeds proptest's), so
//! the suite's time is bounded: about a second for both.

use std::sync::Arc;

use proptest::prelude::*;

use mj_ilc::dynamics::TwoLinkArm;
use mj_ilc::mujoco::Model;
use mj_ilc::plant::{check_arm_model, MujocoPlant, Plant};
use mj_ilc::scenario::Scenario;

/// Keys of the scenario at every level, so random documents reach deep into it.
const KEYS: [&str; 26] = [
    "plant",
    "model",
    "nominal",
    "m1",
    "gains",
    "kv",
    "eta",
    "trajectory",
    "duration",
    "start",
    "travel",
    "disturbance",
    "scale",
    "sines",
    "amplitude",
    "frequency_hz",
    "iterations",
    "dt",
    "learning",
    "law",
    "lead_samples",
    "norm_optimal",
    "r",
    "limits",
    "tau_max",
    "noise",
];

fn json() -> impl Strategy<Value = serde_json::Value> {
    use serde_json::Value;
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        (-1e6f64..1e6).prop_map(|v| serde_json::json!(v)),
        prop_oneof![
            Just(0.0),
            Just(1e-300),
            Just(1e308),
            Just(-1.0),
            Just(4.0),
            Just(0.001)
        ]
        .prop_map(|v| serde_json::json!(v)),
        (0u64..5000).prop_map(|v| serde_json::json!(v)),
        prop_oneof![
            Just("paper"),
            Just("inverse_model"),
            Just("norm_optimal"),
            Just("clip"),
            Just("x"),
            Just("")
        ]
        .prop_map(|s| Value::String(s.into())),
    ];
    leaf.prop_recursive(4, 48, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(Value::Array),
            prop::collection::vec((prop::sample::select(&KEYS[..]), inner), 0..5).prop_map(|kv| {
                Value::Object(kv.into_iter().map(|(k, v)| (k.to_string(), v)).collect())
            }),
        ]
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Random JSON, as a scenario and as a summary's scenario: read or refused, and a scenario
    /// that is read builds its pieces for the paper's arm or refuses them, without a panic.
    #[test]
    fn scenario_reader_never_panics(doc in json(), as_summary in any::<bool>()) {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.json");
        let doc = if as_summary {
            serde_json::json!({"mujoco_version": "2.2.2", "scenario": doc})
        } else {
            doc
        };
        std::fs::write(&p, doc.to_string()).unwrap();
        if let Ok(s) = Scenario::from_json_file(&p) {
            if s.steps() <= 100_000 {
                let _ = s.plan(mj_ilc::plant::PlantFactory::info(&two_link()));
                let _ = s.plan_with_model(
                    mj_ilc::plant::PlantFactory::info(&two_link()),
                    Box::new(TwoLinkArm::PAPER),
                );
            }
        }
    }
}

/// An actuator of a random arm: kind, joint index, gear, control range.
type Actuator = (&'static str, usize, f64, Option<(f64, f64)>);

/// A random arm: a chain or a tree of up to four bodies with joints of any type, and actuators of
/// several kinds, on any joint name (some that do not exist), with random gears and limits.
fn mjcf() -> impl Strategy<Value = String> {
    let joint = prop_oneof![Just("hinge"), Just("slide"), Just("ball"), Just("free")];
    let body = (
        joint,
        prop::option::of(0usize..4),
        (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0),
        0.01f64..5.0,
        any::<bool>(),
    );
    let actuator = (
        prop_oneof![Just("motor"), Just("position"), Just("velocity")],
        0usize..5,
        prop_oneof![Just(1.0), Just(2.0), Just(-1.0)],
        prop::option::of((-50.0f64..50.0, -50.0f64..50.0)),
    );
    (
        prop::collection::vec(body, 1..5),
        prop::collection::vec(actuator, 0..5),
        any::<bool>(),
        prop::option::of(1.0f64..200.0),
    )
        .prop_map(|(bodies, random_actuators, ordered, limit)| {
            // Half the documents get one motor per joint in joint order (the shape the check
            // wants, perhaps limited), the others actuators on any joint.
            let actuators: Vec<Actuator> = if ordered {
                bodies
                    .iter()
                    .enumerate()
                    .filter(|(_, b)| !b.4)
                    .map(|(i, _)| ("motor", i, 1.0, limit.map(|l| (-l, l))))
                    .collect()
            } else {
                random_actuators
            };
            let mut xml = String::from("<mujoco><option timestep=\"0.001\"/><worldbody>\n");
            for (i, (kind, parent_hint, axis, mass, jointless)) in bodies.iter().enumerate() {
                let _ = parent_hint; // bodies nest in order: a chain, or siblings when told
                let joint = if *jointless {
                    String::new()
                } else {
                    format!(
                        "<joint name=\"q{i}\" type=\"{kind}\" axis=\"{} {} {}\"/>",
                        axis.0,
                        axis.1,
                        axis.2 + 1e-3
                    )
                };
                xml.push_str(&format!(
                    "<body name=\"b{i}\" pos=\"0.3 0 0\">{joint}<geom type=\"sphere\" \
                     size=\"0.05\" mass=\"{mass}\"/>\n"
                ));
                if parent_hint.is_some_and(|h| h % 2 == 0) {
                    xml.push_str("</body>\n");
                    // A sibling: reopen nothing; the remaining closes balance below.
                    xml.push_str(&format!("<body name=\"s{i}\">\n"));
                }
            }
            for _ in &bodies {
                xml.push_str("</body>\n");
            }
            xml.push_str("</worldbody><actuator>\n");
            for (kind, j, gear, range) in &actuators {
                let limits = range.map_or(String::new(), |(a, b)| {
                    format!(
                        " ctrllimited=\"true\" ctrlrange=\"{} {}\"",
                        a.min(b),
                        a.max(b)
                    )
                });
                xml.push_str(&format!(
                    "<{kind} joint=\"q{j}\" gear=\"{gear}\"{limits}/>\n"
                ));
            }
            xml.push_str("</actuator></mujoco>\n");
            xml
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// Random MJCF: MuJoCo compiles it or says why; an arm the check accepts becomes a plant
    /// that steps; nothing panics.
    #[test]
    fn arm_check_never_panics(xml in mjcf()) {
        if let Ok(model) = Model::from_xml_str("fuzz.xml", &xml) {
            if check_arm_model(&model).is_ok() {
                let n = model.nv();
                let mut plant = MujocoPlant::new(Arc::new(model)).unwrap();
                let zero = vec![0.0; n];
                plant.reset(&zero, &zero).unwrap();
                prop_assert!(plant.step(&zero, &zero).is_ok());
            }
        }
    }
}

/// The generator reaches what it is for: of 200 random documents, many compile and some pass the
/// arm check (so the property above exercises the check and the plant, not only the compiler's
/// refusals). Measured with the deterministic runner: 103 compiled, 14 accepted.
#[test]
fn the_mjcf_generator_reaches_the_arm_check() {
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let (mut compiled, mut accepted) = (0, 0);
    for _ in 0..200 {
        let xml = mjcf().new_tree(&mut runner).unwrap().current();
        if let Ok(model) = Model::from_xml_str("fuzz.xml", &xml) {
            compiled += 1;
            if check_arm_model(&model).is_ok() {
                accepted += 1;
            }
        }
    }
    eprintln!("compiled {compiled}, accepted {accepted} of 200");
    assert!(
        compiled >= 50 && accepted >= 5,
        "compiled {compiled}, accepted {accepted}"
    );
}

/// The paper's closed-form arm as a plant, without MuJoCo.
fn two_link() -> mj_ilc::plant::AnalyticArm {
    mj_ilc::plant::AnalyticArm::two_link(TwoLinkArm::PAPER, 1e-3)
}
