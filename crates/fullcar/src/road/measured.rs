//! A measured road: heights of the left and right tracks against distance, interpolated
//! linearly.

use super::{Road, RoadError};

/// A measured profile. The run starts at its first distance; beyond its last, the last heights
/// hold.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    distance: Vec<f64>,
    right: Vec<f64>,
    left: Vec<f64>,
    /// Wheelbase `a + b`, m: the rear wheels see the tracks this much later.
    pub wheelbase: f64,
}

impl Measured {
    /// A profile from its samples: distances strictly increasing, all values finite, at least
    /// two rows. Errors name the 1-based row.
    pub fn new(
        distance: Vec<f64>,
        right: Vec<f64>,
        left: Vec<f64>,
        wheelbase: f64,
    ) -> Result<Self, RoadError> {
        if distance.len() < 2 {
            return Err(RoadError::Measured(format!(
                "a measured profile needs at least two rows, found {}",
                distance.len()
            )));
        }
        for row in 0..distance.len() {
            if ![distance[row], right[row], left[row]]
                .iter()
                .all(|v| v.is_finite())
            {
                return Err(RoadError::Measured(format!(
                    "row {}: values must be finite numbers",
                    row + 1
                )));
            }
            if row > 0 && distance[row] <= distance[row - 1] {
                return Err(RoadError::Measured(format!(
                    "row {}: distance {} does not increase (previous {})",
                    row + 1,
                    distance[row],
                    distance[row - 1]
                )));
            }
        }
        Ok(Self {
            distance,
            right,
            left,
            wheelbase,
        })
    }

    /// The right and left heights `s` metres after the profile's first distance, m.
    pub fn tracks(&self, s: f64) -> (f64, f64) {
        let x = self.distance[0] + s.max(0.0);
        let last = self.distance.len() - 1;
        if x >= self.distance[last] {
            return (self.right[last], self.left[last]);
        }
        let j = self
            .distance
            .partition_point(|&d| d <= x)
            .saturating_sub(1)
            .min(last - 1);
        let t = (x - self.distance[j]) / (self.distance[j + 1] - self.distance[j]);
        let at = |v: &[f64]| v[j] + t * (v[j + 1] - v[j]);
        (at(&self.right), at(&self.left))
    }

    /// The smallest spacing of the samples, m.
    pub fn smallest_spacing(&self) -> f64 {
        self.distance
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min)
    }
}

impl Road for Measured {
    fn heights(&self, x: f64) -> [f64; 4] {
        let front = self.tracks(x);
        let rear = if x < self.wheelbase {
            (self.right[0], self.left[0])
        } else {
            self.tracks(x - self.wheelbase)
        };
        [front.0, front.1, rear.0, rear.1]
    }

    fn max_wavenumber(&self) -> Option<f64> {
        Some(1.0 / (2.0 * self.smallest_spacing()))
    }
}
