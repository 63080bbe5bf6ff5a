//! A single-node Slurm cluster that a test starts and stops itself (issue 13): Debian's
//! `slurm-wlm` (Slurm 22.05) and `munge`, every file in one temporary folder, nothing of the
//! system's `/etc/slurm`, `/etc/munge`, `/run` or systemd touched.
//!
//! What runs, all in the foreground as children of the test, each stopped by its process id:
//!
//! - `munged -F --socket DIR/munge-socket/munge.sock --key-file DIR/munge/munge.key ...`, with a
//!   fresh key from `mungekey --create`;
//! - `slurmctld -D -f DIR/slurm.conf` and `slurmd -D -f DIR/slurm.conf`, the configuration naming
//!   this host (`hostname -s`) with the CPU layout `slurmd -C` reports, on two TCP ports that were
//!   free a moment before, and talking to each other on 127.0.0.1 only.
//!
//! [`Cluster::stop`] (and the `Drop` guard, should the test fail first) cancels what is still
//! queued, stops slurmd, slurmctld and munged in that order, and then kills by pid any process
//! still working inside the folder (a job step orphaned by a crash), so nothing is left behind.
#![allow(dead_code)]

use std::fs;
use std::net::TcpListener;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use rustix::process::{kill_process, Pid, Signal};

use super::{on_path, run_with_timeout};

/// The programs the cluster needs: the daemons, the key generator and the clients it calls.
const PROGRAMS: [&str; 8] = [
    "munged",
    "mungekey",
    "slurmctld",
    "slurmd",
    "sbatch",
    "sinfo",
    "squeue",
    "scancel",
];

/// How long the daemons get to come up and the node to report `idle`: they take well under a
/// second here; the margin is for a loaded two-core machine.
const START_TIMEOUT: Duration = Duration::from_secs(60);

/// How long a daemon gets to exit after SIGTERM before it is sent SIGKILL.
const STOP_TIMEOUT: Duration = Duration::from_secs(10);

/// Why this machine cannot run the cluster, or `None` when it can.
///
/// Not root: `slurmd` must be root to start jobs. As root, a missing program is a reason too,
/// except under CI (`CI` set), whose `.ci/run` installs the packages: there a missing program
/// must fail the test rather than let it pass unrun.
pub fn unavailable() -> Option<String> {
    if !rustix::process::getuid().is_root() {
        return Some("needs root (slurmd starts the jobs as their owner)".into());
    }
    let missing: Vec<&str> = PROGRAMS.into_iter().filter(|p| !on_path(p)).collect();
    if missing.is_empty() {
        return None;
    }
    let reason = format!(
        "{} not installed (apt-get install slurm-wlm munge)",
        missing.join(", ")
    );
    assert!(
        std::env::var_os("CI").is_none(),
        "{reason}: .ci/run installs them"
    );
    Some(reason)
}

/// One daemon: its name and its process (its stdout and stderr go to `log/<name>.out`).
struct Daemon {
    name: &'static str,
    child: Child,
}

/// A running single-node cluster; see the module docs.
pub struct Cluster {
    /// Stopped in reverse order: slurmd, slurmctld, munged.
    daemons: Vec<Daemon>,
    conf: PathBuf,
    /// The working folder of every job (`sbatch --chdir`) and where `%A_%a.out` go.
    jobs: PathBuf,
    stopped: bool,
    /// Dropped last, after `Drop` has stopped the daemons: the whole folder goes with it.
    dir: tempfile::TempDir,
}

impl Cluster {
    /// Starts munged, slurmctld and slurmd and waits until the node is `idle`.
    ///
    /// # Panics
    ///
    /// When a daemon does not start or the node does not come up, with every daemon's output.
    pub fn start() -> Cluster {
        let dir = tempfile::Builder::new()
            .prefix("mj_ilc-slurm-")
            .tempdir()
            .expect("a temporary folder");
        let root = dir.path().to_path_buf();
        // munged refuses a socket whose folder is not searchable by everyone (clients of any user
        // must reach it), and that folder's parents too.
        set_mode(&root, 0o755);
        let munge_dir = mkdir(&root, "munge", 0o700);
        let socket_dir = mkdir(&root, "munge-socket", 0o755);
        let state = mkdir(&root, "state", 0o755);
        let spool = mkdir(&root, "spool", 0o755);
        let log = mkdir(&root, "log", 0o755);
        let jobs = mkdir(&root, "jobs", 0o755);
        let key = munge_dir.join("munge.key");
        let socket = socket_dir.join("munge.sock");

        let o = Command::new("mungekey")
            .arg("--create")
            .arg(format!("--keyfile={}", key.display()))
            .output()
            .expect("mungekey starts");
        assert!(o.status.success(), "mungekey: {}", text(&o.stderr));

        let host = hostname();
        let conf = root.join("slurm.conf");
        let (ctld_port, slurmd_port) = free_ports();
        let conf_text = slurm_conf(&SlurmConf {
            host: &host,
            node: &node_line(&host),
            ctld_port,
            slurmd_port,
            socket: &socket,
            state: &state,
            spool: &spool,
            log: &log,
            root: &root,
        });
        fs::write(&conf, conf_text).expect("slurm.conf written");

        let mut cluster = Cluster {
            daemons: Vec::new(),
            conf,
            jobs,
            stopped: false,
            dir,
        };
        let mut munged = Command::new("munged");
        munged
            .arg("--foreground")
            .arg(format!("--socket={}", socket.display()))
            .arg(format!("--key-file={}", key.display()))
            .arg(format!(
                "--pid-file={}",
                munge_dir.join("munged.pid").display()
            ))
            .arg(format!("--log-file={}", log.join("munged.log").display()))
            .arg(format!(
                "--seed-file={}",
                munge_dir.join("munged.seed").display()
            ));
        cluster.spawn("munged", munged);
        // slurmctld and slurmd fail at once without the socket: wait for munged to create it.
        cluster.wait_for("the munge socket", || socket.exists());

        let mut ctld = Command::new("slurmctld");
        ctld.arg("-D").arg("-f").arg(&cluster.conf);
        cluster.spawn("slurmctld", ctld);
        let mut slurmd = Command::new("slurmd");
        slurmd.arg("-D").arg("-f").arg(&cluster.conf);
        cluster.spawn("slurmd", slurmd);

        let conf = cluster.conf.clone();
        cluster.wait_for("the node to be idle", || {
            let o = client(&conf, "sinfo")
                .args(["-h", "-N", "-o", "%T"])
                .output();
            o.is_ok_and(|o| o.status.success() && text(&o.stdout).trim() == "idle")
        });
        cluster
    }

    /// `program` (a Slurm client: `sbatch`, `sinfo`, ...) set up to talk to this cluster: its
    /// `SLURM_CONF`, and none of the `SLURM_*` variables of a job the test itself may run in.
    pub fn command(&self, program: &str) -> Command {
        client(&self.conf, program)
    }

    /// `slurm.conf`.
    pub fn conf(&self) -> &Path {
        &self.conf
    }

    /// Runs `sbatch --wait` with `args` on `script` (the job's folder and output files set) and
    /// returns its output: sbatch's exit code is the highest of the tasks'.
    ///
    /// # Panics
    ///
    /// When sbatch has not returned after `timeout`: the jobs are cancelled and the daemons'
    /// and jobs' output shown.
    pub fn sbatch_wait(&self, args: &[&str], script: &Path, timeout: Duration) -> Output {
        let mut c = self.command("sbatch");
        c.arg("--wait")
            .arg(format!("--chdir={}", self.jobs.display()))
            .arg(format!("--output={}/slurm-%A_%a.out", self.jobs.display()))
            .args(args)
            .arg(script);
        match run_with_timeout(c, &self.jobs, timeout) {
            Some(o) => o,
            None => {
                self.cancel_all();
                panic!(
                    "sbatch --wait did not return in {timeout:?}\n{}",
                    self.diagnostics()
                );
            }
        }
    }

    /// slurm.conf and the end of every daemon's and job's output and log so far, for a failure
    /// message.
    pub fn diagnostics(&self) -> String {
        let mut files: Vec<PathBuf> = Vec::new();
        for folder in ["log", "jobs"] {
            if let Ok(entries) = fs::read_dir(self.dir.path().join(folder)) {
                let mut more: Vec<PathBuf> = entries.flatten().map(|e| e.path()).collect();
                more.sort();
                files.extend(more);
            }
        }
        let mut s = format!("slurm.conf:\n{}\n", read(&self.conf));
        for f in files.iter().filter(|f| f.is_file()) {
            s += &format!("--- {}:\n{}\n", f.display(), tail(&read(f), 4000));
        }
        s
    }

    /// Cancels every job, stops the daemons and kills whatever still works inside the folder;
    /// returns a line for each process that had to be killed that way or did not stop on SIGTERM
    /// (a test asserts there are none).
    pub fn stop(&mut self) -> Vec<String> {
        if self.stopped {
            return Vec::new();
        }
        self.stopped = true;
        let mut problems = Vec::new();
        if self
            .daemons
            .iter_mut()
            .all(|d| matches!(d.child.try_wait(), Ok(None)))
        {
            self.cancel_all();
        }
        while let Some(mut d) = self.daemons.pop() {
            if !terminate(&mut d.child) {
                problems.push(format!("{} ignored SIGTERM for {STOP_TIMEOUT:?}", d.name));
            }
        }
        for (pid, what) in processes_inside(self.dir.path()) {
            if let Some(p) = Pid::from_raw(pid) {
                let _ = kill_process(p, Signal::KILL);
            }
            problems.push(format!("left behind, killed: {pid} {what}"));
        }
        problems
    }

    /// Starts one daemon, its output to `log/<name>.out`, and remembers it for [`Cluster::stop`].
    fn spawn(&mut self, name: &'static str, mut cmd: Command) {
        let output = self.dir.path().join("log").join(format!("{name}.out"));
        let file = fs::File::create(&output).expect("daemon output file");
        let err = file.try_clone().expect("daemon output file");
        cmd.env("SLURM_CONF", &self.conf)
            .stdin(Stdio::null())
            .stdout(file)
            .stderr(err);
        let child = cmd
            .spawn()
            .unwrap_or_else(|e| panic!("{name} does not start: {e}"));
        self.daemons.push(Daemon { name, child });
    }

    /// Polls `ready` every 100 ms until it holds; panics if a daemon exits or [`START_TIMEOUT`]
    /// passes first.
    fn wait_for(&mut self, what: &str, mut ready: impl FnMut() -> bool) {
        let start = Instant::now();
        loop {
            if ready() {
                return;
            }
            for d in &mut self.daemons {
                if let Ok(Some(status)) = d.child.try_wait() {
                    let name = d.name;
                    panic!(
                        "{name} exited ({status}) while waiting for {what}\n{}",
                        self.diagnostics()
                    );
                }
            }
            if start.elapsed() > START_TIMEOUT {
                panic!("no {what} after {START_TIMEOUT:?}\n{}", self.diagnostics());
            }
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// Cancels every job of the cluster's one partition and waits (at most 30 s: `KillWait` is
    /// 2 s) until none is left, so that no job step outlives slurmd.
    fn cancel_all(&self) {
        let _ = self.command("scancel").arg("--partition=test").output();
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs(30) {
            let o = self.command("squeue").args(["-h", "-o", "%i"]).output();
            if o.is_ok_and(|o| o.status.success() && text(&o.stdout).trim().is_empty()) {
                return;
            }
            std::thread::sleep(Duration::from_millis(200));
        }
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let problems = self.stop();
        if !problems.is_empty() {
            eprintln!("slurm cluster stop: {}", problems.join("; "));
        }
    }
}

/// `program` with `SLURM_CONF` set to `conf` and no other `SLURM_*` variable.
fn client(conf: &Path, program: &str) -> Command {
    let mut c = Command::new(program);
    for (k, _) in std::env::vars_os() {
        if k.to_string_lossy().starts_with("SLURM_") {
            c.env_remove(k);
        }
    }
    c.env("SLURM_CONF", conf);
    c
}

/// What `slurm.conf` is made of.
struct SlurmConf<'a> {
    host: &'a str,
    node: &'a str,
    ctld_port: u16,
    slurmd_port: u16,
    socket: &'a Path,
    state: &'a Path,
    spool: &'a Path,
    log: &'a Path,
    root: &'a Path,
}

/// The smallest configuration that runs batch jobs on one node as root with no cgroups, no
/// database and no systemd (each choice says why).
fn slurm_conf(c: &SlurmConf<'_>) -> String {
    let SlurmConf {
        host,
        node,
        ctld_port,
        slurmd_port,
        ..
    } = c;
    let socket = c.socket.display();
    let state = c.state.display();
    let spool = c.spool.display();
    let log = c.log.display();
    let root = c.root.display();
    format!(
        "\
# Written by tests/common/slurm.rs for one test run; see the module docs.
ClusterName=mjilctest
# 127.0.0.1: the daemons and clients talk over loopback only.
SlurmctldHost={host}(127.0.0.1)
SlurmctldPort={ctld_port}
SlurmdPort={slurmd_port}
# The test runs as root, and so do the daemons and the jobs.
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={socket}
StateSaveLocation={state}
SlurmdSpoolDir={spool}
SlurmctldPidFile={root}/slurmctld.pid
SlurmdPidFile={root}/slurmd.pid
SlurmctldLogFile={log}/slurmctld.log
SlurmdLogFile={log}/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# No cgroups (a container may have none to give): processes are tracked through /proc and
# tasks are neither bound nor confined.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MpiDefault=none
# One core per task, so that array tasks share the node.
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/builtin
# A node that registers is usable at once, whatever its state was.
ReturnToService=2
# sbatch --wait polls every 2 s only while MinJobAge/2 exceeds its interval (otherwise it waits
# 2, 8, 32 s); 5 s keeps a finished job long enough for the next poll to see its exit code.
MinJobAge=5
# A cancelled task is killed 2 s after its SIGTERM, not 30.
KillWait=2
{node} NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=test Nodes={host} Default=YES MaxTime=INFINITE State=UP
"
    )
}

/// The node's line: `slurmd -C`'s CPU layout (CPUs, boards, sockets, cores, threads), which
/// slurmd checks itself against when it registers. Its `RealMemory` is left out (the default
/// asks for 1 MB), so that a node whose free memory reads lower is not drained for it.
fn node_line(host: &str) -> String {
    let o = Command::new("slurmd")
        .arg("-C")
        .output()
        .expect("slurmd -C starts");
    let out = text(&o.stdout);
    let line = out
        .lines()
        .find(|l| l.starts_with("NodeName="))
        .unwrap_or_else(|| {
            panic!(
                "slurmd -C printed no NodeName line: {out}{}",
                text(&o.stderr)
            )
        });
    let fields: Vec<&str> = line
        .split_whitespace()
        .filter(|f| !f.starts_with("RealMemory=") && !f.starts_with("UpTime="))
        .collect();
    assert_eq!(
        fields[0],
        format!("NodeName={host}"),
        "slurmd -C names another host than hostname -s"
    );
    fields.join(" ")
}

/// `hostname -s`.
fn hostname() -> String {
    let o = Command::new("hostname")
        .arg("-s")
        .output()
        .expect("hostname starts");
    let h = text(&o.stdout).trim().to_string();
    assert!(o.status.success() && !h.is_empty(), "hostname -s failed");
    h
}

/// Two distinct TCP ports free on every address at this moment (both listeners are held until
/// both are chosen). Another program could take one before slurmctld binds it; then the start
/// fails with "Address already in use" in the logs.
fn free_ports() -> (u16, u16) {
    let a = TcpListener::bind(("0.0.0.0", 0)).expect("a free port");
    let b = TcpListener::bind(("0.0.0.0", 0)).expect("a free port");
    (
        a.local_addr().unwrap().port(),
        b.local_addr().unwrap().port(),
    )
}

/// SIGTERM, then SIGKILL after [`STOP_TIMEOUT`]; reaps the child. False if SIGKILL was needed.
fn terminate(child: &mut Child) -> bool {
    if matches!(child.try_wait(), Ok(Some(_))) {
        return true;
    }
    if let Some(pid) = Pid::from_raw(child.id() as i32) {
        let _ = kill_process(pid, Signal::TERM);
    }
    let start = Instant::now();
    while start.elapsed() < STOP_TIMEOUT {
        if matches!(child.try_wait(), Ok(Some(_))) {
            return true;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let _ = child.kill();
    let _ = child.wait();
    false
}

/// Every process other than this one whose working folder, command line or an open file lies
/// inside `dir`: `(pid, command line)`.
fn processes_inside(dir: &Path) -> Vec<(i32, String)> {
    let me = std::process::id() as i32;
    let Ok(entries) = fs::read_dir("/proc") else {
        return Vec::new();
    };
    let mut found = Vec::new();
    for e in entries.flatten() {
        let Some(pid) = e.file_name().to_str().and_then(|s| s.parse::<i32>().ok()) else {
            continue;
        };
        if pid == me {
            continue;
        }
        let p = e.path();
        let cmdline = fs::read(p.join("cmdline"))
            .map(|b| text(&b).replace('\0', " ").trim().to_string())
            .unwrap_or_default();
        let inside = |l: PathBuf| l.starts_with(dir);
        let hit = fs::read_link(p.join("cwd")).is_ok_and(inside)
            || cmdline.contains(&*dir.to_string_lossy())
            || fs::read_dir(p.join("fd")).is_ok_and(|fds| {
                fds.flatten()
                    .any(|fd| fs::read_link(fd.path()).is_ok_and(inside))
            });
        if hit {
            found.push((pid, cmdline));
        }
    }
    found
}

fn mkdir(root: &Path, name: &str, mode: u32) -> PathBuf {
    let d = root.join(name);
    fs::create_dir(&d).expect("a cluster folder");
    set_mode(&d, mode);
    d
}

fn set_mode(p: &Path, mode: u32) {
    fs::set_permissions(p, fs::Permissions::from_mode(mode)).expect("chmod");
}

fn read(p: &Path) -> String {
    fs::read(p).map(|b| text(&b)).unwrap_or_default()
}

/// The last `n` bytes of `s` (at a character boundary).
fn tail(s: &str, n: usize) -> &str {
    let mut i = s.len().saturating_sub(n);
    while !s.is_char_boundary(i) {
        i += 1;
    }
    &s[i..]
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}
