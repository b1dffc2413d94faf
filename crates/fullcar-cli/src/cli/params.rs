//! `fullcar params`: the parameters in force, as TOML.

use std::io::Write;

use clap::Args;
use fullcar::config::params_to_toml;
use fullcar::model::{GROUPS, PARAMETERS};

use super::ModelArgs;

pub const EXAMPLES: &str = "Examples:
  fullcar params > car.toml                 # Table 1 (with h = 0.5 m) as a file to edit
  fullcar params --set m_c=500 --set k_wz=30000
  fullcar params --list                     # every name, its unit and meaning";

#[derive(Debug, Args)]
pub struct ParamsArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// List the parameter and group names with their units instead of printing values.
    #[arg(long)]
    list: bool,
}

pub fn run(args: &ParamsArgs) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    if args.list {
        for info in PARAMETERS {
            writeln!(
                out,
                "{:<6} {:<6} {}",
                info.name,
                info.kind.unit(),
                info.description
            )?;
        }
        writeln!(out, "groups (set all four wheels): {}", GROUPS.join(", "))?;
        return Ok(());
    }
    let params = args.model.params()?;
    params.validate().map_err(fullcar::Error::from)?;
    out.write_all(params_to_toml(&params).as_bytes())?;
    Ok(())
}
