//! `fullcar sweep`: peaks of every response over a range of one parameter or the speed.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use crate::output::{
    OutputFiles, PlotRequest, RunMetadata, Table, command_line, describe_nonlinear, metadata_json,
    quantity, road_name, save_figure, sweep_header, sweep_panels, sweep_row, table_figure,
    write_sweep_csv, write_sweep_ensemble_csv,
};
use clap::Args;
use fullcar::analysis::{
    Outputs, Peaks, RunLength, SweepBase, ensemble_columns, ensemble_statistics, range, seed_range,
    sweep_seeds,
};
use fullcar::model::{Contact, Coordinate, FullCar};

use super::{ComfortArgs, ModelArgs, RoadArgs, RunArgs};

pub const EXAMPLES: &str = "Examples:
  fullcar sweep --speeds 3:50:0.1 --out speed.csv --plot speed   # the paper's sweep
  fullcar sweep --param m_c --values 500,1000,2000,3000 --out mass.csv
  fullcar sweep --param k_wz --from 15000 --to 40000 --step 5000 --speed 10
  fullcar sweep --speeds 3:50:1 --distance 125      # the same length of road at every speed
  fullcar sweep --speeds 5:40:5 --road iso8608 --road-set class=C --seeds 8 --out c.csv";

#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    run: RunArgs,
    #[command(flatten)]
    comfort: ComfortArgs,
    #[command(flatten)]
    road: RoadArgs,
    /// With --road iso8608: repeat the sweep on this many random roads (seeds --seed, --seed+1,
    /// …) and report every column's mean, standard deviation and standard error of the mean
    /// over them (`<column>_mean`, `_std`, `_se`).
    #[arg(long, default_value_t = 1, value_name = "N", allow_hyphen_values = true, value_parser = super::whole_u64)]
    seeds: u64,
    /// Constant speed v for sweeps of a parameter, m/s.
    #[arg(
        long,
        default_value_t = 20.0,
        value_name = "M_PER_S",
        allow_hyphen_values = true,
        conflicts_with = "speeds"
    )]
    speed: f64,
    /// Sweep the speed over these values, m/s: a list v1,v2,… or a range FROM:TO:STEP (the
    /// same as --param speed with --values or --from/--to/--step).
    #[arg(
        long,
        value_name = super::SPEEDS,
        value_parser = super::speeds_parser,
        allow_hyphen_values = true,
        conflicts_with_all = ["param", "from", "values"]
    )]
    speeds: Option<super::SpeedList>,
    /// What to sweep: `speed` (m/s), a parameter name, or a group of four wheels (k_wz, …);
    /// its values by --values or --from/--to/--step, in its own unit.
    #[arg(long, value_name = "NAME", required_unless_present = "speeds")]
    param: Option<String>,
    /// First value of the range.
    #[arg(long, allow_hyphen_values = true, requires_all = ["to", "step"], conflicts_with = "values")]
    from: Option<f64>,
    /// Last value of the range, included when it is on the grid of --step.
    #[arg(long, allow_hyphen_values = true, requires_all = ["from", "step"])]
    to: Option<f64>,
    /// Step of the range; its sign must lead from --from to --to.
    #[arg(long, allow_hyphen_values = true, requires_all = ["from", "to"])]
    step: Option<f64>,
    /// The values as a list instead of a range: v1,v2,…
    #[arg(
        long,
        value_delimiter = ',',
        value_name = "V1,V2,…",
        allow_hyphen_values = true,
        required_unless_present_any = ["from", "speeds"]
    )]
    values: Vec<f64>,
    /// Duration of each run, s (the paper keeps the time: 6.25 s).
    #[arg(
        long,
        default_value_t = 6.25,
        value_name = "S",
        allow_hyphen_values = true
    )]
    duration: f64,
    /// Length of road for each run instead, m: each run lasts distance / v.
    #[arg(
        long,
        value_name = "M",
        conflicts_with = "duration",
        allow_hyphen_values = true
    )]
    distance: Option<f64>,
    /// Which column groups each run reports, comma-separated: peaks, comfort, road-holding,
    /// working-space, or all. Fewer groups run faster (peaks alone skip the ISO 2631-1 filters).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "all",
        value_name = "GROUPS"
    )]
    outputs: Vec<String>,
    /// Write the results here as CSV: the swept name, then the columns of the groups asked for
    /// (max_abs_<q> and max_abs_<q>_ddot, then comfort, road holding, working space).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Write what the sweep was made from (version, command, road, step, every parameter of
    /// the base car) here as JSON.
    #[arg(long, value_name = "FILE")]
    meta: Option<PathBuf>,
    /// Instead of time-domain runs: the linear car's exact stationary response on the random
    /// road's PSD (`fullcar spectral`; the road iso8608 unless --road says, or a measured
    /// profile's own by --road-csv) at each value, its
    /// r.m.s. columns (a_wz_rms, a_v, tyre_load_rms_w1..4, deflection_rms_*, <q>_rms,
    /// <q>_ddot_rms); no seeds.
    #[arg(long)]
    spectral: bool,
    /// Draw the sweep to STEM.png and STEM.svg: the seat's and the body's peaks, then comfort
    /// or tyre loads, whichever the sweep has (the mean over seeds); `fullcar plot` draws any
    /// other columns of the CSV.
    #[arg(long, value_name = "STEM")]
    plot: Option<PathBuf>,
}

pub fn run(args: &SweepArgs) -> anyhow::Result<()> {
    let mut outputs = OutputFiles::new();
    args.model.declare_inputs(&mut outputs);
    args.road.declare_inputs(&args.run.road_set, &mut outputs);
    let csv = outputs.add_optional("--out", args.out.as_ref())?;
    let meta_file = outputs.add_optional("--meta", args.meta.as_ref())?;
    let plots = outputs.add_plots("--plot", args.plot.as_ref())?;
    let param = args.param.as_deref().unwrap_or("speed");
    let values = match (&args.speeds, args.from, args.to, args.step) {
        (Some(speeds), ..) => speeds.0.clone(),
        (None, Some(from), Some(to), Some(step)) => {
            range(from, to, step).map_err(fullcar::Error::from)?
        }
        _ => args.values.clone(),
    };
    if args.spectral {
        return spectral(args, param, &values, outputs, (csv, meta_file, plots));
    }
    let vehicle = args.model.vehicle()?;
    let base = SweepBase {
        params: vehicle.params.clone(),
        nonlinear: vehicle.nonlinear.clone(),
        road: args.road.spec(&args.run.road_set)?,
        speed: args.speed,
        length: match args.distance {
            Some(distance) => RunLength::Distance(distance),
            None => RunLength::Duration(args.duration),
        },
        dt: args.run.dt,
        method: args.run.method.into(),
        variant: args.run.model.into(),
        comfort: args.comfort.settings(),
        outputs: Outputs::from_names(args.outputs.iter().map(String::as_str))
            .map_err(fullcar::Error::from)?,
    };
    // The road's own seed, however it was given (--seed, --road-set seed=N, a road file).
    let first_seed = base.road.seed().unwrap_or(0);
    let seeds = seed_range(first_seed, args.seeds).map_err(fullcar::Error::from)?;
    let progress = super::progress::Progress::new(values.len() * seeds.len(), "runs");
    let start = Instant::now();
    let per_seed = sweep_seeds(&base, param, &values, &seeds, &|runs| {
        progress.advance(runs)
    })
    .map_err(fullcar::Error::from)?;
    let elapsed = start.elapsed();
    // After the sweep (a refused setting is the one line said): the fastest run samples the
    // road most coarsely; warn if it cannot resolve the profile or the peaks.
    let fastest = if param == "speed" {
        values.iter().copied().fold(0.0, f64::max)
    } else {
        args.speed
    };
    if let Ok(probe) = base.road.build(&base.params.footprint(), 1.0)
        && let Ok(car) = FullCar::with_variant(&base.params, base.variant)
    {
        super::warn_if_undersampled(probe.as_ref(), &base.road, &car, fastest, base.dt);
    }

    progress.finish();
    let summaries = &per_seed[0];
    let header = sweep_header(param, &base.outputs);
    // The CSV's bytes, which the figure is drawn from: what is plotted is what is written.
    let mut table = Vec::new();
    if csv.is_some() || !plots.is_empty() {
        if seeds.len() == 1 {
            write_sweep_csv(&mut table, &header, &values, summaries)?;
        } else {
            let statistics: Vec<Vec<[f64; 3]>> = (0..values.len())
                .map(|k| {
                    let rows: Vec<Vec<f64>> =
                        per_seed.iter().map(|runs| sweep_row(&runs[k])).collect();
                    ensemble_statistics(&rows)
                })
                .collect();
            write_sweep_ensemble_csv(&mut table, &header, &values, &statistics)?;
        }
    }
    if let Some(slot) = csv {
        outputs.write(slot, |out| out.write_all(&table))?;
    }
    if !plots.is_empty() {
        let text = String::from_utf8_lossy(&table);
        let table =
            Table::from_csv(&text).map_err(|e| anyhow::anyhow!("the sweep's table: {e}"))?;
        let seeds_note = match seeds.len() {
            1 => String::new(),
            n => format!(
                ", mean over {n} roads (seeds {first_seed} to {})",
                seeds[seeds.len() - 1]
            ),
        };
        let (titles, panels) = sweep_panels(&table.header);
        let request = PlotRequest {
            x: Some(param.to_string()),
            panels,
            titles,
            title: format!(
                "Sweep of {param}: {}, {}{seeds_note}",
                road_name(&base.road),
                describe_nonlinear(&base.nonlinear)
            ),
            ..PlotRequest::default()
        };
        let figure = table_figure(&table, &request)
            .map_err(|e| anyhow::anyhow!("the sweep's figure: {e}"))?;
        for (slot, _) in &plots {
            save_figure(&figure, &mut outputs, *slot)?;
        }
    }

    if let Some(slot) = meta_file {
        let meta = RunMetadata::of_sweep(
            &base,
            &vehicle,
            command_line(),
            fullcar::config::road_to_toml(
                &base.road,
                args.road.profile_path(&args.run.road_set).as_deref(),
            ),
            match seeds.len() {
                1 => header.clone(),
                _ => ensemble_columns(&header[0], &header[1..]),
            },
        );
        outputs.write(slot, |out| out.write_all(metadata_json(&meta).as_bytes()))?;
    }
    let mut out = super::report(&outputs);
    outputs.commit()?;
    writeln!(
        out,
        "fullcar sweep: {} over {} values ({} to {}), {} model with {}, {} method, dt = {} s, in {:.3} s",
        param,
        values.len(),
        values[0],
        values[values.len() - 1],
        base.variant,
        describe_nonlinear(&base.nonlinear),
        base.method,
        base.dt,
        elapsed.as_secs_f64(),
    )?;
    let peaks: Vec<Peaks> = summaries.iter().filter_map(|s| s.peaks).collect();
    if peaks.len() < values.len() {
        writeln!(out, "columns: {}", header[1..].join(", "))?;
    } else {
        peaks_by_value(&mut out, param, &values, &peaks)?;
    }
    let leaving = summaries
        .iter()
        .filter(|s| s.road_holding.is_some_and(|r| r.leaves_road.is_some()))
        .count();
    let events: usize = summaries.iter().map(|s| s.events).sum();
    match base.nonlinear.contact {
        _ if summaries.iter().all(|s| s.road_holding.is_none()) => {}
        Contact::Linear if leaving > 0 => writeln!(
            out,
            "a wheel leaves the road at {leaving} of {} values: there the linear model does not hold \
             (--contact unilateral lets the wheels leave the road)",
            values.len()
        )?,
        Contact::Unilateral => writeln!(
            out,
            "a wheel leaves the road at {leaving} of {} values",
            values.len()
        )?,
        Contact::Linear => writeln!(out, "no wheel leaves the road")?,
    }
    if events > 0 {
        writeln!(
            out,
            "{events} events in all (tyres leaving or meeting the road, stops engaging, dampers turning)"
        )?;
    }
    if let Some(path) = &args.out {
        let path = super::shown(path);
        if seeds.len() > 1 {
            writeln!(
                out,
                "(the table is seed {first_seed}'s; mean, standard deviation and standard error over {} seeds written to {})",
                seeds.len(),
                path
            )?;
        } else {
            writeln!(out, "results written to {path}")?;
        }
    }
    for (_, path) in &plots {
        writeln!(out, "figure written to {}", super::shown(path))?;
    }
    Ok(())
}

/// Per coordinate, the largest peak of the sweep and the value where it occurs.
fn peaks_by_value(
    out: &mut dyn Write,
    param: &str,
    values: &[f64],
    peaks: &[Peaks],
) -> std::io::Result<()> {
    writeln!(
        out,
        "{:<9} {:>12} {:>12} {:>16} {:>12}",
        "response",
        "largest |q|",
        &format!("at {param}"),
        "largest |q_ddot|",
        &format!("at {param}")
    )?;
    for q in Coordinate::ALL {
        let i = q.index();
        let largest =
            |get: &dyn Fn(usize) -> f64| {
                (0..values.len()).map(|k| (get(k), values[k])).fold(
                    (0.0, values[0]),
                    |best, next| if next.0 > best.0 { next } else { best },
                )
            };
        let (d, d_at) = largest(&|k| peaks[k].displacement[i]);
        let (a, a_at) = largest(&|k| peaks[k].acceleration[i]);
        let unit = q.unit();
        writeln!(
            out,
            "{:<9} {:>12} {d_at:>12} {:>16} {a_at:>12}",
            q.name(),
            quantity(d, unit),
            quantity(a, &format!("{unit}/s²")),
        )?;
    }
    Ok(())
}

/// `sweep --spectral`: the stationary responses, one row per value, the CSV drawn as the
/// time-domain sweep's is.
fn spectral(
    args: &SweepArgs,
    param: &str,
    values: &[f64],
    mut outputs: OutputFiles,
    (csv, meta_file, plots): (
        Option<crate::output::Slot>,
        Option<crate::output::Slot>,
        Vec<(crate::output::Slot, PathBuf)>,
    ),
) -> anyhow::Result<()> {
    use super::Usage;
    // What a stationary response has no use for is refused rather than ignored.
    let time_domain = [
        ("--seeds", args.seeds != 1),
        ("--seed", args.road.seed.is_some()),
        ("--distance", args.distance.is_some()),
        ("--duration", args.duration != 6.25),
        ("--dt", args.run.dt != 0.001),
        (
            "--method",
            fullcar::numerics::Method::from(args.run.method) != fullcar::numerics::Method::Exact,
        ),
        ("--outputs", args.outputs != ["all"]),
        ("--window", args.comfort.window.is_some()),
    ];
    if let Some((flag, _)) = time_domain.iter().find(|(_, given)| *given) {
        return Err(Usage(format!(
            "{flag} is for time-domain runs; --spectral is the stationary response, with no seed, length, step or output groups"
        ))
        .into());
    }
    // The random road by default: the stationary response is of one.
    let road = super::RoadArgs {
        road: args.road.road.clone().or_else(|| {
            (args.road.road_file.is_none() && args.road.road_csv.is_none())
                .then(|| "iso8608".to_string())
        }),
        road_file: args.road.road_file.clone(),
        road_csv: args.road.road_csv.clone(),
        seed: None,
    };
    let spec = road.spec(&args.run.road_set)?;
    let Some((spectrum, road_words)) =
        fullcar::analysis::RoadSpectrum::of_road(&spec).map_err(fullcar::Error::from)?
    else {
        return Err(Usage(format!(
            "--spectral is for a random road (--road iso8608, or a measured profile by --road-csv), not --road {}",
            spec.name()
        ))
        .into());
    };
    let vehicle = args.model.vehicle()?;
    // Refused unless linear; the sweep builds each value's own linear model.
    match fullcar::analysis::spectral_model(&vehicle, args.run.model.into()) {
        Err(fullcar::analysis::SpectralError::NotLinear(parts)) => {
            return Err(Usage(format!(
                "--spectral is the linear car's response, and this one has {}: sweep it in the time domain on long roads with --seeds instead",
                parts.join(", ")
            ))
            .into());
        }
        Err(other) => return Err(fullcar::Error::from(other).into()),
        Ok(_) => {}
    }
    super::warn_on_track_width(&spec, &vehicle.params);
    let spectral_settings = fullcar::analysis::SpectralSettings {
        comfort: args.comfort.settings(),
        ..fullcar::analysis::SpectralSettings::new(args.speed, spectrum)
    };
    let start = Instant::now();
    let results = fullcar::analysis::spectral_sweep(
        &vehicle,
        args.run.model.into(),
        param,
        values,
        &spectral_settings,
    )?;
    let elapsed = start.elapsed().as_secs_f64();
    let mut header = vec![param.to_string()];
    header.extend(results[0].columns.iter().map(|(n, _)| n.clone()));
    let mut table = Vec::new();
    {
        let mut writer = csv::Writer::from_writer(&mut table);
        writer.write_record(&header)?;
        for (v, r) in values.iter().zip(&results) {
            let mut row = vec![*v];
            row.extend(r.columns.iter().map(|(_, x)| *x));
            writer.serialize(row).map_err(std::io::Error::other)?;
        }
        writer.flush()?;
    }
    if let Some(slot) = csv {
        outputs.write(slot, |out| out.write_all(&table))?;
    }
    if let Some(slot) = meta_file {
        let meta = RunMetadata {
            command: command_line(),
            road: spec.name().into(),
            road_file: fullcar::config::road_to_toml(
                &spec,
                road.profile_path(&args.run.road_set).as_deref(),
            ),
            speed: args.speed,
            duration: None,
            dt: f64::NAN,
            method: "spectral (the stationary response; adaptive Gauss-Kronrod in ln f)".into(),
            model: fullcar::model::ModelVariant::from(args.run.model).to_string(),
            vehicle: vehicle.clone(),
            columns: header.clone(),
        };
        outputs.write(slot, |out| out.write_all(metadata_json(&meta).as_bytes()))?;
    }
    if !plots.is_empty() {
        let text = String::from_utf8_lossy(&table);
        let table =
            Table::from_csv(&text).map_err(|e| anyhow::anyhow!("the sweep's table: {e}"))?;
        let (titles, panels) = sweep_panels(&table.header);
        let request = PlotRequest {
            x: Some(param.to_string()),
            panels,
            titles,
            title: format!("Spectral sweep of {param}: {road_words}"),
            ..PlotRequest::default()
        };
        let figure = table_figure(&table, &request)
            .map_err(|e| anyhow::anyhow!("the sweep's figure: {e}"))?;
        for (slot, _) in &plots {
            save_figure(&figure, &mut outputs, *slot)?;
        }
    }
    let mut out = super::report(&outputs);
    outputs.commit()?;
    writeln!(
        out,
        "fullcar sweep --spectral: {param} over {} values ({} to {}), the stationary response on {road_words}, in {:.3} s",
        values.len(),
        values[0],
        values[values.len() - 1],
        elapsed
    )?;
    let worst = results
        .iter()
        .flat_map(|r| r.errors.iter().copied())
        .fold(0.0, f64::max);
    for name in ["a_wz_rms", "a_v", "tyre_load_rms_w1", "deflection_rms_w1"] {
        let unit = fullcar::analysis::column_unit(name).unwrap_or("");
        let (k, largest) = results
            .iter()
            .enumerate()
            .map(|(k, r)| (k, r.get(name).unwrap_or(f64::NAN)))
            .fold((0, f64::NEG_INFINITY), |best, next| {
                if next.1 > best.1 { next } else { best }
            });
        writeln!(
            out,
            "  largest {name} = {} at {param} = {}",
            crate::output::quantity(largest, unit),
            values[k]
        )?;
    }
    writeln!(
        out,
        "  every variance to a relative error estimate of {}",
        fullcar::Num(fullcar::significant(worst, 2))
    )?;
    if let Some(path) = &args.out {
        writeln!(out, "results written to {}", super::shown(path))?;
    }
    for (_, path) in &plots {
        writeln!(out, "figure written to {}", super::shown(path))?;
    }
    Ok(())
}
