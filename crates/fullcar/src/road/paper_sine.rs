//! The paper's sine road, eq. 20.

use super::{Road, RoadError};
use crate::model::Params;

/// The paper's road (eq. 20): `r_i = A·sin(π·(x − s_i)/λ)` while `0 ≤ x − s_i ≤ L`, else 0.
///
/// Each crest or trough is `λ` long, so the default 25 m hold five half-waves. The default lags
/// `s = (0, λ/2, a+b, a+b+λ/2)` let the left front wheel meet the sine 2.5 m after the right
/// front one, which rolls the car, and the rear wheels follow one wheelbase behind.
///
/// ```
/// use fullcar::model::Params;
/// use fullcar::road::{PaperSine, Road};
/// let road = PaperSine::for_car(&Params::default());
/// let r = road.heights(2.5); // half a crest in for wheel 1, wheel 2 just starting
/// assert!((r[0] - 0.1).abs() < 1e-12 && r[1] == 0.0);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct PaperSine {
    /// Amplitude `A`, m. Paper: 0.1 m.
    pub amplitude: f64,
    /// Half-wavelength `λ` (length of one crest or trough), m. Paper: 5 m.
    pub lambda: f64,
    /// Length `L` of the disturbed road, m. Paper: 25 m.
    pub length: f64,
    /// Lags `s_1..s_4` at which each wheel meets the sine, m. Paper: `(0, λ/2, a+b, a+b+λ/2)`.
    pub lags: [f64; 4],
}

/// The settings of the sine road, as typed after `--road-set`.
pub const SETTINGS: [&str; 7] = ["amplitude", "lambda", "length", "s_1", "s_2", "s_3", "s_4"];

impl PaperSine {
    /// The paper's road for a car of wheelbase `a + b`.
    pub fn for_car(params: &Params) -> Self {
        let lambda = 5.0;
        let wheelbase = params.a + params.b;
        Self {
            amplitude: 0.1,
            lambda,
            length: 25.0,
            lags: [0.0, lambda / 2.0, wheelbase, wheelbase + lambda / 2.0],
        }
    }

    /// Sets one setting by name (`amplitude`, `lambda`, `length`, `s_1`..`s_4`).
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), RoadError> {
        match name {
            "amplitude" => self.amplitude = value,
            "lambda" => self.lambda = value,
            "length" => self.length = value,
            "s_1" | "s_2" | "s_3" | "s_4" => {
                let wheel = name.as_bytes()[2] - b'1';
                self.lags[usize::from(wheel)] = value;
            }
            _ => {
                return Err(RoadError::Unknown {
                    name: name.to_string(),
                    allowed: SETTINGS.join(", "),
                });
            }
        }
        Ok(())
    }

    /// The settings with their values, in the order of [`super::PAPER_SINE_SETTINGS`].
    pub fn settings(&self) -> [(&'static str, f64); 7] {
        let [s1, s2, s3, s4] = self.lags;
        let values = [self.amplitude, self.lambda, self.length, s1, s2, s3, s4];
        std::array::from_fn(|i| (SETTINGS[i], values[i]))
    }

    /// Checks every setting: a finite amplitude, a positive half-wavelength, a length and lags
    /// that are finite and not negative.
    pub fn validate(&self) -> Result<(), RoadError> {
        for (name, value) in self.settings() {
            let rule = match name {
                "amplitude" if !value.is_finite() => "the amplitude must be finite (m)",
                "lambda" if !(value.is_finite() && value > 0.0) => {
                    "the half-wavelength must be finite and greater than zero (m)"
                }
                "length" | "s_1" | "s_2" | "s_3" | "s_4"
                    if !(value.is_finite() && value >= 0.0) =>
                {
                    "lengths and lags must be finite and zero or more (m)"
                }
                _ => continue,
            };
            return Err(RoadError::Invalid {
                name: name.to_string(),
                value,
                rule,
            });
        }
        Ok(())
    }
}

impl Road for PaperSine {
    fn heights(&self, x: f64) -> [f64; 4] {
        self.lags.map(|lag| {
            let along = x - lag;
            if (0.0..=self.length).contains(&along) {
                self.amplitude * (std::f64::consts::PI * along / self.lambda).sin()
            } else {
                0.0
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_wheel_sees_the_sine_after_its_lag_and_only_for_the_road_length() {
        let road = PaperSine::for_car(&Params::default());
        assert_eq!(road.lags, [0.0, 2.5, 1.4 + 1.7, 1.4 + 1.7 + 2.5]);
        // Wheel 3 is a quarter half-wave in: sin(π/4).
        let r = road.heights(1.4 + 1.7 + 1.25);
        assert!((r[2] - 0.1 * std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-15);
        assert_eq!(road.heights(-1.0), [0.0; 4]);
        assert_eq!(road.heights(25.0 + 5.6 + 1e-9), [0.0; 4]);
        assert!(road.heights(12.5)[0] > 0.099, "third half-wave is a crest");
    }

    #[test]
    fn settings_round_trip_and_validate() {
        let mut road = PaperSine::for_car(&Params::default());
        road.set("s_3", 4.0).unwrap();
        road.set("amplitude", 0.2).unwrap();
        assert_eq!(road.lags[2], 4.0);
        assert_eq!(road.settings()[0], ("amplitude", 0.2));
        assert!(road.set("wavelength", 1.0).is_err());
        road.set("lambda", 0.0).unwrap();
        assert!(
            road.validate()
                .unwrap_err()
                .to_string()
                .contains("lambda = 0")
        );
    }
}
