//! The main job: one run of the scenario, its table, and every file it writes.

use std::path::PathBuf;
use std::sync::Arc;

use clap::Args;

use mj_ilc::control::Controller;
use mj_ilc::experiment::{self, Status};
use mj_ilc::report::video::MotionOptions;
use mj_ilc::report::{self, OutputOptions, RunFiles, Summary, VideoOutcome, VIDEO_FILE};
use mj_ilc::studies::checked_run::{self, DhatCheck};
use mj_ilc::studies::compare::CHECKPOINTS;

use crate::defaults::plant_and_defaults;
use crate::log_dir::TrialLogs;
use crate::progress::Progress;
use crate::scenario_args::positive_count;
use crate::{build_scenario, commit, in_config, result_set, Failure, OutputArgs, ScenarioArgs};

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Plant MJCF or URDF file, as published: its joints' own actuators are switched off and
    /// the controller drives them by torque; what the scenario leaves unsaid (start, travel,
    /// disturbance, η) is decided for the arm [default: the built-in arm of section 4,
    /// models/two_link.xml]. The controller keeps its own nominal model whatever the plant.
    #[arg(long, visible_alias = "plant", value_name = "PATH")]
    model: Option<PathBuf>,

    #[command(flatten)]
    output: OutputArgs,

    /// Also write trace_k<k>.csv for every k that is a multiple of K
    #[arg(long, value_name = "K", value_parser = positive_count)]
    trace_every: Option<usize>,

    /// Also write every iteration's trial log, DIR/trial_k<k>.csv (the format of `trial
    /// --log-out`), creating DIR if needed
    #[arg(long, value_name = "DIR")]
    log_dir: Option<PathBuf>,

    /// Print the table row of k = 1, every K-th iteration and the last [default: every
    /// iteration up to 100 iterations; beyond, k = 1, 5, 10, 20, 100, 1000 and every tenth of
    /// the run]
    #[arg(long, value_name = "K", value_parser = positive_count)]
    print_every: Option<usize>,

    /// At which iterations to check d̂ against the torque the controller's model is missing
    /// (`mj_inverse` at every sample, about a quarter of an iteration's cost): `sparse` is the
    /// last and k = 10, 100, … up to a tenth of the run; the others are null in summary.json's
    /// dhat_error
    #[arg(long, value_name = "WHEN", value_enum, default_value_t = DhatCheck::default())]
    dhat_check: DhatCheck,

    /// Also show the arm moving: motion.webm (the first and the last iteration side by side,
    /// each over a translucent ghost at the desired q_d, 30 frames per second of simulated time,
    /// rendered headless by MuJoCo from the plant's MJCF and encoded by ffmpeg) and
    /// arm_k<N>.png, a still of the last; both on the report page. Skipped, with a one-line
    /// reason, on a machine without EGL or ffmpeg
    #[arg(long)]
    video: bool,

    #[command(flatten)]
    scenario: ScenarioArgs,
}

pub fn run(args: &RunArgs) -> Result<(), Failure> {
    let scenario = build_scenario(&args.scenario, args.model.as_deref())?;
    let (scenario, arm) = plant_and_defaults(&args.scenario, scenario)?;
    // Every per-joint value is checked against the plant before anything is written.
    let plan = scenario
        .plan(arm.info())
        .map_err(|e| in_config(&args.scenario, e))?;
    let limited = plan.controller.torque_limits().is_some();
    let set = result_set(&args.output.out)?;
    if let Some(w) = &arm.info().load_warning {
        errln!("warning: MuJoCo, loading the model: {w}");
    }
    let mut logs = TrialLogs::new(args.log_dir.as_deref(), scenario.learning.output)?;
    let label = scenario.run_label(args.scenario.config.as_deref());
    let scenario = scenario
        .with_absolute_model_paths()
        .map_err(Failure::input)?;
    let options = OutputOptions {
        plots: !args.output.no_plots,
        trace_every: args.trace_every,
    };
    let mut files = RunFiles::new(set.dir(), options);
    if args.video {
        files = files.with_video(Arc::clone(&arm), MotionOptions::default());
    }
    let progress = Progress::new(scenario.iterations, "iteration");
    let torques = scenario.learning.output == mj_ilc::scenario::LearningOutput::Torque;
    let mut heading = || {
        if let Some(joints) = report::joints_table(arm.info(), !torques) {
            outln!("{joints}");
        }
        outln!(
            "{}",
            report::table_header(arm.info().dof(), limited, torques)
        );
    };
    let n = scenario.iterations;
    let mut row = |stats: &mj_ilc::experiment::IterationStats, trace: &_| {
        if prints_row(stats.k, n, args.print_every) || stats.diverged {
            progress.println(&report::table_row(stats, limited, torques));
        }
        progress.set(stats.k, format!("RMS {:.3e} rad", stats.rms_error));
        files.observe(stats, trace);
        logs.observe(stats, trace);
    };
    let result =
        checked_run::run_announced(plan, arm.as_ref(), args.dhat_check, &mut heading, &mut row)
            .map_err(Failure::run)?;
    progress.finish();
    logs.finish()?;
    for w in &result.warnings {
        errln!("warning: {w}");
    }
    let summary = Summary::new(&scenario, arm.info(), &result);
    let written = files
        .finish(&summary, &label, result.nominal.as_ref())
        .map_err(Failure::output)?;
    say_video(written.video);
    let outcome = &result.outcome;
    if let Some((k, e)) = outcome.best() {
        outln!("smallest RMS error {e:.5e} rad at k = {k}");
    }
    let failure = failure_of(outcome);
    if let Some(message) = &failure {
        outln!("{}", message.replacen("the ", "", 1));
    }
    commit(set)?;
    outln!("open {}", args.output.out.join("index.html").display());
    match failure {
        Some(message) => Err(Failure { code: 3, message }),
        None => Ok(()),
    }
}

/// What became of the video, in one line.
fn say_video(video: Option<VideoOutcome>) {
    match video {
        Some(VideoOutcome::Written {
            frames,
            duration,
            still,
            seconds,
        }) => outln!(
            "video: {VIDEO_FILE} ({frames} frames, {duration:.2} s) and {still}, rendered and \
             encoded in {seconds:.1} s"
        ),
        Some(VideoOutcome::Skipped { reason, still }) => match still {
            Some(still) => errln!("video skipped (the still {still} is written): {reason}"),
            None => errln!("video skipped: {reason}"),
        },
        None => {}
    }
}

/// How the run failed, if it did: the simulation diverged, or the learning is diverging.
fn failure_of(outcome: &experiment::RunOutcome) -> Option<String> {
    match (outcome.status(), &outcome.divergence) {
        (_, Some(d)) => Some(format!(
            "the simulation diverged in iteration {} at t = {:.3} s: {}",
            d.k, d.t, d.reason
        )),
        (Status::Diverging, None) => Some(format!(
            "the learning is diverging: the RMS error grew to {:.3}× its smallest earlier value \
             (more than {}×)",
            outcome.max_growth(),
            experiment::DIVERGING_FACTOR
        )),
        _ => None,
    }
}

/// Whether iteration `k` of `n` gets a table row (see `--print-every`).
fn prints_row(k: usize, n: usize, every: Option<usize>) -> bool {
    match every {
        Some(every) => k == 1 || k == n || k.is_multiple_of(every),
        None if n <= 100 => true,
        None => k == n || CHECKPOINTS.contains(&k) || k.is_multiple_of(n.div_ceil(10)),
    }
}
