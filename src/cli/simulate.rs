//! `fullcar simulate`: one run over the paper's sine road.

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use fullcar::analysis::peaks;
use fullcar::io::{parse_assignment, peaks_table, write_atomically, write_trajectory_csv};
use fullcar::model::FullCar;
use fullcar::numerics::{Method, RunSettings, simulate};
use fullcar::road::PaperSine;

use super::ModelArgs;

pub const EXAMPLES: &str = "Examples:
  fullcar simulate --out run.csv                    # the paper's run: 20 m/s, 6.25 s, dt = 1 ms
  fullcar simulate --set m_c=500 --speed 10 --out light.csv
  fullcar simulate --method euler --dt 0.001        # the paper's forward Euler, for comparison
  fullcar simulate --road-set amplitude=0.05 --road-set lambda=2.5";

/// The discretisation methods, as the command line names them.
#[derive(Debug, Clone, Copy, ValueEnum)]
enum MethodArg {
    /// First-order hold from one matrix exponential: exact for the sampled road.
    Exact,
    /// Forward Euler, as the paper; first order and only conditionally stable.
    Euler,
    /// Classic fourth-order Runge-Kutta.
    Rk4,
}

impl From<MethodArg> for Method {
    fn from(method: MethodArg) -> Self {
        match method {
            MethodArg::Exact => Method::Exact,
            MethodArg::Euler => Method::Euler,
            MethodArg::Rk4 => Method::Rk4,
        }
    }
}

#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Constant speed v, m/s.
    #[arg(
        long,
        default_value_t = 20.0,
        value_name = "M_PER_S",
        allow_negative_numbers = true
    )]
    speed: f64,
    /// Duration of the run, s; a whole number of steps of --dt.
    #[arg(
        long,
        default_value_t = 6.25,
        value_name = "S",
        allow_negative_numbers = true
    )]
    duration: f64,
    /// Step and sample interval, s.
    #[arg(
        long,
        default_value_t = 0.001,
        value_name = "S",
        allow_negative_numbers = true
    )]
    dt: f64,
    /// Discretisation method.
    #[arg(long, value_enum, default_value_t = MethodArg::Exact)]
    method: MethodArg,
    /// Change a setting of the sine road (eq. 20): amplitude, lambda (half-wavelength),
    /// length, s_1..s_4 (wheel lags); m, repeatable.
    #[arg(long = "road-set", value_name = "KEY=VALUE")]
    road_set: Vec<String>,
    /// Write the time history here as CSV (t, x, r_1..r_4, then q, q_dot, q_ddot of each
    /// coordinate); written whole or not at all.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

pub fn run(args: &SimulateArgs) -> anyhow::Result<()> {
    let params = args.model.params()?;
    let car = FullCar::new(&params).map_err(fullcar::Error::from)?;
    let mut road = PaperSine::for_car(&params);
    for text in &args.road_set {
        let (name, value) = parse_assignment(text, "--road-set")?;
        road.set(&name, value).map_err(fullcar::Error::from)?;
    }
    road.validate().map_err(fullcar::Error::from)?;
    let settings = RunSettings {
        speed: args.speed,
        duration: args.duration,
        dt: args.dt,
        method: args.method.into(),
    };
    let trajectory = simulate(&car, &road, &settings).map_err(fullcar::Error::from)?;
    if let Some(path) = &args.out {
        write_atomically(path, |out| write_trajectory_csv(out, &trajectory))
            .map_err(fullcar::Error::from)?;
    }

    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "fullcar simulate: {} method, dt = {} s, {} samples; {} m/s for {} s ({} m); \
         m_c = {} kg, h = {} m (h is our assumption, not in Table 1)",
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
    if let Some(path) = &args.out {
        writeln!(out, "time history written to {}", path.display())?;
    }
    Ok(())
}
