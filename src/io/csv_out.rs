//! The time-history CSV of `fullcar simulate`.

use std::io::Write;

use crate::model::{Coordinate, N_DOF, N_WHEELS};
use crate::numerics::{MaxAbs, Trajectory};

/// The columns: `t,x,r_1..r_4`, then `<q>,<q>_dot,<q>_ddot` for each coordinate of eq. 5.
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
    header
}

/// Writes one row per sample, SI units and radians, floats in shortest round-trip form.
pub fn write_trajectory_csv(out: &mut dyn Write, trajectory: &Trajectory) -> std::io::Result<()> {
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
        writer
            .serialize(row.as_slice())
            .map_err(std::io::Error::other)?;
    }
    writer.flush()
}

/// The columns of a sweep: the swept name, then `max_abs_<q>` and `max_abs_<q>_ddot` for each
/// coordinate of eq. 5.
pub fn sweep_header(name: &str) -> Vec<String> {
    let mut header = vec![name.to_string()];
    for q in Coordinate::ALL {
        let q = q.name();
        header.extend([format!("max_abs_{q}"), format!("max_abs_{q}_ddot")]);
    }
    header
}

/// Writes one row per swept value.
pub fn write_sweep_csv(
    out: &mut dyn Write,
    name: &str,
    values: &[f64],
    peaks: &[MaxAbs],
) -> std::io::Result<()> {
    let mut writer = csv::Writer::from_writer(out);
    writer.write_record(sweep_header(name))?;
    let mut row = Vec::with_capacity(1 + 2 * N_DOF);
    for (value, peak) in values.iter().zip(peaks) {
        row.clear();
        row.push(*value);
        for i in 0..N_DOF {
            row.extend([peak.displacement[i], peak.acceleration[i]]);
        }
        writer
            .serialize(row.as_slice())
            .map_err(std::io::Error::other)?;
    }
    writer.flush()
}
