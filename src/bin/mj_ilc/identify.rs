//! `mj_ilc identify`: the nominal model from trial logs (docs/guide/identification.md).

use std::path::{Path, PathBuf};

use clap::Args;

use mj_ilc::identification::LogData;
use mj_ilc::report::identification::write_identification;
use mj_ilc::report::trial_log::read_identification_log;
use mj_ilc::studies::identify::{self, Identified, IdentifyStudyError};

use crate::flag_values::positive_number;
use crate::{commit, result_set, Failure};

#[derive(Debug, Args)]
pub struct IdentifyArgs {
    /// The nominal model (MJCF or URDF): its chain's structure is identified, its parameters
    /// are the comparison and decide what the logs cannot
    #[arg(long, value_name = "PATH")]
    model: PathBuf,

    /// A trial log to identify from (t,q1..qn[,dq1..dqn],tau1..taun); give several to use
    /// them all
    #[arg(long = "log", value_name = "FILE", required = true)]
    logs: Vec<PathBuf>,

    /// A log held out: the identified model's fit is measured on it and drawn
    #[arg(long, value_name = "FILE")]
    validate: Option<PathBuf>,

    /// The width of the Savitzky–Golay window that smooths q, q̇, τ and gives q̈, s
    #[arg(long, value_name = "S", default_value_t = 0.05, value_parser = positive_number)]
    window: f64,

    /// The folder written: identified.xml, identification.json, identified_torque.png/.svg
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
}

fn read(path: &Path, n: usize) -> Result<LogData, Failure> {
    read_identification_log(path, n).map_err(Failure::input)
}

fn study_failure(e: IdentifyStudyError) -> Failure {
    match e {
        IdentifyStudyError::Written(_) => Failure::output(e),
        other => Failure::input(other),
    }
}

pub fn identify(args: &IdentifyArgs) -> Result<(), Failure> {
    let (info, _) = identify::nominal_model(&args.model).map_err(study_failure)?;
    let n = info.dof();
    let logs: Vec<LogData> = args
        .logs
        .iter()
        .map(|p| read(p, n))
        .collect::<Result<_, _>>()?;
    let held = args.validate.as_deref().map(|p| read(p, n)).transpose()?;
    let id = identify::identify(&args.model, &logs, held, args.window).map_err(study_failure)?;
    print_summary(&id);
    let set = result_set(&args.out)?;
    write_identification(set.dir(), &id).map_err(Failure::output)?;
    commit(set)
}

fn print_summary(id: &Identified) {
    let r = &id.result;
    outln!(
        "identify: {} base parameters of {} from {} equations; condition number {:.4e}; consistent model in {} steps",
        r.base.len(),
        r.nominal.len(),
        r.equations,
        r.condition_number,
        r.consistent.steps
    );
    outln!(
        "{:<28} {:>9} {:>9} {:>9}  per joint: identified % (nominal %)",
        "log",
        "ident. %",
        "LS %",
        "nominal %"
    );
    for f in &id.fits {
        let per: Vec<String> = f
            .identified
            .percent
            .iter()
            .zip(&f.nominal.percent)
            .map(|(a, b)| format!("{a:.3} ({b:.1})"))
            .collect();
        let name = if f.validation {
            format!("{} (held out)", f.log)
        } else {
            f.log.clone()
        };
        outln!(
            "{:<28} {:>9.4} {:>9.4} {:>9.3}  {}",
            name,
            f.identified.overall_percent,
            f.least_squares.overall_percent,
            f.nominal.overall_percent,
            per.join(", ")
        );
    }
}
