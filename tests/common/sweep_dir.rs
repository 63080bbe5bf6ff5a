//! A finished tiny sweep folder to damage, and `mj_ilc sweep` bounded in time and memory (a
//! defect under test may block for ever or read `/dev/zero` until memory runs out).

use std::collections::BTreeSet;
use std::fs;
use std::os::unix::fs::FileTypeExt as _;
use std::os::unix::process::CommandExt as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;
use std::time::Duration;

/// Longest a sweep command of these tests may take: each runs at most two cases of 0.1 s, so only
/// a hang comes near it.
pub const TIMEOUT: Duration = Duration::from_secs(60);

/// Address space a sweep command may take: ample for two cases of a two-link arm, and a read of
/// `/dev/zero` into memory fails at it instead of filling the machine.
const ADDRESS_SPACE_BYTES: u64 = 3 << 30;

/// The tiny sweep file the folders are made from: two cases (η = 1, 2) of one 0.1 s iteration.
pub const TINY_SWEEP: &str = r#"{"base": {"iterations": 1, "trajectory": {"duration": 0.1}}, "axes": {"gains.eta": [1, 2]}}"#;

/// `mj_ilc sweep ARGS` in `cwd` with `env` set (and none of the array engines' variables
/// inherited); panics naming the command if it has not ended within [`TIMEOUT`].
pub fn sweep_in(cwd: &Path, args: &[&str], env: &[(&str, &std::ffi::OsStr)]) -> Output {
    let mut cmd = Command::new(super::bin());
    cmd.arg("sweep").args(args).current_dir(cwd);
    for var in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_COUNT",
        "JOB_COMPLETION_INDEX",
        "RUST_BACKTRACE",
    ] {
        cmd.env_remove(var);
    }
    cmd.envs(env.iter().copied());
    // SAFETY: between fork and exec the child only calls setrlimit, a plain system call.
    unsafe {
        cmd.pre_exec(|| {
            let limit = rustix::process::Rlimit {
                current: Some(ADDRESS_SPACE_BYTES),
                maximum: Some(ADDRESS_SPACE_BYTES),
            };
            rustix::process::setrlimit(rustix::process::Resource::As, limit)
                .map_err(std::io::Error::from)
        });
    }
    super::run_with_timeout(cmd, cwd, TIMEOUT)
        .unwrap_or_else(|| panic!("`mj_ilc sweep {args:?}` did not end within {TIMEOUT:?}"))
}

/// `mj_ilc sweep ARGS` in `cwd`.
pub fn sweep(cwd: &Path, args: &[&str]) -> Output {
    sweep_in(cwd, args, &[])
}

/// A finished run of [`TINY_SWEEP`], made once per test binary: the folder holding `s.json` and
/// the sweep folder `out/`.
fn template() -> &'static Path {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        fs::write(dir.path().join("s.json"), TINY_SWEEP).unwrap();
        let o = sweep(dir.path(), &["run", "s.json", "--out", "out"]);
        assert!(o.status.success(), "{}", super::stderr(&o));
        dir
    })
    .path()
}

/// A fresh copy of a finished two-case sweep in a new folder: `s.json` and `out/` (plan.json,
/// cases/0 and cases/1), nothing merged yet.
pub fn finished_sweep() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    copy_tree(&template().join("s.json"), &dir.path().join("s.json"));
    copy_tree(&template().join("out"), &dir.path().join("out"));
    dir
}

/// Copies the file or folder `from` to `to` (regular files and folders only).
pub fn copy_tree(from: &Path, to: &Path) {
    if from.is_dir() {
        fs::create_dir_all(to).unwrap();
        for e in fs::read_dir(from).unwrap().flatten() {
            copy_tree(&e.path(), &to.join(e.file_name()));
        }
    } else {
        fs::copy(from, to).unwrap();
    }
}

/// Every entry under `dir` (links not followed): its file name, its kind and, for a regular
/// file, its bytes. What the user had must still be somewhere after a command, if not in place.
pub fn entries(dir: &Path) -> BTreeSet<(String, &'static str, Vec<u8>)> {
    let mut out = BTreeSet::new();
    let Ok(read) = fs::read_dir(dir) else {
        return out;
    };
    for e in read.flatten() {
        let t = e.file_type().unwrap();
        let name = e.file_name().to_string_lossy().into_owned();
        let (kind, bytes) = if t.is_symlink() {
            let target = fs::read_link(e.path()).unwrap();
            ("link", target.to_string_lossy().into_owned().into_bytes())
        } else if t.is_dir() {
            out.extend(entries(&e.path()));
            ("folder", Vec::new())
        } else if t.is_fifo() {
            ("fifo", Vec::new())
        } else {
            ("file", fs::read(e.path()).unwrap())
        };
        out.insert((name, kind, bytes));
    }
    out
}

/// Asserts that `o` exited 2 with one short line of error, panic-free, holding every needle.
pub fn refused(o: &Output, what: &str, needles: &[&str]) {
    let err = super::stderr(o);
    assert_eq!(o.status.code(), Some(2), "{what}: {err}");
    assert_clean(&err, what);
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{what}: one line expected: {err}"
    );
    for n in needles {
        assert!(err.contains(n), "{what}: should say {n}: {err}");
    }
}

/// Asserts that `err` is short and holds no panic.
pub fn assert_clean(err: &str, what: &str) {
    assert!(!err.contains("panicked"), "{what}: {err}");
    assert!(
        err.len() < 1000,
        "{what}: {} bytes of stderr: {err}",
        err.len()
    );
}

/// The sweep folder of `dir` (see [`finished_sweep`]).
pub fn out(dir: &tempfile::TempDir) -> PathBuf {
    dir.path().join("out")
}
