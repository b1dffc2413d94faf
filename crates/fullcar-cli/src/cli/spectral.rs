//! `fullcar spectral`: the stationary response of the linear car on a random road, from the
//! road's PSD (no seeds, no samples).

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use fullcar::analysis::{
    RoadSpectrum, SpectralResponse, SpectralSettings, response_psds, spectral_response,
};
use fullcar::road::{BandSpectrum, RoadSpec};

use super::{ModelArg, ModelArgs, RoadArgs, Usage};
use crate::output::{Figure, OutputFiles, Panel, Series, quantity, save_figure, write_figure_csv};

pub const EXAMPLES: &str = "Examples:
  fullcar spectral                                          # Table 1 on ISO 8608 class C at 20 m/s
  fullcar spectral --road-set class=D --road-set correlation=0.5 --speed 25 --psd psd_d
  fullcar spectral --speeds 5:40:5 --out spectral.csv       # every r.m.s. against speed
  fullcar spectral --control lqr --speeds 10,20,30          # the active suspension's closed loop
  fullcar road --road iso8608 --distance 1000 --out road.csv
  fullcar spectral --road-csv road.csv --speeds 10,20       # a measured profile's own PSD";

#[derive(Debug, Args)]
pub struct SpectralArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Which equations: the energy-consistent model, or the paper's as printed.
    #[arg(long = "model", value_name = "MODEL", value_enum, default_value_t = ModelArg::Energy)]
    model_variant: ModelArg,
    /// The road: iso8608 (its settings by --road-set: class, n_min, n_max, correlation,
    /// coherence, track_width), or measured with --road-csv (its own PSD) [default: iso8608,
    /// or measured with --road-csv].
    #[arg(long, value_name = "NAME")]
    road: Option<String>,
    /// A TOML road file instead (`type = "iso8608"`).
    #[arg(long, value_name = "FILE", conflicts_with = "road")]
    road_file: Option<PathBuf>,
    /// Change a setting of the road, KEY=VALUE, repeatable (class=D, correlation=0.5, …); its
    /// seed, synthesis and components do not matter here.
    #[arg(long = "road-set", value_name = "KEY=VALUE")]
    road_set: Vec<String>,
    /// The profile of a measured road: CSV with a header and columns distance, right, left
    /// (m); the response is on its own PSD (Welch, in third octaves), graded by ISO 8608 and
    /// its IRI.
    #[arg(long, value_name = "FILE")]
    road_csv: Option<PathBuf>,
    /// Speed v, m/s.
    #[arg(
        long,
        default_value_t = 20.0,
        value_name = "M_PER_S",
        allow_hyphen_values = true,
        conflicts_with = "speeds"
    )]
    speed: f64,
    /// Several speeds, m/s: a list v1,v2,… or a range FROM:TO:STEP, one row each.
    #[arg(
        long,
        value_name = super::SPEEDS,
        value_parser = super::speeds_parser,
        allow_hyphen_values = true
    )]
    speeds: Option<super::SpeedList>,
    /// Comfort factor k_z of the seat's vertical axis in the total value a_v (seat surface: 1).
    #[arg(
        long = "k-z",
        default_value_t = 1.0,
        value_name = "FACTOR",
        allow_hyphen_values = true
    )]
    k_z: f64,
    /// Comfort factor k_y of the seat's lateral axis (seat surface: 1).
    #[arg(
        long = "k-y",
        default_value_t = 1.0,
        value_name = "FACTOR",
        allow_hyphen_values = true
    )]
    k_y: f64,
    /// Write every r.m.s. here as CSV: speed, then the sweep's columns (a_wz_rms, a_wy_rms,
    /// a_v, tyre_load_rms_w1..4, deflection_rms_*), then <q>_rms and <q>_ddot_rms.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Draw the seat's and the tyres' response PSDs (log-log) to STEM.png and STEM.svg, with
    /// every output's PSD as STEM.csv; at --speed, or the first of --speeds.
    #[arg(long, value_name = "STEM")]
    psd: Option<PathBuf>,
}

/// The columns the console shows, in this order.
const SHOWN: [&str; 9] = [
    "a_wz_rms",
    "a_wy_rms",
    "a_v",
    "tyre_load_rms_w1",
    "tyre_load_rms_w3",
    "deflection_rms_w1",
    "deflection_rms_w3",
    "r_cz_rms",
    "theta_cy_rms",
];

pub fn run(args: &SpectralArgs) -> anyhow::Result<()> {
    let mut outputs = OutputFiles::new();
    args.model.declare_inputs(&mut outputs);
    let road = RoadArgs {
        road: args.road.clone().or_else(|| {
            (args.road_file.is_none() && args.road_csv.is_none()).then(|| "iso8608".to_string())
        }),
        road_file: args.road_file.clone(),
        road_csv: args.road_csv.clone(),
        seed: None,
    };
    road.declare_inputs(&args.road_set, &mut outputs);
    let csv = outputs.add_optional("--out", args.out.as_ref())?;
    let psd_plots = outputs.add_plots("--psd", args.psd.as_ref())?;
    let psd_csv = match &args.psd {
        Some(stem) => {
            let mut name = stem.with_extension("").into_os_string();
            name.push(".csv");
            Some((
                outputs.add("--psd", &PathBuf::from(&name))?,
                PathBuf::from(name),
            ))
        }
        None => None,
    };
    let spec = road.spec(&args.road_set)?;
    let Some((spectrum, road_words)) =
        RoadSpectrum::of_road(&spec).map_err(fullcar::Error::from)?
    else {
        return Err(Usage(format!(
            "--road {} is not a random road: the spectral response is of ISO 8608 roads (--road iso8608) and measured profiles (--road-csv); `fullcar simulate` runs any road",
            spec.name()
        ))
        .into());
    };
    if let RoadSpec::Measured(profile) = &spec
        && let RoadSpectrum::Measured(bands) = &spectrum
    {
        for line in grades(profile, bands) {
            super::note_later(format!("fullcar spectral: {line}"));
        }
    }
    // The stationary response exists for the linear car alone (an active LQR suspension's
    // closed loop is linear): a car with elements beyond it is refused rather than described
    // without them.
    let vehicle = args.model.vehicle()?;
    let model = match fullcar::analysis::spectral_model(&vehicle, args.model_variant.into()) {
        Err(fullcar::analysis::SpectralError::NotLinear(parts)) => {
            return Err(Usage(format!(
                "the spectral response is of the linear car, and this one has {}: run time-domain ensembles instead, `fullcar sweep --road iso8608 --seeds 8 --distance 2000`",
                parts.join(", ")
            ))
            .into());
        }
        other => other.map_err(fullcar::Error::from)?,
    };
    super::warn_on_track_width(&spec, &vehicle.params);
    let car = model.car;
    let speeds = match &args.speeds {
        Some(speeds) => speeds.0.clone(),
        None => vec![args.speed],
    };
    let settings_at = |speed: f64| SpectralSettings {
        comfort: fullcar::analysis::ComfortSettings {
            k_z: args.k_z,
            k_y: args.k_y,
            window: None,
        },
        ..SpectralSettings::new(speed, spectrum.clone())
    };
    let start = Instant::now();
    let results: Vec<SpectralResponse> = speeds
        .iter()
        .map(|&v| spectral_response(&car, &settings_at(v)))
        .collect::<Result<_, _>>()
        .map_err(fullcar::Error::from)?;
    let elapsed = start.elapsed().as_secs_f64();
    if let Some(slot) = csv {
        outputs.write(slot, |w| {
            let mut writer = csv::Writer::from_writer(w);
            let mut header = vec!["speed".to_string()];
            header.extend(results[0].columns.iter().map(|(n, _)| n.clone()));
            writer.write_record(&header)?;
            for (v, r) in speeds.iter().zip(&results) {
                let mut row = vec![*v];
                row.extend(r.columns.iter().map(|(_, x)| *x));
                writer.serialize(row).map_err(std::io::Error::other)?;
            }
            writer.flush()
        })?;
    }
    if let Some((slot, _)) = &psd_csv {
        let figure = psd_figure(&car, &settings_at(speeds[0]), &road_words)?;
        outputs.write(*slot, |w| write_figure_csv(w, &figure.0))?;
        for (slot, _) in &psd_plots {
            save_figure(&figure.1, &mut outputs, *slot)?;
        }
    }
    let mut out = super::report(&outputs);
    outputs.commit()?;
    writeln!(
        out,
        "fullcar spectral: the linear car's stationary response on {road_words}, {} speed{}, in {:.3} s",
        speeds.len(),
        if speeds.len() == 1 { "" } else { "s" },
        elapsed
    )?;
    write!(out, "{:>8}", "speed")?;
    for name in SHOWN {
        write!(out, " {name:>17}")?;
    }
    writeln!(out)?;
    for (v, r) in speeds.iter().zip(&results) {
        write!(out, "{:>8}", format!("{v} m/s"))?;
        for name in SHOWN {
            let unit = fullcar::analysis::column_unit(name).unwrap_or("");
            write!(
                out,
                " {:>17}",
                quantity(r.get(name).unwrap_or(f64::NAN), unit)
            )?;
        }
        writeln!(out)?;
    }
    let worst = results
        .iter()
        .flat_map(|r| r.errors.iter().copied())
        .fold(0.0, f64::max);
    let evaluations: usize = results.iter().map(|r| r.evaluations).sum();
    writeln!(
        out,
        "exact to a relative error estimate of {} in every variance ({} frequencies in all; the band in time {}-{} Hz at {} m/s)",
        fullcar::Num(fullcar::significant(worst, 2)),
        evaluations,
        fullcar::significant(results[0].band.0, 3),
        fullcar::significant(results[0].band.1, 3),
        speeds[0]
    )?;
    if let Some(path) = &args.out {
        writeln!(out, "results written to {}", super::shown(path))?;
    }
    if let Some((_, path)) = &psd_csv {
        writeln!(out, "PSDs written to {}", super::shown(path))?;
        for (_, path) in &psd_plots {
            writeln!(out, "figure written to {}", super::shown(path))?;
        }
    }
    if model.closed_loop {
        eprintln!("fullcar spectral: note: the closed loop of the active suspension (LQR)");
    }
    Ok(())
}

/// Each track of a measured profile graded: its ISO 8608 class and its IRI, in words.
fn grades(profile: &fullcar::road::Profile, bands: &BandSpectrum) -> Vec<String> {
    let dx = bands.spacing;
    let count = (profile.length() / dx).floor() as usize + 1;
    let start = profile.distance()[0];
    let (right, left): (Vec<f64>, Vec<f64>) = (0..count)
        .map(|k| profile.tracks(start + k as f64 * dx))
        .unzip();
    let segment = (count / 8).clamp(256, 1 << 16);
    // Graded from four segments' resolution, as `fullcar road --psd` grades.
    let lowest = 4.0 / (segment as f64 * dx);
    [("right track", right), ("left track", left)]
        .into_iter()
        .map(|(name, heights)| {
            let welch = fullcar::road::displacement_psd(&heights, dx, segment);
            let name = format!("the profile's {name}");
            super::road::grade(&name, &heights, dx, &welch, lowest, f64::INFINITY)
        })
        .collect()
}

/// The PSDs at 400 log-spaced frequencies over the road's band: every output's (for the CSV)
/// and the figure of the seat's accelerations and the tyres' loads.
fn psd_figure(
    car: &fullcar::model::FullCar,
    settings: &SpectralSettings,
    road_words: &str,
) -> anyhow::Result<(Figure, Figure)> {
    let frequencies = settings.psd_frequencies().map_err(fullcar::Error::from)?;
    let columns = response_psds(car, settings, &frequencies).map_err(fullcar::Error::from)?;
    let series = |name: &str, label: &str| Series {
        label: label.to_string(),
        column: name.to_string(),
        y: columns
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, y)| y.clone())
            .unwrap_or_default(),
    };
    let all = Figure {
        name: "psd".into(),
        title: String::new(),
        x_label: "f (Hz)".into(),
        x_column: "f_hz".into(),
        x: frequencies.clone(),
        panels: vec![Panel::new(
            "",
            "",
            columns.iter().map(|(n, _)| series(n, n)).collect(),
        )],
        log_x: true,
        x2: None,
    };
    let mut drawn = Figure {
        name: "psd".into(),
        title: format!("Response PSDs at {} m/s on {road_words}", settings.speed),
        x_label: "f (Hz)".into(),
        x_column: "f_hz".into(),
        x: frequencies,
        panels: vec![
            Panel {
                log_y: true,
                ..Panel::new(
                    "(a) the seat's accelerations",
                    "PSD ((m/s²)²/Hz)",
                    vec![
                        series("r_dz_ddot_psd", "vertical d²r_dz/dt²"),
                        series("a_wz_psd", "vertical, ISO 2631-1 weighted (Wk) a_wz"),
                        series("r_dy_ddot_psd", "lateral d²r_dy/dt²"),
                        series("a_wy_psd", "lateral, weighted (Wd) a_wy"),
                    ],
                )
            },
            Panel {
                log_y: true,
                ..Panel::new(
                    "(b) the tyres' dynamic loads",
                    "PSD (N²/Hz)",
                    (1..=4)
                        .map(|w| series(&format!("tyre_load_w{w}_psd"), &format!("wheel {w}")))
                        .collect(),
                )
            },
        ],
        log_x: true,
        x2: None,
    };
    // Eight decades below each panel's peak are drawn; the notches of the rear wheels' delay
    // reach far lower and would leave the curves a sliver of the axis (the CSV has them).
    for panel in &mut drawn.panels {
        let peak = panel
            .series
            .iter()
            .flat_map(|s| s.y.iter().copied())
            .filter(|y| y.is_finite())
            .fold(0.0, f64::max);
        for series in &mut panel.series {
            for y in &mut series.y {
                if *y < peak * 1e-8 {
                    *y = f64::NAN;
                }
            }
        }
    }
    Ok((all, drawn))
}
