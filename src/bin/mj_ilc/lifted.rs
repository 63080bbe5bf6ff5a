//! `mj_ilc lifted`: law (17)'s iteration map from the lifted system, ρ and the induced norm
//! against η, the η limits they predict, beside the measured ones.

use std::path::PathBuf;

use clap::Args;

use mj_ilc::analysis::lifted::{PredictError, ARNOLDI_STEPS};
use mj_ilc::format::number;
use mj_ilc::plant::PlantFactory;
use mj_ilc::report::{self, plots};
use mj_ilc::scenario::{Law, ValidScenario};
use mj_ilc::studies::eta_limit::MIN_TOLERANCE;
use mj_ilc::studies::lifted::{self, LiftedStudyError, Options};

use crate::scenario_args::positive_count;
use crate::{commit, result_set, validated, with_flags, Failure, ScenarioArgs};

#[derive(Debug, Args)]
pub struct LiftedArgs {
    /// Leads to analyse (comma-separated samples; ρ is exact for 0 and 1 without a Q-filter,
    /// where the map is block triangular, and estimated by Arnoldi otherwise, where the map
    /// allows) [default: 0,1]
    #[arg(long, value_name = "LEADS", value_delimiter = ',', default_values_t = [0usize, 1])]
    leads: Vec<usize>,

    /// Iterations over which the linear map's run, and the measured runs, must stay bounded
    #[arg(long, value_name = "N", default_value_t = 1000, value_parser = positive_count)]
    horizon: usize,

    /// Lower end of the η range searched and drawn, N·m·s/rad
    #[arg(long, value_name = "ETA", default_value_t = 0.1)]
    low: f64,

    /// Upper end of the η range, N·m·s/rad; the measured search needs it unbounded
    #[arg(long, value_name = "ETA", default_value_t = 1000.0)]
    high: f64,

    /// Stop the bisections when high/low is below 1 + this
    #[arg(long, value_name = "REL", default_value_t = 0.01)]
    tolerance: f64,

    /// Points of the ρ and norm curves against η
    #[arg(long, value_name = "N", default_value_t = 17, value_parser = positive_count)]
    points: usize,

    /// Skip the measurements (the eta-limit bisection over MuJoCo runs of --horizon iterations,
    /// about a minute on the paper's arm, and the scenario's own run)
    #[arg(long)]
    no_measure: bool,

    /// Print lifted.json's content to stdout instead of the table
    #[arg(long)]
    json: bool,

    /// Plant MJCF file [default: the scenario's]
    #[arg(long, value_name = "PATH")]
    model: Option<PathBuf>,

    /// Folder for lifted.json and lifted.png/.svg; written whole or not at all
    #[arg(long, value_name = "DIR", default_value = "results")]
    out: PathBuf,

    #[command(flatten)]
    scenario: ScenarioArgs,
}

pub fn lifted(args: &LiftedArgs) -> Result<(), Failure> {
    let ok = |v: f64| v.is_finite() && v > 0.0;
    let range_ok = ok(args.low) && ok(args.high) && args.low < args.high;
    if !(range_ok && args.tolerance.is_finite() && args.tolerance >= MIN_TOLERANCE) {
        return Err(Failure::input(format!(
            "--low {} --high {} --tolerance {}: expected finite numbers with 0 < low < high and \
             a tolerance of at least {}",
            number(args.low),
            number(args.high),
            number(args.tolerance),
            number(MIN_TOLERANCE)
        )));
    }
    let scenario = validated(
        &args.scenario,
        with_flags(&args.scenario, args.model.as_deref())?,
    )?;
    crate::defaults::torque_loop_only(&scenario, "lifted")?;
    let (scenario, arm) = crate::defaults::plant_and_defaults(&args.scenario, scenario)?;
    let options = Options {
        predict: mj_ilc::analysis::lifted::Options {
            leads: args.leads.clone(),
            horizon: args.horizon,
            low: args.low,
            high: args.high,
            tolerance: args.tolerance,
            points: args.points.max(2),
        },
        measure: !args.no_measure,
    };
    // Checked before the output folder is touched.
    options
        .predict
        .check(scenario.steps())
        .map_err(|e| Failure::input(format!("--{e}")))?;
    let set = result_set(&args.out)?;
    let plant = match (&scenario.plant.socket, &scenario.plant.model) {
        (Some(address), _) => format!("the plant at {address}"),
        (None, Some(p)) => p.display().to_string(),
        (None, None) => "the built-in two-link arm".to_string(),
    };
    if matches!(scenario.learning.law, Law::NormOptimal(_)) {
        return norm_optimal(args, &scenario, arm.as_ref(), set, &plant);
    }
    let estimated: Vec<String> = args
        .leads
        .iter()
        .filter(|&&l| l >= 2 || scenario.learning.qfilter_hz.is_some())
        .map(|l| l.to_string())
        .collect();
    if !estimated.is_empty() {
        errln!(
            "estimating: ρ by Arnoldi on T and Tᵀ for lead{} {} (the map is not triangular \
             there), at {} η and the probes of its limit, each up to {} steps: minutes on a \
             full horizon",
            if estimated.len() == 1 { "" } else { "s" },
            estimated.join(", "),
            options.predict.points + 1,
            ARNOLDI_STEPS
        );
    }
    if options.measure {
        errln!(
            "measuring: the eta-limit bisection over {}-iteration runs on the plant (--no-measure skips it)",
            args.horizon
        );
    }
    let result = lifted::analyse(&scenario, arm.as_ref(), &options).map_err(study_failure)?;
    let mut text = report::tables::lifted_text(&plant, &result);
    if scenario.nominal.model.is_some() && scenario.nominal.model != scenario.plant.model {
        text.push_str(
            "note: the plant differs from the controller's nominal model, and the analysis is \
             the nominal arm's; the measured runs are the plant's\n",
        );
    }
    let curves: Vec<plots::LiftedCurve> = result
        .leads
        .iter()
        .map(|l| {
            (
                l.prediction.lead,
                l.prediction
                    .curve
                    .iter()
                    .map(|p| (p.eta, p.rho.unwrap_or(f64::NAN), p.norm))
                    .collect(),
                l.measured.as_ref().map(|m| m.bounded),
            )
        })
        .collect();
    let figure = plots::lifted_figure(
        "lifted",
        format!("Law (17)'s iteration map against η ({plant})"),
        &curves,
    );
    publish(args, set, &scenario, &result, &text, &figure)
}

/// Writes lifted.json and the figure, prints the table (or, with `--json`, the JSON alone on
/// stdout) and commits the folder.
fn publish<T: serde::Serialize>(
    args: &LiftedArgs,
    set: report::ResultSet,
    scenario: &ValidScenario,
    result: &T,
    text: &str,
    figure: &plots::Figure,
) -> Result<(), Failure> {
    let path = report::write_study_json(set.dir(), "lifted.json", scenario, result)
        .map_err(Failure::output)?;
    if args.json {
        let json = std::fs::read_to_string(&path).map_err(Failure::output)?;
        outp!("{json}");
    } else {
        outp!("{text}");
    }
    plots::write_figure(set.dir(), figure).map_err(Failure::output)?;
    if args.json {
        // stdout holds the JSON alone.
        let target = set.target().to_path_buf();
        set.commit().map_err(Failure::output)?;
        errln!(
            "wrote lifted.json and lifted.png/.svg to {}",
            target.display()
        );
        Ok(())
    } else {
        commit(set)
    }
}

/// `mj_ilc lifted` for the norm-optimal law: its run on the plant predicted from the lifted
/// maps of the model and of the plant's rigid-body chain, beside the measured run.
fn norm_optimal(
    args: &LiftedArgs,
    scenario: &ValidScenario,
    arm: &dyn PlantFactory,
    set: report::ResultSet,
    plant: &str,
) -> Result<(), Failure> {
    let result =
        lifted::predict_norm_optimal(scenario, arm, !args.no_measure).map_err(study_failure)?;
    let mut runs = vec![(
        "predicted (linear maps)".to_string(),
        result.prediction.predicted_rms.clone(),
    )];
    if let Some(m) = &result.measured_rms {
        runs.push(("measured (MuJoCo)".to_string(), m.clone()));
    }
    let figure = plots::rms_comparison(
        "lifted",
        format!("The norm-optimal law's run, predicted and measured ({plant})"),
        &runs,
    );
    let text = report::tables::newton_text(plant, &result);
    publish(args, set, scenario, &result, &text, &figure)
}

/// What the scenario asks that the analysis cannot do, or cannot measure, is bad input; a loop
/// that cannot be linearised is not.
fn study_failure(e: LiftedStudyError) -> Failure {
    match e {
        LiftedStudyError::Predict(PredictError::Linearisation(_)) => Failure::output(e),
        LiftedStudyError::EtaLimit(e) => Failure::input(format!("{e} (--low, --high)")),
        other => Failure::run(other),
    }
}
