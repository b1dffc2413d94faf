//! The time-history CSV of `fullcar simulate`.

use std::io::Write;

use crate::model::{Coordinate, N_DOF, N_WHEELS};
use crate::numerics::Trajectory;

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
