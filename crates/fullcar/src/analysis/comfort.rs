//! Comfort and road holding as engineers measure them: ISO 2631-1 weighted r.m.s., running
//! r.m.s. (MTVV), vibration dose value, crest factor and comfort band of the seat; dynamic tyre
//! loads against the static ones; suspension and seat working space.

use crate::model::{FullCar, N_WHEELS};
use crate::{Num, Setting, Vocabulary};

pub use crate::model::GRAVITY;

/// The crest factor above which ISO 2631-1 says the basic r.m.s. method may underestimate
/// the vibration (clause 6.2.1), so MTVV or VDV should be reported too.
pub const CREST_LIMIT: f64 = 9.0;

/// The running r.m.s. integration time of ISO 2631-1, s.
pub const ISO_WINDOW: f64 = 1.0;

/// How comfort is evaluated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComfortSettings {
    /// Multiplying factor `k_z` of the vertical axis for the total value (seat surface: 1).
    pub k_z: f64,
    /// Multiplying factor `k_y` of the lateral axis (seat surface: 1).
    pub k_y: f64,
    /// Integration time `τ` of the running r.m.s., s; `None` for ISO 2631-1's 1 s, or the
    /// whole run when that is shorter.
    pub window: Option<f64>,
}

impl Default for ComfortSettings {
    fn default() -> Self {
        Self {
            k_z: 1.0,
            k_y: 1.0,
            window: None,
        }
    }
}

/// Why comfort cannot be evaluated.
#[derive(Debug, Clone, PartialEq)]
pub enum ComfortError {
    /// A comfort factor is negative or not finite.
    BadFactor {
        /// [`Setting::KZ`] or [`Setting::KY`].
        setting: Setting,
        /// Its value.
        value: f64,
    },
    /// The running-r.m.s. window is not positive or longer than the run.
    BadWindow {
        /// The window, s.
        window: f64,
        /// The run's duration, s.
        duration: f64,
    },
    /// The running-r.m.s. window is shorter than one step.
    WindowBelowStep {
        /// The window, s.
        window: f64,
        /// The step, s.
        dt: f64,
    },
}

impl ComfortError {
    /// The error in one line, the settings named in `words`.
    pub fn describe(&self, words: &dyn Vocabulary) -> String {
        match self {
            ComfortError::BadFactor { setting, value } => format!(
                "{} is not allowed: a comfort factor must be finite and zero or more",
                words.assignment(*setting, &Num(*value))
            ),
            ComfortError::BadWindow { window, duration } => format!(
                "{} s is not allowed: it must be greater than zero and no longer than the run ({} s)",
                words.assignment(Setting::Window, &Num(*window)),
                Num(*duration)
            ),
            ComfortError::WindowBelowStep { window, dt } => format!(
                "{} s is not allowed: a running r.m.s. needs at least one step, {}",
                words.assignment(Setting::Window, &Num(*window)),
                words.assignment(Setting::Dt, &Num(*dt))
            ),
        }
    }
}

crate::words::display_with_plain_names!(ComfortError);

impl ComfortSettings {
    /// Checks the comfort factors, and gives the running-r.m.s. window in samples for a run of
    /// `duration` s at step `dt`: `τ / dt`, at least one sample.
    pub fn window_samples(&self, duration: f64, dt: f64) -> Result<usize, ComfortError> {
        for (setting, value) in [(Setting::KZ, self.k_z), (Setting::KY, self.k_y)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ComfortError::BadFactor { setting, value });
            }
        }
        let window = match self.window {
            None => ISO_WINDOW.min(duration),
            Some(window) => {
                if !(window.is_finite() && window > 0.0 && window <= duration * (1.0 + 1e-9)) {
                    return Err(ComfortError::BadWindow { window, duration });
                }
                // To rounding: a window of one step is allowed.
                if window < dt * (1.0 - 1e-9) {
                    return Err(ComfortError::WindowBelowStep { window, dt });
                }
                window
            }
        };
        Ok(((window / dt).round() as usize).max(1))
    }
}

/// The static tyre loads, N: see [`FullCar::static_tyre_loads`].
pub fn static_tyre_loads(car: &FullCar) -> [f64; N_WHEELS] {
    car.static_tyre_loads()
}

/// The comfort metrics of one weighted axis.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct AxisComfort {
    /// Weighted r.m.s. `a_w`, m/s².
    pub rms: f64,
    /// Maximum transient vibration value: the largest running r.m.s., m/s².
    pub mtvv: f64,
    /// Vibration dose value `(∫ a_w⁴ dt)^¼`, m/s^1.75.
    pub vdv: f64,
    /// Peak `|a_w|`, m/s².
    pub peak: f64,
    /// Crest factor `peak / rms`.
    pub crest: f64,
}

/// The seat's comfort over a run (ISO 2631-1): each weighted axis and the total value.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Comfort {
    /// Seat vertical (Wk).
    pub seat_z: AxisComfort,
    /// Seat lateral (Wd).
    pub seat_y: AxisComfort,
    /// Total value `a_v = √((k_z a_wz)² + (k_y a_wy)²)`, m/s².
    pub a_v: f64,
}

/// Road holding over a run: the dynamic tyre loads against the static ones.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct RoadHolding {
    /// Static tyre loads, N.
    pub static_loads: [f64; N_WHEELS],
    /// Largest `|dynamic load|` per wheel, N.
    pub peak_dynamic_load: [f64; N_WHEELS],
    /// R.m.s. of each wheel's dynamic tyre load over the run, N: road holding as ride studies
    /// judge it (a tyre's grip varies with its load).
    pub rms_dynamic_load: [f64; N_WHEELS],
    /// Largest unloading per wheel as a share of its static load (1 = the wheel leaves).
    pub unloading_ratio: [f64; N_WHEELS],
    /// The first wheel (0-based) to leave the road and when, s: with unilateral tyres the
    /// instant located on the exact flow, with linear ones the first sample at which its tyre
    /// would have to pull; `None` if none does.
    pub leaves_road: Option<(usize, f64)>,
    /// How long each wheel is in the air, s: with unilateral tyres from the lift-off and
    /// touch-down instants located on the exact flow; in the linear model how long its tyre
    /// pulls on the road, the crossings interpolated between samples.
    pub airborne: [f64; N_WHEELS],
    /// How many times each wheel leaves the road.
    pub lift_offs: [f64; N_WHEELS],
    /// When each wheel first leaves the road, s: located on the exact flow with unilateral
    /// tyres, interpolated between samples with linear ones.
    pub first_lift_off: [Option<f64>; N_WHEELS],
}

/// Working space over a run: how far each suspension corner and the seat deflect.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct WorkingSpace {
    /// `(peak, r.m.s.)` deflection of each suspension corner, then the seat vertical and
    /// lateral, m.
    pub deflections: [(f64, f64); N_DEFLECTIONS],
    /// How many times each corner meets its bump or rebound stop (0 without stops).
    pub stop_contacts: [f64; N_WHEELS],
    /// The largest force of each corner's stops, N (0 without stops).
    pub peak_stop_force: [f64; N_WHEELS],
    /// When each corner first meets a stop, s, located on the exact flow (`None` without
    /// stops or contact).
    pub first_stop_contact: [Option<f64>; N_WHEELS],
}

/// Number of deflections in [`WorkingSpace`]: four corners, the seat vertical and lateral.
pub const N_DEFLECTIONS: usize = 6;

/// The force elements whose deflections make the working space, by stiffness name, in order.
pub const DEFLECTION_ELEMENTS: [&str; N_DEFLECTIONS] =
    ["k_w1z", "k_w2z", "k_w3z", "k_w4z", "k_dz", "k_dy"];

/// The comfort reaction bands of ISO 2631-1 Annex C (public transport), m/s²: they overlap.
pub const COMFORT_BANDS: [(f64, f64, &str); 6] = [
    (0.0, 0.315, "not uncomfortable"),
    (0.315, 0.63, "a little uncomfortable"),
    (0.5, 1.0, "fairly uncomfortable"),
    (0.8, 1.6, "uncomfortable"),
    (1.25, 2.5, "very uncomfortable"),
    (2.0, f64::INFINITY, "extremely uncomfortable"),
];

/// The Annex C reaction for a total value, naming both bands where two overlap.
pub fn comfort_band(a_v: f64) -> String {
    let bands: Vec<&str> = COMFORT_BANDS
        .iter()
        .filter(|(lo, hi, _)| a_v >= *lo && a_v < *hi)
        .map(|(_, _, name)| *name)
        .collect();
    bands.join(" to ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_overlap_as_annex_c_says() {
        assert_eq!(comfort_band(0.2), "not uncomfortable");
        assert_eq!(
            comfort_band(0.55),
            "a little uncomfortable to fairly uncomfortable"
        );
        assert_eq!(comfort_band(1.3), "uncomfortable to very uncomfortable");
        assert_eq!(comfort_band(3.0), "extremely uncomfortable");
    }
}
