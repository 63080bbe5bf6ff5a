//! `mj_ilc`: runs the paper's DOB-ILC on the MuJoCo arm and reports per iteration.
//!
//! Exit codes: 0 completed; 2 bad input (flags, model, output folder); 3 the simulation diverged;
//! 1 any other failure (e.g. a write error after the run).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;

use mj_ilc::experiment;
use mj_ilc::plant::{load_arm_model, MujocoPlant, Plant, BUILTIN_MODEL_NAME};
use mj_ilc::report::{self, Summary};
use mj_ilc::scenario::Scenario;

/// Co-simulation of the disturbance-observer-based iterative learning controller of the paper on
/// a two-link arm stepped by MuJoCo. Without flags it runs the paper's scenario (section 4):
/// 20 iterations of 4 s at 1 ms, and writes results/summary.json.
#[derive(Debug, Parser)]
#[command(name = "mj_ilc", version, allow_negative_numbers = true)]
struct Cli {
    /// Plant MJCF file [default: the built-in arm of section 4, models/two_link.xml]. The
    /// controller keeps its own nominal model whatever the plant.
    #[arg(long, value_name = "PATH")]
    model: Option<PathBuf>,

    /// Number of iterations (trials) [default: 20]
    #[arg(long, value_name = "N", value_parser = positive_count)]
    iterations: Option<usize>,

    /// Duration T of each iteration, s; a whole multiple of the 1 ms period [default: 4]
    #[arg(long, value_name = "SECONDS", value_parser = positive_number)]
    duration: Option<f64>,

    /// Folder for summary.json; created if missing
    #[arg(long, value_name = "DIR", default_value = "results")]
    out: PathBuf,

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
}

fn scenario_from(cli: &Cli) -> Scenario {
    let mut s = Scenario::default();
    s.plant.model = cli.model.clone();
    if let Some(n) = cli.iterations {
        s.iterations = n;
    }
    if let Some(t) = cli.duration {
        s.trajectory.duration = t;
    }
    let g = &mut s.gains;
    g.kv = cli.kv.unwrap_or(g.kv);
    g.kp = cli.kp.unwrap_or(g.kp);
    g.sigma = cli.sigma.unwrap_or(g.sigma);
    g.eta = cli.eta.unwrap_or(g.eta);
    s
}

fn flag_for(key: &str) -> String {
    match key {
        "trajectory.duration" => "--duration".into(),
        "iterations" => "--iterations".into(),
        k if k.starts_with("gains.") => format!("--{}", &k[6..]),
        k => k.to_string(),
    }
}

fn run(cli: &Cli) -> Result<(), Failure> {
    let scenario = scenario_from(cli);
    scenario.validate().map_err(|e| {
        Failure::input(format!(
            "{} {}: expected {}",
            flag_for(&e.key),
            e.value,
            e.expected
        ))
    })?;
    let model =
        load_arm_model(scenario.plant.model.as_deref(), scenario.dt).map_err(Failure::input)?;
    report::prepare_output_dir(&cli.out).map_err(Failure::input)?;
    if let Some(w) = model.load_warning() {
        eprintln!("warning: MuJoCo, loading the model: {w}");
    }
    let model_name = scenario.plant.model.as_ref().map_or_else(
        || BUILTIN_MODEL_NAME.to_string(),
        |p| p.display().to_string(),
    );
    let mut plant = MujocoPlant::new(&model).map_err(Failure::input)?;

    println!("{}", report::table_header());
    let outcome = experiment::run(&mut plant, &scenario, &mut |stats, _trace| {
        println!("{}", report::table_row(stats));
    });
    let summary = Summary::new(&scenario, model_name, &outcome, plant.warnings());
    let path = cli.out.join("summary.json");
    report::write_json(&path, &summary).map_err(|e| Failure {
        code: 1,
        message: e.to_string(),
    })?;
    if let Some(d) = &outcome.divergence {
        println!(
            "diverged in iteration {} at t = {:.3} s: {}",
            d.k, d.t, d.reason
        );
        println!("wrote {}", path.display());
        return Err(Failure {
            code: 3,
            message: format!(
                "the simulation diverged in iteration {} at t = {:.3} s: {}",
                d.k, d.t, d.reason
            ),
        });
    }
    println!("wrote {}", path.display());
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}
