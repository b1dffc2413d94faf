//! Input and output: parameter files, CSV time histories, tables, and safe file writing.
//!
//! Nothing here computes a response; it reads settings in and writes results out.

mod atomic;
mod config;
mod csv_out;
mod table;

pub use atomic::{OutputError, write_atomically};
pub use config::{
    ConfigError, params_from_toml, params_to_toml, parse_assignment, read_params_file,
};
pub use csv_out::{sweep_header, trajectory_header, write_sweep_csv, write_trajectory_csv};
pub use table::peaks_table;
