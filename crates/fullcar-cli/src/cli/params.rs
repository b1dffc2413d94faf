//! `fullcar params`: the parameters in force, as TOML.

use std::io::Write;

use clap::Args;
use fullcar::config::vehicle_to_toml;
use fullcar::model::settings::{Kind, SETTINGS};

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
        let mut section = None;
        for setting in SETTINGS.iter() {
            if section != Some(setting.section) {
                section = Some(setting.section);
                let per_corner = SETTINGS
                    .iter()
                    .any(|s| s.section == setting.section && s.per_corner);
                if per_corner {
                    writeln!(
                        out,
                        "# {} (per corner: n = 1..4, or all four without n)",
                        setting.section.title()
                    )?;
                } else {
                    writeln!(out, "# {}", setting.section.title())?;
                }
            }
            let unit = match setting.kind {
                Kind::Word(_) => "word",
                _ => setting.unit,
            };
            writeln!(out, "{:<18} {:<8} {}", setting.name, unit, setting.doc)?;
        }
        let paper = fullcar::model::settings::paper_groups();
        writeln!(
            out,
            "# groups (set all four wheels): {}; every group with _front or _rear sets one axle's two (k_wz_front: wheels 1 and 2, k_wz_rear: 3 and 4)",
            paper.join(", ")
        )?;
        return Ok(());
    }
    let vehicle = args.model.vehicle()?;
    vehicle.validate().map_err(fullcar::Error::from)?;
    out.write_all(vehicle_to_toml(&vehicle).as_bytes())?;
    Ok(())
}
