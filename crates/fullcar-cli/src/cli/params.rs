//! `fullcar params`: the parameters in force, as TOML.

use std::io::Write;

use clap::Args;
use fullcar::config::vehicle_to_toml;
use fullcar::model::{GROUPS, Nonlinear, PARAMETERS};

use super::ModelArgs;

pub const EXAMPLES: &str = "Examples:
  fullcar params > car.toml                 # Table 1 (with h = 0.5 m) as a file to edit
  fullcar params --set m_c=500 --set k_wz=30000
  fullcar params --contact unilateral --set k_wz_stop=2e5 --set c_wz_rebound=3000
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
        writeln!(
            out,
            "beyond the paper's linear car (per corner n = 1..4, or for all four without n):"
        )?;
        for (name, unit, meaning) in Nonlinear::SETTINGS {
            writeln!(out, "{name:<16} {unit:<6} {meaning}")?;
        }
        for (name, unit, meaning) in Nonlinear::LQR_SETTINGS {
            writeln!(out, "{name:<16} {unit:<6} {meaning}")?;
        }
        writeln!(
            out,
            "contact = \"linear\" | \"unilateral\" and damper_wnz = [[v, f], ...] (m/s, N) in a --config file; --contact and --control on the command line"
        )?;
        return Ok(());
    }
    let vehicle = args.model.vehicle()?;
    vehicle.validate().map_err(fullcar::Error::from)?;
    out.write_all(vehicle_to_toml(&vehicle).as_bytes())?;
    Ok(())
}
