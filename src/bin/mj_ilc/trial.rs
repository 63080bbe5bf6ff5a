//! `mj_ilc trial` and `mj_ilc learn`: the loop on a robot, one trial and one learning step at a
//! time, through files (docs/guide/on-the-robot.md).

use std::path::PathBuf;

use clap::Args;

use mj_ilc::report::trial_log::{self, LogError};
use mj_ilc::studies::trial::{self, TrialError};

use crate::trial_account::{carry_failure, Account, GateAccount};
use crate::{build_scenario, Failure, ScenarioArgs};

#[derive(Debug, Args)]
pub struct TrialArgs {
    /// The learned feed-forward to play (t,dhat1..dhatn, as `learn` writes it) [default: d̂ = 0,
    /// the first trial]
    #[arg(long, value_name = "FILE")]
    dhat: Option<PathBuf>,

    /// Where the trial's log is written (t,q1..qn,dq1..dqn,tau1..taun)
    #[arg(long, value_name = "FILE")]
    log_out: PathBuf,

    #[command(flatten)]
    scenario: ScenarioArgs,
}

#[derive(Debug, Args)]
pub struct LearnArgs {
    /// The trial's log (t,q1..qn[,dq1..dqn],tau1..taun)
    #[arg(long, value_name = "FILE")]
    log: PathBuf,

    /// The feed-forward the trial ran with [default: d̂ = 0, the first trial]
    #[arg(long, value_name = "FILE")]
    previous: Option<PathBuf>,

    /// Where the next feed-forward is written (t,dhat1..dhatn); its account beside it, with
    /// .json for the extension
    #[arg(long, value_name = "FILE")]
    out: PathBuf,

    /// Write the step even if the safety gate refuses it (said on stderr and in the account)
    #[arg(long)]
    force: bool,

    #[command(flatten)]
    scenario: ScenarioArgs,
}

fn failure(e: TrialError) -> Failure {
    Failure::run(e)
}

fn log_failure(e: LogError) -> Failure {
    Failure::input(e)
}

/// The learned signal at `path` for `scenario` on `n` joints, and its name for errors; none
/// without a path.
fn feedforward(
    path: Option<&std::path::Path>,
    scenario: &mj_ilc::scenario::ValidScenario,
    n: usize,
) -> Result<(Option<nalgebra::DMatrix<f64>>, String), Failure> {
    let Some(p) = path else {
        return Ok((None, String::new()));
    };
    let (dt, samples, output) = (scenario.dt, scenario.steps() + 1, scenario.learning.output);
    let read = trial_log::read_feedforward(p, n, dt, samples, output).map_err(log_failure)?;
    Ok((Some(read), p.display().to_string()))
}

/// `mj_ilc trial`: one trial on the scenario's plant, its log written.
pub fn trial(args: &TrialArgs) -> Result<(), Failure> {
    let scenario = build_scenario(&args.scenario, None)?;
    let (scenario, arm) = crate::defaults::plant_and_defaults(&args.scenario, scenario)?;
    let (samples, output) = (scenario.steps() + 1, scenario.learning.output);
    let (dhat, label) = feedforward(args.dhat.as_deref(), &scenario, arm.info().dof())?;
    let played = trial::play(
        &scenario,
        arm.as_ref(),
        dhat.as_ref().map(|d| (d, label.as_str())),
    )
    .map_err(failure)?;
    if played.stats.diverged {
        return Err(Failure {
            code: 3,
            message: format!(
                "the trial diverged at t = {} s; no log is written",
                mj_ilc::format::number(*played.trace.t.last().unwrap_or(&0.0))
            ),
        });
    }
    trial_log::write_trial_log(&args.log_out, &played.trace, output).map_err(Failure::output)?;
    outln!(
        "trial: RMS error {:.5e} rad; wrote {} ({samples} samples)",
        played.stats.rms_error,
        args.log_out.display()
    );
    Ok(())
}

/// `mj_ilc learn`: one learning step from a trial's log.
pub fn learn(args: &LearnArgs) -> Result<(), Failure> {
    let scenario = build_scenario(&args.scenario, None)?;
    let (scenario, arm) = crate::defaults::plant_and_defaults(&args.scenario, scenario)?;
    let (n, samples, dt) = (arm.info().dof(), scenario.steps() + 1, scenario.dt);
    let output = scenario.learning.output;
    let log = trial_log::read_trial_log(&args.log, n, dt, samples, output).map_err(log_failure)?;
    let (previous, label) = feedforward(args.previous.as_deref(), &scenario, n)?;
    let law = scenario.learning.law.name().as_str();
    let account = match &args.previous {
        Some(p) => {
            trial_log::read_account(&p.with_extension("json"), n, samples).map_err(log_failure)?
        }
        None => None,
    };
    let carried = account
        .as_ref()
        .filter(|a| a.law == law)
        .and_then(|a| a.carried.as_ref());
    let step = trial::learn(
        &scenario,
        arm.info(),
        &log.q,
        &log.qd,
        previous.as_ref().map(|dhat| trial::Previous {
            dhat,
            label: &label,
            carried,
        }),
    )
    .map_err(|e| carry_failure(e, args.previous.as_deref(), account.as_ref()))?;
    let passed = step.gate.passes();
    if !passed && !args.force {
        return Err(Failure {
            code: 4,
            message: format!(
                "the safety gate refuses this step ({}); nothing is written (--force writes it)",
                step.gate.refusals.join("; ")
            ),
        });
    }
    if !passed {
        errln!(
            "warning: written with --force although the safety gate refuses it: {}",
            step.gate.refusals.join("; ")
        );
    }
    let account = Account {
        format: 1,
        law,
        log: &args.log,
        previous: args.previous.as_deref(),
        joints: n,
        samples,
        dt,
        trial_rms_error: step.trial.rms_error,
        dq_derived: log.qd_derived,
        predicted: step.predicted.trial(),
        limits: step.limits.as_deref(),
        gate: GateAccount {
            passed,
            refusals: &step.gate.refusals,
            forced: !passed,
        },
        notice: step.notice.as_deref(),
        scenario: &scenario,
        carried: step.carried.as_ref(),
    };
    let json = args.out.with_extension("json");
    trial_log::write_feedforward(&args.out, dt, &step.dhat, output).map_err(Failure::output)?;
    mj_ilc::report::write_json(&json, &account).map_err(Failure::output)?;
    let predicted = match &step.predicted {
        trial::Predicted::Trial(p) => format!("{:.5e} rad predicted next", p.rms_error),
        trial::Predicted::Unpredictable { reason } => {
            format!("the next trial not predicted: {reason}")
        }
    };
    outln!(
        "learn: the trial's RMS error {:.5e} rad, {predicted}; wrote {} and {}",
        step.trial.rms_error,
        args.out.display(),
        json.display()
    );
    if let Some(notice) = &step.notice {
        outln!("learn: {notice}");
    }
    Ok(())
}
