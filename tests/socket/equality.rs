//! A run over a socket equals the same run in-process: to the bit with the Rust reference server
//! (the same MuJoCo plant, every number sent in its shortest round-trip digits), and to 1e-6 per
//! iteration with the Python server on pip's MuJoCo.

use mj_ilc::experiment::{IterationStats, Trace};
use mj_ilc::scenario::{Scenario, ValidScenario};
use mj_ilc::studies::checked_run;

use super::servers::{python_for, python_server, repo, rust_server};

/// The paper's scenario for `iterations` iterations on the plant at `socket`, known by the
/// paper's MJCF arm as the nominal model.
fn over_socket(socket: &str, iterations: usize) -> ValidScenario {
    let mut s = Scenario {
        iterations,
        ..Scenario::default()
    };
    s.plant.socket = Some(socket.parse().unwrap());
    s.nominal.model = Some(repo("models/two_link.xml"));
    s.validate().unwrap()
}

/// The same scenario with the served file as an in-process plant.
fn in_process(s: &ValidScenario) -> ValidScenario {
    s.with(|s| {
        s.plant.socket = None;
        s.plant.model = Some(repo("models/two_link.xml"));
    })
    .unwrap()
}

/// Every iteration's figures and the last iteration's trace.
fn run(s: &ValidScenario) -> (Vec<IterationStats>, Trace) {
    let arm = s.load_plant().unwrap();
    let mut last = Trace::default();
    let outcome = checked_run::run_outcome(s, arm.as_ref(), &mut |_, t| last.copy_from(t)).unwrap();
    assert!(outcome.divergence.is_none());
    (outcome.iterations, last)
}

fn bits(xs: impl Iterator<Item = f64>) -> Vec<u64> {
    xs.map(f64::to_bits).collect()
}

#[test]
fn the_rust_server_over_a_unix_socket_gives_the_in_process_run_to_the_bit() {
    let dir = tempfile::tempdir().unwrap();
    let address = format!("unix:{}", dir.path().join("arm.sock").display());
    let server = rust_server(&repo("models/two_link.xml"), &address, &[]);
    let s = over_socket(&server.address, 20);
    let (socket, socket_trace) = run(&s);
    let (local, local_trace) = run(&in_process(&s));
    assert_eq!(socket.len(), 20);
    // Bit for bit: IterationStats compares every f64 with ==, and the traces by their bits.
    assert_eq!(socket, local);
    for j in 0..2 {
        let (a, b) = (&socket_trace, &local_trace);
        assert_eq!(bits(a.q.joint(j)), bits(b.q.joint(j)), "q{}", j + 1);
        assert_eq!(bits(a.qd.joint(j)), bits(b.qd.joint(j)), "q̇{}", j + 1);
        assert_eq!(bits(a.tau.joint(j)), bits(b.tau.joint(j)), "τ{}", j + 1);
    }
    // The paper's run learns: the error at k = 20 is a fraction of k = 1's.
    assert!(socket[19].rms_error < 0.2 * socket[0].rms_error);
}

#[test]
fn the_rust_server_over_tcp_gives_the_in_process_run_to_the_bit() {
    let server = rust_server(&repo("models/two_link.xml"), "tcp:127.0.0.1:0", &[]);
    assert!(
        server.address.starts_with("tcp:127.0.0.1:"),
        "{}",
        server.address
    );
    let s = over_socket(&server.address, 3);
    assert_eq!(run(&s).0, run(&in_process(&s)).0);
}

#[test]
fn the_python_server_on_pip_mujoco_agrees_to_1e_6_per_iteration() {
    let Some(python) = python_for("the Python server") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let address = format!("unix:{}", dir.path().join("py.sock").display());
    let server = python_server(&python, &repo("models/two_link.xml"), &address, &[]);
    let s = over_socket(&server.address, 5);
    let (socket, _) = run(&s);
    let (local, _) = run(&in_process(&s));
    assert_eq!(socket.len(), local.len());
    // Another MuJoCo (4.x against this build's), and tau − d summed as one applied force rather
    // than as an actuator force plus an applied one: rounding differences of ~1e-15, far inside
    // the 1e-6 the issue asks; a wrong sign, joint or step would differ at order 1.
    for (a, b) in socket.iter().zip(&local) {
        let rel = (a.rms_error / b.rms_error - 1.0).abs();
        assert!(
            rel < 1e-6,
            "k = {}: {} vs {} ({rel:e})",
            a.k,
            a.rms_error,
            b.rms_error
        );
        for j in 0..2 {
            let rel = (a.max_abs_torque[j] / b.max_abs_torque[j] - 1.0).abs();
            assert!(rel < 1e-6, "k = {} joint {}: max|τ| {rel:e}", a.k, j + 1);
        }
    }
}

/// `iterations` of reference output on the iiwa 14 servo arm at `socket` (the controller sends
/// q_ref; the server's servos track it), and the same with the file as an in-process plant.
/// The socket scenario comes back too.
fn servo_runs(
    socket: &str,
    iterations: usize,
) -> (Vec<IterationStats>, Vec<IterationStats>, ValidScenario) {
    let model = repo("models/arms/iiwa14_servo.xml");
    let mut s = Scenario {
        iterations,
        ..Scenario::default()
    };
    s.plant.socket = Some(socket.parse().unwrap());
    s.nominal.model = Some(model.clone());
    s.learning.output = mj_ilc::scenario::LearningOutput::Reference;
    let arm = mj_ilc::plant::load_arm(Some(&model), s.dt).unwrap();
    use mj_ilc::plant::PlantFactory;
    let (s, _) = mj_ilc::analysis::arm_defaults::fill(&s, arm.info(), false).unwrap();
    let s = s.validate().unwrap();
    let local = s
        .with(|s| {
            s.plant.socket = None;
            s.plant.model = Some(model.clone());
        })
        .unwrap();
    (run(&s).0, run(&local).0, s)
}

/// A plant over the socket whose servos take `{"op":"step","q_ref":[..],"d":[..]}`: with the
/// Rust server (`--servos`) the run is the in-process one to the bit; with the Python server on
/// pip's MuJoCo within 1e-6 per iteration (seen 1.8e-15). A torque controller against a servo
/// server is refused in the plant's words.
#[test]
fn a_servo_arm_over_the_socket_tracks_references_as_in_process() {
    let dir = tempfile::tempdir().unwrap();
    let model = repo("models/arms/iiwa14_servo.xml");
    let address = format!("unix:{}", dir.path().join("servo.sock").display());
    let server = rust_server(&model, &address, &["--servos"]);
    let (socket, local, s) = servo_runs(&server.address, 3);
    assert_eq!(socket, local);
    assert!(
        socket[2].rms_error < 0.5 * socket[0].rms_error,
        "{socket:?}"
    );
    let torque = s
        .with(|s| s.learning.output = mj_ilc::scenario::LearningOutput::Torque)
        .unwrap();
    let arm = torque.load_plant().unwrap();
    let e = checked_run::run_outcome(&torque, arm.as_ref(), &mut |_, _| {}).unwrap_err();
    assert!(
        e.to_string()
            .contains("servos track references: a step gives \"q_ref\""),
        "{e}"
    );
    let Some(python) = python_for("the Python server with servos") else {
        return;
    };
    let address = format!("unix:{}", dir.path().join("py.sock").display());
    let server = python_server(&python, &model, &address, &["--servos"]);
    let (socket, local, _) = servo_runs(&server.address, 3);
    for (a, b) in socket.iter().zip(&local) {
        let rel = (a.rms_error / b.rms_error - 1.0).abs();
        assert!(rel < 1e-6, "k = {}: {rel:e}", a.k);
    }
}
