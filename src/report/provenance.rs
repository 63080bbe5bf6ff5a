//! Where a result came from: the program, the physics library, the model files and the machine.
//! Written into every `summary.json`, so that two results that differ can be traced to what
//! differed (a rebuilt binary, an edited model, another CPU).

use std::sync::OnceLock;

use serde::Serialize;

use crate::plant::ArmInfo;
use crate::scenario::Nominal;

/// The `provenance` object of `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Provenance {
    /// `mj_ilc`'s version (Cargo.toml).
    pub mj_ilc_version: &'static str,
    /// The git commit the binary was built from (`git rev-parse HEAD` when it was built); `null`
    /// if it was built outside a git checkout. Uncommitted changes are not recorded.
    pub git_commit: Option<&'static str>,
    /// The MuJoCo library's `mj_versionString()`.
    pub mujoco_version: String,
    /// SHA-256 of the plant's MJCF file (of the built-in model's text for the built-in arm); files
    /// it includes are not hashed. `null` if it cannot be read.
    pub plant_model_sha256: Option<String>,
    /// SHA-256 of the nominal model's file (MJCF or chain JSON); `null` if the scenario has none
    /// (the closed-form model, or the plant's own).
    pub nominal_model_sha256: Option<String>,
    /// The CPU's model name (`/proc/cpuinfo`), `null` where it is not known.
    pub cpu_model: Option<String>,
    /// The vector extensions the CPU has, as detected at run time: the C library's maths
    /// functions (`sin`, `cos`, which MuJoCo and the trajectory call) pick their code by these.
    pub cpu_vector_extensions: Vec<&'static str>,
    /// The vector extensions `mj_ilc` itself was compiled to use (its `target_feature`s).
    pub compiled_vector_extensions: Vec<&'static str>,
}

impl Provenance {
    /// The provenance of a run on the arm `plant` with the controller's model `nominal`, on
    /// this machine.
    pub fn collect(plant: &ArmInfo, nominal: Option<&Nominal>) -> Provenance {
        Provenance {
            mj_ilc_version: env!("CARGO_PKG_VERSION"),
            git_commit: option_env!("MJ_ILC_GIT_COMMIT").filter(|c| !c.is_empty()),
            mujoco_version: crate::mujoco::version_string(),
            plant_model_sha256: plant.sha256.clone(),
            nominal_model_sha256: nominal.and_then(|n| n.sha256()).map(str::to_string),
            cpu_model: cpu_model().clone(),
            cpu_vector_extensions: cpu_vector_extensions(),
            compiled_vector_extensions: compiled_vector_extensions(),
        }
    }
}

/// The MuJoCo library's version string (`mj_versionString()`), as every result records it.
pub fn mujoco_version() -> String {
    crate::mujoco::version_string()
}

fn cpu_model() -> &'static Option<String> {
    static MODEL: OnceLock<Option<String>> = OnceLock::new();
    MODEL.get_or_init(|| {
        let info = std::fs::read_to_string("/proc/cpuinfo").ok()?;
        info.lines()
            .find(|l| l.starts_with("model name"))
            .and_then(|l| l.split_once(':'))
            .map(|(_, v)| v.trim().to_string())
    })
}

#[cfg(target_arch = "x86_64")]
fn cpu_vector_extensions() -> Vec<&'static str> {
    let detected = [
        ("sse2", std::arch::is_x86_feature_detected!("sse2")),
        ("sse4.2", std::arch::is_x86_feature_detected!("sse4.2")),
        ("avx", std::arch::is_x86_feature_detected!("avx")),
        ("avx2", std::arch::is_x86_feature_detected!("avx2")),
        ("fma", std::arch::is_x86_feature_detected!("fma")),
        ("avx512f", std::arch::is_x86_feature_detected!("avx512f")),
    ];
    detected.iter().filter(|d| d.1).map(|d| d.0).collect()
}

#[cfg(target_arch = "aarch64")]
fn cpu_vector_extensions() -> Vec<&'static str> {
    let detected = [
        ("neon", std::arch::is_aarch64_feature_detected!("neon")),
        ("sve", std::arch::is_aarch64_feature_detected!("sve")),
    ];
    detected.iter().filter(|d| d.1).map(|d| d.0).collect()
}

#[cfg(not(any(target_arch = "x86_64", target_arch = "aarch64")))]
fn cpu_vector_extensions() -> Vec<&'static str> {
    Vec::new()
}

fn compiled_vector_extensions() -> Vec<&'static str> {
    let compiled = [
        ("sse2", cfg!(target_feature = "sse2")),
        ("sse4.2", cfg!(target_feature = "sse4.2")),
        ("avx", cfg!(target_feature = "avx")),
        ("avx2", cfg!(target_feature = "avx2")),
        ("fma", cfg!(target_feature = "fma")),
        ("avx512f", cfg!(target_feature = "avx512f")),
        ("neon", cfg!(target_feature = "neon")),
    ];
    compiled.iter().filter(|c| c.1).map(|c| c.0).collect()
}
