//! `fullcar simulate`: one run over the paper's sine road.

use std::io::Write;
use std::path::PathBuf;

use crate::output::{
    OutputFiles, RunMetadata, command_line, describe_nonlinear, metadata_json, metrics_json,
    metrics_text, peaks_table, road_name, run_figure, save_figure, write_trajectory_csv,
};
use clap::Args;
use fullcar::analysis::{TimeHistory, peaks};
use fullcar::model::FullCar;
use fullcar::numerics::{RunSettings, trajectory_bytes};

use super::{ComfortArgs, ModelArgs, RoadArgs, RunArgs, shown};

pub const EXAMPLES: &str = "Examples:
  fullcar simulate --out run.csv                    # the paper's run: 20 m/s, 6.25 s, dt = 1 ms
  fullcar simulate --set m_c=500 --speed 10 --out light.csv
  fullcar simulate --method euler --dt 0.001        # the paper's forward Euler, for comparison
  fullcar simulate --road-set amplitude=0.05 --road-set lambda=2.5
  fullcar simulate --road bump --road-set height=0.08 --road-set side=left --speed 5
  fullcar simulate --road iso8608 --road-set class=D --seed 7 --duration 10
  fullcar simulate --contact unilateral --plot run   # run.png, run.svg: the time history drawn";

#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    run: RunArgs,
    #[command(flatten)]
    comfort: ComfortArgs,
    #[command(flatten)]
    road: RoadArgs,
    /// Constant speed v, m/s.
    #[arg(
        long,
        default_value_t = 20.0,
        value_name = "M_PER_S",
        allow_hyphen_values = true
    )]
    speed: f64,
    /// Duration of the run, s; a whole number of steps of --dt.
    #[arg(
        long,
        default_value_t = 6.25,
        value_name = "S",
        allow_hyphen_values = true
    )]
    duration: f64,
    /// Write the comfort, road-holding and working-space metrics here as JSON (with the run's
    /// metadata under `run`).
    #[arg(long, value_name = "FILE")]
    metrics: Option<PathBuf>,
    /// Write what the run was made from (version, command, road, step, every parameter) here as
    /// JSON, beside a CSV that has no room for it.
    #[arg(long, value_name = "FILE")]
    meta: Option<PathBuf>,
    /// Write the time history here as CSV (t, x, r_1..r_4, then q, q_dot, q_ddot of each
    /// coordinate, a_wz, a_wy, tyre_load_w1..4, tyre_force_w1..4); written whole or not at all;
    /// `-` for standard output.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Draw the time history to STEM.png and STEM.svg: the seat's accelerations, the seat's
    /// and the body's vertical displacement with the road, the tyre loads, pitch and roll.
    #[arg(long, value_name = "STEM")]
    plot: Option<PathBuf>,
    /// With --plot: these columns of the time history instead, comma-separated, one panel
    /// each time it is given (up to four), as `fullcar plot --y` draws them.
    #[arg(long, value_name = "COLUMN,…", requires = "plot")]
    plot_signals: Vec<String>,
}

pub fn run(args: &SimulateArgs) -> anyhow::Result<()> {
    // Every output checked before any work: none may be an input or another output.
    let mut outputs = OutputFiles::new();
    args.model.declare_inputs(&mut outputs);
    args.road.declare_inputs(&args.run.road_set, &mut outputs);
    let csv = outputs.add_optional("--out", args.out.as_ref())?;
    let json = outputs.add_optional("--metrics", args.metrics.as_ref())?;
    let meta_file = outputs.add_optional("--meta", args.meta.as_ref())?;
    let plots = outputs.add_plots("--plot", args.plot.as_ref())?;
    let vehicle = args.model.vehicle()?;
    let params = vehicle.params.clone();
    let variant = args.run.model.into();
    let settings = RunSettings {
        speed: args.speed,
        duration: args.duration,
        dt: args.run.dt,
        method: args.run.method.into(),
    };
    // The run's own settings first: a bad speed is named as the speed, not as the road it would
    // need.
    settings.steps().map_err(fullcar::Error::from)?;
    let spec = args.road.spec(&args.run.road_set)?;

    // The whole history is held (about 380 bytes a sample): refuse what the machine cannot hold.
    let steps = settings.steps().map_err(fullcar::Error::from)?;
    let passive = FullCar::with_variant(&params, variant).map_err(fullcar::Error::from)?;
    let elements = vehicle
        .nonlinear
        .elements(&passive, &passive.static_tyre_loads())
        .len();
    super::check_memory(trajectory_bytes(steps + 1, elements), "the time history")?;
    let fullcar::analysis::Run {
        car,
        trajectory,
        summary: metrics,
        actuators,
        warnings,
    } = fullcar::analysis::run(
        &vehicle,
        variant,
        &spec,
        &settings,
        &args.comfort.settings(),
    )
    .map_err(fullcar::Error::from)?;
    // After the run: a refused setting is the one line said.
    for warning in &warnings {
        super::print_warning(warning);
    }
    if let Some(slot) = csv {
        let history = TimeHistory::new(&car, &trajectory);
        outputs.write(slot, |out| write_trajectory_csv(out, &history))?;
    }
    if !plots.is_empty() {
        let history = TimeHistory::new(&car, &trajectory);
        let title = format!(
            "One run: {}, {} m/s, {}",
            road_name(&spec),
            fullcar::significant(settings.speed, 4),
            describe_nonlinear(&vehicle.nonlinear)
        );
        let figure = if args.plot_signals.is_empty() {
            run_figure(&history, &title, settings.speed)
        } else {
            signals_figure(&history, &args.plot_signals, title)?
        };
        for (slot, _) in plots {
            save_figure(&figure, &mut outputs, slot)?;
        }
    }
    let meta = RunMetadata {
        command: command_line(),
        road: spec.name().to_string(),
        road_file: fullcar::config::road_to_toml(
            &spec,
            args.road.profile_path(&args.run.road_set).as_deref(),
        ),
        speed: settings.speed,
        duration: Some(settings.duration),
        dt: settings.dt,
        method: settings.method.to_string(),
        model: car.variant().to_string(),
        vehicle: vehicle.clone(),
        columns: TimeHistory::new(&car, &trajectory).columns(),
    };
    if let Some(slot) = json {
        outputs.write(slot, |out| {
            out.write_all(
                metrics_json(&metrics, &vehicle.nonlinear, actuators.as_ref(), &meta).as_bytes(),
            )
        })?;
    }
    if let Some(slot) = meta_file {
        outputs.write(slot, |out| out.write_all(metadata_json(&meta).as_bytes()))?;
    }
    let mut out = super::report(&outputs);
    outputs.commit()?;

    writeln!(
        out,
        "fullcar simulate: {} road, {} model with {}, {} method, dt = {} s, {} samples; {} m/s for {} s ({} m); \
         m_c = {} kg, h = {} m (h is our assumption, not in Table 1)",
        spec.name(),
        car.variant(),
        describe_nonlinear(&vehicle.nonlinear),
        settings.method,
        settings.dt,
        trajectory.len(),
        settings.speed,
        settings.duration,
        settings.speed * settings.duration,
        params.m_c,
        params.h,
    )?;
    out.write_all(peaks_table(&peaks(&trajectory)).as_bytes())?;
    out.write_all(metrics_text(&metrics, &vehicle.nonlinear).as_bytes())?;
    if let Some(actuators) = &actuators {
        out.write_all(crate::output::actuators_text(actuators, &vehicle.nonlinear).as_bytes())?;
    }
    if !trajectory.elements.is_empty() {
        writeln!(
            out,
            "{} (tyres leaving or meeting the road, stops engaging, dampers turning, valves switching), {}",
            match trajectory.events {
                1 => "1 event".to_string(),
                n => format!("{n} events"),
            },
            match trajectory.modes {
                1 => "1 set of active segments".to_string(),
                n => format!("{n} distinct sets of active segments"),
            }
        )?;
    }
    if let Some(path) = &args.out {
        writeln!(out, "time history written to {}", shown(path))?;
    }
    if let Some(path) = &args.metrics {
        writeln!(out, "metrics written to {}", shown(path))?;
    }
    if let Some(path) = &args.meta {
        writeln!(out, "metadata written to {}", shown(path))?;
    }
    if let Some(stem) = &args.plot {
        writeln!(
            out,
            "figure written to {} and {}",
            shown(&stem.with_extension("png")),
            shown(&stem.with_extension("svg"))
        )?;
    }
    Ok(())
}

/// The time history's columns `signals` asks for (one panel per flag), drawn against time as
/// `fullcar plot` draws a CSV's.
fn signals_figure(
    history: &TimeHistory,
    signals: &[String],
    title: String,
) -> anyhow::Result<crate::output::Figure> {
    let header = history.columns();
    let mut columns = vec![Vec::with_capacity(history.len()); header.len()];
    let mut row = Vec::new();
    for k in 0..history.len() {
        history.row(k, &mut row);
        for (column, value) in columns.iter_mut().zip(&row) {
            column.push(*value);
        }
    }
    let table = crate::output::Table {
        numeric: vec![true; header.len()],
        header,
        columns,
    };
    let request = crate::output::PlotRequest {
        x: Some("t".into()),
        panels: signals
            .iter()
            .map(|list| list.split(',').map(|c| c.trim().to_string()).collect())
            .collect(),
        title,
        ..crate::output::PlotRequest::default()
    };
    crate::output::table_figure(&table, &request)
        .map_err(|e| super::Usage(format!("--plot-signals: {e}")).into())
}
