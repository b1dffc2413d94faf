//! Modal analysis against its definitions: `K φ = ω² M φ` with M-orthonormal shapes, and
//! damped eigenvalues that are the roots of `det(M s² + C s + K) = 0`.

mod common;

use fullcar::analysis::{DampedKind, damped_modes, undamped_modes};
use fullcar::model::{FullCar, N_DOF};
use nalgebra::{Complex, DMatrix, SMatrix};

#[test]
fn undamped_modes_solve_the_generalised_problem_with_m_orthonormal_shapes() {
    let car = FullCar::new(&common::lopsided_params()).unwrap();
    let modes = undamped_modes(&car);
    assert_eq!(modes.len(), N_DOF);
    assert_eq!(
        modes.iter().filter(|m| m.rigid).count(),
        1,
        "one rigid drift"
    );
    let m = SMatrix::<f64, N_DOF, N_DOF>::from_diagonal(car.mass());
    let k_scale = car.stiffness().abs().max();
    for (i, a) in modes.iter().enumerate() {
        let residual = car.stiffness() * a.shape - m * a.shape * a.omega_squared;
        // Rounding in a symmetric eigensolver: a few ulps of ‖K‖.
        assert!(
            residual.abs().max() < 1e-9 * k_scale,
            "mode {i}: residual {}",
            residual.abs().max()
        );
        for (j, b) in modes.iter().enumerate() {
            let product = (a.shape.transpose() * m * b.shape)[(0, 0)];
            let expected = if i == j { 1.0 } else { 0.0 };
            assert!(
                (product - expected).abs() < 1e-10,
                "φ{i}ᵀ M φ{j} = {product}"
            );
        }
        assert!((a.shares.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }
    assert!(
        modes
            .windows(2)
            .all(|w| w[0].omega_squared <= w[1].omega_squared),
        "sorted"
    );
}

#[test]
fn damped_eigenvalues_are_roots_of_the_characteristic_polynomial() {
    let car = FullCar::new(&common::lopsided_params()).unwrap();
    let modes = damped_modes(&car).unwrap();
    let count: usize = modes
        .iter()
        .map(|m| {
            m.multiplicity
                * if m.kind == DampedKind::Oscillatory {
                    2
                } else {
                    1
                }
        })
        .sum();
    assert_eq!(count, 2 * N_DOF, "all 28 eigenvalues accounted for");
    let complex = |m: &SMatrix<f64, N_DOF, N_DOF>| {
        DMatrix::from_fn(N_DOF, N_DOF, |i, j| Complex::new(m[(i, j)], 0.0))
    };
    let (m, c, k) = (
        complex(&SMatrix::from_diagonal(car.mass())),
        complex(car.damping()),
        complex(car.stiffness()),
    );
    for mode in modes.iter().filter(|m| m.kind != DampedKind::Rigid) {
        let s = mode.eigenvalue;
        let quadratic = &m * (s * s) + &c * s + &k;
        let singular = quadratic.clone().singular_values();
        let smallest = singular.min() / singular.max();
        // A root makes M s² + C s + K singular: its smallest singular value vanishes to
        // rounding (relative 1e-16 · condition); anywhere else it is of order 1e-3 or more.
        assert!(
            smallest < 1e-9,
            "λ = {s}: smallest singular value {smallest:e}"
        );
        assert!(
            mode.residual < 1e-9,
            "λ = {s}: eigenvector residual {:e}",
            mode.residual
        );
        let off_root = &m * ((s * 1.05) * (s * 1.05)) + &c * (s * 1.05) + &k;
        let singular = off_root.singular_values();
        assert!(
            singular.min() / singular.max() > 1e-7,
            "5 % off a root is not a root"
        );
    }
}

#[test]
fn the_modes_that_explain_the_paper_s_speed_peaks_are_labelled_by_what_moves() {
    let car = FullCar::new(&fullcar::model::Params::default()).unwrap();
    let modes = undamped_modes(&car);
    let label = |hz: f64| {
        let m = modes
            .iter()
            .min_by(|a, b| {
                (a.frequency_hz - hz)
                    .abs()
                    .total_cmp(&(b.frequency_hz - hz).abs())
            })
            .unwrap();
        fullcar::analysis::mode_label(&m.shares)
    };
    assert!(label(0.85).starts_with("body roll"), "{}", label(0.85));
    assert!(label(0.98).starts_with("body bounce"), "{}", label(0.98));
    assert!(label(1.89).starts_with("body pitch"), "{}", label(1.89));
}

#[test]
fn the_four_wheel_hop_modes_are_told_apart_by_their_pattern() {
    // Table 1's car: four hop modes near 10 Hz, one each of bounce, pitch, roll and warp (the
    // patterns are orthogonal, so each mode is nearly one of them), in the undamped and the
    // damped modes alike.
    use fullcar::analysis::{damped_modes, undamped_modes, wheel_pattern};
    use fullcar::model::Coordinate;
    let car = fullcar::model::FullCar::new(&fullcar::model::Params::default()).unwrap();
    let hop = |shares: &[f64]| {
        (0..4)
            .map(|w| shares[Coordinate::r_w1z.index() + w])
            .sum::<f64>()
    };
    let undamped: Vec<_> = undamped_modes(&car)
        .into_iter()
        .filter(|m| hop(&m.shares) > 0.5)
        .map(|m| {
            wheel_pattern(std::array::from_fn(|w| {
                m.shape[Coordinate::r_w1z.index() + w]
            }))
            .unwrap()
        })
        .collect();
    let damped: Vec<_> = damped_modes(&car)
        .unwrap()
        .into_iter()
        .filter(|m| hop(&m.shares) > 0.5)
        .map(|m| wheel_pattern(m.wheels).unwrap())
        .collect();
    for patterns in [undamped, damped] {
        let mut names: Vec<&str> = patterns.iter().map(|p| p.0).collect();
        names.sort();
        assert_eq!(names, ["bounce", "pitch", "roll", "warp"], "{patterns:?}");
        assert!(patterns.iter().all(|p| p.1 > 0.9), "{patterns:?}");
    }
    // A wheel alone is a quarter of each pattern.
    let alone = wheel_pattern([1.0, 0.0, 0.0, 0.0]).unwrap();
    assert!((alone.1 - 0.25).abs() < 1e-12);
}
