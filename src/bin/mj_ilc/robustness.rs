//! `mj_ilc robustness`: the scenario on plants the controller does not know.

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use mj_ilc::experiment::Status;
use mj_ilc::report::{self, plots};
use mj_ilc::studies::robustness::{PlantCase, Robustness, RobustnessRow, StudyPlant};

use crate::progress::Progress;
use crate::{build_scenario, commit, in_config, result_set, Failure, OutputArgs, ScenarioArgs};

#[derive(Debug, Args)]
pub struct RobustnessArgs {
    /// Plant MJCF files to run on (for an arm of your own: its variants); the controller keeps
    /// the scenario's nominal model on every one [default: the built-in plants of models/plants/,
    /// for the two-link arm]
    #[arg(long, value_name = "PATH", num_args = 1..)]
    plants: Vec<PathBuf>,

    /// Which runs: with the scenario's disturbance, without it, or both
    #[arg(long, value_enum, default_value = "both")]
    disturbance: DisturbanceCases,

    #[command(flatten)]
    output: OutputArgs,

    #[command(flatten)]
    scenario: ScenarioArgs,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum DisturbanceCases {
    Both,
    On,
    Off,
}

pub fn robustness(args: &RobustnessArgs) -> Result<(), Failure> {
    let base = build_scenario(&args.scenario, None)?;
    crate::defaults::torque_loop_only(&base, "robustness")?;
    let (base, own) = crate::defaults::plant_and_defaults(&args.scenario, base)?;
    // The built-in plants are two-link arms, for the two-link scenario.
    let cases = if !args.plants.is_empty() {
        args.plants.iter().cloned().map(PlantCase::File).collect()
    } else if own.info().dof() == 2 {
        PlantCase::builtin()
    } else {
        Vec::new()
    };
    let plants = cases
        .iter()
        .map(|c| c.load(base.dt, base.plant.joints.as_deref()))
        .collect::<Result<Vec<StudyPlant>, _>>()
        .map_err(Failure::input)?;
    // Every plant is loaded and checked, and the nominal model fixed, before anything is written.
    let study =
        Robustness::new(base, own.info(), plants).map_err(|e| in_config(&args.scenario, e))?;
    let set = result_set(&args.output.out)?;
    let cases: &[bool] = match args.disturbance {
        DisturbanceCases::Both => &[true, false],
        DisturbanceCases::On => &[true],
        DisturbanceCases::Off => &[false],
    };
    let base = study.scenario();
    let progress = Progress::new(cases.len() * study.plant_count(), "run");
    let rows = study.run(cases, &|| progress.inc());
    progress.finish();
    // Every error of the study's runs is its input's: a plant or scenario that does not fit.
    let rows = rows.map_err(Failure::input)?;
    outp!("{}", report::tables::robustness_table(&rows));
    #[derive(Serialize)]
    struct Body<'a> {
        plants: &'a [RobustnessRow],
    }
    report::write_study_json(set.dir(), "robustness.json", base, &Body { plants: &rows })
        .map_err(Failure::output)?;
    if !args.output.no_plots {
        for on in cases {
            let runs: Vec<(String, Vec<f64>)> = rows
                .iter()
                .filter(|r| (r.disturbance == "on") == *on)
                .map(|r| (r.plant.clone(), r.rms_error.clone()))
                .collect();
            let tag = if *on { "d_on" } else { "d_off" };
            let title = format!(
                "RMS error on every plant, law {}, disturbance {}",
                base.learning.law.name().as_str(),
                if *on { "on" } else { "off" }
            );
            let figure = plots::rms_comparison(&format!("robustness_{tag}"), title, &runs);
            plots::write_figure(set.dir(), &figure).map_err(Failure::output)?;
        }
    }
    commit(set)?;
    if rows.iter().any(|r| r.status != Status::Completed) {
        return Err(Failure {
            code: 3,
            message: "at least one plant diverged or is diverging (see the table)".into(),
        });
    }
    Ok(())
}
