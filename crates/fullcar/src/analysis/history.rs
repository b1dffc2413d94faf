//! A run's time history as named columns: what the command line writes as CSV and the Python
//! binding returns as a DataFrame.

use crate::model::{Coordinate, FullCar, N_DOF, N_WHEELS};
use crate::numerics::{Row, Signal, System, Trajectory};

/// The time history of a recorded run, one row per sample.
///
/// Columns: `t, x, r_1..r_4`, then `<q>, <q>_dot, <q>_ddot` for each coordinate of eq. 5, then
/// the ISO 2631-1 weighted seat accelerations `a_wz, a_wy` (m/s²) and the dynamic tyre loads
/// `tyre_load_1..4` (N, positive when the tyre is compressed more than at rest). SI units and
/// radians.
#[derive(Clone, Debug)]
pub struct TimeHistory<'a> {
    trajectory: &'a Trajectory,
    tyre_loads: Vec<Row>,
}

impl<'a> TimeHistory<'a> {
    /// The time history of `trajectory`, a run of `car`.
    pub fn new(car: &FullCar, trajectory: &'a Trajectory) -> Self {
        let system = System::new(car, &[]);
        let tyre_loads = (0..N_WHEELS)
            .map(|w| system.row(&Signal::TyreLoad(w)).unwrap_or_default())
            .collect();
        Self {
            trajectory,
            tyre_loads,
        }
    }

    /// The column names, in order.
    pub fn header() -> Vec<String> {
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

    /// Number of rows (samples).
    pub fn len(&self) -> usize {
        self.trajectory.len()
    }

    /// `true` when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.trajectory.is_empty()
    }

    /// Row `k` into `row` (cleared first), in the order of [`TimeHistory::header`].
    pub fn row(&self, k: usize, row: &mut Vec<f64>) {
        let run = self.trajectory;
        let (x, u, a) = (&run.states[k], &run.inputs[k], &run.accelerations[k]);
        row.clear();
        row.extend([run.time(k), run.distance(k)]);
        row.extend(u.iter());
        for i in 0..N_DOF {
            row.extend([x[i], x[N_DOF + i], a[i]]);
        }
        row.extend(run.weighted[k]);
        for load in &self.tyre_loads {
            row.push(load.eval(u.as_slice(), x.as_slice(), &[]));
        }
    }
}
