//! Regression: every file written through a temporary file (summary.json, the traces, the page,
//! the video, a sweep's case folders) was created 0600 by tempfile, so a web server or a colleague
//! could not read a report whose figures (written directly) they could read. Files now get 0666
//! and folders 0777, less the umask, as if written directly.

use crate::common;
use std::os::unix::fs::PermissionsExt;
use std::path::Path;
use std::process::Command;

/// Every entry below `dir` with its mode bits (permissions only).
fn modes(dir: &Path) -> Vec<(String, u32)> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let meta = e.metadata().unwrap();
        out.push((
            e.path().display().to_string(),
            meta.permissions().mode() & 0o777,
        ));
        if meta.is_dir() {
            out.extend(modes(&e.path()));
        }
    }
    out
}

#[test]
fn written_files_follow_the_umask_like_any_other() {
    let dir = tempfile::tempdir().unwrap();
    common::write_tiny_sweep(dir.path());
    for (umask, file, folder) in [("022", 0o644, 0o755), ("077", 0o600, 0o700)] {
        let run = dir.path().join(format!("run{umask}"));
        let sweep = dir.path().join(format!("sweep{umask}"));
        let script = format!(
            "umask {umask} && {bin} --iterations 1 --duration 0.1 --out {run} >/dev/null && \
             {bin} sweep run s.json --out {sweep} >/dev/null",
            bin = common::bin(),
            run = run.display(),
            sweep = sweep.display()
        );
        let o = Command::new("sh")
            .args(["-c", &script])
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", common::stderr(&o));
        let all: Vec<(String, u32)> = modes(&run).into_iter().chain(modes(&sweep)).collect();
        assert!(all.iter().any(|(p, _)| p.ends_with("summary.json")));
        for (path, mode) in all {
            let is_dir = Path::new(&path).is_dir();
            let want = if is_dir { folder } else { file };
            assert_eq!(
                mode, want,
                "umask {umask}: {path} is {mode:o}, expected {want:o}"
            );
        }
    }
}
