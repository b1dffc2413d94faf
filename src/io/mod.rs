//! Input and output: parameter files, CSV time histories, tables, and safe file writing.
//!
//! Nothing here computes a response; it reads settings in and writes results out.

mod atomic;
mod config;
mod csv_out;
mod equations;
mod figure;
mod frf_out;
mod metrics_out;
mod modes_out;
mod paper_figures;
mod report;
mod road_in;
mod table;

pub use atomic::{OutputError, StagedDirectory, write_atomically};
pub use config::{
    ConfigError, params_from_toml, params_to_toml, parse_assignment, read_params_file,
};
pub use csv_out::{
    sweep_header, sweep_row, trajectory_header, write_sweep_csv, write_sweep_spread_csv,
    write_trajectory_csv,
};
pub use equations::{EquationFormat, equation_line, equations_document};
pub use figure::{
    FIGURE_SIZE, Figure, Panel, Series, Threshold, draw_figure, register_embedded_font, render_png,
    render_svg, save_figure, write_figure_csv,
};
pub use frf_out::{frf_figure, speed_response_figure};
pub use metrics_out::{metric_columns, metrics_json, metrics_text};
pub use modes_out::{ModeRow, mode_rows, modes_csv, modes_json, modes_table};
pub use paper_figures::{comfort_figure, paper_figures};
pub use report::summary_markdown;
pub use road_in::{read_profile_csv, read_road_file};
pub use table::peaks_table;
