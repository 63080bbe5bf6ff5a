//! `mj_ilc schema`: the JSON Schema of a scenario file (`mj_ilc::scenario::schema`), for editors.

use std::path::PathBuf;

use clap::Args;

use mj_ilc::report;

use crate::Failure;

#[derive(Debug, Args)]
pub struct SchemaArgs {
    /// Write the schema to this file instead of stdout
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

pub fn schema(args: &SchemaArgs) -> Result<(), Failure> {
    let schema = mj_ilc::scenario::schema();
    match &args.out {
        Some(path) => {
            report::write_json(path, &schema).map_err(Failure::output)?;
            errln!("wrote {}", path.display());
        }
        None => {
            let text = serde_json::to_string_pretty(&schema).map_err(Failure::output)?;
            outln!("{text}");
        }
    }
    Ok(())
}
