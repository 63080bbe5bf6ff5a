//! The plants the socket tests drive: the two reference servers (`examples/socket_plant.rs` and
//! `examples/socket_plant.py`) as processes, and scripted fakes that misbehave on purpose.

use std::io::{BufRead, BufReader, Write};
use std::os::unix::net::UnixListener;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

/// The repository's root.
pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A file of the repository.
pub fn repo(path: &str) -> PathBuf {
    root().join(path)
}

/// A server process, killed when dropped.
pub struct Server {
    child: Child,
    /// The address it listens on, as it printed it.
    pub address: String,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Starts `command` and waits for its `listening on ADDRESS` line.
fn start(mut command: Command) -> Server {
    let mut child = command
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .unwrap_or_else(|e| panic!("{command:?} starts: {e}"));
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let address = line
        .strip_prefix("listening on ")
        .unwrap_or_else(|| panic!("{command:?} printed {line:?}, not `listening on ADDRESS`"))
        .trim()
        .to_string();
    Server { child, address }
}

/// The Rust reference server, serving `model` at `address`.
pub fn rust_server(model: &Path, address: &str, extra: &[&str]) -> Server {
    // Test binaries are in target/<profile>/deps; `cargo test` builds the examples beside them;
    // `cargo test --test socket` alone does not: then it is built here.
    let exe = std::env::current_exe().unwrap();
    let profile_dir = exe.parent().unwrap().parent().unwrap();
    let bin = profile_dir.join("examples/socket_plant");
    if !bin.exists() {
        let mut cargo = Command::new(env!("CARGO"));
        cargo
            .args(["build", "--example", "socket_plant"])
            .current_dir(root());
        if profile_dir.file_name().is_some_and(|n| n == "release") {
            cargo.arg("--release");
        }
        assert!(
            cargo.status().unwrap().success(),
            "cargo builds the example"
        );
    }
    assert!(bin.exists(), "{} is built", bin.display());
    let mut c = Command::new(bin);
    c.arg(model).arg(address).args(extra);
    start(c)
}

/// The Python with pip's `mujoco` a test of `what` runs on; `None`, said as NOT RUN, where there
/// is none. Under `CI`, which makes the venv before the tests, there always is one: its absence
/// fails the test.
pub fn python_for(what: &str) -> Option<PathBuf> {
    let python = python_with_mujoco();
    if python.is_none() {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI: no Python with mujoco at target/mujoco4-venv (or $MJ_ILC_PYTHON)"
        );
        eprintln!(
            "NOT RUN ({what}): no Python with pip's mujoco (target/mujoco4-venv or $MJ_ILC_PYTHON)"
        );
    }
    python
}

/// A Python with pip's `mujoco`: `$MJ_ILC_PYTHON`, else the venv `.ci/run` makes.
pub fn python_with_mujoco() -> Option<PathBuf> {
    let python = std::env::var_os("MJ_ILC_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo("target/mujoco4-venv/bin/python"));
    let ok = Command::new(&python)
        .args(["-c", "import mujoco"])
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    ok.then_some(python)
}

/// The Python reference server on `python`, serving `model` at `address`, with `extra` flags.
pub fn python_server(python: &Path, model: &Path, address: &str, extra: &[&str]) -> Server {
    let mut c = Command::new(python);
    c.arg(repo("examples/socket_plant.py"))
        .arg(model)
        .arg(address)
        .args(extra);
    start(c)
}

/// What a fake plant does with the request on line `i` (0: hello).
pub enum Answer {
    /// Answers with this line (a newline is added).
    Line(String),
    /// Closes the connection.
    Close,
    /// Keeps the connection open and never answers.
    Silent,
}

/// A fake plant at a UNIX socket in `dir`, serving one connection by `script`; its address.
pub fn fake_plant(dir: &Path, script: impl Fn(usize, &str) -> Answer + Send + 'static) -> String {
    let path = dir.join("fake.sock");
    let listener = UnixListener::bind(&path).unwrap();
    std::thread::spawn(move || {
        let (stream, _) = listener.accept().unwrap();
        let mut out = stream.try_clone().unwrap();
        for (i, line) in BufReader::new(stream).lines().enumerate() {
            let Ok(line) = line else { return };
            match script(i, &line) {
                Answer::Line(reply) => {
                    if out.write_all(format!("{reply}\n").as_bytes()).is_err() {
                        return;
                    }
                }
                Answer::Close => return,
                Answer::Silent => {
                    std::thread::sleep(std::time::Duration::from_secs(60));
                    return;
                }
            }
        }
    });
    format!("unix:{}", path.display())
}

/// A well-behaved two-joint fake's answer to `line`: hello, or a state at rest (q = 0).
pub fn at_rest(line: &str) -> Answer {
    if line.contains("\"hello\"") {
        Answer::Line(r#"{"ok":true,"protocol":1,"joints":2}"#.into())
    } else {
        Answer::Line(r#"{"t":0.0,"q":[0.0,0.0],"dq":[0.0,0.0]}"#.into())
    }
}
