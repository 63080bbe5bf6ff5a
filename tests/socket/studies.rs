//! The studies run over a socket plant as on any other: `compare` and a sweep with `plant.socket`
//! as an axis give, with the Rust reference server, what they give in-process (one connection
//! per run, so the server sees as many connections as runs).

use std::path::Path;

use super::common::{mj_ilc, stderr, stdout};
use super::servers::{repo, rust_server};

fn ok(o: &std::process::Output) {
    assert!(
        o.status.success(),
        "stdout:\n{}\nstderr:\n{}",
        stdout(o),
        stderr(o)
    );
}

fn json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

#[test]
fn compare_over_a_socket_gives_the_in_process_table() {
    let dir = tempfile::tempdir().unwrap();
    let address = format!("unix:{}", dir.path().join("arm.sock").display());
    let model = repo("models/two_link.xml");
    let server = rust_server(&model, &address, &[]);
    let model = model.to_str().unwrap();
    let short = [
        "--iterations",
        "3",
        "--duration",
        "0.5",
        "--nominal",
        model,
        "--no-plots",
    ];
    let mut socket = vec![
        "compare",
        "--plant-socket",
        &server.address,
        "--out",
        "socket",
    ];
    socket.extend_from_slice(&short);
    ok(&mj_ilc(dir.path(), &socket));
    let mut local = vec!["compare", "--model", model, "--out", "local"];
    local.extend_from_slice(&short);
    ok(&mj_ilc(dir.path(), &local));
    let (a, b) = (
        json(&dir.path().join("socket/compare.json")),
        json(&dir.path().join("local/compare.json")),
    );
    let laws = a["laws"].as_array().unwrap();
    assert!(laws.len() >= 5, "every law ran: {laws:?}");
    // Serialised f64s are their shortest round-trip digits, so equal text is equal bits.
    assert_eq!(a["laws"], b["laws"]);
}

#[test]
fn a_sweep_with_the_socket_as_an_axis_gives_the_in_process_cases() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let arm = rust_server(
        &repo("models/two_link.xml"),
        &format!("unix:{}", d.join("a.sock").display()),
        &[],
    );
    let payload = repo("models/plants/payload.xml");
    let heavy = rust_server(
        &payload,
        &format!("unix:{}", d.join("b.sock").display()),
        &[],
    );
    let base = serde_json::json!({
        "iterations": 3,
        "trajectory": {"duration": 0.5},
        "nominal": {"model": repo("models/two_link.xml")},
    });
    let write = |name: &str, key: &str, plants: serde_json::Value| {
        let sweep = serde_json::json!({"base": base, "axes": {key: plants, "gains.eta": [1, 3]}});
        std::fs::write(d.join(name), sweep.to_string()).unwrap();
    };
    write(
        "socket.json",
        "plant.socket",
        serde_json::json!([arm.address, heavy.address]),
    );
    write(
        "local.json",
        "plant.model",
        serde_json::json!([repo("models/two_link.xml"), payload]),
    );
    ok(&mj_ilc(
        d,
        &["sweep", "run", "socket.json", "--out", "socket"],
    ));
    ok(&mj_ilc(
        d,
        &["sweep", "run", "local.json", "--out", "local"],
    ));
    for id in 0..4 {
        let case = |set: &str| json(&d.join(format!("{set}/cases/{id}/summary.json")));
        let (a, b) = (case("socket"), case("local"));
        assert_eq!(
            a["iterations"].as_array().unwrap().len(),
            3,
            "case {id} ran"
        );
        assert_eq!(a["iterations"], b["iterations"], "case {id}");
    }
    // The two plants differ (the payload arm tracks worse at k = 1), so the axis reached them.
    let first = |id: usize| {
        json(&d.join(format!("socket/cases/{id}/summary.json")))["iterations"][0]["rms_error"]
            .as_f64()
            .unwrap()
    };
    assert_ne!(first(0), first(2));
}
