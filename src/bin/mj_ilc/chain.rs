//! `mj_ilc chain`: the plain chain description of an MJCF arm, as JSON, for `nominal.model`.

use std::path::PathBuf;

use clap::Args;

use mj_ilc::plant::read_chain_file;
use mj_ilc::report;

use crate::Failure;

#[derive(Debug, Args)]
pub struct ChainArgs {
    /// MJCF file of the arm (any fixed-base serial chain of hinge and slide joints)
    #[arg(value_name = "MJCF")]
    model: PathBuf,

    /// Write the JSON to this file instead of stdout
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

pub fn chain(args: &ChainArgs) -> Result<(), Failure> {
    let desc = read_chain_file(&args.model).map_err(|e| match e {
        mj_ilc::plant::ChainFileError::Mujoco(e) => Failure::input(e),
        other => Failure::input(format!("{}: {other}", args.model.display())),
    })?;
    match &args.out {
        Some(path) => {
            report::write_json(path, &desc).map_err(Failure::output)?;
            errln!("wrote {} ({} joints)", path.display(), desc.dof());
        }
        None => {
            let text = serde_json::to_string_pretty(&desc).map_err(Failure::output)?;
            outln!("{text}");
        }
    }
    Ok(())
}
