//! `fullcar plot`: a figure of any CSV the tool writes, columns against a column.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;

use crate::output::{OutputFiles, PlotRequest, Table, save_figure, table_figure};

pub const EXAMPLES: &str = "Examples:
  fullcar simulate --out run.csv
  fullcar plot run.csv --y r_dz_ddot,r_cz_ddot --y tyre_load_w1,tyre_load_w3   # two panels against t
  fullcar sweep --speeds 3:50:0.5 --out speed.csv
  fullcar plot speed.csv --y max_abs_r_dz --y a_wz_rms --plot speed_peaks
  fullcar frf --response r_dz_ddot --out h.csv
  fullcar plot h.csv --y magnitude --log-x --log-y
  fullcar optimise --pareto --vary c_wz=500:4000 --minimise a_v --grid 9 --out front.csv
  fullcar plot front.csv --x tyre_load_rms --y a_v           # the designs as dots";

#[derive(Debug, Args)]
pub struct PlotArgs {
    /// The CSV to draw: any the tool writes (a time history, a sweep, a road, a PSD, an FRF, a
    /// front, a figure's data), or another with a header row.
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// The column along the x axis [default: the first numeric column].
    #[arg(long, value_name = "COLUMN")]
    x: Option<String>,
    /// The columns of one panel, comma-separated; repeat for up to four panels [default: the
    /// numeric column after x]. Each is drawn in its engineering unit (mm, °, kN).
    #[arg(long, value_name = "COLUMN,…")]
    y: Vec<String>,
    /// A logarithmic x axis.
    #[arg(long)]
    log_x: bool,
    /// Logarithmic y axes (values that are not positive are left out).
    #[arg(long)]
    log_y: bool,
    /// Dots instead of lines [default: lines, unless x is out of order].
    #[arg(long)]
    dots: bool,
    /// The figure's title [default: the file's name].
    #[arg(long, value_name = "TEXT")]
    title: Option<String>,
    /// Draw the figure to STEM.png and STEM.svg [default: the CSV's path without .csv].
    #[arg(long, value_name = "STEM")]
    plot: Option<PathBuf>,
}

pub fn run(args: &PlotArgs) -> anyhow::Result<()> {
    let panels: Vec<Vec<String>> = args
        .y
        .iter()
        .map(|list| list.split(',').map(|c| c.trim().to_string()).collect())
        .collect();
    let mut outputs = OutputFiles::new();
    outputs.input("the CSV to draw", &args.file);
    let stem = args
        .plot
        .clone()
        .unwrap_or_else(|| args.file.with_extension(""));
    let plots = outputs.add_plots("--plot", Some(&stem))?;
    let text = std::fs::read(&args.file)
        .map_err(|e| anyhow::anyhow!("cannot read {}: {e}", super::shown(&args.file)))?;
    let text = String::from_utf8(text).map_err(|_| {
        super::Usage(format!(
            "{} is not UTF-8 text: a CSV table is",
            super::shown(&args.file)
        ))
    })?;
    let worded =
        |e: crate::output::PlotError| super::Usage(format!("{}: {e}", super::shown(&args.file)));
    let table = Table::from_csv(&text).map_err(worded)?;
    let title = args.title.clone().unwrap_or_else(|| {
        args.file
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    });
    let request = PlotRequest {
        x: args.x.clone(),
        panels,
        log_x: args.log_x,
        log_y: args.log_y,
        title,
        titles: Vec::new(),
        points: args.dots,
    };
    let figure = table_figure(&table, &request).map_err(worded)?;
    for (slot, _) in &plots {
        save_figure(&figure, &mut outputs, *slot)?;
    }
    let mut out = super::report(&outputs);
    outputs.commit()?;
    for (_, path) in &plots {
        writeln!(out, "figure written to {}", super::shown(path))?;
    }
    Ok(())
}
