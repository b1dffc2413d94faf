//! Physics: road profiles, the input that drives the car.
//!
//! A road is anything that gives the heights under the four wheels once the car has travelled
//! a distance `x`. The paper's sine (eq. 20) is the first profile; bumps, random ISO 8608 roads
//! and measured profiles implement the same trait.

mod iso8608;
mod measured;
mod paper_sine;
mod profiles;
mod spec;

pub use iso8608::{Iso8608, Iso8608Settings, N0, class_gd_n0};
pub use measured::Measured;
pub use paper_sine::{PaperSine, SETTINGS as PAPER_SINE_SETTINGS};
pub use profiles::{BumpShape, Obstacle, ObstacleKind, Side};
pub use spec::{ProfileSamples, ROAD_NAMES, RoadSpec};

/// A road profile as the four wheels meet it.
pub trait Road: Send + Sync {
    /// Road heights `r_1..r_4` (m) under wheels 1 to 4 (right front, left front, right rear,
    /// left rear) when the car has travelled `x` metres from where the run starts (`x = v·t`).
    fn heights(&self, x: f64) -> [f64; 4];

    /// The highest wavenumber (cycles/m) the profile holds much content at, if known: a run
    /// resolves it only if its spatial sampling `v·dt` is below half a wavelength.
    fn max_wavenumber(&self) -> Option<f64> {
        None
    }
}

/// Why a road could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RoadError {
    /// The road has no setting of that name.
    #[error("unknown road setting `{name}`: this road has {allowed}")]
    Unknown {
        /// The name given.
        name: String,
        /// The settings the road has.
        allowed: String,
    },
    /// An ISO 8608 class outside A-H.
    #[error("road class `{0}` is not allowed: ISO 8608 classes are A to H")]
    BadClass(String),
    /// A measured profile cannot be used.
    #[error("measured road: {0}")]
    Measured(String),
    /// An unknown road name.
    #[error("unknown road `{name}`: use {allowed}")]
    UnknownRoad {
        /// The name given.
        name: String,
        /// The roads there are.
        allowed: String,
    },
    /// A setting's value is not a number or not one of the words allowed.
    #[error("road setting {name} = `{value}` is not allowed: {rule}")]
    BadValue {
        /// The setting.
        name: String,
        /// The text given.
        value: String,
        /// What is allowed.
        rule: String,
    },
    /// A setting's value is not allowed.
    #[error("road setting {name} = {value} is not allowed: {rule}")]
    Invalid {
        /// The setting.
        name: String,
        /// Its value.
        value: f64,
        /// What is allowed.
        rule: &'static str,
    },
}
