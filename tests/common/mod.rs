//! Helpers shared by the tests that run the real `mj_ilc` binary.
#![allow(dead_code)]

pub mod slurm;
pub mod sweep_dir;

use std::fs;
use std::os::unix::fs::PermissionsExt;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Runs `mj_ilc` with `args` in `cwd`.
pub fn mj_ilc(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mj_ilc"))
        .args(args)
        .current_dir(cwd)
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("mj_ilc starts")
}

/// An `eta-limit` short enough for a test: two iterations, lead 1, bracket [1, 1e4].
pub const QUICK_ETA_LIMIT: [&str; 9] = [
    "eta-limit",
    "--iterations",
    "2",
    "--leads",
    "1",
    "--low",
    "1",
    "--high",
    "1e4",
];

/// The `mj_ilc` binary under test.
pub fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_mj_ilc")
}

/// Runs `script` with the shell `sh_path` (`sh`, `bash`) in `cwd`.
pub fn shell(sh_path: &str, cwd: &Path, script: &str) -> Output {
    Command::new(sh_path)
        .args(["-c", script])
        .current_dir(cwd)
        .output()
        .expect("the shell starts")
}

/// stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// stdout as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Reads `dir/summary.json`.
pub fn summary(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json exists");
    serde_json::from_str(&text).expect("summary.json is JSON")
}

/// A two-joint arm MJCF with `joints` and `actuators` swapped in, for bad-model tests.
pub fn arm_xml(joint_type: &str, actuators: &str) -> String {
    format!(
        r#"<mujoco>
  <option timestep="0.001" integrator="RK4"><flag contact="disable"/></option>
  <worldbody>
    <body name="a">
      <joint name="q1" type="{joint_type}" axis="0 -1 0"/>
      <inertial pos="1 0 0" mass="0.5" diaginertia="1e-6 1e-6 1e-6"/>
      <body name="b" pos="1 0 0">
        <joint name="q2" type="{joint_type}" axis="0 -1 0"/>
        <inertial pos="1.4 0 0" mass="0.5" diaginertia="1e-6 1e-6 1e-6"/>
      </body>
    </body>
  </worldbody>
  <actuator>{actuators}</actuator>
</mujoco>
"#
    )
}

/// Two plain gear-1 motors.
pub const TWO_MOTORS: &str = r#"<motor joint="q1" gear="1"/><motor joint="q2" gear="1"/>"#;

/// Writes `text` to `dir/name` and returns the path as a string.
pub fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

/// Whether `program` is an executable file in a `PATH` folder.
pub fn on_path(program: &str) -> bool {
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path).any(|d| {
        fs::metadata(d.join(program))
            .is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
    })
}

/// Runs `cmd` with its stdout and stderr in files under `dir` (a pipe could fill and block it
/// while this polls); `None` if it has not exited after `timeout`, then it is killed.
pub fn run_with_timeout(mut cmd: Command, dir: &Path, timeout: Duration) -> Option<Output> {
    let out = tempfile::NamedTempFile::new_in(dir).expect("stdout file");
    let err = tempfile::NamedTempFile::new_in(dir).expect("stderr file");
    let mut child = cmd
        .stdin(Stdio::null())
        .stdout(out.reopen().expect("stdout file"))
        .stderr(err.reopen().expect("stderr file"))
        .spawn()
        .expect("the command starts");
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if start.elapsed() > timeout {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    Some(Output {
        status,
        stdout: fs::read(out.path()).unwrap_or_default(),
        stderr: fs::read(err.path()).unwrap_or_default(),
    })
}

/// Mounts a tmpfs of `size` (e.g. `"6m"`) at a new folder `small` in `dir`, runs `check` on it
/// and unmounts it, also when `check` panics. Returns `false`, having run nothing, where the
/// mount fails (it needs root).
pub fn on_small_tmpfs(dir: &Path, size: &str, check: impl FnOnce(&Path)) -> bool {
    let mnt = dir.join("small");
    std::fs::create_dir(&mnt).unwrap();
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
        .arg(&mnt)
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !mounted {
        return false;
    }
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| check(&mnt)));
    let _ = Command::new("umount").arg(&mnt).status();
    if let Err(e) = result {
        std::panic::resume_unwind(e);
    }
    true
}

/// An 8-bit RGB PNG: width, height and its pixels, rows top-down.
pub fn read_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// Writes `dir/s.json`: a two-case sweep (η = 1, 2) of one 0.1 s iteration each, for tests that
/// need a sweep file and not its results.
pub fn write_tiny_sweep(dir: &Path) {
    std::fs::write(
        dir.join("s.json"),
        r#"{"base": {"iterations": 1, "trajectory": {"duration": 0.1}}, "axes": {"gains.eta": [1, 2]}}"#,
    )
    .unwrap();
}
