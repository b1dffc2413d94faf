//! `fullcar equations`: the equations of motion written out from the assembled elements.

use std::io::Write;

use crate::output::{EquationFormat, equations_document};
use clap::{Args, ValueEnum};
use fullcar::model::FullCar;

use super::{ModelArg, ModelArgs};

pub const EXAMPLES: &str = "Examples:
  fullcar equations                          # Markdown, the energy-consistent model
  fullcar equations --format latex > eom.tex
  fullcar equations --compare-paper          # where eq. 6-19 as printed differ
  fullcar equations --model paper-printed    # the printed set itself";

#[derive(Debug, Clone, Copy, ValueEnum)]
enum FormatArg {
    /// Unicode lines in Markdown.
    Markdown,
    /// A LaTeX align* block.
    Latex,
}

#[derive(Debug, Args)]
pub struct EquationsArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = FormatArg::Markdown)]
    format: FormatArg,
    /// Which equations: the energy-consistent model, or the paper's as printed.
    #[arg(long = "model", value_name = "MODEL", value_enum, default_value_t = ModelArg::Energy)]
    variant: ModelArg,
    /// After the equations, list the terms that eq. 6-19 as printed leave out.
    #[arg(long)]
    compare_paper: bool,
    /// Write to this file instead of standard output (whole or not at all).
    #[arg(long, value_name = "FILE")]
    out: Option<std::path::PathBuf>,
}

pub fn run(args: &EquationsArgs) -> anyhow::Result<()> {
    let (params, note) = args.model.linear_params("equations")?;
    let car = FullCar::new(&params).map_err(fullcar::Error::from)?;
    let format = match args.format {
        FormatArg::Markdown => EquationFormat::Markdown,
        FormatArg::Latex => EquationFormat::Latex,
    };
    let text = equations_document(
        car.elements(),
        args.variant.into(),
        format,
        args.compare_paper,
    );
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
