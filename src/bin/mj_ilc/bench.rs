//! `mj_ilc bench`: how fast the pieces run, measured and printed (never asserted in tests).

use std::path::PathBuf;
use std::time::Instant;

use std::sync::Arc;

use clap::Args;

use mj_ilc::experiment::{IterationStats, Trace};
use mj_ilc::plant::PlantFactory;
use mj_ilc::report::{self, OutputOptions, RunFiles, Summary};
use mj_ilc::scenario::ValidScenario;
use mj_ilc::studies::bench::{self, BenchError};
use mj_ilc::studies::checked_run::{self, DhatCheck};

use crate::{build_scenario, commit, result_set, Failure, ScenarioArgs};

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Repetitions of each measurement; the median and the fastest are printed
    #[arg(long, value_name = "R", default_value_t = 5)]
    repeat: usize,

    /// Folder the output-writing measurement writes into; created if missing
    #[arg(long, value_name = "DIR", default_value = "results/bench")]
    out: PathBuf,

    /// Measure a sweep instead: the whole of `sweep run` on 1 and 2 threads (cases per second)
    /// and the per-case overhead beyond the runs themselves; writes nothing but temporary folders
    #[arg(long, value_name = "SWEEP", conflicts_with = "process")]
    sweep: Option<PathBuf>,

    /// Measure whole processes instead: `mj_ilc --no-plots` (the main job, start to exit,
    /// writing into a temporary folder) against a process that only loads the plant and steps
    /// it as often, with nothing else (`bench --bare-steps`)
    #[arg(long)]
    process: bool,

    /// Measure the socket instead: the scenario's plant served over a UNIX socket (protocol 1,
    /// by the server of examples/socket_plant.rs on another thread) against the same plant in
    /// this process; with --plant-socket, that plant against its nominal file in this process;
    /// per step, and what the socket adds
    #[arg(long, conflicts_with_all = ["sweep", "process"])]
    socket: bool,

    /// Load the scenario's plant and step it bare for the scenario's iterations × steps, then
    /// exit, printing nothing: the other process `--process` times
    #[arg(long, hide = true)]
    bare_steps: bool,

    #[command(flatten)]
    scenario: ScenarioArgs,
}

/// The scenario's nominal model file as a plant in this process: what a socket plant serving
/// that file is measured against.
fn in_process_nominal(scenario: &ValidScenario) -> Result<Arc<dyn PlantFactory>, Failure> {
    let local = scenario
        .with(|s| {
            s.plant.model = s.nominal.model.clone();
            s.plant.socket = None;
            s.plant.timeout = None;
        })
        .map_err(Failure::input)?;
    local.load_plant().map_err(Failure::input)
}

pub fn bench(args: &BenchArgs) -> Result<(), Failure> {
    if args.repeat == 0 || args.repeat > bench::MAX_REPEAT {
        return Err(Failure::input(format!(
            "--repeat {}: expected a whole number from 1 to {}",
            args.repeat,
            bench::MAX_REPEAT
        )));
    }
    if let Some(sweep) = &args.sweep {
        return crate::bench_sweep::bench_sweep(sweep, args.repeat);
    }
    let scenario = build_scenario(&args.scenario, None)?;
    if args.bare_steps {
        let arm = scenario.load_plant().map_err(Failure::input)?;
        let mut bare = arm.bare_loop().map_err(Failure::input)?;
        bare.run(scenario.iterations, scenario.steps());
        return Ok(());
    }
    if args.process {
        return crate::bench_process::bench_process(&args.scenario, args.repeat);
    }
    let (scenario, arm) = crate::defaults::plant_and_defaults(&args.scenario, scenario)?;
    if args.socket {
        // Over a server of the user's (--plant-socket): against the nominal file in-process.
        let (local, remote) = match &scenario.plant.socket {
            Some(_) => (in_process_nominal(&scenario)?, Some(arm.as_ref())),
            None => (Arc::clone(&arm), None),
        };
        let speeds =
            bench::socket_speeds(&scenario, &local, remote, args.repeat).map_err(Failure::run)?;
        outp!("{}", report::tables::socket_bench_text(&speeds));
        return Ok(());
    }
    let set = result_set(&args.out)?;
    let speeds = bench::loop_speeds(&scenario, arm.as_ref(), args.repeat).map_err(|e| match e {
        // A diverging scenario measures nothing: exit 3, as every command for a divergence.
        BenchError::Diverged { .. } => Failure {
            code: 3,
            message: e.to_string(),
        },
        other => Failure::run(other),
    })?;

    // Writing a run's files: the summary of a whole run and the traces of its first iteration.
    let result = checked_run::run_scenario(
        &scenario,
        arm.as_ref(),
        DhatCheck::default(),
        &mut |_, _| {},
    )
    .map_err(Failure::run)?;
    let mut first = Trace::default();
    let mut last_stats: Option<IterationStats> = None;
    let one = scenario
        .with(|s| s.iterations = 1)
        .map_err(Failure::input)?;
    checked_run::run_outcome(&one, arm.as_ref(), &mut |s, t| {
        first.copy_from(t);
        last_stats = Some(s.clone());
    })
    .map_err(Failure::run)?;
    let mut times = Vec::with_capacity(args.repeat);
    for _ in 0..args.repeat {
        let start = Instant::now();
        let summary = Summary::new(&scenario, arm.info(), &result);
        let mut files = RunFiles::new(set.dir(), OutputOptions::default());
        if let Some(s) = &last_stats {
            files.observe(s, &first);
        }
        files
            .finish(&summary, "bench", result.nominal.as_ref())
            .map_err(Failure::output)?;
        times.push(start.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    let writing = (times[times.len() / 2], 4 * arm.info().dof() + 3);
    outp!("{}", report::tables::bench_text(&speeds, Some(writing)));
    commit(set)
}
