//! The displacement PSD of a sampled profile, to hold a road against the classes of ISO 8608.

use std::f64::consts::PI;

use rustfft::num_complex::Complex;

use super::RoadError;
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
    let (n, spectra) = periodograms(heights, heights, dx, segment);
    Welch {
        n,
        gd: spectra.iter().map(|s| s[0]).collect(),
    }
}

/// Welch's estimates (as [`displacement_psd`]'s) of two tracks sampled together: the right
/// track's PSD, the left's, and their cross-spectrum `G_RL = 2 E[X_R X̄_L] dx / Σw²` (complex,
/// m³; `|G_RL|² ≤ G_RR G_LL`), on the FFT's grid of wavenumbers.
pub fn track_spectra(right: &[f64], left: &[f64], dx: f64, segment: usize) -> TrackSpectra {
    let (n, spectra) = periodograms(right, left, dx, segment);
    TrackSpectra {
        right: Welch {
            n: n.clone(),
            gd: spectra.iter().map(|s| s[0]).collect(),
        },
        left: Welch {
            n: n.clone(),
            gd: spectra.iter().map(|s| s[1]).collect(),
        },
        cross: spectra.iter().map(|s| Complex::new(s[2], s[3])).collect(),
    }
}

/// Two tracks' Welch estimates and their cross-spectrum.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackSpectra {
    /// The right track's PSD.
    pub right: Welch,
    /// The left track's PSD.
    pub left: Welch,
    /// The cross-spectrum `G_RL` at the same wavenumbers, m³.
    pub cross: Vec<Complex<f64>>,
}

/// The averaged periodograms of `a` and `b` and their cross-periodogram, `[G_aa, G_bb, Re
/// G_ab, Im G_ab]` at each wavenumber `k / (segment dx)`, `k = 1 … segment/2`.
fn periodograms(a: &[f64], b: &[f64], dx: f64, segment: usize) -> (Vec<f64>, Vec<[f64; 4]>) {
    let samples = a.len().min(b.len());
    let length = segment.min(samples);
    if length < 4 || dx.is_nan() || dx <= 0.0 {
        return (Vec::new(), Vec::new());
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
    let mut sums = vec![[0.0; 4]; half];
    let mut buffers = [
        vec![Complex::new(0.0, 0.0); length],
        vec![Complex::new(0.0, 0.0); length],
    ];
    let hop = (length / 2).max(1);
    let mut segments = 0usize;
    let mut start = 0;
    while start + length <= samples {
        for (buffer, track) in buffers.iter_mut().zip([a, b]) {
            let part = &track[start..start + length];
            let mean = part.iter().sum::<f64>() / length as f64;
            for ((x, &h), &w) in buffer.iter_mut().zip(part).zip(&window) {
                *x = Complex::new((h - mean) * w, 0.0);
            }
            fft.process(buffer);
        }
        let scale = 2.0 * dx / power;
        for (k, sum) in sums.iter_mut().enumerate() {
            let (x, y) = (buffers[0][k + 1], buffers[1][k + 1]);
            let cross = x * y.conj();
            sum[0] += x.norm_sqr() * scale;
            sum[1] += y.norm_sqr() * scale;
            sum[2] += cross.re * scale;
            sum[3] += cross.im * scale;
        }
        segments += 1;
        start += hop;
    }
    let step = 1.0 / (length as f64 * dx);
    (
        (1..=half).map(|k| k as f64 * step).collect(),
        sums.iter()
            .map(|s| s.map(|x| x / segments as f64))
            .collect(),
    )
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

/// The fewest samples a measured profile's spectrum is estimated from.
pub const MIN_SPECTRUM_SAMPLES: usize = 1024;

/// A measured road's two tracks as a spectrum: Welch's estimates of both tracks' PSDs and of
/// their cross-spectrum, each averaged over third-octave bands, constant within a band.
#[derive(Clone, Debug, PartialEq)]
pub struct BandSpectrum {
    /// The bands' edges, cycles/m, increasing.
    pub edges: Vec<f64>,
    /// The right track's `G_d` in each band, m³.
    pub right: Vec<f64>,
    /// The left track's.
    pub left: Vec<f64>,
    /// Their cross-spectrum `G_RL`, m³.
    pub cross: Vec<Complex<f64>>,
    /// The spacing the profile was resampled at, m.
    pub spacing: f64,
}

impl BandSpectrum {
    /// The spectrum of `profile`: resampled at its mean spacing (linear between samples, as a
    /// run reads it), Welch segments of an eighth of it (256 to 65536 samples) overlapping by
    /// half, averaged in third-octave bands (at least two estimates wide) from the grid's second
    /// wavenumber to a quarter of
    /// the sampling rate (above it the interpolation between samples has changed the road).
    pub fn of_profile(profile: &super::Profile) -> Result<Self, RoadError> {
        let distance = profile.distance();
        let count = distance.len();
        let start = distance[0];
        let spacing = profile.length() / (count - 1) as f64;
        if count < MIN_SPECTRUM_SAMPLES || spacing.is_nan() || spacing > 1.0 {
            return Err(RoadError::ProfileTooShortForSpectrum {
                samples: count,
                spacing: crate::Num(crate::significant(spacing, 3)),
            });
        }
        let (right, left): (Vec<f64>, Vec<f64>) = (0..count)
            .map(|k| profile.tracks(start + k as f64 * spacing))
            .unzip();
        let segment = (count / 8).clamp(256, 1 << 16);
        let spectra = track_spectra(&right, &left, spacing, segment);
        // Third octaves, but never narrower than two of the grid's wavenumbers: at the low end
        // the bands are two estimates wide, from the grid's second wavenumber (its first
        // holds the Hann window's leakage of the segment's mean slope).
        let step = 1.0 / (segment as f64 * spacing);
        let highest = 0.25 / spacing;
        let mut edges = vec![1.5 * step];
        while let Some(&last) = edges.last() {
            let next = (last * 2f64.powf(1.0 / 3.0)).max(last + 2.0 * step);
            if next > highest {
                break;
            }
            edges.push(next);
        }
        if edges.len() < 4 {
            return Err(RoadError::ProfileTooShortForSpectrum {
                samples: count,
                spacing: crate::Num(crate::significant(spacing, 3)),
            });
        }
        let right = spectra.right.band_average(&edges);
        let left = spectra.left.band_average(&edges);
        let cross = edges
            .windows(2)
            .map(|band| {
                let (sum, count) = spectra
                    .right
                    .n
                    .iter()
                    .zip(&spectra.cross)
                    .filter(|(n, _)| **n >= band[0] && **n < band[1])
                    .fold((Complex::new(0.0, 0.0), 0usize), |(s, c), (_, g)| {
                        (s + g, c + 1)
                    });
                sum / count as f64
            })
            .collect();
        Ok(Self {
            edges,
            right,
            left,
            cross,
            spacing,
        })
    }

    /// `(G_RR, G_LL, G_RL)` at wavenumber `n` (cycles/m): its band's, zero outside the bands.
    pub fn at(&self, n: f64) -> (f64, f64, Complex<f64>) {
        let band = self.edges.partition_point(|&e| e <= n);
        if band == 0 || band == self.edges.len() {
            return (0.0, 0.0, Complex::new(0.0, 0.0));
        }
        let k = band - 1;
        (self.right[k], self.left[k], self.cross[k])
    }

    /// The band covered, cycles/m.
    pub fn band(&self) -> (f64, f64) {
        (self.edges[0], self.edges[self.edges.len() - 1])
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
