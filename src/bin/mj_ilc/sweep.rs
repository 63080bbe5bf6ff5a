//! `mj_ilc sweep`: plan, run (all cases, or one task's share) and merge a parameter sweep.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::{Args, Subcommand};
use rayon::prelude::*;

use mj_ilc::report::OutputError;
use mj_ilc::sweep::{
    self as layout, CaseState, CaseStatus, FolderError, Models, Partition, Sweep, SweepDir,
};

use crate::progress::Progress;
use crate::sweep_merge::merge;
use crate::sweep_share::partition;
use crate::Failure;

#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(subcommand)]
    command: SweepCommand,
}

#[derive(Debug, Subcommand)]
enum SweepCommand {
    /// Prints the number of cases N and one line per case (id and values); every case is built
    /// and validated, nothing runs
    Plan {
        /// The sweep file (JSON: "base", "axes", "cases"; docs/guide/sweeps.md)
        sweep: PathBuf,
        /// Print the plan as JSON instead
        #[arg(long)]
        json: bool,
    },
    /// Runs the cases (all, or with --index/--count one task's share) on every core; each case
    /// writes DIR/cases/<id>/, and a case already there is skipped, so a killed sweep resumes
    Run(RunArgs),
    /// Joins every case folder of DIR into DIR/sweep.csv and DIR/sweep.json and draws
    /// DIR/sweep.png/.svg; says which cases are missing or failed (exit 5 if any is missing)
    Merge {
        /// The sweep's output folder (the --out of `sweep run`)
        dir: PathBuf,
        /// Skip the figure
        #[arg(long)]
        no_plots: bool,
    },
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// The sweep file
    sweep: PathBuf,

    /// Output folder of the sweep, shared by all its tasks
    #[arg(long, value_name = "DIR", default_value = "results/sweep")]
    out: PathBuf,

    /// Run only the cases with id ≡ I (mod --count) [default: $SLURM_ARRAY_TASK_ID minus
    /// $SLURM_ARRAY_TASK_MIN, or $JOB_COMPLETION_INDEX; without any, every case]
    #[arg(long, value_name = "I")]
    pub index: Option<usize>,

    /// The number of tasks the sweep is split into [default: $SLURM_ARRAY_TASK_COUNT]
    #[arg(long, value_name = "N")]
    pub count: Option<usize>,

    /// Also write each case's figures, traces and index.html (as a single run does)
    #[arg(long)]
    plots: bool,
}

pub fn sweep(args: &SweepArgs) -> Result<(), Failure> {
    match &args.command {
        SweepCommand::Plan { sweep, json } => plan(sweep, *json),
        SweepCommand::Run(args) => run(args),
        SweepCommand::Merge { dir, no_plots } => merge(dir, !no_plots),
    }
}

fn plan(path: &Path, json: bool) -> Result<(), Failure> {
    let sweep = Sweep::from_file(path).map_err(Failure::input)?;
    if json {
        let plan = layout::Plan::of(&sweep);
        let text = serde_json::to_string_pretty(&plan).map_err(Failure::output)?;
        outln!("{text}");
        return Ok(());
    }
    outln!(
        "{} cases (sweep file SHA-256 {})",
        sweep.cases.len(),
        sweep.sha256
    );
    for case in &sweep.cases {
        outln!("{:>6}  {}", case.id, case.describe());
    }
    Ok(())
}

/// An output folder that cannot be used is bad input; a failed write is not.
pub fn output_failure(e: OutputError) -> Failure {
    match e {
        OutputError::Folder { .. } | OutputError::NotAResultSet { .. } => Failure::input(e),
        other => Failure::output(other),
    }
}

/// A sweep folder that cannot be used is bad input; a failed write is not.
pub fn folder_failure(e: FolderError) -> Failure {
    match e {
        FolderError::Output(o) => output_failure(o),
        other => Failure::input(other),
    }
}

fn run(args: &RunArgs) -> Result<(), Failure> {
    let sweep = Sweep::from_file(&args.sweep).map_err(Failure::input)?;
    let partition = partition(args)?;
    let dir = SweepDir::open(&args.out, &sweep).map_err(folder_failure)?;
    let owned: Vec<_> = sweep.owned(partition).collect();
    let states: Vec<CaseState> = owned.par_iter().map(|c| dir.case_state(c.id)).collect();
    let mut todo = Vec::new();
    for (case, state) in owned.iter().zip(states) {
        match state {
            CaseState::Done(_) => continue,
            CaseState::Missing => {}
            CaseState::Invalid(e) => errln!(
                "note: {e}: case {} runs again, and its folder is then moved to {}",
                case.id,
                args.out.join(layout::REPLACED).display()
            ),
        }
        todo.push(*case);
    }
    let share = if partition == Partition::ALL {
        String::new()
    } else {
        format!(
            " (task {} of {}: ids ≡ {} mod {})",
            partition.index(),
            partition.count(),
            partition.index(),
            partition.count()
        )
    };
    outln!(
        "sweep {}: {}; this task{share} has {}, {} already done, {} to run",
        args.sweep.display(),
        cases(sweep.cases.len()),
        owned.len(),
        owned.len() - todo.len(),
        todo.len()
    );
    let started = Instant::now();
    let models = Models::load(todo.iter().copied());
    let progress = Progress::new(todo.len(), "case");
    let records = todo
        .par_iter()
        .map(|case| {
            let record = dir.run_case(case, &models, args.plots)?;
            progress.inc();
            let result = match (record.status, record.final_rms_error) {
                (CaseStatus::Failed, _) => {
                    format!("failed: {}", record.error.as_deref().unwrap_or(""))
                }
                (status, Some(e)) => format!("{}, final RMS error {e:.5e} rad", status.as_str()),
                (status, None) => status.as_str().to_string(),
            };
            progress.println(&format!(
                "case {:>4} ({}): {result}, {:.2} s",
                case.id,
                case.describe(),
                record.wall_time_s
            ));
            Ok(record)
        })
        .collect::<Result<Vec<_>, OutputError>>();
    progress.finish();
    let records = records.map_err(Failure::output)?;
    let elapsed = started.elapsed().as_secs_f64();
    let count = |s: CaseStatus| records.iter().filter(|r| r.status == s).count();
    if !records.is_empty() {
        outln!(
            "ran {} in {elapsed:.2} s ({:.2} cases/s on {} threads): {} completed, {} \
             diverging, {} diverged, {} failed",
            cases(records.len()),
            records.len() as f64 / elapsed,
            rayon::current_num_threads(),
            count(CaseStatus::Completed),
            count(CaseStatus::Diverging),
            count(CaseStatus::Diverged),
            count(CaseStatus::Failed)
        );
    }
    outln!(
        "then: mj_ilc sweep merge {} (once every task is done)",
        args.out.display()
    );
    Ok(())
}

/// `n` cases, in words.
fn cases(n: usize) -> String {
    format!("{n} case{}", if n == 1 { "" } else { "s" })
}
