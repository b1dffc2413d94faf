//! The time-history CSV of `fullcar simulate` and the peaks CSV of `fullcar sweep`.

use std::io::Write;

use super::metrics_out::metric_columns;
use fullcar::analysis::{Metrics, RunSummary};
use fullcar::model::{Coordinate, N_DOF, N_WHEELS};
use fullcar::numerics::Trajectory;

/// The columns: `t,x,r_1..r_4`, then `<q>,<q>_dot,<q>_ddot` for each coordinate of eq. 5,
/// then the ISO 2631-1 weighted seat accelerations `a_wz,a_wy` and the dynamic tyre loads
/// `tyre_load_1..4` (N, positive when the tyre is compressed more than at rest).
pub fn trajectory_header() -> Vec<String> {
    let mut header = vec!["t".to_string(), "x".to_string()];
    header.extend((1..=N_WHEELS).map(|i| format!("r_{i}")));
    for q in Coordinate::ALL {
        let name = q.name();
        header.extend([
            name.to_string(),
            format!("{name}_dot"),
            format!("{name}_ddot"),
        ]);
    }
    header.extend(["a_wz", "a_wy"].map(String::from));
    header.extend((1..=N_WHEELS).map(|i| format!("tyre_load_{i}")));
    header
}

/// Writes one row per sample, SI units and radians, floats in shortest round-trip form; the
/// dynamic tyre loads `k_ri (r_i − r_wiz)` use the tyre stiffnesses `k_r` (N/m).
pub fn write_trajectory_csv(
    out: &mut dyn Write,
    trajectory: &Trajectory,
    k_r: [f64; N_WHEELS],
) -> std::io::Result<()> {
    let mut writer = csv::Writer::from_writer(out);
    writer.write_record(trajectory_header())?;
    let mut row = Vec::with_capacity(2 + N_WHEELS + 3 * N_DOF);
    for k in 0..trajectory.len() {
        let (x, u, a) = (
            &trajectory.states[k],
            &trajectory.inputs[k],
            &trajectory.accelerations[k],
        );
        row.clear();
        row.extend([trajectory.time(k), trajectory.distance(k)]);
        row.extend(u.iter());
        for i in 0..N_DOF {
            row.extend([x[i], x[N_DOF + i], a[i]]);
        }
        row.extend(trajectory.weighted[k]);
        for (w, q) in Coordinate::WHEEL_Z.iter().enumerate() {
            row.push(k_r[w] * (u[w] - x[q.index()]));
        }
        writer
            .serialize(row.as_slice())
            .map_err(std::io::Error::other)?;
    }
    writer.flush()
}

/// The columns of a sweep: the swept name, then `max_abs_<q>` and `max_abs_<q>_ddot` for each
/// coordinate of eq. 5, then the comfort, road-holding and working-space metrics.
pub fn sweep_header(name: &str) -> Vec<String> {
    let mut header = vec![name.to_string()];
    for q in Coordinate::ALL {
        let q = q.name();
        header.extend([format!("max_abs_{q}"), format!("max_abs_{q}_ddot")]);
    }
    header.extend(
        metric_columns(&Metrics::default())
            .into_iter()
            .map(|(name, _)| name),
    );
    header
}

/// The numbers of one sweep row after the swept value: the peaks, then the metrics.
pub fn sweep_row(summary: &RunSummary) -> Vec<f64> {
    let peak = &summary.stats.peaks;
    let mut row: Vec<f64> = (0..N_DOF)
        .flat_map(|i| [peak.displacement[i], peak.acceleration[i]])
        .collect();
    row.extend(metric_columns(&summary.metrics).into_iter().map(|(_, v)| v));
    row
}

/// Writes a sweep over several random roads: the swept name, then `<column>_mean` and
/// `<column>_std` for every column of a single sweep.
pub fn write_sweep_spread_csv(
    out: &mut dyn Write,
    name: &str,
    values: &[f64],
    means: &[Vec<f64>],
    spreads: &[Vec<f64>],
) -> std::io::Result<()> {
    let mut writer = csv::Writer::from_writer(out);
    let mut header = vec![name.to_string()];
    for column in sweep_header(name).into_iter().skip(1) {
        header.extend([format!("{column}_mean"), format!("{column}_std")]);
    }
    writer.write_record(&header)?;
    for ((value, mean), spread) in values.iter().zip(means).zip(spreads) {
        let mut row = vec![*value];
        for (m, s) in mean.iter().zip(spread) {
            row.extend([*m, *s]);
        }
        writer
            .serialize(row.as_slice())
            .map_err(std::io::Error::other)?;
    }
    writer.flush()
}

/// Writes one row per swept value.
pub fn write_sweep_csv(
    out: &mut dyn Write,
    name: &str,
    values: &[f64],
    summaries: &[RunSummary],
) -> std::io::Result<()> {
    let mut writer = csv::Writer::from_writer(out);
    writer.write_record(sweep_header(name))?;
    for (value, summary) in values.iter().zip(summaries) {
        let mut row = vec![*value];
        row.extend(sweep_row(summary));
        writer
            .serialize(row.as_slice())
            .map_err(std::io::Error::other)?;
    }
    writer.flush()
}
