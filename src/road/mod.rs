//! Physics: road profiles, the input that drives the car.
//!
//! A road is anything that gives the heights under the four wheels once the car has travelled
//! a distance `x`. The paper's sine (eq. 20) is the first profile; bumps, random ISO 8608 roads
//! and measured profiles implement the same trait.

mod paper_sine;

pub use paper_sine::{PaperSine, SETTINGS as PAPER_SINE_SETTINGS};

/// A road profile as the four wheels meet it.
pub trait Road: Send + Sync {
    /// Road heights `r_1..r_4` (m) under wheels 1 to 4 (right front, left front, right rear,
    /// left rear) when the car has travelled `x` metres from where the run starts (`x = v·t`).
    fn heights(&self, x: f64) -> [f64; 4];
}

/// Why a road could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RoadError {
    /// The road has no setting of that name.
    #[error("unknown road setting `{name}`: the paper's sine road has {allowed}")]
    Unknown {
        /// The name given.
        name: String,
        /// The settings the road has.
        allowed: String,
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
