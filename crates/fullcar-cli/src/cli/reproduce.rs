//! `fullcar reproduce`: the mass study and the speed sweep, as CSV, PNG, SVG and a summary.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use crate::output::{
    OutputError, StagedDirectory, claim_text, comfort_figure, computed_text, contact_figure,
    paper_figures, paper_text, render_png, render_svg, summary_markdown, write_atomically,
    write_figure_csv,
};
use clap::Args;
use fullcar::analysis::{
    StudySettings, explain_peaks, findings, mass_study, speed_study, unilateral_study,
};
use fullcar::numerics::Method;

use super::{ComfortArgs, ModelArgs, RunArgs};

pub const EXAMPLES: &str = "Examples:
  fullcar reproduce                          # everything into results/
  fullcar reproduce --out paper --set h=0.3  # the same with another seat lever
  fullcar reproduce --method euler           # as the paper computed it (no Figure 9)
  fullcar reproduce --set k_wz_stop=2e5      # Figure 9's unilateral car with bump stops";

#[derive(Debug, Args)]
pub struct ReproduceArgs {
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    run: RunArgs,
    #[command(flatten)]
    comfort: ComfortArgs,
    /// Directory for the figures (PNG, SVG), their data (CSV) and summary.md; created if
    /// needed, written only when everything has been computed and drawn.
    #[arg(long, value_name = "DIR", default_value = "results")]
    out: PathBuf,
}

pub fn run(args: &ReproduceArgs) -> anyhow::Result<()> {
    let start = Instant::now();
    let vehicle = args.model.vehicle()?;
    // The paper's studies are of the paper's linear car.
    let settings = StudySettings {
        params: vehicle.params.clone(),
        nonlinear: Default::default(),
        road: args.run.sine_settings()?,
        dt: args.run.dt,
        method: args.run.method.into(),
        variant: args.run.model.into(),
        comfort: args.comfort.settings(),
    };
    let mass = mass_study(&settings).map_err(fullcar::Error::from)?;
    let speed = speed_study(&settings, &|_| {}).map_err(fullcar::Error::from)?;
    let results = findings(&mass, &speed);
    let explanations = explain_peaks(&settings, &speed).map_err(fullcar::Error::from)?;
    let mut figures = paper_figures(&mass, &speed);
    figures.push(comfort_figure(&speed));
    // Figure 9's car: the elements beyond the paper given on the command line (or in the
    // file) on unilateral tyres. It is stepped exactly only, so not with the paper's Euler.
    let contrast = if settings.method == Method::Exact {
        let with_elements = StudySettings {
            nonlinear: vehicle.nonlinear.clone(),
            ..settings.clone()
        };
        Some(unilateral_study(&with_elements).map_err(fullcar::Error::from)?)
    } else {
        None
    };
    let computed = start.elapsed();
    if let Some(contrast) = &contrast {
        figures.push(contact_figure(&speed, &contrast.speed));
    }

    let mut staged = StagedDirectory::new(&args.out)?;
    for figure in &figures {
        let csv = staged.file(&format!("{}.csv", figure.name));
        write_atomically(&csv, |out| write_figure_csv(out, figure))?;
        for extension in ["png", "svg"] {
            let path = staged.file(&format!("{}.{extension}", figure.name));
            let drawn = match extension {
                "png" => render_png(figure, &path),
                _ => render_svg(figure, &path),
            };
            drawn.map_err(|message| OutputError {
                path: args.out.join(format!("{}.{extension}", figure.name)),
                source: std::io::Error::other(message),
            })?;
        }
    }
    let mut files = staged.files().to_vec();
    files.push("summary.md".into());
    let summary = summary_markdown(
        &results,
        &explanations,
        &mass,
        &speed,
        &settings,
        contrast.as_ref(),
        &files,
    );
    let path = staged.file("summary.md");
    write_atomically(&path, |out| out.write_all(summary.as_bytes()))?;
    staged.commit()?;

    let mut out = std::io::stdout().lock();
    let agreed = results.iter().filter(|f| f.agrees()).count();
    writeln!(
        out,
        "fullcar reproduce: mass study (4 runs) and speed sweep ({} speeds){} in {:.2} s, \
         figures drawn, {:.2} s in all",
        speed.speeds.len(),
        if contrast.is_some() {
            ", each with linear and unilateral tyres,"
        } else {
            ""
        },
        computed.as_secs_f64(),
        start.elapsed().as_secs_f64()
    )?;
    writeln!(
        out,
        "{agreed} of {} findings of the paper agree:",
        results.len()
    )?;
    for f in &results {
        let mark = if f.agrees() { "agrees " } else { "DIFFERS" };
        let (figure, claim) = claim_text(f.claim);
        writeln!(
            out,
            "  {mark} {figure:<8} {claim}: paper {}, computed {}",
            paper_text(f),
            computed_text(f)
        )?;
    }
    if let Some(contrast) = &contrast {
        let holding = contrast.findings.iter().filter(|f| f.agrees()).count();
        writeln!(
            out,
            "with unilateral tyres (Figure 9), {holding} of {} still agree; see summary.md",
            contrast.findings.len()
        )?;
    }
    writeln!(
        out,
        "written to {}/ ({} files)",
        args.out.display(),
        files.len()
    )?;
    Ok(())
}
