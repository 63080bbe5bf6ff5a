//! `mj_ilc conditions`: the Theorem's constants and its four conditions for the scenario's gains,
//! for any arm: with the paper's constants beside the closed-form ones for its two-link model,
//! and computed numerically over the trajectory and a box around it for any other.

use clap::Args;

use mj_ilc::analysis::conditions::{self, ConditionsError, Options};
use mj_ilc::report;

use crate::{build_scenario, in_config, Failure, ScenarioArgs};

#[derive(Debug, Args)]
pub struct ConditionsArgs {
    /// Print the result as JSON ("computed": constants and conditions with "lhs", "rhs",
    /// "holds"; "region"; "paper" for the paper's arm; "numerical" for any other) instead of
    /// the table
    #[arg(long)]
    json: bool,

    /// l_m for the paper's column (the paper omits it), kg·m²/rad [default: the computed one,
    /// 0.7(1 + √2)]
    #[arg(long, value_name = "L_M")]
    l_m_paper: Option<f64>,

    /// l_d for the paper's column (the paper omits it), N·m [default: the computed one, 75√6]
    #[arg(long, value_name = "L_D")]
    l_d_paper: Option<f64>,

    /// V_m, the bound on ‖q̇‖, rad/s [default: sup ‖q̇_d(t)‖ of the trajectory]
    #[arg(long, value_name = "V_M")]
    v_m: Option<f64>,

    /// l_u, the bound on ‖u‖ (assumption A4), N·m [default: the paper's 100]
    #[arg(long, value_name = "L_U")]
    l_u: Option<f64>,

    /// Paper's two-link arm: points per 2π of the configuration sweeps (refined after), 16 to
    /// 4096 [default: 360]
    #[arg(long, value_name = "N")]
    grid: Option<usize>,

    /// Other arms: the box is each joint's range over q_d(t) widened by this on both sides, rad
    /// for hinges, m for slides [default: 0.1]
    #[arg(long, value_name = "MARGIN")]
    margin: Option<f64>,

    /// Other arms: Latin-hypercube points of the box (the best refined after), 16 to 1048576
    /// [default: 4096]
    #[arg(long, value_name = "N")]
    samples: Option<usize>,

    /// Other arms: seed of the Latin hypercube [default: 1]
    #[arg(long, value_name = "SEED")]
    seed: Option<u64>,

    #[command(flatten)]
    scenario: ScenarioArgs,
}

pub fn conditions(args: &ConditionsArgs) -> Result<(), Failure> {
    let scenario = build_scenario(&args.scenario, None)?;
    crate::defaults::torque_loop_only(&scenario, "conditions")?;
    let (scenario, arm) = crate::defaults::plant_and_defaults(&args.scenario, scenario)?;
    let defaults = Options::default();
    let options = Options {
        l_m_paper: args.l_m_paper.unwrap_or(defaults.l_m_paper),
        l_d_paper: args.l_d_paper.unwrap_or(defaults.l_d_paper),
        v_m: args.v_m.or(defaults.v_m),
        l_u: args.l_u.unwrap_or(defaults.l_u),
        grid: args.grid.unwrap_or(defaults.grid),
        margin: args.margin.unwrap_or(defaults.margin),
        samples: args.samples.unwrap_or(defaults.samples),
        seed: args.seed.unwrap_or(defaults.seed),
    };
    let report =
        conditions::assess_for_plant(&scenario, arm.info(), &options).map_err(|e| match e {
            ConditionsError::BadOption {
                option,
                value,
                expected,
            } => Failure::input(format!(
                "--{} {value}: expected {expected}",
                option.replace('_', "-")
            )),
            // Errors of the scenario's values are named under its file.
            e @ (ConditionsError::BadScenario(_) | ConditionsError::PerJointGain { .. }) => {
                in_config(&args.scenario, e)
            }
            other => Failure::input(other),
        })?;
    if args.json {
        let text = serde_json::to_string_pretty(&report).map_err(Failure::output)?;
        outln!("{text}");
    } else {
        outp!("{}", report::conditions::render_text(&report));
    }
    Ok(())
}
