//! What `mj_ilc learn` writes beside a feed-forward, and how a step that misses what its law
//! carried is reported.

use serde::Serialize;

use mj_ilc::report::trial_log;
use mj_ilc::studies::trial::TrialError;

use crate::Failure;

/// What `learn` writes beside the feed-forward.
#[derive(Serialize)]
pub struct Account<'a> {
    pub format: u32,
    pub law: &'static str,
    pub log: &'a std::path::Path,
    pub previous: Option<&'a std::path::Path>,
    pub joints: usize,
    pub samples: usize,
    pub dt: f64,
    /// The logged trial's RMS error, rad, from the q the controller saw.
    pub trial_rms_error: f64,
    /// Whether q̇ was derived from q (the log had no dq columns).
    pub dq_derived: bool,
    /// The next trial predicted along this one; `null` if it could not be.
    pub predicted: Option<&'a mj_ilc::analysis::lifted::NextTrial>,
    /// The controller's torque limits [lower, upper] per joint, N·m; `null`: unlimited.
    pub limits: Option<&'a [[f64; 2]]>,
    pub gate: GateAccount<'a>,
    /// A change the law made to itself with this step.
    pub notice: Option<&'a str>,
    pub scenario: &'a mj_ilc::scenario::Scenario,
    /// What the law carries to the next step (read back from here by it); `null` for a law
    /// that carries nothing.
    pub carried: Option<&'a serde_json::Value>,
}

/// The gate's verdict as the account writes it.
#[derive(Serialize)]
pub struct GateAccount<'a> {
    pub passed: bool,
    pub refusals: &'a [String],
    /// Written although the gate refused it (`--force`).
    pub forced: bool,
}

/// A learning step's failure; one that misses what the law carried names the account it read.
pub fn carry_failure(
    e: TrialError,
    previous: Option<&std::path::Path>,
    account: Option<&trial_log::StepAccount>,
) -> Failure {
    let (TrialError::CarryMissing { .. }, Some(previous)) = (&e, previous) else {
        return Failure::run(e);
    };
    let json = previous.with_extension("json");
    let why = match account {
        None => "not found".to_string(),
        Some(a) => format!("written by learning.law {}", a.law),
    };
    Failure::input(format!("{e} ({}: {why})", json.display()))
}
