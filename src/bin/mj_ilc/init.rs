//! `mj_ilc init`: the scenario a published arm runs with, every value written out.

use std::path::PathBuf;

use clap::Args;

use mj_ilc::report;

use crate::defaults::with_defaults;
use crate::scenario_args::{with_flags, ScenarioArgs};
use crate::{validated, Failure};

#[derive(Debug, Args)]
pub struct InitArgs {
    /// The arm: an MJCF or URDF file, as published
    #[arg(value_name = "MODEL")]
    model: PathBuf,

    /// The scenario file to write (JSON)
    #[arg(long, value_name = "FILE")]
    out: PathBuf,

    /// The chain's joints, base to tip, comma-separated (plant.joints) [default: every joint,
    /// or the --config file's]
    #[arg(long, value_name = "NAMES", value_delimiter = ',')]
    joints: Option<Vec<String>>,

    #[command(flatten)]
    scenario: ScenarioArgs,
}

pub fn init(args: &InitArgs) -> Result<(), Failure> {
    let mut scenario = with_flags(&args.scenario, Some(&args.model))?;
    if let Some(joints) = &args.joints {
        scenario.plant.joints = Some(joints.clone());
    }
    // Written absolute, so the file runs from any folder (a scenario's paths are relative to it).
    for p in [&mut scenario.plant.model, &mut scenario.nominal.model]
        .into_iter()
        .flatten()
    {
        if let Ok(abs) = std::fs::canonicalize(&*p) {
            *p = abs;
        }
    }
    let (_, dof) = write_explicit(&args.scenario, scenario, &args.model, &args.out)?;
    errln!(
        "wrote {} ({dof} joints; run it with mj_ilc --config {})",
        args.out.display(),
        args.out.display()
    );
    Ok(())
}

/// Writes `scenario` at `out` with every value explicit (the arm's defaults decided), once it
/// has been planned on its plant (so a scenario that would be refused is not written; `model`
/// names the arm in that refusal); returns it and the arm's joint count.
pub fn write_explicit(
    flags: &ScenarioArgs,
    scenario: mj_ilc::scenario::Scenario,
    model: &std::path::Path,
    out: &std::path::Path,
) -> Result<(mj_ilc::scenario::ValidScenario, usize), Failure> {
    let scenario = validated(flags, scenario)?;
    let arm = scenario.load_plant().map_err(Failure::input)?;
    let explicit = with_defaults(flags, scenario, arm.info(), true)?;
    explicit
        .plan(arm.info())
        .map_err(|e| Failure::input(format!("{}: {e}", model.display())))?;
    report::write_json(out, &*explicit).map_err(Failure::output)?;
    Ok((explicit, arm.info().dof()))
}
