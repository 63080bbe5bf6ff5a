//! `mj_ilc`: runs the paper's DOB-ILC on the MuJoCo arm and reports per iteration.
//!
//! Exit codes: 0 completed; 2 bad input (flags, scenario file, model, output folder); 3 the
//! simulation diverged; 1 any other failure (e.g. a write error after the run).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use rayon::prelude::*;
use serde::Serialize;

mod progress;

use progress::Progress;

use mj_ilc::plant::{load_arm_model, PlantVariant, BUILTIN_MODEL_NAME, PLANTS};
use mj_ilc::report::{self, OutputOptions, RunFiles, Summary};
use mj_ilc::scenario::Scenario;
use mj_ilc::study::{self, Study};

/// Co-simulation of the disturbance-observer-based iterative learning controller of the paper on
/// a two-link arm stepped by MuJoCo. Without arguments it runs the paper's scenario (section 4):
/// 20 iterations of 4 s at 1 ms, and writes results/summary.json.
#[derive(Debug, Parser)]
#[command(
    name = "mj_ilc",
    version,
    allow_negative_numbers = true,
    args_conflicts_with_subcommands = true
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,

    #[command(flatten)]
    run: RunArgs,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Runs the scenario on every plant of models/plants/ (the nominal arm and the arms that differ
    /// from the controller's model), with the scenario's disturbance and without it, in parallel;
    /// prints a table and writes robustness.json.
    Robustness(RobustnessArgs),
}

/// The scenario: a file, and flags that override it.
#[derive(Debug, Args)]
struct ScenarioArgs {
    /// JSON scenario file (keys in the README; a summary.json written by mj_ilc is accepted and
    /// re-runs that result). Flags override its values. [default: the paper's scenario]
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,

    /// Number of iterations (trials) [default: 20]
    #[arg(long, value_name = "N", value_parser = positive_count)]
    iterations: Option<usize>,

    /// Duration T of each iteration, s; a whole multiple of the 1 ms period [default: 4]
    #[arg(long, value_name = "SECONDS", value_parser = positive_number)]
    duration: Option<f64>,

    /// Velocity gain kv of law (16), Kv = kv·I, 1/s [default: 150]
    #[arg(long, value_name = "KV", value_parser = positive_number)]
    kv: Option<f64>,

    /// Position gain kp of law (16), Kp = kp·I, 1/s²; the paper takes kp = σ·kv [default: 18000]
    #[arg(long, value_name = "KP", value_parser = positive_number)]
    kp: Option<f64>,

    /// σ of z = ė + σe in law (17), 1/s [default: 120]
    #[arg(long, value_name = "SIGMA", value_parser = positive_number)]
    sigma: Option<f64>,

    /// Learning gain η of law (17), d̂ ← d̂ + η z, N·m·s/rad [default: 3]
    #[arg(long, value_name = "ETA", value_parser = positive_number)]
    eta: Option<f64>,
}

#[derive(Debug, Args)]
struct RunArgs {
    /// Plant MJCF file [default: the built-in arm of section 4, models/two_link.xml]. The
    /// controller keeps its own nominal model whatever the plant.
    #[arg(long, value_name = "PATH")]
    model: Option<PathBuf>,

    /// Folder for summary.json, the traces, the figures and index.html; created if missing
    #[arg(long, value_name = "DIR", default_value = "results")]
    out: PathBuf,

    /// Skip the figures (PNG and SVG); summary.json, the traces and index.html are still written
    #[arg(long)]
    no_plots: bool,

    /// Also write trace_k<k>.csv for every k that is a multiple of K
    #[arg(long, value_name = "K", value_parser = positive_count)]
    trace_every: Option<usize>,

    #[command(flatten)]
    scenario: ScenarioArgs,
}

#[derive(Debug, Args)]
struct RobustnessArgs {
    /// Folder for robustness.json; created if missing
    #[arg(long, value_name = "DIR", default_value = "results")]
    out: PathBuf,

    #[command(flatten)]
    scenario: ScenarioArgs,
}

fn positive_number(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(format!("{v} is not allowed: expected a finite number > 0")),
        Err(_) => Err(format!(
            "'{s}' is not a number: expected a finite number > 0"
        )),
    }
}

fn positive_count(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(v) if v > 0 => Ok(v),
        _ => Err(format!(
            "'{s}' is not allowed: expected a whole number >= 1"
        )),
    }
}

/// A failure, with the exit code it maps to.
struct Failure {
    code: u8,
    message: String,
}

impl Failure {
    fn input(message: impl ToString) -> Self {
        Failure {
            code: 2,
            message: message.to_string(),
        }
    }
    fn output(message: impl ToString) -> Self {
        Failure {
            code: 1,
            message: message.to_string(),
        }
    }
}

/// The scenario of the file (or the paper's), with the flags applied, validated. A bad value from
/// a flag is reported under the flag's name, one from the file under the file and key path.
fn build_scenario(args: &ScenarioArgs, model: Option<&Path>) -> Result<Scenario, Failure> {
    let mut s = match &args.config {
        Some(path) => Scenario::from_json_file(path).map_err(Failure::input)?,
        None => Scenario::default(),
    };
    if let Some(m) = model {
        s.plant.model = Some(m.to_path_buf());
    }
    if let Some(n) = args.iterations {
        s.iterations = n;
    }
    if let Some(t) = args.duration {
        s.trajectory.duration = t;
    }
    let g = &mut s.gains;
    g.kv = args.kv.unwrap_or(g.kv);
    g.kp = args.kp.unwrap_or(g.kp);
    g.sigma = args.sigma.unwrap_or(g.sigma);
    g.eta = args.eta.unwrap_or(g.eta);
    s.validate().map_err(|e| {
        let flag = match e.key.as_str() {
            "trajectory.duration" if args.duration.is_some() => Some("--duration".to_string()),
            "iterations" if args.iterations.is_some() => Some("--iterations".to_string()),
            k if k.starts_with("gains.") => Some(format!("--{}", &k[6..])),
            _ => None,
        };
        match (flag, &args.config) {
            (Some(flag), _) => {
                Failure::input(format!("{flag} {}: expected {}", e.value, e.expected))
            }
            (None, Some(file)) => Failure::input(format!("{}: {e}", file.display())),
            (None, None) => Failure::input(e),
        }
    })?;
    Ok(s)
}

/// Resolves the plant path to an absolute one, so the scenario written back re-runs from anywhere.
fn absolute_model_path(s: &mut Scenario) {
    if let Some(p) = &s.plant.model {
        if let Ok(abs) = std::fs::canonicalize(p) {
            s.plant.model = Some(abs);
        }
    }
}

/// Names the run in figure titles and the report page: the scenario file (or the paper's
/// scenario) and the plant.
fn run_label(args: &RunArgs, scenario: &Scenario) -> String {
    let file_name = |p: &Path| {
        p.file_name().map_or_else(
            || p.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        )
    };
    let scenario_name = args
        .scenario
        .config
        .as_deref()
        .map_or_else(|| "paper's scenario".to_string(), file_name);
    let plant = scenario
        .plant
        .model
        .as_deref()
        .map_or_else(|| "built-in two_link.xml".to_string(), file_name);
    format!("{scenario_name}, plant {plant}")
}

fn run(args: &RunArgs) -> Result<(), Failure> {
    let mut scenario = build_scenario(&args.scenario, args.model.as_deref())?;
    let model =
        load_arm_model(scenario.plant.model.as_deref(), scenario.dt).map_err(Failure::input)?;
    report::prepare_output_dir(&args.out).map_err(Failure::input)?;
    if let Some(w) = model.load_warning() {
        eprintln!("warning: MuJoCo, loading the model: {w}");
    }
    let model_name = scenario.plant.model.as_ref().map_or_else(
        || BUILTIN_MODEL_NAME.to_string(),
        |p| p.display().to_string(),
    );
    let label = run_label(args, &scenario);
    absolute_model_path(&mut scenario);

    let options = OutputOptions {
        plots: !args.no_plots,
        trace_every: args.trace_every,
    };
    let mut files = RunFiles::new(&args.out, options);
    let progress = Progress::new(scenario.iterations, "iteration");
    println!("{}", report::table_header());
    let result = study::run(&scenario, &model, &mut |stats, trace| {
        progress.println(&report::table_row(stats));
        progress.set(stats.k, format!("RMS {:.3e} rad", stats.rms_error));
        files.observe(stats, trace);
    })
    .map_err(Failure::input)?;
    progress.finish();
    let summary = Summary::new(&scenario, model_name, &result);
    let written = files
        .finish(&summary, &label, scenario.nominal.params())
        .map_err(Failure::output)?;
    if let Some(d) = &result.outcome.divergence {
        println!(
            "diverged in iteration {} at t = {:.3} s: {}",
            d.k, d.t, d.reason
        );
    }
    println!(
        "wrote {} files to {}; open {}",
        written.len(),
        args.out.display(),
        args.out.join("index.html").display()
    );
    if let Some(d) = &result.outcome.divergence {
        return Err(Failure {
            code: 3,
            message: format!(
                "the simulation diverged in iteration {} at t = {:.3} s: {}",
                d.k, d.t, d.reason
            ),
        });
    }
    Ok(())
}

/// One line of the robustness report.
#[derive(Debug, Serialize)]
struct RobustnessRow {
    plant: &'static str,
    description: &'static str,
    /// `"on"` (the scenario's d(t)) or `"off"`.
    disturbance: &'static str,
    status: &'static str,
    rms_error_first: f64,
    rms_error_last: f64,
    ratio: f64,
    max_abs_error_last: [f64; 2],
    dhat_error_last: Option<f64>,
    rms_error: Vec<f64>,
}

fn robustness_row(
    variant: &'static PlantVariant,
    disturbance_on: bool,
    study: &Study,
) -> RobustnessRow {
    let its = &study.outcome.iterations;
    let (first, last) = (
        its.first().map_or(f64::NAN, |s| s.rms_error),
        its.last().map_or(f64::NAN, |s| s.rms_error),
    );
    RobustnessRow {
        plant: variant.name,
        description: variant.description,
        disturbance: if disturbance_on { "on" } else { "off" },
        status: if study.outcome.divergence.is_some() {
            "diverged"
        } else {
            "completed"
        },
        rms_error_first: first,
        rms_error_last: last,
        ratio: last / first,
        max_abs_error_last: its.last().map_or([f64::NAN; 2], |s| s.max_abs_error),
        dhat_error_last: study.dhat_error.last().copied(),
        rms_error: its.iter().map(|s| s.rms_error).collect(),
    }
}

fn robustness(args: &RobustnessArgs) -> Result<(), Failure> {
    let base = build_scenario(&args.scenario, None)?;
    report::prepare_output_dir(&args.out).map_err(Failure::input)?;
    let jobs: Vec<(&'static PlantVariant, bool)> = PLANTS
        .iter()
        .flat_map(|p| [(p, true), (p, false)])
        .collect();
    let progress = Progress::new(jobs.len(), "run");
    let rows: Result<Vec<RobustnessRow>, String> = jobs
        .par_iter()
        .map(|&(variant, on)| {
            let model = variant.load(base.dt).map_err(|e| e.to_string())?;
            let mut scenario = base.clone();
            scenario.plant.model = None;
            if !on {
                scenario.disturbance.scale = 0.0;
            }
            let result = study::run(&scenario, &model, &mut |_, _| {})?;
            progress.inc();
            Ok(robustness_row(variant, on, &result))
        })
        .collect();
    progress.finish();
    let rows = rows.map_err(Failure::output)?;
    println!(
        "{:<16} {:>4}  {:>11}  {:>11}  {:>7}  {:>11}  {:>9}  status",
        "plant", "d", "RMS k=1", "RMS last", "ratio", "max|e| last", "d̂ error"
    );
    for r in &rows {
        println!(
            "{:<16} {:>4}  {:>11.4e}  {:>11.4e}  {:>7.4}  {:>11.4e}  {:>9}  {}",
            r.plant,
            r.disturbance,
            r.rms_error_first,
            r.rms_error_last,
            r.ratio,
            r.max_abs_error_last[0].max(r.max_abs_error_last[1]),
            r.dhat_error_last
                .map_or("-".to_string(), |v| format!("{v:.4}")),
            r.status
        );
    }
    #[derive(Serialize)]
    struct Report<'a> {
        mujoco_version: String,
        scenario: &'a Scenario,
        plants: &'a [RobustnessRow],
    }
    let path = args.out.join("robustness.json");
    let report = Report {
        mujoco_version: mj_ilc::mujoco::version_string(),
        scenario: &base,
        plants: &rows,
    };
    report::write_json(&path, &report).map_err(Failure::output)?;
    println!("wrote {}", path.display());
    if rows.iter().any(|r| r.status == "diverged") {
        return Err(Failure {
            code: 3,
            message: "at least one plant diverged (see the table)".into(),
        });
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        None => run(&cli.run),
        Some(Command::Robustness(args)) => robustness(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}
