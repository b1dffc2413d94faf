//! Peak absolute values of each response of a run.

use crate::model::{Coordinate, N_DOF};
use crate::numerics::Trajectory;

/// The largest absolute value of a signal and the time it occurs.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Peak {
    /// `max |y|` over the run, in the signal's unit.
    pub value: f64,
    /// The time of the first sample where it occurs, s.
    pub time: f64,
}

impl Peak {
    fn of(samples: impl Iterator<Item = f64>, dt: f64) -> Self {
        let mut peak = Peak::default();
        for (k, y) in samples.enumerate() {
            if y.abs() > peak.value {
                peak = Peak {
                    value: y.abs(),
                    time: k as f64 * dt,
                };
            }
        }
        peak
    }
}

/// The peaks of one coordinate's displacement, velocity and acceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResponsePeaks {
    /// The coordinate.
    pub coordinate: Coordinate,
    /// Peak of `q` (m or rad).
    pub displacement: Peak,
    /// Peak of `q̇` (m/s or rad/s).
    pub velocity: Peak,
    /// Peak of `q̈` (m/s² or rad/s²).
    pub acceleration: Peak,
}

/// The peaks of every coordinate, in the order of eq. 5.
pub fn peaks(trajectory: &Trajectory) -> Vec<ResponsePeaks> {
    let dt = trajectory.dt;
    Coordinate::ALL
        .iter()
        .map(|&coordinate| {
            let i = coordinate.index();
            ResponsePeaks {
                coordinate,
                displacement: Peak::of(trajectory.states.iter().map(|x| x[i]), dt),
                velocity: Peak::of(trajectory.states.iter().map(|x| x[N_DOF + i]), dt),
                acceleration: Peak::of(trajectory.accelerations.iter().map(|a| a[i]), dt),
            }
        })
        .collect()
}
