//! `fullcar optimise`: design parameters chosen to minimise a comfort or road-holding column
//! over operating speeds, subject to constraints.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use fullcar::analysis::{
    Constraint, OptimiseSettings, Outputs, Relation, RunLength, SweepBase, Variable, optimise,
};
use fullcar::model::Vehicle;

use super::{ComfortArgs, ModelArgs, RoadArgs, RunArgs, Usage};
use crate::output::OutputFiles;

pub const EXAMPLES: &str = "Examples:
  fullcar optimise --vary c_wz=500:4000 --minimise a_wz_rms --road iso8608 --out best.toml
  fullcar optimise --vary k_wz=15000:40000 --vary c_wz=500:4000 --vary k_dz=4000:16000 \\
      --minimise a_v --speeds 10,20,30 --constraint 'unloading_ratio_w3<0.8' --out best.toml
  fullcar optimise --vary c_wz=500:4000 --minimise vdv_z --contact unilateral \\
      --constraint 'airborne_w1<0.001' --constraint 'airborne_w3<0.001'
  fullcar simulate --config best.toml        # the optimum, run again";

#[derive(Debug, Args)]
pub struct OptimiseArgs {
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    run: RunArgs,
    #[command(flatten)]
    comfort: ComfortArgs,
    #[command(flatten)]
    road: RoadArgs,
    /// A parameter or group to vary, NAME=LO:HI (SI units); repeatable.
    #[arg(long, value_name = "NAME=LO:HI", required = true)]
    vary: Vec<String>,
    /// The sweep column to minimise, averaged over the operating speeds (a_wz_rms, a_v, vdv_z,
    /// max_abs_r_dz_ddot, tyre_load_peak_w1, …).
    #[arg(long, value_name = "COLUMN")]
    minimise: String,
    /// A constraint on a sweep column at every operating speed, 'COLUMN<LIMIT' or
    /// 'COLUMN>LIMIT'; repeatable.
    #[arg(long, value_name = "COLUMN<LIMIT")]
    constraint: Vec<String>,
    /// The operating speed, m/s.
    #[arg(
        long,
        default_value_t = 20.0,
        allow_hyphen_values = true,
        conflicts_with = "speeds"
    )]
    speed: f64,
    /// Several operating speeds instead, m/s: v1,v2,…
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    speeds: Vec<f64>,
    /// Duration of each run, s.
    #[arg(long, default_value_t = 6.25, allow_hyphen_values = true)]
    duration: f64,
    /// Particles of the swarm.
    #[arg(long, default_value_t = 16, value_parser = super::whole_usize_parser)]
    particles: usize,
    /// Iterations of the swarm.
    #[arg(long, default_value_t = 25, value_parser = super::whole_u64)]
    iterations: u64,
    /// Seed of the swarm's random numbers (the same seed, the same search).
    #[arg(long = "search-seed", default_value_t = 1, value_parser = super::whole_u64)]
    search_seed: u64,
    /// Write the optimised car here as a parameter file that `simulate --config` takes.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Write the convergence history here as CSV (iteration, best penalised cost).
    #[arg(long, value_name = "FILE")]
    history: Option<PathBuf>,
}

/// `NAME=LO:HI`.
fn variable(text: &str) -> Result<Variable, Usage> {
    let bad = || {
        Usage(format!(
            "--vary `{}` is not NAME=LO:HI with two numbers (--vary c_wz=500:4000)",
            text.chars().take(40).collect::<String>()
        ))
    };
    let (name, range) = text.split_once('=').ok_or_else(bad)?;
    let (lo, hi) = range.split_once(':').ok_or_else(bad)?;
    Ok(Variable {
        name: name.trim().to_string(),
        lo: lo.trim().parse().map_err(|_| bad())?,
        hi: hi.trim().parse().map_err(|_| bad())?,
    })
}

/// `COLUMN<LIMIT` or `COLUMN>LIMIT`.
fn constraint(text: &str) -> Result<Constraint, Usage> {
    let bad = || {
        Usage(format!(
            "--constraint `{}` is not COLUMN<LIMIT or COLUMN>LIMIT with a number (--constraint 'unloading_ratio_w3<0.8')",
            text.chars().take(40).collect::<String>()
        ))
    };
    let (column, limit, relation) = if let Some((c, l)) = text.split_once('<') {
        (c, l, Relation::Below)
    } else if let Some((c, l)) = text.split_once('>') {
        (c, l, Relation::Above)
    } else {
        return Err(bad());
    };
    let limit: f64 = limit.trim().parse().map_err(|_| bad())?;
    if !limit.is_finite() {
        return Err(bad());
    }
    Ok(Constraint {
        column: column.trim().to_string(),
        relation,
        limit,
    })
}

pub fn run(args: &OptimiseArgs) -> anyhow::Result<()> {
    let mut outputs = OutputFiles::new();
    args.model.declare_inputs(&mut outputs);
    args.road.declare_inputs(&mut outputs);
    let toml = outputs.add_optional("--out", args.out.as_ref())?;
    let history_file = outputs.add_optional("--history", args.history.as_ref())?;
    let variables = args
        .vary
        .iter()
        .map(|v| variable(v))
        .collect::<Result<Vec<_>, _>>()?;
    let constraints = args
        .constraint
        .iter()
        .map(|c| constraint(c))
        .collect::<Result<Vec<_>, _>>()?;
    let vehicle = args.model.vehicle()?;
    let speeds = if args.speeds.is_empty() {
        vec![args.speed]
    } else {
        args.speeds.clone()
    };
    let settings = OptimiseSettings {
        base: SweepBase {
            params: vehicle.params.clone(),
            nonlinear: vehicle.nonlinear.clone(),
            road: args.road.spec(&args.run.road_set)?,
            speed: speeds[0],
            length: RunLength::Duration(args.duration),
            dt: args.run.dt,
            method: args.run.method.into(),
            variant: args.run.model.into(),
            comfort: args.comfort.settings(),
            outputs: Outputs::default(),
        },
        speeds: speeds.clone(),
        variables,
        objective: args.minimise.clone(),
        constraints,
        particles: args.particles,
        iterations: args.iterations,
        seed: args.search_seed,
    };
    let start = Instant::now();
    let optimum = optimise(&settings).map_err(|e| match e {
        fullcar::analysis::OptimiseError::Sweep(s) => anyhow::Error::from(fullcar::Error::from(s)),
        other => anyhow::Error::from(Usage(other.to_string())),
    })?;
    let elapsed = start.elapsed().as_secs_f64();

    let best_vehicle = Vehicle {
        params: optimum.params.clone(),
        nonlinear: vehicle.nonlinear.clone(),
    };
    if let Some(slot) = toml {
        let mut text = format!(
            "# Optimised by {}\n# {} = {} averaged over {} m/s (Table-1 base car: {})\n",
            crate::output::command_line(),
            settings.objective,
            optimum.best.objective,
            speeds
                .iter()
                .map(|v| v.to_string())
                .collect::<Vec<_>>()
                .join(", "),
            optimum.base.objective
        );
        text.push_str(&fullcar::config::vehicle_to_toml(&best_vehicle));
        outputs.write(slot, |w| w.write_all(text.as_bytes()))?;
    }
    if let Some(slot) = history_file {
        outputs.write(slot, |w| {
            writeln!(w, "iteration,best_penalised_cost")?;
            for (k, cost) in optimum.history.iter().enumerate() {
                writeln!(w, "{k},{cost}")?;
            }
            Ok(())
        })?;
    }
    let mut out = super::report(&outputs);
    outputs.commit()?;
    writeln!(
        out,
        "fullcar optimise: {} over {} (at {} m/s), {} evaluations in {:.1} s ({:.1} a second); swarm of {}, {} iterations, seed {}",
        settings.objective,
        settings
            .variables
            .iter()
            .map(|v| format!("{} in [{}, {}]", v.name, v.lo, v.hi))
            .collect::<Vec<_>>()
            .join(", "),
        speeds
            .iter()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join(", "),
        optimum.evaluations,
        elapsed,
        optimum.evaluations as f64 / elapsed.max(1e-9),
        settings.particles,
        settings.iterations,
        settings.seed
    )?;
    for (v, (x, base)) in settings
        .variables
        .iter()
        .zip(optimum.best.x.iter().zip(&optimum.base.x))
    {
        writeln!(out, "  {:<12} {:>12.6}   (base car {base})", v.name, x)?;
    }
    let change = 100.0 * (optimum.best.objective / optimum.base.objective - 1.0);
    writeln!(
        out,
        "  {} = {:.6} against {:.6} for the base car: {:.1} % {}",
        settings.objective,
        optimum.best.objective,
        optimum.base.objective,
        change.abs(),
        if change <= 0.0 {
            "lower"
        } else {
            "higher (the base car breaks the constraints the optimum keeps, or none could be kept)"
        }
    )?;
    if !optimum.best.feasible() {
        writeln!(
            out,
            "  no design within the bounds met every constraint: the best found breaks the least"
        )?;
    }
    for (c, (value, margin)) in settings
        .constraints
        .iter()
        .zip(optimum.best.constrained.iter().zip(&optimum.best.margins))
    {
        let sign = match c.relation {
            Relation::Below => "<",
            Relation::Above => ">",
        };
        writeln!(
            out,
            "  constraint {}{sign}{}: worst {value:.6}, margin {margin:.6} ({})",
            c.column,
            c.limit,
            if *margin > 0.0 { "met" } else { "NOT met" }
        )?;
    }
    let shown: Vec<String> = optimum.history.iter().map(|c| format!("{c:.6}")).collect();
    writeln!(
        out,
        "  best penalised cost by iteration: {}",
        shown.join(" ")
    )?;
    if let Some(path) = &args.out {
        writeln!(out, "optimised car written to {}", super::shown(path))?;
    }
    Ok(())
}
