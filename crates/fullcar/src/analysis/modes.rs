//! Modal analysis: the undamped modes of `K φ = ω² M φ` and the damped modes of `A`, each
//! labelled by the coordinates that hold its energy.

use nalgebra::{Complex, DMatrix, DVector, SVector, SymmetricEigen};

use crate::model::{Coordinate, FullCar, N_DOF};
use crate::numerics::{N_STATE, StateSpace};

/// Shares of a mode's energy per coordinate, each in [0, 1], summing to 1.
pub type Shares = [f64; N_DOF];

/// An undamped mode: `K φ = ω² M φ`, `φᵀ M φ = 1`.
#[derive(Clone, Debug, PartialEq)]
pub struct UndampedMode {
    /// Natural frequency `ω / 2π`, Hz (0 for a rigid-body mode).
    pub frequency_hz: f64,
    /// `ω²`, 1/s².
    pub omega_squared: f64,
    /// Mass-normalised shape `φ`.
    pub shape: SVector<f64, N_DOF>,
    /// Kinetic-energy share of each coordinate, `m_i φ_i²`.
    pub shares: Shares,
    /// A rigid-body mode (the lateral drift): no stiffness holds it.
    pub rigid: bool,
}

/// How the four wheels move against one another in a mode: their vertical motions
/// `r_w1z..r_w4z` (right front, left front, right rear, left rear) projected on the four
/// patterns in phase (bounce), front against rear (pitch), right against left (roll) and
/// diagonally (warp), which are orthogonal: the name of the largest and its share of the
/// wheels' motion. `None` when the wheels do not move vertically.
pub fn wheel_pattern(wheels: [f64; 4]) -> Option<(&'static str, f64)> {
    let total: f64 = wheels.iter().map(|w| w * w).sum();
    if total <= 0.0 || !total.is_finite() {
        return None;
    }
    [
        ("bounce", [1.0, 1.0, 1.0, 1.0]),
        ("pitch", [1.0, 1.0, -1.0, -1.0]),
        ("roll", [1.0, -1.0, 1.0, -1.0]),
        ("warp", [1.0, -1.0, -1.0, 1.0]),
    ]
    .into_iter()
    .map(|(name, p)| {
        let dot: f64 = wheels.iter().zip(p).map(|(w, p)| w * p).sum();
        (name, dot * dot / (4.0 * total))
    })
    .max_by(|a, b| a.1.total_cmp(&b.1))
}

/// The wheels' vertical motions in a shape (indices of `r_w1z..r_w4z`).
fn wheel_motions(shape: impl Fn(usize) -> f64) -> [f64; 4] {
    std::array::from_fn(|w| shape(Coordinate::r_w1z.index() + w))
}

/// [`mode_label`], led for a wheel-hop mode (the wheels' vertical motion holding half its
/// energy or more) by the pattern of the four wheels: `"wheel hop, pitch pattern 96 %: wheel 1
/// hop 30 %, …"`.
pub fn mode_label_with_wheels(shares: &Shares, wheels: [f64; 4]) -> String {
    let label = mode_label(shares);
    let hop: f64 = (0..4).map(|w| shares[Coordinate::r_w1z.index() + w]).sum();
    match wheel_pattern(wheels) {
        Some((pattern, share)) if hop >= 0.5 => {
            format!(
                "wheel hop, {pattern} pattern {:.0} %: {label}",
                share * 100.0
            )
        }
        _ => label,
    }
}

/// How a damped mode moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DampedKind {
    /// A complex pair: a decaying oscillation.
    Oscillatory,
    /// A real eigenvalue: decays without oscillating.
    Overdamped,
    /// The double zero eigenvalue of the lateral drift.
    Rigid,
}

/// A damped mode: an eigenvalue `λ` of `A` (one of each complex pair) and its eigenvector.
#[derive(Clone, Debug, PartialEq)]
pub struct DampedMode {
    /// The eigenvalue, 1/s.
    pub eigenvalue: Complex<f64>,
    /// Damped frequency `|Im λ| / 2π`, Hz.
    pub frequency_hz: f64,
    /// Undamped natural frequency `|λ| / 2π`, Hz.
    pub natural_frequency_hz: f64,
    /// Damping ratio `−Re λ / |λ|` (1 for overdamped real roots, 0 for the rigid mode).
    pub damping_ratio: f64,
    /// Kinetic-energy-like share of each coordinate, `m_i |v_i|²` normalised.
    pub shares: Shares,
    /// `‖A v − λ v‖ / (‖A‖ ‖v‖)` of the eigenvector found.
    pub residual: f64,
    /// What kind of mode it is.
    pub kind: DampedKind,
    /// How many times this eigenvalue occurs (the four lateral wheels share theirs).
    pub multiplicity: usize,
    /// The wheels' vertical motions `r_w1z..r_w4z` in the eigenvector, turned so that the
    /// largest is real: their pattern ([`wheel_pattern`]).
    pub wheels: [f64; 4],
}

fn normalised(mut shares: Shares) -> Shares {
    let total: f64 = shares.iter().sum();
    if total > 0.0 {
        for s in &mut shares {
            *s /= total;
        }
    }
    shares
}

/// The undamped modes, lowest frequency first, rigid-body modes flagged.
pub fn undamped_modes(car: &FullCar) -> Vec<UndampedMode> {
    // M is diagonal: with S = M^-½ K M^-½ (symmetric), K φ = ω² M φ becomes S ψ = ω² ψ and
    // φ = M^-½ ψ is M-orthonormal when ψ is orthonormal.
    let root = car.mass().map(f64::sqrt);
    let s = car.stiffness().component_div(&(root * root.transpose()));
    let s = (s + s.transpose()) * 0.5;
    let eigen = SymmetricEigen::new(s);
    let scale = eigen.eigenvalues.abs().max();
    let mut modes: Vec<UndampedMode> = (0..N_DOF)
        .map(|k| {
            let omega_squared = eigen.eigenvalues[k];
            let shape = eigen.eigenvectors.column(k).component_div(&root);
            let rigid = omega_squared.abs() < 1e-10 * scale;
            let shares = normalised(std::array::from_fn(|i| car.mass()[i] * shape[i] * shape[i]));
            UndampedMode {
                frequency_hz: if rigid {
                    0.0
                } else {
                    omega_squared.max(0.0).sqrt() / std::f64::consts::TAU
                },
                omega_squared,
                shape,
                shares,
                rigid,
            }
        })
        .collect();
    modes.sort_by(|a, b| a.omega_squared.total_cmp(&b.omega_squared));
    modes
}

/// Solves `(A − σ I) x = b` repeatedly from `start`: inverse iteration towards the eigenvector
/// of the eigenvalue nearest `σ`, kept orthogonal to `others` (found for the same eigenvalue).
fn inverse_iteration(
    a: &DMatrix<Complex<f64>>,
    lambda: Complex<f64>,
    start: DVector<Complex<f64>>,
    others: &[DVector<Complex<f64>>],
) -> DVector<Complex<f64>> {
    let n = a.nrows();
    let scale = a.norm();
    // Shift off the eigenvalue by a hair so the matrix can be factorised.
    let sigma = lambda + Complex::new(1e-9 * scale, 1e-9 * scale);
    let shifted = a - DMatrix::<Complex<f64>>::identity(n, n) * sigma;
    let lu = shifted.lu();
    let mut v = start;
    for _ in 0..4 {
        for other in others {
            let projection = other.dotc(&v);
            v -= other * projection;
        }
        v = lu.solve(&v).unwrap_or(v);
        let norm = v.norm();
        if norm > 0.0 {
            v /= Complex::new(norm, 0.0);
        }
    }
    v
}

/// The damped modes: one per complex pair and per real eigenvalue, the drift once as rigid;
/// slowest first. `None` if the eigenvalues cannot be computed.
pub fn damped_modes(car: &FullCar) -> Option<Vec<DampedMode>> {
    let ss = StateSpace::new(car);
    let eigenvalues = ss.eigenvalues()?;
    let a_real = DMatrix::from_column_slice(N_STATE, N_STATE, ss.a().as_slice());
    let a = a_real.map(|x| Complex::new(x, 0.0));
    let scale = a_real.abs().max();
    let zero = 1e-7 * scale;
    let mut chosen: Vec<Complex<f64>> = eigenvalues
        .iter()
        .copied()
        .filter(|l| l.norm() > zero && l.im >= -1e-9 * scale)
        .map(|l| {
            if l.im.abs() <= 1e-9 * scale {
                Complex::new(l.re, 0.0)
            } else {
                l
            }
        })
        .collect();
    chosen.sort_by(|x, y| x.norm().total_cmp(&y.norm()));

    let mut modes = Vec::new();
    if eigenvalues.iter().any(|l| l.norm() <= zero) {
        let drift = FullCar::lateral_drift_shape();
        let mut position = crate::numerics::State::zeros();
        position.fixed_rows_mut::<N_DOF>(0).copy_from(&drift);
        modes.push(DampedMode {
            eigenvalue: Complex::new(0.0, 0.0),
            frequency_hz: 0.0,
            natural_frequency_hz: 0.0,
            damping_ratio: 0.0,
            shares: normalised(std::array::from_fn(|i| car.mass()[i] * drift[i] * drift[i])),
            residual: (ss.a() * position).norm() / (scale * position.norm()),
            kind: DampedKind::Rigid,
            multiplicity: eigenvalues.iter().filter(|l| l.norm() <= zero).count(),
            wheels: [0.0; 4],
        });
    }
    let mut found: Vec<(Complex<f64>, DVector<Complex<f64>>)> = Vec::new();
    for (k, &lambda) in chosen.iter().enumerate() {
        let same: Vec<DVector<Complex<f64>>> = found
            .iter()
            .filter(|(l, _)| (l - lambda).norm() < 1e-6 * lambda.norm())
            .map(|(_, v)| v.clone())
            .collect();
        // A start vector that is not special for any mode.
        let start = DVector::from_fn(N_STATE, |i, _| {
            Complex::new(
                1.0 + ((i * 7 + k * 13) % 11) as f64 * 0.1,
                ((i * 3 + k) % 5) as f64 * 0.1,
            )
        });
        let v = inverse_iteration(&a, lambda, start, &same);
        let residual = (&a * &v - &v * lambda).norm() / (a.norm() * v.norm());
        let shares = normalised(std::array::from_fn(|i| car.mass()[i] * v[i].norm_sqr()));
        let largest = (0..4)
            .map(|w| v[Coordinate::r_w1z.index() + w])
            .max_by(|a, b| a.norm().total_cmp(&b.norm()))
            .unwrap_or(Complex::new(1.0, 0.0));
        let turn = if largest.norm() > 0.0 {
            largest.conj() / largest.norm()
        } else {
            Complex::new(1.0, 0.0)
        };
        let wheels = wheel_motions(|i| (v[i] * turn).re);
        found.push((lambda, v));
        // A repeated eigenvalue is one mode of higher multiplicity.
        if !same.is_empty()
            && let Some(mode) = modes
                .iter_mut()
                .rev()
                .find(|m| (m.eigenvalue - lambda).norm() < 1e-6 * lambda.norm())
        {
            mode.multiplicity += 1;
            for (total, extra) in mode.shares.iter_mut().zip(shares) {
                *total += extra;
            }
            mode.shares = normalised(mode.shares);
            mode.residual = mode.residual.max(residual);
            continue;
        }
        let oscillatory = lambda.im > 0.0;
        modes.push(DampedMode {
            eigenvalue: lambda,
            frequency_hz: lambda.im.abs() / std::f64::consts::TAU,
            natural_frequency_hz: lambda.norm() / std::f64::consts::TAU,
            damping_ratio: if oscillatory {
                -lambda.re / lambda.norm()
            } else {
                1.0
            },
            shares,
            residual,
            kind: if oscillatory {
                DampedKind::Oscillatory
            } else {
                DampedKind::Overdamped
            },
            multiplicity: 1,
            wheels,
        });
    }
    Some(modes)
}

/// The coordinates holding at least 5 % of a mode's energy, largest first, at most four:
/// `"body bounce 82 %, seat vertical 11 %"`.
pub fn mode_label(shares: &Shares) -> String {
    let mut ranked: Vec<(Coordinate, f64)> = Coordinate::ALL
        .iter()
        .map(|&q| (q, shares[q.index()]))
        .collect();
    ranked.sort_by(|a, b| b.1.total_cmp(&a.1));
    ranked
        .iter()
        .take(4)
        .filter(|(_, share)| *share >= 0.05)
        .map(|(q, share)| format!("{} {:.0} %", q.motion(), share * 100.0))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The speed at which the paper's sine road, of half-wavelength `lambda` (m), drives a mode of
/// frequency `f` (Hz) head on: the road's period in space is `2λ`, so `v = 2 λ f`, m/s.
pub fn resonant_speed(frequency_hz: f64, lambda: f64) -> f64 {
    2.0 * lambda * frequency_hz
}
