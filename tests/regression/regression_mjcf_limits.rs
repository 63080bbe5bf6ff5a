//! Regression (issue 23, N21): what an MJCF document asks of MuJoCo's compiler is bounded before
//! `mj_loadXML` sees it.
//!
//! A 1.9 kB model with `<size nuser_body="100000000"/>` took 2.3 GB before MuJoCo refused it;
//! a model of many geoms or bodies compiled for minutes (compile time grows with the square of
//! their number); an `<include>` or a mesh that is a named pipe blocked the compiler for good.
//! Each is refused at once (exit 2), naming the file and what it asks for.

use crate::common;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use common::{run_with_timeout, stderr};

/// The one-joint body every document below holds, so that only the refused part differs.
const BODY: &str = r#"<worldbody><body><joint/><geom size="0.1"/></body></worldbody>"#;

/// `chain FILE` in `dir`, killed after 20 s (a refusal takes milliseconds; MuJoCo's compile of
/// the refused documents took minutes or blocked); the output and how long it took.
fn chain(dir: &Path, file: &str) -> (std::process::Output, Duration) {
    let mut cmd = Command::new(common::bin());
    cmd.args(["chain", file]).current_dir(dir);
    let start = Instant::now();
    let o = run_with_timeout(cmd, dir, Duration::from_secs(20))
        .unwrap_or_else(|| panic!("chain {file} did not exit within 20 s"));
    (o, start.elapsed())
}

fn refused(dir: &Path, file: &str, needles: &[&str]) {
    let (o, took) = chain(dir, file);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{file}: {err}");
    assert!(o.stdout.is_empty(), "{file}: partial output");
    for needle in needles {
        assert!(err.contains(needle), "{file}: should say {needle:?}: {err}");
    }
    assert!(err.len() < 400, "{file}: {} bytes of message", err.len());
    // Refused before compiling: well under the 1.7 s the largest accepted document compiles in.
    assert!(took < Duration::from_secs(5), "{file}: took {took:?}");
}

#[test]
fn n21_allocating_size_attributes_are_bounded() {
    let dir = tempfile::tempdir().unwrap();
    for (attr, value) in [
        ("nuser_body", "100000000"),
        ("nuser_geom", "18446744073709551615"),
        ("nkey", "1e9"),
        ("nstack", "2000000000"),
        ("njmax", "10000000"),
        ("memory", "2G"),
    ] {
        let name = format!("{attr}.xml");
        common::write(
            dir.path(),
            &name,
            &format!(r#"<mujoco><size {attr}="{value}"/>{BODY}</mujoco>"#),
        );
        refused(
            dir.path(),
            &name,
            &[&name, "line 1", &format!("<size {attr}=")],
        );
    }
    // Values within the bounds are MuJoCo's to judge: these compile.
    common::write(
        dir.path(),
        "ok.xml",
        &format!(r#"<mujoco><size nuser_body="3" nkey="2" njmax="500"/>{BODY}</mujoco>"#),
    );
    let (o, _) = chain(dir.path(), "ok.xml");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn n21_element_count_is_bounded_across_includes() {
    let dir = tempfile::tempdir().unwrap();
    // 25 000 geoms in one body: MuJoCo took 21 s for 64 000.
    let geoms = "<geom size=\"0.01\"/>".repeat(25_000);
    common::write(
        dir.path(),
        "many.xml",
        &format!("<mujoco><worldbody><body><joint/>{geoms}</body></worldbody></mujoco>"),
    );
    refused(
        dir.path(),
        "many.xml",
        &["many.xml", "more than 20000 elements"],
    );
    // The same geoms split over two included files count together.
    let half = "<geom size=\"0.01\"/>".repeat(12_500);
    common::write(dir.path(), "half.xml", &format!("<mujoco>{half}</mujoco>"));
    common::write(
        dir.path(),
        "split.xml",
        r#"<mujoco><worldbody><body><joint/><include file="half.xml"/><include file="half.xml"/></body></worldbody></mujoco>"#,
    );
    refused(
        dir.path(),
        "split.xml",
        &["split.xml", "in half.xml", "20000"],
    );
}

#[test]
fn n21_includes_and_assets_that_are_not_files_are_refused_without_blocking() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = |name: &str| {
        rustix::fs::mkfifoat(
            rustix::fs::CWD,
            dir.path().join(name),
            rustix::fs::Mode::RUSR,
        )
        .unwrap()
    };
    fifo("inc.xml");
    common::write(
        dir.path(),
        "include.xml",
        &format!(r#"<mujoco><include file="inc.xml"/>{BODY}</mujoco>"#),
    );
    refused(
        dir.path(),
        "include.xml",
        &["include.xml", "inc.xml", "FIFO"],
    );

    fifo("part.stl");
    common::write(
        dir.path(),
        "mesh.xml",
        r#"<mujoco><asset><mesh name="m" file="part.stl"/></asset>
           <worldbody><body><joint/><geom type="mesh" mesh="m"/></body></worldbody></mujoco>"#,
    );
    refused(
        dir.path(),
        "mesh.xml",
        &["mesh.xml", "<mesh> file", "part.stl", "FIFO"],
    );

    // A mesh folder set by <compiler>, and a texture that is a device behind a link.
    std::fs::create_dir(dir.path().join("assets")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", dir.path().join("assets/skin.png")).unwrap();
    common::write(
        dir.path(),
        "texture.xml",
        &format!(
            r#"<mujoco><compiler texturedir="assets"/><asset><texture name="t" type="2d" file="skin.png"/></asset>{BODY}</mujoco>"#
        ),
    );
    refused(
        dir.path(),
        "texture.xml",
        &["texture.xml", "assets/skin.png", "character device"],
    );
}

/// The library refuses the same document given as text.
#[test]
fn n21_a_document_in_memory_is_bounded_too() {
    let e = mj_ilc::mujoco::Model::from_xml_str(
        "arm.xml",
        &format!(r#"<mujoco><size nuser_body="100000000"/>{BODY}</mujoco>"#),
    )
    .unwrap_err();
    let text = e.to_string();
    assert!(
        text.starts_with("arm.xml: line 1: <size nuser_body=\"100000000\">"),
        "{text}"
    );
}
