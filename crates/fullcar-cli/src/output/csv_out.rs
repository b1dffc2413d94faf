//! The time-history CSV of `fullcar simulate` and the CSV of `fullcar sweep`: tables the core
//! computed, written as they are.

use std::io::Write;

use fullcar::analysis::{Outputs, RunSummary, TimeHistory};

/// Writes one row per sample, floats in shortest round-trip form.
pub fn write_trajectory_csv(out: &mut dyn Write, history: &TimeHistory) -> std::io::Result<()> {
    let mut writer = csv::Writer::from_writer(out);
    writer.write_record(history.columns())?;
    let mut row = Vec::new();
    for k in 0..history.len() {
        history.row(k, &mut row);
        writer
            .serialize(row.as_slice())
            .map_err(std::io::Error::other)?;
    }
    writer.flush()
}

/// The columns of a sweep: the swept name, then the summary's columns for `outputs`.
pub fn sweep_header(name: &str, outputs: &Outputs) -> Vec<String> {
    let mut header = vec![name.to_string()];
    header.extend(outputs.column_names());
    header
}

/// The numbers of one sweep row after the swept value.
pub fn sweep_row(summary: &RunSummary) -> Vec<f64> {
    summary.columns().into_iter().map(|(_, v)| v).collect()
}

/// Writes a sweep over several random roads: the swept name, then every column's statistics
/// over the seeds (`fullcar::analysis::ensemble_columns`).
pub fn write_sweep_ensemble_csv(
    out: &mut dyn Write,
    header: &[String],
    values: &[f64],
    statistics: &[Vec<[f64; 3]>],
) -> std::io::Result<()> {
    let mut writer = csv::Writer::from_writer(out);
    writer.write_record(fullcar::analysis::ensemble_columns(
        &header[0],
        &header[1..],
    ))?;
    for (value, columns) in values.iter().zip(statistics) {
        let mut row = vec![*value];
        row.extend(columns.iter().flatten());
        writer
            .serialize(row.as_slice())
            .map_err(std::io::Error::other)?;
    }
    writer.flush()
}

/// Writes one row per swept value under `header` (from [`sweep_header`]).
pub fn write_sweep_csv(
    out: &mut dyn Write,
    header: &[String],
    values: &[f64],
    summaries: &[RunSummary],
) -> std::io::Result<()> {
    let mut writer = csv::Writer::from_writer(out);
    writer.write_record(header)?;
    for (value, summary) in values.iter().zip(summaries) {
        let mut row = vec![*value];
        row.extend(sweep_row(summary));
        writer
            .serialize(row.as_slice())
            .map_err(std::io::Error::other)?;
    }
    writer.flush()
}
