//! A measured road: heights of the left and right tracks against distance, interpolated
//! linearly.

use std::sync::Arc;

use super::{Road, RoadError};

/// The samples of a measured profile, checked: at least two, all finite, distances strictly
/// increasing, as many heights on each track as distances.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    distance: Vec<f64>,
    right: Vec<f64>,
    left: Vec<f64>,
}

impl Profile {
    /// A profile from its samples (m). Errors name the 0-based sample.
    pub fn new(distance: Vec<f64>, right: Vec<f64>, left: Vec<f64>) -> Result<Self, RoadError> {
        if right.len() != distance.len() || left.len() != distance.len() {
            return Err(RoadError::ProfileLengths {
                distance: distance.len(),
                right: right.len(),
                left: left.len(),
            });
        }
        if distance.len() < 2 {
            return Err(RoadError::ProfileTooShort(distance.len()));
        }
        for sample in 0..distance.len() {
            let heights_ok = [right[sample], left[sample]]
                .iter()
                .all(|h| h.abs() <= super::MAX_HEIGHT);
            if !(distance[sample].abs() <= super::MAX_LENGTH && heights_ok) {
                return Err(RoadError::ProfileNotFinite { sample });
            }
            if sample > 0 && distance[sample] <= distance[sample - 1] {
                return Err(RoadError::ProfileNotIncreasing {
                    sample,
                    distance: distance[sample],
                    previous: distance[sample - 1],
                });
            }
        }
        Ok(Self {
            distance,
            right,
            left,
        })
    }

    /// Distances of the samples, m.
    pub fn distance(&self) -> &[f64] {
        &self.distance
    }

    /// Heights of the right track, m.
    pub fn right(&self) -> &[f64] {
        &self.right
    }

    /// Heights of the left track, m.
    pub fn left(&self) -> &[f64] {
        &self.left
    }

    /// The length the profile covers, from its first distance to its last, m.
    pub fn length(&self) -> f64 {
        self.distance[self.distance.len() - 1] - self.distance[0]
    }

    /// The right and left heights `s` metres after the profile's first distance, m; before it
    /// the first heights, beyond its end the last.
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

/// A measured profile under the car's wheels. The run starts at the profile's first distance;
/// beyond its last, the last heights hold.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    profile: Arc<Profile>,
    wheelbase: f64,
}

impl Measured {
    /// The profile under a car of wheelbase `a + b` (m): the rear wheels see it that much later.
    pub fn new(profile: Arc<Profile>, wheelbase: f64) -> Result<Self, RoadError> {
        if !(0.0..=super::MAX_LENGTH).contains(&wheelbase) {
            return Err(RoadError::Invalid {
                name: "wheelbase".into(),
                value: wheelbase,
                rule: "must be from 0 to 1e6 m",
            });
        }
        Ok(Self { profile, wheelbase })
    }

    /// The profile.
    pub fn profile(&self) -> &Profile {
        &self.profile
    }
}

impl Road for Measured {
    fn heights(&self, x: f64) -> [f64; 4] {
        let profile = &self.profile;
        let front = profile.tracks(x);
        let rear = if x < self.wheelbase {
            (profile.right[0], profile.left[0])
        } else {
            profile.tracks(x - self.wheelbase)
        };
        [front.0, front.1, rear.0, rear.1]
    }

    fn max_wavenumber(&self) -> Option<f64> {
        Some(1.0 / (2.0 * self.profile.smallest_spacing()))
    }
}
