//! `mj_ilc excite`: an excitation for identification, written as a scenario that runs it
//! (docs/guide/identification.md).

use std::path::PathBuf;

use clap::Args;

use mj_ilc::identification::excitation::{self, Limits, Options};
use mj_ilc::scenario::FourierSpec;
use mj_ilc::studies::identify::nominal_model;

use crate::flag_values::positive_number;
use crate::init::write_explicit;
use crate::scenario_args::{positive_count, with_flags, ScenarioArgs};
use crate::Failure;

#[derive(Debug, Args)]
pub struct ExciteArgs {
    /// The arm (MJCF or URDF): its structure decides the criterion, its limits bound the motion
    #[arg(long, value_name = "PATH")]
    model: PathBuf,

    /// The scenario file written (JSON): the arm run along the excitation, disturbance off
    #[arg(long, value_name = "FILE")]
    out: PathBuf,

    /// Harmonics L of the series
    #[arg(long, value_name = "L", default_value_t = 5, value_parser = positive_count)]
    harmonics: usize,

    /// Base frequency f, Hz: the period is 1/f
    #[arg(long, value_name = "HZ", default_value_t = 0.1, value_parser = positive_number)]
    base_frequency: f64,

    /// Periods in the scenario's horizon
    #[arg(long, value_name = "P", default_value_t = 1, value_parser = positive_count)]
    periods: usize,

    /// The largest |q̇| of every joint, rad/s
    #[arg(long, value_name = "RAD_PER_S", default_value_t = 1.0, value_parser = positive_number)]
    max_velocity: f64,

    /// The search's seed: another seed gives another excitation (a held-out log)
    #[arg(long, value_name = "N", default_value_t = 1)]
    seed: u64,

    #[command(flatten)]
    scenario: ScenarioArgs,
}

pub fn excite(args: &ExciteArgs) -> Result<(), Failure> {
    let (f, v) = (args.base_frequency, args.max_velocity);
    let (info, mut model) = nominal_model(&args.model).map_err(Failure::input)?;
    let n = info.dof();
    let limits = Limits {
        ranges: info.joints.iter().map(|j| j.range).collect(),
        velocity: vec![v; n],
        torque: info.joints.iter().map(|j| j.torque_limit.range).collect(),
    };
    let options = Options {
        harmonics: args.harmonics,
        base_frequency: f,
        seed: args.seed,
    };
    let found = excitation::excite(&mut model, &limits, &options).map_err(Failure::input)?;
    let mut scenario = with_flags(&args.scenario, Some(&args.model))?;
    if let Ok(abs) = std::fs::canonicalize(&args.model) {
        scenario.plant.model = Some(abs);
    }
    let s = &found.series;
    scenario.trajectory.duration = args.periods as f64 / f;
    scenario.trajectory.start = None;
    scenario.trajectory.travel = None;
    scenario.trajectory.fourier = Some(FourierSpec {
        base_frequency: f,
        offset: s.offset().to_vec(),
        sine: s.sine().to_vec(),
        cosine: s.cosine().to_vec(),
    });
    scenario.disturbance.scale = 0.0;
    if args.scenario.iterations.is_none() {
        scenario.iterations = 1;
    }
    let (explicit, _) = write_explicit(&args.scenario, scenario, &args.model, &args.out)?;
    outln!(
        "excite: condition number {:.4e} (best random series {:.4e}); {} harmonics at {} Hz, {} s",
        found.condition_number,
        found.first_condition_number,
        args.harmonics,
        mj_ilc::format::number(f),
        mj_ilc::format::number(explicit.trajectory.duration)
    );
    outln!(
        "{:<20} {:>12} {:>12} {:>12} {:>12} {:>12}",
        "joint",
        "|q−mid| rad",
        "of range",
        "|q̇| rad/s",
        "|τ| N·m",
        "of limit"
    );
    for (j, p) in found.peaks.iter().enumerate() {
        let joint = &info.joints[j];
        let range = joint.range.map_or("none".to_string(), |[lo, hi]| {
            format!("{:.3}", 0.5 * (hi - lo))
        });
        let limit = joint
            .torque_limit
            .range
            .map_or("none".to_string(), |[lo, hi]| format!("{:.1}", hi.max(-lo)));
        outln!(
            "{:<20} {:>12.4} {:>12} {:>12.4} {:>12.2} {:>12}",
            joint.name,
            p[0],
            range,
            p[1],
            p[2],
            limit
        );
    }
    errln!(
        "wrote {}; run it with mj_ilc --config {} --log-dir DIR",
        args.out.display(),
        args.out.display()
    );
    Ok(())
}
