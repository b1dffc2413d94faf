//! Helpers shared by the integration tests.
#![allow(dead_code)]

use fullcar::model::Params;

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
