//! `fullcar road`: a road's settings as TOML, and its profile as CSV or a figure.

use std::fmt::Write as _;
use std::io::Write;
use std::path::PathBuf;

use crate::output::{Figure, OutputFiles, Panel, Series, road_name, save_figure, write_figure_csv};
use clap::Args;

use fullcar::road::RoadSpec;

use crate::output::clean;

use super::{CarArgs, RoadArgs};

pub const EXAMPLES: &str = "Examples:
  fullcar road --road bump > bump.toml              # the settings of a bump, as a road file
  fullcar road --road iso8608 --road-set class=D --seed 3 --plot road_d
  fullcar road --road-file bump.toml --distance 20 --out profile.csv
  fullcar road --road iso8608 --distance 2000 --psd psd  # its PSD, ISO 8608 class and IRI
  fullcar road --road-file examples/roads/crg/belgian_block.crg --distance 14 --plot belgian  # an OpenCRG surface";

#[derive(Debug, Args)]
pub struct RoadCommandArgs {
    #[command(flatten)]
    model: CarArgs,
    #[command(flatten)]
    road: RoadArgs,
    /// Change a setting of the road, KEY=VALUE; repeatable.
    #[arg(long = "road-set", value_name = "KEY=VALUE")]
    road_set: Vec<String>,
    /// How far along the road to write or draw, m [default: 30] (a road's own `length`
    /// setting, set by --road-set, is how long its disturbance is).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    distance: Option<f64>,
    /// The old name of --distance.
    #[arg(long, value_name = "M", allow_hyphen_values = true, hide = true)]
    length: Option<f64>,
    /// Write the heights under the four wheels every 1 cm as CSV (x, r_1..r_4).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Draw the profile to STEM.png and STEM.svg.
    #[arg(long, value_name = "STEM")]
    plot: Option<PathBuf>,
    /// Draw the displacement PSD of both tracks of the --distance of road (Welch, Hann
    /// segments) against the class lines of ISO 8608 to STEM.png and STEM.svg, with the data
    /// as STEM.csv, and grade each track: its ISO 8608 class and its IRI (as comments after
    /// the road file printed).
    #[arg(long, value_name = "STEM")]
    psd: Option<PathBuf>,
}

/// The longest road `fullcar road` writes or draws, m.
const MAX_ROAD_COMMAND_LENGTH: f64 = 1e4;

pub fn run(args: &RoadCommandArgs) -> anyhow::Result<()> {
    let mut outputs = OutputFiles::new();
    args.model.declare_inputs(&mut outputs);
    args.road.declare_inputs(&args.road_set, &mut outputs);
    let csv = outputs.add_optional("--out", args.out.as_ref())?;
    let plots = outputs.add_plots("--plot", args.plot.as_ref())?;
    let psd_plots = outputs.add_plots("--psd", args.psd.as_ref())?;
    let psd_csv = match &args.psd {
        Some(stem) => outputs.add_optional("--psd", Some(&stem.with_extension("csv")))?,
        None => None,
    };
    let params = args.model.vehicle()?.params;
    params.validate().map_err(fullcar::Error::from)?;
    let spec = args.road.spec(&args.road_set)?;
    // Written every 1 cm: a million rows (about 60 MB of CSV) at most.
    let length = super::renamed(
        "road",
        ("--distance", &args.distance),
        ("--length", &args.length),
    )?
    .unwrap_or(30.0);
    if !(0.01..=MAX_ROAD_COMMAND_LENGTH).contains(&length) {
        return Err(super::Usage(format!(
            "--distance {} is not allowed: it must be from 0.01 to 10000 m (the profile is sampled every 1 cm, a million rows at most)",
            fullcar::Num(length)
        ))
        .into());
    }
    // The road itself (under a point contact), and with a tyre radius the effective road the
    // rigid discs meet, drawn beside it.
    let footprint = params.footprint();
    let point = fullcar::road::Footprint {
        envelope: 0.0,
        ..footprint
    };
    let road = spec.build(&point, length).map_err(fullcar::Error::from)?;
    let enveloped = if footprint.envelope > 0.0 {
        Some(
            spec.build(&footprint, length)
                .map_err(fullcar::Error::from)?,
        )
    } else {
        None
    };
    let mut text =
        fullcar::config::road_to_toml(&spec, args.road.profile_path(&args.road_set).as_deref());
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
    if let RoadSpec::Crg(crg) = &spec {
        let surface = &crg.surface;
        let ((u0, u1), (v0, v1), (nu, nv)) = (surface.u_range(), surface.v_range(), surface.dims());
        let _ = writeln!(
            text,
            "# the surface: u from {} to {} m ({nu} cross sections), v from {} to {} m ({nv} long sections); this car's tracks at v = {} (right) and {} m (left)",
            clean(u0),
            clean(u1),
            clean(v0),
            clean(v1),
            clean(crg.settings.offset - params.c),
            clean(crg.settings.offset + params.d)
        );
    }

    let x: Vec<f64> = (0..=(length * 100.0).round() as usize)
        .map(|k| k as f64 * 0.01)
        .collect();
    let heights: Vec<[f64; 4]> = x.iter().map(|&d| road.heights(d)).collect();
    let effective: Option<Vec<[f64; 4]>> = enveloped
        .as_ref()
        .map(|e| x.iter().map(|&d| e.heights(d)).collect());
    let series = |w: usize, label: &str| {
        let mut out = vec![Series {
            label: label.to_string(),
            column: format!("r_{}", w + 1),
            y: heights.iter().map(|h| h[w]).collect(),
        }];
        if let Some(effective) = &effective {
            out.push(Series {
                label: format!(
                    "r_{}, effective (rigid disc, R_0 = {} m)",
                    w + 1,
                    clean(footprint.envelope)
                ),
                column: format!("r_{}_effective", w + 1),
                y: effective.iter().map(|h| h[w]).collect(),
            });
        }
        out
    };
    let wheels = |a: (usize, &str), b: (usize, &str)| {
        let mut out = series(a.0, a.1);
        out.extend(series(b.0, b.1));
        out
    };
    let figure = Figure {
        name: "road".into(),
        title: format!("Heights under the wheels: {}", road_name(&spec)),
        x_label: "x, distance travelled by the front axle (m)".into(),
        x_column: "x".into(),
        x,
        panels: vec![
            Panel {
                title: "front wheels".into(),
                y_label: "road height r_i (mm)".into(),
                series: wheels((0, "r_1, right front"), (1, "r_2, left front")),
                thresholds: Vec::new(),
                bands: Vec::new(),
                spans: Vec::new(),
                span_label: String::new(),
                guides: Vec::new(),
                log_y: false,
                scale: 1000.0,
                underlay: true,
                points: false,
            },
            Panel {
                title: "rear wheels (one wheelbase later)".into(),
                y_label: "road height r_i (mm)".into(),
                series: wheels((2, "r_3, right rear"), (3, "r_4, left rear")),
                thresholds: Vec::new(),
                bands: Vec::new(),
                spans: Vec::new(),
                span_label: String::new(),
                guides: Vec::new(),
                log_y: false,
                scale: 1000.0,
                underlay: true,
                points: false,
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
    if args.psd.is_some() {
        let (psd, grades) = psd_figure(&spec, &heights, length)?;
        for line in grades {
            let _ = writeln!(text, "# {line}");
        }
        if let Some(slot) = psd_csv {
            outputs.write(slot, |w| write_figure_csv(w, &psd))?;
        }
        for (slot, _) in psd_plots {
            save_figure(&psd, &mut outputs, slot)?;
        }
    }
    let mut out = super::report(&outputs);
    outputs.commit()?;
    out.write_all(text.as_bytes())?;
    Ok(())
}

/// A track graded in words: the ISO 8608 class of its PSD `welch` fitted over `lowest ..
/// highest` (cycles/m, within the band the standard grades) and the IRI of its `heights`
/// sampled every `dx` m.
pub(super) fn grade(
    name: &str,
    heights: &[f64],
    dx: f64,
    welch: &fullcar::road::Welch,
    lowest: f64,
    highest: f64,
) -> String {
    let iri = fullcar::road::iri(heights, dx).map_or("–".to_string(), |i| {
        format!("{} m/km", fullcar::significant(i, 3))
    });
    match fullcar::road::fit_class(welch, lowest, highest) {
        Some(fit) => format!(
            "{name}: ISO 8608 class {} (Gd(n0) = {:.3e} m³ on the w = 2 line over {}-{} cycles/m; its own line w = {:.2}, Gd(n0) = {:.3e} m³), IRI {iri}",
            fit.class,
            fit.gd_n0,
            fullcar::significant(fit.band.0, 3),
            fullcar::significant(fit.band.1, 3),
            fit.waviness,
            fit.fitted_gd_n0,
        ),
        None => format!(
            "{name}: too short a road to grade by ISO 8608 (fewer than three third octaves of 0.011-2.83 cycles/m resolved), IRI {iri}"
        ),
    }
}

/// The displacement PSD of both tracks against the ISO 8608 class lines: Welch over segments
/// of an eighth of the road (at most 2¹⁶ samples, 655 m), averaged over 60 log-spaced bands
/// from four segments' resolution to 10 cycles/m (where ISO 8608 stops; the 1 cm sampling
/// reaches 50).
///
/// With it, each track's grade in words: the ISO 8608 class its PSD falls in (the `w = 2` line
/// fitted over third octaves of the band ISO 8608 grades, 0.011 to 2.83 cycles/m, as far as
/// the road's length resolves) and its International Roughness Index.
fn psd_figure(
    spec: &RoadSpec,
    heights: &[[f64; 4]],
    length: f64,
) -> anyhow::Result<(Figure, Vec<String>)> {
    const DX: f64 = 0.01;
    if length < 2.0 {
        return Err(super::Usage(format!(
            "--distance {} is too short for --psd: it must be at least 2 m (a PSD needs some \
             wavelengths of road)",
            fullcar::Num(length)
        ))
        .into());
    }
    let segment = (heights.len() / 8).clamp(200, 1 << 16);
    let lowest = 4.0 / (segment as f64 * DX);
    let highest = 10.0;
    let count = 60;
    let edges: Vec<f64> = (0..=count)
        .map(|i| lowest * (highest / lowest).powf(i as f64 / count as f64))
        .collect();
    let n: Vec<f64> = edges.windows(2).map(|e| (e[0] * e[1]).sqrt()).collect();
    let track = |w: usize| -> Vec<f64> { heights.iter().map(|h| h[w]).collect() };
    let welch = [0, 1].map(|w| fullcar::road::displacement_psd(&track(w), DX, segment));
    let grades = [(0, "right track (r_1)"), (1, "left track (r_2)")]
        .iter()
        .map(|&(w, name)| grade(name, &track(w), DX, &welch[w], lowest, highest))
        .collect();
    let right = welch[0].band_average(&edges);
    let left = welch[1].band_average(&edges);
    // The lowest bands may hold no wavenumber of the grid: left out.
    let kept: Vec<usize> = (0..n.len())
        .filter(|&i| right[i].is_finite() && left[i].is_finite())
        .collect();
    let pick = |v: &[f64]| -> Vec<f64> { kept.iter().map(|&i| v[i]).collect() };
    let (n, right, left) = (pick(&n), pick(&right), pick(&left));
    let guides = fullcar::road::RoadClass::ALL
        .iter()
        .map(|&class| {
            (
                n.iter()
                    .map(|&k| (k, fullcar::road::class_psd(class, k)))
                    .collect(),
                format!("{class}"),
            )
        })
        .collect();
    Ok((
        Figure {
            name: "psd".into(),
            title: format!(
                "Road: {}: displacement PSD over {} m",
                road_name(spec),
                clean(length)
            ),
            x_label: "wavenumber n (cycles/m)".into(),
            x_column: "n".into(),
            x: n,
            panels: vec![Panel {
                guides,
                log_y: true,
                ..Panel::new(
                    "both tracks (Welch, Hann, averaged in bands) against the ISO 8608 class lines \
                 A-H, Gd(n0)(n/n0)^-2",
                    "displacement PSD Gd(n) (m³)",
                    vec![
                        Series {
                            label: "right track (r_1)".into(),
                            column: "gd_right".into(),
                            y: right,
                        },
                        Series {
                            label: "left track (r_2)".into(),
                            column: "gd_left".into(),
                            y: left,
                        },
                    ],
                )
            }],
            log_x: true,
            x2: None,
        },
        grades,
    ))
}
