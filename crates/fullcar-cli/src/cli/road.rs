//! `fullcar road`: a road's settings as TOML, and its profile as CSV or a figure.

use std::fmt::Write as _;
use std::io::Write;
use std::path::PathBuf;

use crate::output::{Figure, OutputFiles, Panel, Series, save_figure, write_figure_csv};
use clap::Args;

use fullcar::road::RoadSpec;

use crate::output::clean;

use super::{ModelArgs, RoadArgs};

pub const EXAMPLES: &str = "Examples:
  fullcar road --road bump                          # the settings of a bump, as a road file
  fullcar road --road iso8608 --road-set class=D --seed 3 --plot road_d
  fullcar road --road-file bump.toml --length 20 --out profile.csv";

#[derive(Debug, Args)]
pub struct RoadCommandArgs {
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    road: RoadArgs,
    /// Change a setting of the road, KEY=VALUE; repeatable.
    #[arg(long = "road-set", value_name = "KEY=VALUE")]
    road_set: Vec<String>,
    /// Length of road to write or draw, m.
    #[arg(
        long,
        default_value_t = 30.0,
        value_name = "M",
        allow_hyphen_values = true
    )]
    length: f64,
    /// Write the heights under the four wheels every 1 cm as CSV (x, r_1..r_4).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Draw the profile to STEM.png and STEM.svg.
    #[arg(long, value_name = "STEM")]
    plot: Option<PathBuf>,
}

/// The longest road `fullcar road` writes or draws, m.
const MAX_ROAD_COMMAND_LENGTH: f64 = 1e4;

pub fn run(args: &RoadCommandArgs) -> anyhow::Result<()> {
    let mut outputs = OutputFiles::new();
    args.model.declare_inputs(&mut outputs);
    args.road.declare_inputs(&args.road_set, &mut outputs);
    let csv = outputs.add_optional("--out", args.out.as_ref())?;
    let plots = outputs.add_plots("--plot", args.plot.as_ref())?;
    let params = args.model.vehicle()?.params;
    params.validate().map_err(fullcar::Error::from)?;
    let spec = args.road.spec(&args.road_set)?;
    // Written every 1 cm: a million rows (about 60 MB of CSV) at most.
    if !(0.01..=MAX_ROAD_COMMAND_LENGTH).contains(&args.length) {
        return Err(super::Usage(format!(
            "--length {} is not allowed: it must be from 0.01 to 10000 m (the profile is sampled every 1 cm, a million rows at most)",
            fullcar::Num(args.length)
        ))
        .into());
    }
    let road = spec
        .build(params.a + params.b, args.length)
        .map_err(fullcar::Error::from)?;
    let mut text = fullcar::config::road_to_toml(&spec, args.road.profile_path().as_deref());
    if let RoadSpec::PaperSine(settings) = &spec {
        let lags = settings.lags(params.a + params.b);
        let _ = writeln!(
            text,
            "# lags in force for this car (unset ones follow lambda and a + b): {}",
            lags.iter()
                .enumerate()
                .map(|(i, lag)| format!("s_{} = {}", i + 1, clean(*lag)))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }

    let x: Vec<f64> = (0..=(args.length * 100.0).round() as usize)
        .map(|k| k as f64 * 0.01)
        .collect();
    let heights: Vec<[f64; 4]> = x.iter().map(|&d| road.heights(d)).collect();
    let wheel = |w: usize, label: &str| Series {
        label: label.to_string(),
        column: format!("r_{}", w + 1),
        y: heights.iter().map(|h| h[w]).collect(),
    };
    let figure = Figure {
        name: "road".into(),
        title: format!("Road {}: heights under the wheels", spec.name()),
        x_label: "x, distance travelled by the front axle (m)".into(),
        x_column: "x".into(),
        x,
        panels: vec![
            Panel {
                title: "front wheels".into(),
                y_label: "road height r_i (mm)".into(),
                series: vec![wheel(0, "r_1, right front"), wheel(1, "r_2, left front")],
                thresholds: Vec::new(),
                bands: Vec::new(),
                spans: Vec::new(),
                span_label: String::new(),
                log_y: false,
                scale: 1000.0,
                underlay: true,
            },
            Panel {
                title: "rear wheels (one wheelbase later)".into(),
                y_label: "road height r_i (mm)".into(),
                series: vec![wheel(2, "r_3, right rear"), wheel(3, "r_4, left rear")],
                thresholds: Vec::new(),
                bands: Vec::new(),
                spans: Vec::new(),
                span_label: String::new(),
                log_y: false,
                scale: 1000.0,
                underlay: true,
            },
        ],
        log_x: false,
        x2: None,
    };
    if let Some(slot) = csv {
        outputs.write(slot, |w| write_figure_csv(w, &figure))?;
    }
    for (slot, _) in plots {
        save_figure(&figure, &mut outputs, slot)?;
    }
    let mut out = super::report(&outputs);
    outputs.commit()?;
    out.write_all(text.as_bytes())?;
    Ok(())
}
