//! How rough a measured profile is, as the standards grade it: the ISO 8608 class its
//! displacement PSD falls in, and its International Roughness Index.

use nalgebra::{Matrix4, SMatrix, Vector4};

use super::iso8608::{N0, RoadClass};
use super::spectrum::Welch;

/// Where a profile's PSD lies against ISO 8608.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClassFit {
    /// `Gd(n₀)` of the line of ISO 8608's slope (`w = 2`) through the PSD, m³: the level
    /// the classes are graded by.
    pub gd_n0: f64,
    /// The class whose band holds `gd_n0` (bounds the geometric means between classes).
    pub class: RoadClass,
    /// `Gd(n₀)` of the least-squares line with its own slope, m³.
    pub fitted_gd_n0: f64,
    /// That line's waviness `w` (its slope, negated).
    pub waviness: f64,
    /// The wavenumbers fitted over, cycles/m.
    pub band: (f64, f64),
}

/// The band ISO 8608 grades over, cycles/m (0.011 to 2.83).
pub const CLASS_BAND: (f64, f64) = (0.011, 2.83);

/// The class of `gd_n0` (m³): A below 32e-6 m³, the band of each class from half to twice its
/// geometric mean, H from 131072e-6 m³. `None` for a level that is not positive and finite.
pub fn class_of(gd_n0: f64) -> Option<RoadClass> {
    if !(gd_n0 > 0.0 && gd_n0.is_finite()) {
        return None;
    }
    RoadClass::ALL
        .iter()
        .rev()
        .find(|c| gd_n0 >= c.gd_n0() / 2.0)
        .or(Some(&RoadClass::A))
        .copied()
}

/// Fits `welch` (a displacement PSD) by straight lines in log-log over third-octave bands of
/// `band ∩ [lowest, highest]` cycles/m, each band's mean (`Welch::band_average`) weighed
/// equally, so that the many estimates at high wavenumbers do not outweigh the few at low
/// ones: once with ISO 8608's slope `w = 2` (its `Gd(n₀)` grades the class) and once with its
/// own. `None` if fewer than three bands hold estimates.
pub fn fit_class(welch: &Welch, lowest: f64, highest: f64) -> Option<ClassFit> {
    let lo = lowest.max(CLASS_BAND.0);
    let hi = highest.min(CLASS_BAND.1);
    if !(lo > 0.0 && hi > lo) {
        return None;
    }
    let count = (3.0 * (hi / lo).log2()).floor() as usize;
    let edges: Vec<f64> = (0..=count)
        .map(|i| lo * 2f64.powf(i as f64 / 3.0))
        .collect();
    let points: Vec<(f64, f64)> = welch
        .band_average(&edges)
        .iter()
        .zip(edges.windows(2))
        .filter(|(g, _)| g.is_finite() && **g > 0.0)
        .map(|(g, e)| (((e[0] * e[1]).sqrt() / N0).ln(), g.ln()))
        .collect();
    if points.len() < 3 {
        return None;
    }
    let m = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / m, b + y / m));
    // ln Gd = ln Gd(n₀) − w ln(n/n₀).
    let gd_n0 = points.iter().map(|(x, y)| y + 2.0 * x).sum::<f64>() / m;
    let sxy: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = points.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    let slope = sxy / sxx;
    let gd_n0 = gd_n0.exp();
    Some(ClassFit {
        gd_n0,
        class: class_of(gd_n0)?,
        fitted_gd_n0: (my - slope * mx).exp(),
        waviness: -slope,
        band: (edges[0], edges[edges.len() - 1]),
    })
}

/// The golden car of the International Roughness Index (Sayers 1995; ASTM E1926), per unit
/// sprung mass: tyre stiffness `k₁` 653 s⁻², suspension stiffness `k₂` 63.3 s⁻², damping `c`
/// 6.0 s⁻¹, unsprung mass `μ` 0.15, at 80 km/h.
const GOLDEN_CAR: (f64, f64, f64, f64) = (653.0, 63.3, 6.0, 0.15);
/// The golden car's speed, m/s (80 km/h).
pub const IRI_SPEED: f64 = 80.0 / 3.6;
/// The profile's moving average before the golden car, m.
pub const IRI_BASE_LENGTH: f64 = 0.25;
/// The distance whose mean slope starts the golden car, m.
const IRI_LEAD_IN: f64 = 11.0;

/// The International Roughness Index of `heights` (m) sampled every `dx` m, m/km: the golden
/// car driven at 80 km/h over the profile (smoothed first by a moving average of
/// [`IRI_BASE_LENGTH`] when the samples are closer), its suspension's rectified velocity
/// averaged over the distance and divided by the speed. The car starts on the profile's
/// first point, both masses moving with the mean slope of its first 11 m; the profile is
/// linear between samples, and each step is the car's exact flow for that (a matrix
/// exponential). `None` for fewer than two samples or a spacing that is not positive and at
/// most 1 m.
pub fn iri(heights: &[f64], dx: f64) -> Option<f64> {
    if heights.len() < 2 || !(dx > 0.0 && dx <= 1.0) {
        return None;
    }
    let window = ((IRI_BASE_LENGTH / dx).round() as usize).max(1);
    let profile: Vec<f64> = if window > 1 && heights.len() > window {
        heights
            .windows(window)
            .map(|w| w.iter().sum::<f64>() / window as f64)
            .collect()
    } else {
        heights.to_vec()
    };
    if profile.len() < 2 {
        return None;
    }
    let (k1, k2, c, mu) = GOLDEN_CAR;
    let v = IRI_SPEED;
    // z = [z_s, ż_s, z_u, ż_u, y, ẏ]: the road height y moves at the constant rate ẏ within a
    // step.
    let mut a = SMatrix::<f64, 6, 6>::zeros();
    a[(0, 1)] = 1.0;
    a[(1, 0)] = -k2;
    a[(1, 1)] = -c;
    a[(1, 2)] = k2;
    a[(1, 3)] = c;
    a[(2, 3)] = 1.0;
    a[(3, 0)] = k2 / mu;
    a[(3, 1)] = c / mu;
    a[(3, 2)] = -(k2 + k1) / mu;
    a[(3, 3)] = -c / mu;
    a[(3, 4)] = k1 / mu;
    a[(4, 5)] = 1.0;
    let step = (a * (dx / v)).exp();
    let phi: Matrix4<f64> = step.fixed_view::<4, 4>(0, 0).into();
    let from_y = step.fixed_view::<4, 1>(0, 4).into_owned();
    let from_rate = step.fixed_view::<4, 1>(0, 5).into_owned();
    let lead = ((IRI_LEAD_IN / dx).round() as usize).clamp(1, profile.len() - 1);
    let rate = (profile[lead] - profile[0]) / (lead as f64 * dx) * v;
    let mut x = Vector4::new(profile[0], rate, profile[0], rate);
    let mut sum = 0.0;
    for pair in profile.windows(2) {
        let rate = (pair[1] - pair[0]) / dx * v;
        x = phi * x + from_y * pair[0] + from_rate * rate;
        sum += (x[1] - x[3]).abs();
    }
    let steps = (profile.len() - 1) as f64;
    Some(1000.0 * sum / (steps * v))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Complex;

    /// The golden car's suspension velocity over the road's, `(ż_s − ż_u) / ẏ`, at `omega` rad/s,
    /// solved by hand from its two equations.
    fn suspension_over_road(omega: f64) -> f64 {
        let (k1, k2, c, mu) = GOLDEN_CAR;
        let iw = Complex::new(0.0, omega);
        let spring = k2 + c * iw;
        // (s² + spring) Zs − spring Zu = 0;  −spring Zs + (μ s² + spring + k1) Zu = k1 Y.
        let a11 = iw * iw + spring;
        let a22 = mu * iw * iw + spring + k1;
        let det = a11 * a22 - spring * spring;
        let zs = spring * k1 / det;
        let zu = a11 * k1 / det;
        (zs - zu).norm()
    }

    #[test]
    fn the_iri_of_a_long_sine_is_its_steady_rectified_suspension_velocity() {
        // A sine of amplitude A and wavelength λ, through the moving average of 5 samples (its
        // amplitude times the Dirichlet kernel), drives the suspension at A ω |H| sin: its mean
        // rectified value is 2/π of that, IRI = (2/π) A ω |H| / v. 2 km dilute the start's
        // transient to well under 1 %: tolerance 1 %.
        let dx = 0.05;
        for lambda in [1.0, 2.5, 8.0, 20.0] {
            let amplitude = 0.005;
            let heights: Vec<f64> = (0..40_000)
                .map(|k| amplitude * (std::f64::consts::TAU * k as f64 * dx / lambda).sin())
                .collect();
            let got = iri(&heights, dx).unwrap();
            let omega = std::f64::consts::TAU * IRI_SPEED / lambda;
            let phase = std::f64::consts::PI * dx / lambda;
            let kernel = ((5.0 * phase).sin() / (5.0 * phase.sin())).abs();
            let expected = 1000.0 * 2.0 / std::f64::consts::PI * amplitude * kernel * omega
                / IRI_SPEED
                * suspension_over_road(omega);
            assert!(
                (got / expected - 1.0).abs() < 0.01,
                "λ = {lambda}: {got} against {expected}"
            );
        }
    }

    #[test]
    fn a_flat_or_tilted_road_has_no_roughness_and_scaling_scales_it() {
        // A constant slope moves both masses together (the start is at its slope): IRI 0.
        let tilted: Vec<f64> = (0..2000).map(|k| 0.01 * k as f64 * 0.1).collect();
        assert!(iri(&tilted, 0.1).unwrap() < 1e-9);
        let bumpy: Vec<f64> = (0..5000)
            .map(|k| (0.37 * k as f64).sin() * 0.003 + (0.05 * k as f64).cos() * 0.01)
            .collect();
        let twice: Vec<f64> = bumpy.iter().map(|h| 2.0 * h).collect();
        let (one, two) = (iri(&bumpy, 0.1).unwrap(), iri(&twice, 0.1).unwrap());
        assert!((two / one - 2.0).abs() < 1e-9, "{one} {two}");
        assert_eq!(iri(&[0.0], 0.1), None);
        assert_eq!(iri(&bumpy, 0.0), None);
    }

    #[test]
    fn levels_fall_in_their_classes() {
        assert_eq!(class_of(256e-6), Some(RoadClass::C));
        assert_eq!(class_of(128e-6), Some(RoadClass::C));
        assert_eq!(class_of(127e-6), Some(RoadClass::B));
        assert_eq!(class_of(1e-9), Some(RoadClass::A));
        assert_eq!(class_of(1.0), Some(RoadClass::H));
        assert_eq!(class_of(0.0), None);
        assert_eq!(class_of(f64::NAN), None);
    }

    #[test]
    fn a_class_line_fits_to_itself() {
        // A PSD that is exactly a class line (on a fine grid) fits to its level and w = 2.
        let n: Vec<f64> = (1..100_000).map(|k| k as f64 * 0.0001).collect();
        let gd = n
            .iter()
            .map(|n| 4.0 * 256e-6 * (n / N0).powf(-2.5))
            .collect();
        let fit = fit_class(&Welch { n, gd }, 0.0, 100.0).unwrap();
        assert!((fit.waviness - 2.5).abs() < 0.02, "{fit:?}");
        let n: Vec<f64> = (1..100_000).map(|k| k as f64 * 0.0001).collect();
        let gd = n.iter().map(|n| 256e-6 * (n / N0).powi(-2)).collect();
        let fit = fit_class(&Welch { n, gd }, 0.0, 100.0).unwrap();
        assert_eq!(fit.class, RoadClass::C);
        // A band's mean of n⁻² against its centre's: within 1 % for third octaves.
        assert!((fit.gd_n0 / 256e-6 - 1.0).abs() < 0.01, "{fit:?}");
        assert!((fit.waviness - 2.0).abs() < 0.01, "{fit:?}");
    }
}
