//! `mj_ilc compare` (every learning law and baseline on one scenario) and `mj_ilc eta-limit`
//! (the largest η for which law (17) stays bounded).

use std::path::{Path, PathBuf};

use clap::Args;
use serde::Serialize;

use mj_ilc::experiment::Status;
use mj_ilc::format::number;
use std::sync::Arc;

use mj_ilc::plant::{PlantFactory, PlantVariant, PLANTS};
use mj_ilc::report::{self, plots};
use mj_ilc::scenario::ValidScenario;
use mj_ilc::studies::compare;
use mj_ilc::studies::eta_limit::{EtaLimitError, Limit, Search};

use crate::progress::Progress;
use crate::{commit, result_set, validated, with_flags, Failure, OutputArgs, ScenarioArgs};

/// Iterations `compare` and `eta-limit` run when neither `--iterations` nor the scenario file
/// says otherwise.
const DEFAULT_COMPARE_ITERATIONS: usize = 100;
const DEFAULT_LIMIT_ITERATIONS: usize = 1000;

#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Built-in plant to run on (a name from models/plants/, e.g. payload) [default: nominal]
    #[arg(long, value_name = "NAME", conflicts_with = "model")]
    plant: Option<String>,

    /// Plant MJCF file instead of a built-in plant
    #[arg(long, value_name = "PATH")]
    model: Option<PathBuf>,

    #[command(flatten)]
    output: OutputArgs,

    #[command(flatten)]
    scenario: ScenarioArgs,
}

#[derive(Debug, Args)]
pub struct EtaLimitArgs {
    /// Leads to search (comma-separated samples) [default: 0,1]
    #[arg(long, value_name = "LEADS", value_delimiter = ',', default_values_t = [0usize, 1])]
    leads: Vec<usize>,

    /// Lower end of the η search; must stay bounded, N·m·s/rad
    #[arg(long, value_name = "ETA", default_value_t = 1.0)]
    low: f64,

    /// Upper end of the η search; must not stay bounded, N·m·s/rad
    #[arg(long, value_name = "ETA", default_value_t = 1000.0)]
    high: f64,

    /// Stop when high/low is below 1 + this
    #[arg(long, value_name = "REL", default_value_t = 0.02)]
    tolerance: f64,

    /// Folder for eta_limit.json; created if missing
    #[arg(long, value_name = "DIR", default_value = "results")]
    out: PathBuf,

    #[command(flatten)]
    scenario: ScenarioArgs,
}

/// The scenario for a study of many runs: the file and flags; without either of them naming the
/// iterations (`--iterations`, or a `--config` file, whose own default is 20), the study's own
/// default count.
fn study_scenario(
    args: &ScenarioArgs,
    model: Option<&Path>,
    default_iterations: usize,
) -> Result<ValidScenario, Failure> {
    let mut s = with_flags(args, model)?;
    if args.iterations.is_none() && args.config.is_none() {
        s.iterations = default_iterations;
    }
    validated(args, s)
}

/// The plant a study runs on: a built-in variant by `plant`'s name, else the `model` file (or the
/// built-in arm), with its name for the tables.
fn plant_arm(
    plant: Option<&str>,
    scenario: &ValidScenario,
    loaded: Arc<dyn PlantFactory>,
) -> Result<(String, Arc<dyn PlantFactory>), Failure> {
    if let Some(name) = plant {
        let variant = PlantVariant::find(name).ok_or_else(|| {
            let names: Vec<&str> = PLANTS.iter().map(|p| p.name).collect();
            Failure::input(format!(
                "--plant {name}: unknown plant; expected one of {}",
                names.join(", ")
            ))
        })?;
        let arm = variant.load(scenario.dt).map_err(Failure::input)?;
        return Ok((variant.name.to_string(), Arc::new(arm)));
    }
    let name = match (&scenario.plant.socket, &scenario.plant.model) {
        (Some(address), _) => address.to_string(),
        (None, Some(p)) => p.display().to_string(),
        (None, None) => "nominal".to_string(),
    };
    Ok((name, loaded))
}

pub fn compare(args: &CompareArgs) -> Result<(), Failure> {
    let base = study_scenario(
        &args.scenario,
        args.model.as_deref(),
        DEFAULT_COMPARE_ITERATIONS,
    )?;
    crate::defaults::torque_loop_only(&base, "compare")?;
    let (base, loaded) = crate::defaults::plant_and_defaults(&args.scenario, base)?;
    let (plant_name, arm) = plant_arm(args.plant.as_deref(), &base, loaded)?;
    let set = result_set(&args.output.out)?;
    let progress = Progress::new(compare::variants().len(), "law");
    let body =
        // A run that cannot start (the scenario does not fit the plant) is bad input, as for
        // the main job.
        compare::run_all(&base, &plant_name, arm.as_ref(), &|| progress.inc())
            .map_err(Failure::run)?;
    progress.finish();
    let rows = &body.laws;

    outp!(
        "{}",
        report::tables::compare_table(&plant_name, base.iterations, rows)
    );
    report::write_study_json(set.dir(), "compare.json", &base, &body).map_err(Failure::output)?;
    if !args.output.no_plots {
        let runs: Vec<(String, Vec<f64>)> = rows
            .iter()
            .map(|r| (r.variant.name.to_string(), r.rms_error.clone()))
            .collect();
        let title = format!("Learning laws compared (plant {plant_name})");
        let figure = plots::rms_comparison("compare", title, &runs);
        plots::write_figure(set.dir(), &figure).map_err(Failure::output)?;
    }
    commit(set)?;
    // One rule for every command: exit 3 when a run it reports diverged or is diverging.
    let failed: Vec<&str> = rows
        .iter()
        .filter(|r| r.status != Status::Completed)
        .map(|r| r.variant.name)
        .collect();
    if failed.is_empty() {
        Ok(())
    } else {
        Err(Failure {
            code: 3,
            message: format!(
                "{} of {} laws diverged or are diverging ({}; see the table)",
                failed.len(),
                rows.len(),
                failed.join(", ")
            ),
        })
    }
}

pub fn eta_limit(args: &EtaLimitArgs) -> Result<(), Failure> {
    let search = Search {
        leads: args.leads.clone(),
        low: args.low,
        high: args.high,
        tolerance: args.tolerance,
    };
    let base = study_scenario(&args.scenario, None, DEFAULT_LIMIT_ITERATIONS)?;
    search.check(&base).map_err(|e| match e {
        EtaLimitError::BadRange { .. } => Failure::input(format!(
            "--low {} --high {} --tolerance {}: expected finite numbers with 0 < low < high and \
             a tolerance of at least {}",
            number(args.low),
            number(args.high),
            number(args.tolerance),
            number(mj_ilc::studies::eta_limit::MIN_TOLERANCE)
        )),
        EtaLimitError::LeadTooLong { lead, steps } => Failure::input(format!(
            "--leads {lead}: expected at most N = {steps} samples"
        )),
        other => Failure::input(other),
    })?;
    crate::defaults::torque_loop_only(&base, "eta-limit")?;
    let (base, arm) = crate::defaults::plant_and_defaults(&args.scenario, base)?;
    let set = result_set(&args.out)?;
    let limits = search
        .run(&base, arm.as_ref(), &|lead, p| {
            errln!("lead {lead}: η = {:.4} {}", p.eta, p.status.as_str());
        })
        .map_err(|e| match e {
            EtaLimitError::Bracket { .. } => Failure::input(format!("{e} (--low, --high)")),
            other => Failure::run(other),
        })?;
    outp!("{}", report::tables::eta_limit_text(&base, &limits));
    #[derive(Serialize)]
    struct Body<'a> {
        limits: &'a [Limit],
    }
    report::write_study_json(
        set.dir(),
        "eta_limit.json",
        &base,
        &Body { limits: &limits },
    )
    .map_err(Failure::output)?;
    commit(set)
}
