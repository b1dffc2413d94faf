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

#[test]
fn an_anti_roll_bar_is_a_spring_on_the_difference_of_its_axles_deflections() {
    // K gains k g gᵀ per bar, g the left corner's suspension deflection minus the right's:
    // r_w(right)z − r_w(left)z + (c + d) θ_cx. Each entry worked by hand from that.
    use fullcar::model::{Coordinate, FullCar, Params};
    let plain = FullCar::new(&Params::default()).unwrap();
    let mut p = Params::default();
    let (k_f, k_r) = (20_000.0, 12_000.0);
    p.set("k_arb_front", k_f).unwrap();
    p.set("k_arb_rear", k_r).unwrap();
    let barred = FullCar::new(&p).unwrap();
    let delta = barred.stiffness() - plain.stiffness();
    let track = p.c + p.d;
    let i = |q: Coordinate| q.index();
    let (w1, w2, w3, w4, roll) = (
        i(Coordinate::r_w1z),
        i(Coordinate::r_w2z),
        i(Coordinate::r_w3z),
        i(Coordinate::r_w4z),
        i(Coordinate::theta_cx),
    );
    let mut expected = nalgebra::SMatrix::<f64, 14, 14>::zeros();
    for (k, right, left) in [(k_f, w1, w2), (k_r, w3, w4)] {
        expected[(right, right)] += k;
        expected[(left, left)] += k;
        expected[(right, left)] -= k;
        expected[(left, right)] -= k;
        expected[(right, roll)] += k * track;
        expected[(roll, right)] += k * track;
        expected[(left, roll)] -= k * track;
        expected[(roll, left)] -= k * track;
        expected[(roll, roll)] += k * track * track;
    }
    // The sums k g gᵀ are rounded once per element (entries up to 1.5e5 N/m).
    assert!(
        (delta - expected).abs().max() < 1e-9,
        "{}",
        (delta - expected).abs().max()
    );
    // Mass, damping and the road's input are untouched, bit for bit; so is the car with bars
    // of zero stiffness, which are no elements at all.
    assert_eq!(barred.mass(), plain.mass());
    assert_eq!(barred.damping(), plain.damping());
    assert_eq!(barred.road_input(), plain.road_input());
    let mut zero = Params::default();
    zero.set("k_arb_front", 0.0).unwrap();
    zero.set("k_arb_rear", 0.0).unwrap();
    let zero = FullCar::new(&zero).unwrap();
    assert_eq!(zero.stiffness(), plain.stiffness());
    assert_eq!(zero.elements(), plain.elements());
}

#[test]
fn anti_roll_bars_stiffen_the_roll_mode_and_leave_bounce_and_pitch_where_they_were() {
    // A car symmetric left to right (the seat on the centre line): bounce and pitch deflect the
    // two corners of an axle alike, so the bars do not bend and those modes keep their
    // frequencies to the eigensolver's rounding; the body's roll mode stiffens.
    use fullcar::analysis::undamped_modes;
    use fullcar::model::{Coordinate, FullCar, Params};
    let mut p = Params::default();
    p.set("f", 0.0).unwrap();
    let plain = FullCar::new(&p).unwrap();
    p.set("k_arb_front", 20_000.0).unwrap();
    p.set("k_arb_rear", 20_000.0).unwrap();
    let barred = FullCar::new(&p).unwrap();
    let mode_of = |car: &FullCar, q: Coordinate| {
        undamped_modes(car)
            .into_iter()
            .max_by(|a, b| a.shares[q.index()].total_cmp(&b.shares[q.index()]))
            .unwrap()
            .frequency_hz
    };
    for q in [Coordinate::r_cz, Coordinate::theta_cy] {
        let (before, after) = (mode_of(&plain, q), mode_of(&barred, q));
        assert!(
            (after - before).abs() <= 1e-9 * before,
            "{q:?}: {before} Hz → {after} Hz"
        );
    }
    let (before, after) = (
        mode_of(&plain, Coordinate::theta_cx),
        mode_of(&barred, Coordinate::theta_cx),
    );
    // The bars add (k_f + k_r)(c + d)² = 90 000 N·m/rad to the springs' 56 250: the body's roll
    // frequency rises by well over a quarter (less than √(146 250 / 56 250) = 1.61, as the
    // tyres are in series and roll couples with the lateral motion).
    assert!(
        after > 1.25 * before && after < 1.61 * before,
        "roll {before} Hz → {after} Hz"
    );
}
