//! `fullcar modes`: natural frequencies, damping and mode shapes, and the speeds they make.

use std::io::Write;

use crate::output::{mode_rows, modes_csv, modes_json, modes_table};
use clap::{Args, ValueEnum};
use fullcar::analysis::{damped_modes, undamped_modes};
use fullcar::model::ModelVariant;

use super::ModelArgs;

pub const EXAMPLES: &str = "Examples:
  fullcar modes                       # the table: frequencies, damping, what moves, at what speed
  fullcar modes --format json > modes.json
  fullcar modes --set m_c=500 --format csv";

#[derive(Debug, Clone, Copy, ValueEnum)]
enum FormatArg {
    /// A readable table.
    Table,
    /// JSON, with the energy shares of every coordinate.
    Json,
    /// CSV, one row per mode.
    Csv,
}

#[derive(Debug, Args)]
pub struct ModesArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = FormatArg::Table)]
    format: FormatArg,
    /// Half-wavelength λ of the sine road, for the speed v = 2λf at which it meets each mode, m.
    #[arg(
        long,
        default_value_t = 5.0,
        value_name = "M",
        allow_hyphen_values = true
    )]
    lambda: f64,
    /// Write to this file instead of standard output (whole or not at all).
    #[arg(long, value_name = "FILE")]
    out: Option<std::path::PathBuf>,
}

pub fn run(args: &ModesArgs) -> anyhow::Result<()> {
    let (car, _, note) = args.model.linear_model("modes", ModelVariant::Energy)?;
    if !(args.lambda.is_finite() && args.lambda > 0.0) {
        return Err(fullcar::Error::from(fullcar::road::RoadError::Invalid {
            name: "--lambda".into(),
            value: args.lambda,
            rule: "the half-wavelength must be finite and greater than zero (m)",
        })
        .into());
    }
    let undamped = undamped_modes(&car);
    let damped = damped_modes(&car)
        .ok_or_else(|| anyhow::anyhow!("the eigenvalues of the state matrix did not converge"))?;
    let rows = mode_rows(&undamped, &damped, args.lambda);
    let text = match args.format {
        FormatArg::Table => modes_table(&rows, args.lambda),
        FormatArg::Json => modes_json(&rows),
        FormatArg::Csv => modes_csv(&rows),
    };
    match &args.out {
        Some(path) => {
            let mut outputs = crate::output::OutputFiles::new();
            args.model.declare_inputs(&mut outputs);
            let slot = outputs.add("--out", path)?;
            outputs.write(slot, |w| w.write_all(text.as_bytes()))?;
            outputs.commit()?;
        }
        None => std::io::stdout().lock().write_all(text.as_bytes())?,
    }
    note.print();
    Ok(())
}
