//! How the left track of a random road follows the right: a constant correlation, or the
//! frequency-dependent one of an isotropic surface.
//!
//! The isotropic model is Dodds and Robson's (C. J. Dodds, J. D. Robson, "The description of
//! road surface roughness", Journal of Sound and Vibration 31(2), 1973, 175–183): the surface's
//! statistics are the same in every direction, so two parallel tracks a distance `B` apart are
//! two lines through one random field. If each track has the displacement PSD
//! `G_d(n) ∝ n^(−w)`, the surface's two-dimensional spectrum is `∝ |κ|^(−(w+1))`, and the
//! cross-spectrum of the tracks over their auto-spectrum is real:
//!
//! `ρ(n) = 2 / Γ(w/2) · (z/2)^(w/2) · K_(w/2)(z)`,  `z = 2π n B`,
//!
//! (`K_ν` the modified Bessel function of the second kind), which is 1 for long wavelengths and
//! falls to 0 for wavelengths short against the track: for ISO 8608's `w = 2` it is `z K₁(z)`,
//! for `w = 1` `e^(−z)`, for `w = 3` `(1 + z) e^(−z)`. The coherence `|G_RL|² / (G_R G_L)` is
//! `ρ(n)²`.

use serde::{Deserialize, Serialize};

/// How the left track is correlated with the right.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Coherence {
    /// One correlation `ρ` at every wavenumber (the road's `correlation` setting).
    #[default]
    Constant,
    /// The isotropic surface's `ρ(n)` for tracks `track_width` apart (module docs).
    Isotropic,
}

impl Coherence {
    /// Every model, in the order the docs list them.
    pub const ALL: [Coherence; 2] = [Coherence::Constant, Coherence::Isotropic];

    /// Its name in settings (`constant`, `isotropic`).
    pub fn name(self) -> &'static str {
        match self {
            Coherence::Constant => "constant",
            Coherence::Isotropic => "isotropic",
        }
    }
}

impl std::fmt::Display for Coherence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The correlation `ρ(n)` of two tracks `track_width` metres apart on an isotropic surface whose
/// tracks have the PSD `∝ n^(−waviness)` (module docs), at wavenumber `n` cycles/m; `waviness`
/// above 0. 1 at `n = 0`, falling monotonically to 0.
pub fn isotropic_correlation(n: f64, track_width: f64, waviness: f64) -> f64 {
    let z = std::f64::consts::TAU * n * track_width;
    let nu = waviness / 2.0;
    if z.is_nan() || nu.is_nan() || nu <= 0.0 {
        return f64::NAN;
    }
    if z < 1e-12 {
        return 1.0;
    }
    if z > 700.0 {
        return 0.0;
    }
    (2.0 / libm::tgamma(nu)) * libm::pow(z / 2.0, nu) * bessel_k(nu, z)
}

/// `K_ν(z)` for `ν > 0`, `0 < z ≤ 700`, from `K_ν(z) = ∫₀^∞ e^(−z cosh t) cosh(νt) dt` by the
/// trapezoidal rule: the integrand is analytic in the strip `|Im t| < π/2` and decays
/// double-exponentially, so a step `h` errs by about `e^(−π²/h)` of the integral (1e-21 at
/// `h = 0.2`), far below rounding. Summed past the integrand's peak (`sinh t = ν/z`) until a
/// term no longer counts.
fn bessel_k(nu: f64, z: f64) -> f64 {
    const H: f64 = 0.2;
    let peak = (nu / z).asinh();
    let term = |t: f64| libm::exp(-z * libm::cosh(t)) * libm::cosh(nu * t);
    let mut sum = 0.5 * term(0.0);
    for k in 1..20_000 {
        let t = k as f64 * H;
        let value = term(t);
        sum += value;
        if t > peak && value <= 1e-18 * sum {
            break;
        }
    }
    H * sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_isotropic_correlation_meets_its_closed_forms() {
        // Half-integer orders have elementary K_ν: w = 1, 3, 5 give e^(−z), (1 + z) e^(−z),
        // (z² + 3z + 3) e^(−z) / 3; w = 2 gives z K₁(z), K₁(1) = 0.6019072301972346 (Abramowitz
        // and Stegun, table 9.8). Tolerance 1e-13: the rule's error is far below rounding, and
        // the sum of some tens of terms rounds to about 1e-15.
        let b = 1.5;
        for n in [0.001, 0.01, 0.1, 0.3, 1.0, 3.0] {
            let z = std::f64::consts::TAU * n * b;
            let cases = [
                (1.0, (-z).exp()),
                (3.0, (1.0 + z) * (-z).exp()),
                (5.0, (z * z + 3.0 * z + 3.0) * (-z).exp() / 3.0),
            ];
            for (w, exact) in cases {
                let got = isotropic_correlation(n, b, w);
                assert!(
                    (got - exact).abs() <= 1e-13,
                    "w = {w}, n = {n}: {got} vs {exact}"
                );
            }
        }
        let n = 1.0 / (std::f64::consts::TAU * b);
        assert!((isotropic_correlation(n, b, 2.0) - 0.6019072301972346).abs() < 1e-13);
        assert_eq!(isotropic_correlation(0.0, b, 2.0), 1.0);
        assert_eq!(isotropic_correlation(1e3, b, 2.0), 0.0);
    }

    #[test]
    fn the_isotropic_correlation_falls_from_one_to_zero() {
        let mut last = 1.0;
        for k in 0..200 {
            let n = 1e-4 * 1.07f64.powi(k);
            let rho = isotropic_correlation(n, 1.5, 2.0);
            assert!(rho <= last && rho >= 0.0, "n = {n}: {rho} after {last}");
            last = rho;
        }
        assert!(last < 1e-12);
    }
}
