//! The paper's sine road, eq. 20.

use serde::{Deserialize, Serialize};

use super::{Road, RoadError};

/// The settings of the paper's road (eq. 20), each with the paper's value as its default.
///
/// A wheel lag left unset follows the road and the car: `s = (0, λ/2, a+b, a+b+λ/2)`, so the
/// left wheels stay half a wave behind the right ones whatever `λ` is.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SineSettings {
    /// Amplitude `A`, m. Paper: 0.1 m.
    pub amplitude: f64,
    /// Half-wavelength `λ` (length of one crest or trough), m. Paper: 5 m.
    pub lambda: f64,
    /// Length `L` of the disturbed road, m. Paper: 25 m.
    pub length: f64,
    /// Lag of wheel 1 (right front), m; default 0.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub s_1: Option<f64>,
    /// Lag of wheel 2 (left front), m; default `λ/2`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub s_2: Option<f64>,
    /// Lag of wheel 3 (right rear), m; default the wheelbase `a + b`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub s_3: Option<f64>,
    /// Lag of wheel 4 (left rear), m; default `a + b + λ/2`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub s_4: Option<f64>,
}

impl Default for SineSettings {
    fn default() -> Self {
        Self {
            amplitude: 0.1,
            lambda: 5.0,
            length: 25.0,
            s_1: None,
            s_2: None,
            s_3: None,
            s_4: None,
        }
    }
}

impl SineSettings {
    /// The lags `s_1..s_4` in force for a car of this wheelbase (m): those set, and eq. 20's
    /// `(0, λ/2, a+b, a+b+λ/2)` for the others.
    pub fn lags(&self, wheelbase: f64) -> [f64; 4] {
        let half = self.lambda / 2.0;
        let defaults = [0.0, half, wheelbase, wheelbase + half];
        let set = [self.s_1, self.s_2, self.s_3, self.s_4];
        std::array::from_fn(|i| set[i].unwrap_or(defaults[i]))
    }
}

/// The paper's road (eq. 20): `r_i = A·sin(π·(x − s_i)/λ)` while `0 ≤ x − s_i ≤ L`, else 0.
///
/// Each crest or trough is `λ` long, so the default 25 m hold five half-waves. The default lags
/// `s = (0, λ/2, a+b, a+b+λ/2)` let the left front wheel meet the sine 2.5 m after the right
/// front one, which rolls the car, and the rear wheels follow one wheelbase behind.
///
/// ```
/// use fullcar::road::{PaperSine, Road, SineSettings};
/// let road = PaperSine::new(&SineSettings::default(), 1.4 + 1.7)?;
/// let r = road.heights(2.5); // half a crest in for wheel 1, wheel 2 just starting
/// assert!((r[0] - 0.1).abs() < 1e-12 && r[1] == 0.0);
/// assert_eq!(road.lags()[3], 1.4 + 1.7 + 2.5);
/// # Ok::<(), fullcar::road::RoadError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct PaperSine {
    amplitude: f64,
    lambda: f64,
    length: f64,
    lags: [f64; 4],
}

impl PaperSine {
    /// The road of `settings` for a car of wheelbase `a + b` (m), after checking every setting:
    /// a finite amplitude, a positive half-wavelength, a length and lags finite and not negative.
    pub fn new(settings: &SineSettings, wheelbase: f64) -> Result<Self, RoadError> {
        let invalid = |name: &str, value: f64, rule| {
            Err(RoadError::Invalid {
                name: name.to_string(),
                value,
                rule,
            })
        };
        if !(0.0..=super::MAX_HEIGHT).contains(&settings.amplitude.abs()) {
            return invalid(
                "amplitude",
                settings.amplitude,
                "the amplitude must be from -10 to 10 m",
            );
        }
        if !(settings.lambda >= 1e-3 && settings.lambda <= super::MAX_LENGTH) {
            return invalid(
                "lambda",
                settings.lambda,
                "the half-wavelength must be from 0.001 to 1e6 m",
            );
        }
        let lags = settings.lags(wheelbase);
        let lengths = [("length", settings.length)]
            .into_iter()
            .chain(["s_1", "s_2", "s_3", "s_4"].into_iter().zip(lags));
        for (name, value) in lengths {
            if !(0.0..=super::MAX_LENGTH).contains(&value) {
                return invalid(name, value, "lengths and lags must be from 0 to 1e6 m");
            }
        }
        Ok(Self {
            amplitude: settings.amplitude,
            lambda: settings.lambda,
            length: settings.length,
            lags,
        })
    }

    /// The paper's own road for a car of wheelbase `a + b` (m).
    pub fn paper(wheelbase: f64) -> Result<Self, RoadError> {
        Self::new(&SineSettings::default(), wheelbase)
    }

    /// Amplitude `A`, m.
    pub fn amplitude(&self) -> f64 {
        self.amplitude
    }

    /// Half-wavelength `λ`, m.
    pub fn lambda(&self) -> f64 {
        self.lambda
    }

    /// Length `L` of the disturbed road, m.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The lags `s_1..s_4` in force, m.
    pub fn lags(&self) -> [f64; 4] {
        self.lags
    }
}

impl Road for PaperSine {
    fn zero_beyond(&self) -> Option<f64> {
        // Past `lag + L` a wheel's height is 0 (the test below is `x − lag ≤ L`).
        Some(self.lags.iter().copied().fold(0.0, f64::max) + self.length)
    }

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

    /// The sine carried from step to step by rotation (`sin(θ + δ)` from `sin θ`, `cos θ` and
    /// the step's `δ = π·v·dt/λ`), from each block's first step, whose heights are
    /// [`Road::heights`]' own bits; `sin` at every step was an eighth of a linear sweep's time.
    /// Each rotation rounds by about an ulp, so a block of `m` steps stays within `m` ulps of
    /// the amplitude (a test bounds 64; the batched kernel asks for 16).
    fn heights_along(&self, speed: f64, dt: f64, first: usize, out: &mut [[f64; 4]]) {
        let Some(last) = out.len().checked_sub(1) else {
            return;
        };
        let scale = std::f64::consts::PI / self.lambda;
        let (step_sin, step_cos) = (scale * speed * dt).sin_cos();
        // `along` as `heights` computes it, at step `j` of the block, for each wheel.
        let along = |j: usize, lag: f64| speed * ((first + j) as f64 * dt) - lag;
        let x0 = speed * (first as f64 * dt);
        let (mut s, mut c) = ([0.0; 4], [0.0; 4]);
        // Whether a wheel is on the sine all through the block, off it all through, or either.
        // `along` never falls as `j` grows, so its two ends decide.
        let mut inside = [Some(true); 4];
        for (wheel, &lag) in self.lags.iter().enumerate() {
            let theta = scale * (x0 - lag);
            (s[wheel], c[wheel]) = (theta.sin(), theta.cos());
            let (start, end) = (along(0, lag), along(last, lag));
            let on = |a: f64| (0.0..=self.length).contains(&a);
            inside[wheel] = if on(start) && on(end) {
                Some(true)
            } else if end < 0.0 || start > self.length {
                Some(false)
            } else {
                None
            };
        }
        for (j, slot) in out.iter_mut().enumerate() {
            for wheel in 0..4 {
                let on = inside[wheel]
                    .unwrap_or_else(|| (0.0..=self.length).contains(&along(j, self.lags[wheel])));
                slot[wheel] = if on { self.amplitude * s[wheel] } else { 0.0 };
            }
            for wheel in 0..4 {
                (s[wheel], c[wheel]) = (
                    s[wheel] * step_cos + c[wheel] * step_sin,
                    c[wheel] * step_cos - s[wheel] * step_sin,
                );
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_wheel_sees_the_sine_after_its_lag_and_only_for_the_road_length() {
        let road = PaperSine::paper(1.4 + 1.7).unwrap();
        assert_eq!(road.lags(), [0.0, 2.5, 1.4 + 1.7, 1.4 + 1.7 + 2.5]);
        // Wheel 3 is a quarter half-wave in: sin(π/4).
        let r = road.heights(1.4 + 1.7 + 1.25);
        assert!((r[2] - 0.1 * std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-15);
        assert_eq!(road.heights(-1.0), [0.0; 4]);
        assert_eq!(road.heights(25.0 + 5.6 + 1e-9), [0.0; 4]);
        assert!(road.heights(12.5)[0] > 0.099, "third half-wave is a crest");
    }

    #[test]
    fn heights_along_are_the_heights_to_rounding_and_their_first_to_the_bit() {
        let road = PaperSine::paper(1.4 + 1.7).unwrap();
        // Blocks of 64 steps: from the start (wheel 1's window opens at 0), across wheel 2's
        // start at 2.5 m, and across the ends of wheels 3 and 4 at 28.1 and 30.6 m.
        for (speed, dt, first) in [(17.3, 1e-3, 0), (3.0, 1e-3, 830), (50.0, 2e-3, 280)] {
            let mut out = [[f64::NAN; 4]; 64];
            road.heights_along(speed, dt, first, &mut out);
            assert_eq!(out[0], road.heights(speed * (first as f64 * dt)));
            let mut worst = 0.0_f64;
            for (j, got) in out.iter().enumerate() {
                let want = road.heights(speed * ((first + j) as f64 * dt));
                for (g, w) in got.iter().zip(want) {
                    // Zero outside each window exactly, as `heights` decides it.
                    assert_eq!(
                        *g == 0.0,
                        w == 0.0,
                        "speed {speed}, step {j}: {g} against {w}"
                    );
                    worst = worst.max((g - w).abs());
                }
            }
            // Each rotation rounds by about an ulp of the unit circle; 64 of them, times the
            // amplitude 0.1 m, stay within 64 · 2.2e-16 · 0.1 m.
            assert!(
                worst <= 64.0 * f64::EPSILON * 0.1,
                "speed {speed}: {worst:e}"
            );
        }
    }

    #[test]
    fn unset_lags_follow_lambda_and_set_ones_stay() {
        let settings = SineSettings {
            lambda: 2.5,
            s_3: Some(4.0),
            ..SineSettings::default()
        };
        let road = PaperSine::new(&settings, 3.1).unwrap();
        assert_eq!(road.lags(), [0.0, 1.25, 4.0, 3.1 + 1.25]);
        let bad = SineSettings {
            lambda: 0.0,
            ..SineSettings::default()
        };
        let err = PaperSine::new(&bad, 3.1).unwrap_err();
        assert!(err.to_string().contains("lambda = 0"), "{err}");
        let huge = SineSettings {
            amplitude: 1e308,
            ..SineSettings::default()
        };
        assert!(
            PaperSine::new(&huge, 3.1).is_err(),
            "an amplitude beyond 10 m"
        );
    }
}
