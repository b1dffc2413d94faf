//! `fullcar reproduce`: the mass study and the speed sweep, as CSV, PNG, SVG and a summary.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use crate::output::{
    OutputError, OutputFiles, Provenance, ResultFile, comfort_figure, contact_figure, counts_text,
    findings_json, paper_figures, save_figure, summary_markdown, write_figure_csv,
};
use clap::Args;
use fullcar::analysis::{
    StudySettings, Verdict, explain_peaks, ledger, mass_study, speed_study, unilateral_study,
};
use fullcar::numerics::Method;

use super::{ComfortArgs, ModelArgs, RunArgs};

pub const EXAMPLES: &str = "Examples:
  fullcar reproduce                          # everything into results/
  fullcar reproduce --out-dir paper --set h=0.3  # the same with another seat lever
  fullcar reproduce --method euler           # as the paper computed it (no Figure 9)
  fullcar reproduce --scale-inertia          # also the mass study with I_cx, I_cy scaled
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
    #[arg(long = "out-dir", value_name = "DIR")]
    out_dir: Option<PathBuf>,
    /// The old name of --out-dir.
    #[arg(long, value_name = "DIR", hide = true)]
    out: Option<PathBuf>,
    /// Also run the mass study with I_cx and I_cy scaled with m_c (the radii of gyration of
    /// the given car kept), and check its claims again; the paper changes m_c alone.
    #[arg(long)]
    scale_inertia: bool,
}

pub fn run(args: &ReproduceArgs) -> anyhow::Result<()> {
    let start = Instant::now();
    let dir = super::renamed(
        "reproduce",
        ("--out-dir", &args.out_dir),
        ("--out", &args.out),
    )?
    .unwrap_or_else(|| PathBuf::from("results"));
    // Every file is declared, and checked, before any work: Figures 3-8, Figure 9 when the
    // method is exact, summary.md.
    let mut outputs = OutputFiles::new();
    args.model.declare_inputs(&mut outputs);
    if dir.as_os_str() == "-" || (dir.exists() && !dir.is_dir()) {
        return Err(OutputError {
            path: dir.clone(),
            source: std::io::Error::other(
                "it is not a directory, and reproduce writes a directory of files",
            ),
        }
        .into());
    }
    let mut names: Vec<String> = (3..=8).map(|n| format!("fig{n}")).collect();
    if Method::from(args.run.method) == Method::Exact {
        names.push("fig9".into());
    }
    let mut files: Vec<String> = names
        .iter()
        .flat_map(|name| ["csv", "png", "svg"].map(|extension| format!("{name}.{extension}")))
        .collect();
    files.push("findings.json".into());
    files.push("summary.md".into());
    let mut slots = std::collections::HashMap::new();
    for file in &files {
        slots.insert(
            file.clone(),
            outputs.add_in_directory("--out-dir", &dir.join(file))?,
        );
    }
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
        scale_inertia: false,
    };
    let mass = mass_study(&settings).map_err(fullcar::Error::from)?;
    let (from, to, step) = fullcar::analysis::STUDY_SPEEDS;
    let runs = fullcar::analysis::range(from, to, step).map_or(0, |s| s.len());
    let progress = super::progress::Progress::new(runs, "runs of the speed study");
    let speed = speed_study(&settings, &|n| progress.advance(n)).map_err(fullcar::Error::from)?;
    progress.finish();
    let results = ledger(&settings, &mass, &speed);
    let scaled = if args.scale_inertia {
        let scaled_settings = StudySettings {
            scale_inertia: true,
            ..settings.clone()
        };
        let scaled_mass = mass_study(&scaled_settings).map_err(fullcar::Error::from)?;
        let scaled_ledger = ledger(&scaled_settings, &scaled_mass, &speed);
        Some((scaled_mass, scaled_ledger))
    } else {
        None
    };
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
    // The sweep's fastest run, 50 m/s, and the lightest car of the mass study sample most
    // coarsely; the paper's car stands for both in the warning.
    if let Ok(car) = fullcar::model::FullCar::with_variant(&settings.params, settings.variant)
        && let Ok(road) = fullcar::road::PaperSine::new(&settings.road, car.wheelbase())
    {
        super::warn_if_undersampled(
            &road,
            &fullcar::road::RoadSpec::PaperSine(settings.road.clone()),
            &car,
            50.0,
            settings.dt,
        );
    }
    if let Some(contrast) = &contrast {
        figures.push(contact_figure(&speed, &contrast.speed));
    }

    let slot = |file: String| {
        slots
            .get(&file)
            .copied()
            .ok_or_else(|| anyhow::anyhow!("internal: {file} was not declared"))
    };
    for figure in &figures {
        outputs.write(slot(format!("{}.csv", figure.name))?, |out| {
            write_figure_csv(out, figure)
        })?;
        for extension in ["png", "svg"] {
            save_figure(
                figure,
                &mut outputs,
                slot(format!("{}.{extension}", figure.name))?,
            )?;
        }
    }
    let described: Vec<ResultFile> = figures
        .iter()
        .flat_map(|figure| {
            [
                ("csv", "the data behind it, SI units"),
                ("png", "bitmap"),
                ("svg", "vector"),
            ]
            .map(|(extension, kind)| ResultFile {
                name: format!("{}.{extension}", figure.name),
                description: format!("{} ({kind})", figure.title),
            })
        })
        .chain([
            ResultFile {
                name: "findings.json".into(),
                description: "the ledger of the paper's claims, machine-readable".into(),
            },
            ResultFile {
                name: "summary.md".into(),
                description: "this summary".into(),
            },
        ])
        .collect();
    let provenance = Provenance {
        command: crate::output::command_line(),
        parameters: fullcar::config::vehicle_to_toml(&vehicle),
    };
    let summary = summary_markdown(
        &results,
        &explanations,
        &mass,
        &speed,
        &settings,
        contrast.as_ref(),
        scaled.as_ref().map(|(m, l)| (m, l.as_slice())),
        &described,
        &provenance,
    );
    let json = findings_json(
        &results,
        contrast.as_ref().map(|c| c.ledger.as_slice()),
        scaled.as_ref().map(|(_, l)| l.as_slice()),
        &provenance.command,
    );
    outputs.write(slot("findings.json".into())?, |out| {
        out.write_all(json.as_bytes())
    })?;
    outputs.write(slot("summary.md".into())?, |out| {
        out.write_all(summary.as_bytes())
    })?;
    let mut out = super::report(&outputs);
    outputs.commit()?;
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
        "of the paper's {} claims (§3-§4): {}; those that do not hold as written:",
        results.len(),
        counts_text(&results)
    )?;
    for c in results.iter().filter(|c| c.verdict != Verdict::Holds) {
        writeln!(out, "  {:<7} {:<9} {}", c.verdict.word(), c.figure, c.id)?;
    }
    if let Some(contrast) = &contrast {
        writeln!(
            out,
            "with unilateral tyres (Figure 9): {}",
            counts_text(&contrast.ledger)
        )?;
    }
    if let Some((_, scaled)) = &scaled {
        let mass_only: Vec<_> = scaled
            .iter()
            .filter(|c| c.study == fullcar::analysis::Study::Mass)
            .cloned()
            .collect();
        writeln!(
            out,
            "mass study with the radii of gyration kept: {} of its {} claims",
            counts_text(&mass_only),
            mass_only.len()
        )?;
    }
    writeln!(
        out,
        "each claim with its sentence, rule and reason: summary.md, findings.json"
    )?;
    writeln!(out, "written to {}/ ({} files)", dir.display(), files.len())?;
    Ok(())
}
