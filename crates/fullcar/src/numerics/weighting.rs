//! The frequency weightings of ISO 2631-1 (Annex A) for whole-body vibration, as analog
//! filters: `W = H_h · H_l · H_t · H_s` (band-limiting high- and low-pass, acceleration-velocity
//! transition, upward step), with the ISO 2631-1 / ISO 8041 parameters.

use std::f64::consts::{FRAC_1_SQRT_2, TAU};

use nalgebra::Complex;

use super::lti::Siso;

/// A frequency weighting of ISO 2631-1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Weighting {
    /// `Wk`: vertical (z) acceleration, seated, for comfort and health.
    Wk,
    /// `Wd`: horizontal (x, y) acceleration.
    Wd,
}

/// The parameters of a weighting, Hz (and quality factors).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WeightingParameters {
    /// High-pass corner `f1`, Hz.
    pub f1: f64,
    /// Low-pass corner `f2`, Hz.
    pub f2: f64,
    /// Acceleration-velocity transition `f3`, Hz.
    pub f3: f64,
    /// Transition pole `f4`, Hz.
    pub f4: f64,
    /// Transition quality `Q4`.
    pub q4: f64,
    /// Upward step `(f5, Q5, f6, Q6)`, if the weighting has one.
    pub step: Option<(f64, f64, f64, f64)>,
}

impl Weighting {
    /// The ISO 2631-1 parameters (Table A.2 of ISO 2631-1:1997, as in ISO 8041).
    pub fn parameters(self) -> WeightingParameters {
        match self {
            Weighting::Wk => WeightingParameters {
                f1: 0.4,
                f2: 100.0,
                f3: 12.5,
                f4: 12.5,
                q4: 0.63,
                step: Some((2.37, 0.91, 3.35, 0.91)),
            },
            Weighting::Wd => WeightingParameters {
                f1: 0.4,
                f2: 100.0,
                f3: 2.0,
                f4: 2.0,
                q4: 0.63,
                step: None,
            },
        }
    }

    /// The factors `(numerator, denominator)` in descending powers of `s`.
    fn factors(self) -> Vec<(Vec<f64>, Vec<f64>)> {
        let p = self.parameters();
        let w = |f: f64| TAU * f;
        let (w1, w2, w3, w4) = (w(p.f1), w(p.f2), w(p.f3), w(p.f4));
        let q1 = FRAC_1_SQRT_2;
        let mut factors = vec![
            // High-pass: s² / (s² + ω1 s / Q1 + ω1²).
            (vec![1.0, 0.0, 0.0], vec![1.0, w1 / q1, w1 * w1]),
            // Low-pass: ω2² / (s² + ω2 s / Q1 + ω2²).
            (vec![w2 * w2], vec![1.0, w2 / q1, w2 * w2]),
            // Transition: (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²), times ω4²/ω4².
            (vec![w4 * w4 / w3, w4 * w4], vec![1.0, w4 / p.q4, w4 * w4]),
        ];
        if let Some((f5, q5, f6, q6)) = p.step {
            let (w5, w6) = (w(f5), w(f6));
            // Upward step: (s² + ω5 s/Q5 + ω5²) / (s² + ω6 s/Q6 + ω6²), unity at high
            // frequency and (f5/f6)² below the step. This is the gain that gives the standard's
            // tabulated Wk (0.482 at 1 Hz, 1.054 at 6.3 Hz, 0.768 at 16 Hz).
            factors.push((vec![1.0, w5 / q5, w5 * w5], vec![1.0, w6 / q6, w6 * w6]));
        }
        factors
    }

    /// The weighting as one state-space filter, its factors in series.
    pub fn filter(self) -> Siso {
        // The factors are the standard's proper, finite transfer functions (a unit test passes
        // each through the checks of `Siso::from_transfer`).
        self.factors()
            .iter()
            .map(|(num, den)| Siso::realise(num, den))
            .reduce(|filter, next| filter.series(&next))
            .unwrap_or_else(|| Siso::realise(&[1.0], &[1.0]))
    }

    /// `W(i 2π f)`, from the factors.
    pub fn response(self, f: f64) -> Complex<f64> {
        self.responder().at(f)
    }

    /// Its factors held, to evaluate `W(i 2π f)` at many frequencies without building them
    /// each time.
    pub fn responder(self) -> Responder {
        Responder {
            factors: self.factors(),
        }
    }

    /// `|W(f)|`, from the factors.
    pub fn magnitude(self, f: f64) -> f64 {
        self.response(f).norm()
    }
}

/// A weighting's factors, held for [`Responder::at`].
#[derive(Clone, Debug, PartialEq)]
pub struct Responder {
    factors: Vec<(Vec<f64>, Vec<f64>)>,
}

impl Responder {
    /// `W(i 2π f)`.
    pub fn at(&self, f: f64) -> Complex<f64> {
        let s = Complex::new(0.0, TAU * f);
        let eval = |coefficients: &[f64]| {
            coefficients
                .iter()
                .fold(Complex::new(0.0, 0.0), |acc, c| acc * s + c)
        };
        self.factors
            .iter()
            .map(|(num, den)| eval(num) / eval(den))
            .product::<Complex<f64>>()
    }

    /// `|W(i 2π f)|²`, in real arithmetic: each factor's polynomials at `s = iω` by Horner
    /// (`(a + ib) iω = −bω + iaω`), the squared magnitudes multiplied and divided once; a
    /// third of [`Responder::at`]'s work where only the gain is needed (a PSD).
    pub fn gain_squared(&self, f: f64) -> f64 {
        let omega = TAU * f;
        let magnitude_squared = |coefficients: &[f64]| {
            let (re, im) = coefficients
                .iter()
                .fold((0.0, 0.0), |(a, b), c| (c - b * omega, a * omega));
            re * re + im * im
        };
        let (num, den) = self.factors.iter().fold((1.0, 1.0), |(n, d), (num, den)| {
            (n * magnitude_squared(num), d * magnitude_squared(den))
        });
        num / den
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gain_squared_is_the_responses_magnitude_squared() {
        // Two evaluations of one rational function, in complex and in real arithmetic: equal
        // to rounding (1e-13 relative covers the few dozen operations of each).
        for weighting in [Weighting::Wk, Weighting::Wd] {
            let responder = weighting.responder();
            for k in 0..200 {
                let f = 0.01 * 1.06_f64.powi(k);
                let complex = responder.at(f).norm_sqr();
                let real = responder.gain_squared(f);
                assert!(
                    (real - complex).abs() <= 1e-13 * complex,
                    "{weighting:?} at {f} Hz: {real} against {complex}"
                );
            }
        }
    }

    #[test]
    fn every_factor_is_a_proper_finite_transfer_function() {
        for weighting in [Weighting::Wk, Weighting::Wd] {
            for (num, den) in weighting.factors() {
                assert!(Siso::from_transfer(&num, &den).is_ok(), "{weighting:?}");
            }
        }
    }
}
