//! The command line: flags parsed by clap, validated into the library's settings, then run.

mod params;
mod simulate;

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use fullcar::io::{parse_assignment, read_params_file};
use fullcar::model::Params;

/// Ride dynamics of a 14-DOF full car with a passenger seat, simulated exactly.
#[derive(Debug, Parser)]
#[command(name = "fullcar", version, about, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Drive the car over the paper's sine road and write the time history.
    #[command(after_help = simulate::EXAMPLES)]
    Simulate(simulate::SimulateArgs),
    /// Print the parameters in force, as TOML that `--config` loads back unchanged.
    #[command(after_help = params::EXAMPLES)]
    Params(params::ParamsArgs),
}

/// The options that choose the car: a parameter file and single overrides.
#[derive(Debug, Args)]
pub struct ModelArgs {
    /// TOML file of parameters (names as in `fullcar params`); unlisted ones keep Table 1 values.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Override one parameter, or a group of four wheels (k_wz, k_wy, c_wz, c_wy, k_r);
    /// repeatable, applied after --config. SI units.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
}

impl ModelArgs {
    /// The parameters: Table 1, then the file, then each `--set` in order; not yet validated.
    fn params(&self) -> Result<Params, fullcar::Error> {
        let mut params = match &self.config {
            Some(path) => read_params_file(path)?,
            None => Params::default(),
        };
        for text in &self.set {
            let (name, value) = parse_assignment(text, "--set")?;
            params
                .set(&name, value)
                .map_err(|source| fullcar::io::ConfigError::Param {
                    origin: "--set".to_string(),
                    source,
                })?;
        }
        Ok(params)
    }
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Simulate(args) => simulate::run(&args),
        Command::Params(args) => params::run(&args),
    }
}
