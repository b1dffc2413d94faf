//! Output: CSV time histories and sweeps, JSON, tables, figures, the summary, and safe file writing.
//!
//! Nothing here computes a response; it reads settings in and writes results out.

mod bars;
mod csv_out;
mod equations;
mod figure;
mod files;
mod findings;
mod frf_out;
mod metrics_out;
mod modes_out;
mod numbers;
mod paper_figures;
mod plots;
mod report;
mod scatter;
mod table;

pub use bars::{BarChart, BarPanel, draw_bars, render_bars};
pub use csv_out::{
    sweep_header, sweep_row, write_sweep_csv, write_sweep_ensemble_csv, write_trajectory_csv,
};
pub use equations::{EquationFormat, equation_line, equations_document};
pub use figure::{
    Band, Corner, FIGURE_SIZE, Figure, Panel, PanelLayout, SecondaryX, Series, Threshold,
    draw_figure, figure_layouts, log_tick_label, register_embedded_font, render_png, render_svg,
    save_drawing, save_figure, tick_label, write_figure_csv,
};
pub use files::{OutputError, OutputFiles, SameFile, Slot, interrupts};
pub use findings::{counts_text, findings_json, ledger_json};
pub use frf_out::{frf_figure, speed_response_figure};
pub use metrics_out::{
    RunMetadata, actuators_text, command_line, describe_nonlinear, metadata_json, metadata_value,
    metrics_json, metrics_text, metrics_value, nonlinear_parts, shell_quote,
};
pub use modes_out::{
    ModeRow, matrices_csv, matrices_json, mode_rows, modes_csv, modes_json, modes_table,
};
pub use numbers::{clean, road_name};
pub use paper_figures::{comfort_figure, contact_figure, paper_figures, run_figure};
pub use plots::{PlotError, PlotRequest, Table, engineering, sweep_panels, table_figure};
pub use report::{Provenance, ResultFile, summary_markdown};
pub use scatter::{Group, Marker, Scatter, draw_scatter, render_scatter};
pub use table::{peaks_table, quantity};
