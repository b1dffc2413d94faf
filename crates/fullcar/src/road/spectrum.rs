//! The displacement PSD of a sampled profile, to hold a road against the classes of ISO 8608.

use std::f64::consts::PI;

use super::iso8608::{N0, RoadClass};

/// A displacement PSD estimated on the FFT's grid of wavenumbers.
#[derive(Clone, Debug, PartialEq)]
pub struct Welch {
    /// The wavenumbers, cycles/m: `k / (segment · dx)` for `k = 1 … segment/2`.
    pub n: Vec<f64>,
    /// The one-sided PSD `Gd(n)` at each, m³ (m² per cycle/m).
    pub gd: Vec<f64>,
}

/// The one-sided displacement PSD of `heights` sampled every `dx` metres, by Welch's method:
/// segments of `segment` samples (at most all of them) overlapping by half, each detrended to
/// its mean and Hann-windowed, their periodograms (by FFT) averaged. `Σ Gd Δn` is the mean
/// square of the profile (Parseval, to the window's leakage).
pub fn displacement_psd(heights: &[f64], dx: f64, segment: usize) -> Welch {
    let length = segment.min(heights.len());
    if length < 4 || dx.is_nan() || dx <= 0.0 {
        return Welch {
            n: Vec::new(),
            gd: Vec::new(),
        };
    }
    let window: Vec<f64> = (0..length)
        .map(|j| {
            let s = (PI * j as f64 / length as f64).sin();
            s * s
        })
        .collect();
    let power: f64 = window.iter().map(|w| w * w).sum();
    let fft = rustfft::FftPlanner::<f64>::new().plan_fft_forward(length);
    let half = length / 2;
    let mut sums = vec![0.0; half];
    let mut buffer = vec![rustfft::num_complex::Complex::new(0.0, 0.0); length];
    let hop = (length / 2).max(1);
    let mut segments = 0usize;
    let mut start = 0;
    while start + length <= heights.len() {
        let part = &heights[start..start + length];
        let mean = part.iter().sum::<f64>() / length as f64;
        for ((b, &h), &w) in buffer.iter_mut().zip(part).zip(&window) {
            *b = rustfft::num_complex::Complex::new((h - mean) * w, 0.0);
        }
        fft.process(&mut buffer);
        for (sum, x) in sums.iter_mut().zip(&buffer[1..=half]) {
            *sum += 2.0 * x.norm_sqr() * dx / power;
        }
        segments += 1;
        start += hop;
    }
    let step = 1.0 / (length as f64 * dx);
    Welch {
        n: (1..=half).map(|k| k as f64 * step).collect(),
        gd: sums.iter().map(|s| s / segments as f64).collect(),
    }
}

impl Welch {
    /// The mean of `Gd` over each band between consecutive `edges` (cycles/m, increasing):
    /// the power per wavenumber of the band, which a line spectrum (a road made of discrete
    /// cosines) has as well as a continuous one. `NaN` for a band with no wavenumber in it.
    pub fn band_average(&self, edges: &[f64]) -> Vec<f64> {
        edges
            .windows(2)
            .map(|band| {
                let (sum, count) = self
                    .n
                    .iter()
                    .zip(&self.gd)
                    .filter(|(n, _)| **n >= band[0] && **n < band[1])
                    .fold((0.0, 0usize), |(s, c), (_, g)| (s + g, c + 1));
                if count == 0 {
                    f64::NAN
                } else {
                    sum / count as f64
                }
            })
            .collect()
    }
}

/// `Gd(n)` of a class's mean line, `Gd(n0) (n / n0)⁻²`, m³.
pub fn class_psd(class: RoadClass, n: f64) -> f64 {
    class.gd_n0() * (n / N0).powi(-2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cosine_s_power_is_its_mean_square() {
        // A cosine of amplitude 0.01 m at 0.5 cycles/m: Σ Gd Δn is its mean square, A²/2
        // (Parseval); 1 % for the window's leakage at the grid's ends.
        let dx = 0.01;
        let heights: Vec<f64> = (0..200_000)
            .map(|k| 0.01 * (2.0 * PI * 0.5 * k as f64 * dx).cos())
            .collect();
        let welch = displacement_psd(&heights, dx, 8192);
        let step = welch.n[0];
        let integral: f64 = welch.gd.iter().sum::<f64>() * step;
        assert!((integral / 5e-5 - 1.0).abs() < 0.01, "{integral}");
        // And it sits at 0.5 cycles/m.
        let (at, _) = welch
            .n
            .iter()
            .zip(&welch.gd)
            .fold((0.0, 0.0), |m, (n, g)| if *g > m.1 { (*n, *g) } else { m });
        assert!((at - 0.5).abs() <= step, "{at}");
    }

    #[test]
    fn an_iso_8608_road_s_estimate_lies_on_its_class() {
        use crate::road::{Iso8608, Iso8608Settings, Road};
        // Class C, 2 km of the right track at 1 cm, segments of 82 m, averaged in 30 bands
        // from 0.1 to 8 cycles/m (each wider than the grid's 0.012): each band's estimate scatters by a few per cent (48
        // half-overlapping segments, several wavenumbers a band), the mean of
        // ln(estimate / class line) over the bands by less. 0.15 (15 %) is the tolerance.
        let road = Iso8608::new(Iso8608Settings::default(), 2.8, 2000.0).unwrap();
        let dx = 0.01;
        let heights: Vec<f64> = (0..200_000)
            .map(|k| road.heights(k as f64 * dx)[0])
            .collect();
        let edges: Vec<f64> = (0..=30)
            .map(|i| 0.1 * (8.0f64 / 0.1).powf(i as f64 / 30.0))
            .collect();
        let welch = displacement_psd(&heights, dx, 8192);
        let bands = welch.band_average(&edges);
        let centre = |i: usize| (edges[i] * edges[i + 1]).sqrt();
        let mean_log = |class| {
            bands
                .iter()
                .enumerate()
                .map(|(i, g)| (g / class_psd(class, centre(i))).ln())
                .sum::<f64>()
                / bands.len() as f64
        };
        // The band's mean of n⁻² against the centre's: within 1 % for bands this narrow.
        let c = mean_log(RoadClass::C);
        assert!(c.abs() < 0.15, "mean ln ratio {c}");
        // One class away is a factor 4 (ln 4 = 1.39): the estimate tells the classes apart.
        assert!(mean_log(RoadClass::D) < -1.0);
        // And at every band, not only on average: within a factor 1.6.
        for (i, g) in bands.iter().enumerate() {
            let ratio = g / class_psd(RoadClass::C, centre(i));
            assert!((0.6..1.6).contains(&ratio), "band {i}: {ratio}");
        }
    }
}
