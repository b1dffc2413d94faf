//! The assembled matrices against the paper's printed equations and the properties an
//! energy-derived model must have.
//!
//! `K = Σ k g gᵀ` and `C = Σ c g gᵀ` over the force elements of eq. 2-3. The printed equations
//! 6-19 are typed here independently, bracket by bracket, from the paper's text; every row must
//! agree except roll (eq. 11), which as printed leaves out the seat's lateral element
//! (docs/model.md).

mod common;

use fullcar::model::{Coordinate, FullCar, N_DOF, Params};
use nalgebra::{SMatrix, SymmetricEigen};
use proptest::prelude::*;

use common::{Row, printed_matrix};

#[test]
fn stiffness_and_damping_rows_are_the_printed_equations_except_roll() {
    let p = common::lopsided_params();
    let car = FullCar::new(&p).unwrap();
    let roll = Coordinate::theta_cx.index();
    for (damping, model) in [(false, car.stiffness()), (true, car.damping())] {
        let printed = printed_matrix(&p, damping);
        for i in (0..N_DOF).filter(|&i| i != roll) {
            let difference = (model.row(i) - printed.row(i)).abs().max();
            assert!(
                difference < 1e-9,
                "row {} ({}) of {} differs from the paper by {difference}",
                i,
                Coordinate::ALL[i].name(),
                if damping { "C" } else { "K" }
            );
        }
        // Roll: the energy adds k_dy·h·[r_dy − r_cy + h·θ_cx] (and the same with c_dy).
        let coefficient = if damping { p.c_dy } else { p.k_dy };
        let mut missing = Row::zeros();
        missing[Coordinate::r_dy.index()] = coefficient * p.h;
        missing[Coordinate::r_cy.index()] = -coefficient * p.h;
        missing[roll] = coefficient * p.h * p.h;
        let difference = (model.row(roll) - printed.row(roll) - missing.transpose())
            .abs()
            .max();
        assert!(
            difference < 1e-9,
            "roll row differs beyond the seat-lateral terms by {difference}"
        );
        assert!(
            (printed - printed.transpose()).abs().max() > 1.0,
            "the as-printed matrix should be asymmetric (docs/model.md)"
        );
    }
}

#[test]
fn road_input_is_the_tyre_stiffness_on_its_own_wheel() {
    let p = common::lopsided_params();
    let car = FullCar::new(&p).unwrap();
    for (wheel, q) in Coordinate::WHEEL_Z.iter().enumerate() {
        for i in 0..N_DOF {
            let expected = if i == q.index() { p.k_r()[wheel] } else { 0.0 };
            assert_eq!(car.road_input()[(i, wheel)], expected, "F[{i}, {wheel}]");
        }
    }
}

#[test]
fn mass_matrix_is_the_kinetic_energy_of_eq_1() {
    let p = common::lopsided_params();
    let car = FullCar::new(&p).unwrap();
    let expected = [
        p.m_d, p.m_d, p.m_c, p.m_c, p.I_cy, p.I_cx, p.m_w, p.m_w, p.m_w, p.m_w, p.m_w, p.m_w,
        p.m_w, p.m_w,
    ];
    assert_eq!(car.mass().as_slice(), expected);
}

/// Smallest eigenvalue of a symmetric matrix, relative to its largest.
fn smallest_relative_eigenvalue(m: &SMatrix<f64, N_DOF, N_DOF>) -> f64 {
    let eigen = SymmetricEigen::new(*m);
    eigen.eigenvalues.min() / eigen.eigenvalues.abs().max()
}

#[test]
fn lateral_drift_costs_no_energy_and_nothing_else_does() {
    let car = FullCar::new(&Params::default()).unwrap();
    let drift = FullCar::lateral_drift_shape();
    assert!((car.stiffness() * drift).abs().max() < 1e-9);
    assert!((car.damping() * drift).abs().max() < 1e-9);
    // Exactly one zero eigenvalue of K: the drift is the only shape that strains nothing.
    let eigen = SymmetricEigen::new(*car.stiffness());
    let scale = eigen.eigenvalues.abs().max();
    let zeros = eigen
        .eigenvalues
        .iter()
        .filter(|l| l.abs() < 1e-10 * scale)
        .count();
    assert_eq!(zeros, 1, "eigenvalues of K: {}", eigen.eigenvalues);
}

proptest! {
    /// Symmetry is exact by construction; positive semidefiniteness holds to rounding, so the
    /// smallest eigenvalue may be negative by about 1e-15 of the largest, never more than 1e-12.
    #[test]
    fn stiffness_and_damping_are_symmetric_positive_semidefinite(
        scale in prop::collection::vec(0.2f64..5.0, 36),
    ) {
        let mut p = Params::default();
        for (info, s) in fullcar::model::PARAMETERS.iter().zip(&scale) {
            let value = p.get(info.name).unwrap() * s;
            p.set(info.name, value).unwrap();
        }
        let car = FullCar::new(&p).unwrap();
        prop_assert_eq!(*car.stiffness(), car.stiffness().transpose());
        prop_assert_eq!(*car.damping(), car.damping().transpose());
        prop_assert!(smallest_relative_eigenvalue(car.stiffness()) > -1e-12);
        prop_assert!(smallest_relative_eigenvalue(car.damping()) > -1e-12);
        prop_assert!(car.mass().iter().all(|&m| m > 0.0));
    }
}

#[test]
fn the_exported_matrices_are_the_model_s_state_space() {
    // From M, C, K, F as exported, the state space written out here: A = [0 I; −M⁻¹K −M⁻¹C],
    // B = [0; M⁻¹F], and the outputs' acceleration rows the lower half of A and B.
    let car = FullCar::new(&common::lopsided_params()).unwrap();
    let matrices = fullcar::analysis::model_matrices(&car);
    let get = |name: &str| matrices.iter().find(|m| m.name == name).unwrap();
    let (m, c, k, f) = (get("M"), get("C"), get("K"), get("F"));
    let (a, b, cy, dy) = (get("A"), get("B"), get("C_y"), get("D_y"));
    assert_eq!(m.rows[0], "r_dz");
    assert_eq!(a.rows[14], "r_dz_dot");
    assert_eq!(cy.rows[28], "r_dz_ddot");
    assert_eq!(f.columns, ["r_1", "r_2", "r_3", "r_4"]);
    let n = 14;
    for i in 0..n {
        for j in 0..n {
            let expected_upper = f64::from(u8::from(i == j));
            assert_eq!(a.values[i][j], 0.0);
            assert_eq!(a.values[i][n + j], expected_upper);
            let lower_k = -k.values[i][j] / m.values[i][i];
            let lower_c = -c.values[i][j] / m.values[i][i];
            assert!((a.values[n + i][j] - lower_k).abs() <= 1e-12 * lower_k.abs().max(1.0));
            assert!((a.values[n + i][n + j] - lower_c).abs() <= 1e-12 * lower_c.abs().max(1.0));
            assert_eq!(cy.values[2 * n + i][j], a.values[n + i][j]);
        }
        for w in 0..4 {
            assert_eq!(b.values[i][w], 0.0);
            let expected = f.values[i][w] / m.values[i][i];
            assert!((b.values[n + i][w] - expected).abs() <= 1e-12 * expected.abs().max(1.0));
            assert_eq!(dy.values[2 * n + i][w], b.values[n + i][w]);
        }
    }
}
