//! `fullcar matrices`: the model's matrices with named rows and columns, for MATLAB, scipy and
//! python-control.

use std::io::Write;

use crate::output::{matrices_csv, matrices_json};
use clap::{Args, ValueEnum};
use fullcar::analysis::model_matrices;

use super::{ModelArg, ModelArgs};

pub const EXAMPLES: &str = "Examples:
  fullcar matrices --out car.csv             # M, C, K, F, A, B, C_y, D_y in long CSV
  fullcar matrices --format json --out car.json --set m_c=500
  # pandas: df = pd.read_csv('car.csv'); K = df[df.matrix == 'K'].pivot(index='row', columns='column', values='value')";

#[derive(Debug, Clone, Copy, ValueEnum)]
enum FormatArg {
    /// One row per entry: matrix, row, column, value (every entry, zeros included).
    Csv,
    /// One object per matrix: its description, row and column names, and values row by row.
    Json,
}

#[derive(Debug, Args)]
pub struct MatricesArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = FormatArg::Csv)]
    format: FormatArg,
    /// Which equations: the energy-consistent model, or the paper's as printed.
    #[arg(long = "model", value_name = "MODEL", value_enum, default_value_t = ModelArg::Energy)]
    variant: ModelArg,
    /// Write to this file instead of standard output (whole or not at all).
    #[arg(long, value_name = "FILE")]
    out: Option<std::path::PathBuf>,
}

pub fn run(args: &MatricesArgs) -> anyhow::Result<()> {
    let mut outputs = crate::output::OutputFiles::new();
    args.model.declare_inputs(&mut outputs);
    let slot = args
        .out
        .as_ref()
        .map(|p| outputs.add("--out", p))
        .transpose()?;
    let (car, _, note) = args.model.linear_model("matrices", args.variant.into())?;
    let matrices = model_matrices(&car);
    let text = match args.format {
        FormatArg::Csv => matrices_csv(&matrices),
        FormatArg::Json => matrices_json(&matrices),
    };
    match slot {
        Some(slot) => {
            outputs.write(slot, |w| w.write_all(text.as_bytes()))?;
            outputs.commit()?;
        }
        None => std::io::stdout().lock().write_all(text.as_bytes())?,
    }
    note.print();
    Ok(())
}
