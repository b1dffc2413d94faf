//! Input: parameter files (TOML), `NAME=VALUE` overrides, road files and measured profiles.
//!
//! This is the layer that reads what a user wrote; nothing below it opens a file.

mod params;
mod roads;

pub use params::{
    ConfigError, params_from_toml, params_to_toml, parse_assignment, read_params_file,
};
pub use roads::{read_profile_csv, read_road_file};
