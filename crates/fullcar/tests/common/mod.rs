//! Helpers shared by the integration tests (the command line's tests include this file too).
#![allow(dead_code)]

use std::path::Path;

use fullcar::model::{Coordinate, N_DOF, Params};
use nalgebra::{SMatrix, SVector};

/// A car whose wheels, levers and sides all differ, so that an index or sign mixed up in the
/// assembly cannot hide behind a symmetry of Table 1.
pub fn lopsided_params() -> Params {
    let mut p = Params::default();
    let values = [
        ("k_w1z", 21000.0),
        ("k_w2z", 23000.0),
        ("k_w3z", 27000.0),
        ("k_w4z", 29000.0),
        ("k_w1y", 11000.0),
        ("k_w2y", 13000.0),
        ("k_w3y", 17000.0),
        ("k_w4y", 19000.0),
        ("c_w1z", 900.0),
        ("c_w2z", 1100.0),
        ("c_w3z", 1300.0),
        ("c_w4z", 1700.0),
        ("c_w1y", 1500.0),
        ("c_w2y", 1550.0),
        ("c_w3y", 1650.0),
        ("c_w4y", 1750.0),
        ("k_r1", 140000.0),
        ("k_r2", 150000.0),
        ("k_r3", 160000.0),
        ("k_r4", 170000.0),
        ("c", 0.7),
        ("d", 0.8),
        ("e", 0.45),
        ("f", 0.3),
        ("h", 0.55),
    ];
    for (name, value) in values {
        p.set(name, value).unwrap();
    }
    p
}

/// Largest absolute entry of a slice.
pub fn max_abs<'a>(values: impl IntoIterator<Item = &'a f64>) -> f64 {
    values.into_iter().fold(0.0, |m, v| m.max(v.abs()))
}

pub type Row = SVector<f64, N_DOF>;

fn vector(terms: &[(Coordinate, f64)]) -> Row {
    let mut v = Row::zeros();
    for &(q, x) in terms {
        v[q.index()] += x;
    }
    v
}

/// The brackets of eq. 2 and the printed equations 6-19, as rows of `K` (with stiffnesses) or
/// `C` (with damping coefficients): `row[i] = Σ multiplier · coefficient · bracket`.
pub fn printed_matrix(p: &Params, damping: bool) -> SMatrix<f64, N_DOF, N_DOF> {
    use Coordinate::*;
    let seat_z = vector(&[(r_dz, 1.0), (r_cz, -1.0), (theta_cy, p.e), (theta_cx, -p.f)]);
    let seat_y = vector(&[(r_dy, 1.0), (r_cy, -1.0), (theta_cx, p.h)]);
    let wz = [
        vector(&[
            (r_cz, 1.0),
            (r_w1z, -1.0),
            (theta_cy, -p.a),
            (theta_cx, -p.c),
        ]),
        vector(&[
            (r_cz, 1.0),
            (r_w2z, -1.0),
            (theta_cy, -p.a),
            (theta_cx, p.d),
        ]),
        vector(&[
            (r_cz, 1.0),
            (r_w3z, -1.0),
            (theta_cy, p.b),
            (theta_cx, -p.c),
        ]),
        vector(&[(r_cz, 1.0), (r_w4z, -1.0), (theta_cy, p.b), (theta_cx, p.d)]),
    ];
    let wy = [r_w1y, r_w2y, r_w3y, r_w4y].map(|w| vector(&[(r_cy, 1.0), (w, -1.0)]));
    let tyre = [r_w1z, r_w2z, r_w3z, r_w4z].map(|w| vector(&[(w, 1.0)]));
    let (s_z, s_y, w_z, w_y, r) = if damping {
        (p.c_dz, p.c_dy, p.c_wz(), p.c_wy(), [0.0; 4])
    } else {
        (p.k_dz, p.k_dy, p.k_wz(), p.k_wy(), p.k_r())
    };
    let mut rows = [Row::zeros(); N_DOF];
    rows[0] = s_z * seat_z; // eq. 6
    rows[1] = s_y * seat_y; // eq. 7
    rows[2] = -s_z * seat_z + (0..4).map(|i| w_z[i] * wz[i]).sum::<Row>(); // eq. 8
    rows[3] = -s_y * seat_y + (0..4).map(|i| w_y[i] * wy[i]).sum::<Row>(); // eq. 9
    rows[4] = s_z * p.e * seat_z - w_z[0] * p.a * wz[0] - w_z[1] * p.a * wz[1]
        + w_z[2] * p.b * wz[2]
        + w_z[3] * p.b * wz[3]; // eq. 10
    rows[5] = -s_z * p.f * seat_z - w_z[0] * p.c * wz[0] + w_z[1] * p.d * wz[1]
        - w_z[2] * p.c * wz[2]
        + w_z[3] * p.d * wz[3]; // eq. 11 as printed
    for i in 0..4 {
        rows[6 + i] = -w_z[i] * wz[i] + r[i] * tyre[i]; // eq. 12-15
        rows[10 + i] = -w_y[i] * wy[i]; // eq. 16-19
    }
    SMatrix::from_rows(&rows.map(|r| r.transpose()))
}

/// A CSV of numbers: its header and rows.
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut reader = csv::Reader::from_path(path).unwrap();
    let header = reader.headers().unwrap().iter().map(String::from).collect();
    let rows = reader
        .records()
        .map(|r| r.unwrap().iter().map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}
