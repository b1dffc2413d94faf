//! Force elements: a spring and a damper acting on one linear deflection.
//!
//! Every term of the paper's potential energy (eq. 2) and dissipation function (eq. 3) is
//! `k/2 · δ²` or `c/2 · δ̇²` with `δ = gᵀ q − r`, where `g` is a constant vector over the 14
//! coordinates and `r` is a road height (tyres only). This module lists those elements; the
//! matrices are assembled from them in [`super::FullCar`].

use nalgebra::SVector;

use super::coordinates::{Coordinate, N_DOF};
use super::params::Params;

/// A linear spring-damper on the deflection `δ = gᵀ q − r_road`.
#[derive(Clone, Debug, PartialEq)]
pub struct ForceElement {
    /// What the element is, in words (`"suspension vertical, wheel 1"`).
    pub label: String,
    /// Name of the stiffness parameter (`"k_w1z"`).
    pub stiffness_name: &'static str,
    /// Name of the damping parameter (`"c_w1z"`), `None` for the undamped tyres.
    pub damping_name: Option<&'static str>,
    /// Stiffness `k`, N/m.
    pub stiffness: f64,
    /// Damping `c`, N·s/m.
    pub damping: f64,
    /// The deflection's coefficients `g` over the coordinates (dimensionless or m).
    pub g: SVector<f64, N_DOF>,
    /// The wheel (0-based) whose road height is subtracted from the deflection, for tyres.
    pub road: Option<usize>,
}

impl ForceElement {
    /// The deflection `δ = gᵀ q − r` for coordinates `q` and road heights `r`, m.
    pub fn deflection(&self, q: &SVector<f64, N_DOF>, r: &[f64; 4]) -> f64 {
        self.g.dot(q) - self.road.map_or(0.0, |wheel| r[wheel])
    }
}

/// Builds a deflection vector from `(coordinate, coefficient)` terms.
fn deflection(terms: &[(Coordinate, f64)]) -> SVector<f64, N_DOF> {
    let mut g = SVector::zeros();
    for &(q, coefficient) in terms {
        g[q.index()] += coefficient;
    }
    g
}

/// The names of the per-wheel parameters, indexed by wheel.
const K_WZ: [&str; 4] = ["k_w1z", "k_w2z", "k_w3z", "k_w4z"];
const C_WZ: [&str; 4] = ["c_w1z", "c_w2z", "c_w3z", "c_w4z"];
const K_WY: [&str; 4] = ["k_w1y", "k_w2y", "k_w3y", "k_w4y"];
const C_WY: [&str; 4] = ["c_w1y", "c_w2y", "c_w3y", "c_w4y"];
const K_R: [&str; 4] = ["k_r1", "k_r2", "k_r3", "k_r4"];

/// The 14 force elements of the paper's model, in the order of eq. 2: seat vertical and
/// lateral, four vertical suspensions, four lateral suspensions, four tyres.
pub fn paper_elements(p: &Params) -> Vec<ForceElement> {
    use Coordinate::*;
    let mut elements = vec![
        ForceElement {
            label: "seat vertical".into(),
            stiffness_name: "k_dz",
            damping_name: Some("c_dz"),
            stiffness: p.k_dz,
            damping: p.c_dz,
            g: deflection(&[(r_dz, 1.0), (r_cz, -1.0), (theta_cy, p.e), (theta_cx, -p.f)]),
            road: None,
        },
        ForceElement {
            label: "seat lateral".into(),
            stiffness_name: "k_dy",
            damping_name: Some("c_dy"),
            stiffness: p.k_dy,
            damping: p.c_dy,
            g: deflection(&[(r_dy, 1.0), (r_cy, -1.0), (theta_cx, p.h)]),
            road: None,
        },
    ];
    // Where each wheel's suspension meets the body: pitch lever (front −a, rear +b) and roll
    // lever (right −c, left +d), the signs of eq. 2.
    let pitch_lever = [-p.a, -p.a, p.b, p.b];
    let roll_lever = [-p.c, p.d, -p.c, p.d];
    let (k_wz, c_wz, k_wy, c_wy, k_r) = (p.k_wz(), p.c_wz(), p.k_wy(), p.c_wy(), p.k_r());
    for wheel in 0..4 {
        elements.push(ForceElement {
            label: format!("suspension vertical, wheel {}", wheel + 1),
            stiffness_name: K_WZ[wheel],
            damping_name: Some(C_WZ[wheel]),
            stiffness: k_wz[wheel],
            damping: c_wz[wheel],
            g: deflection(&[
                (r_cz, 1.0),
                (Coordinate::WHEEL_Z[wheel], -1.0),
                (theta_cy, pitch_lever[wheel]),
                (theta_cx, roll_lever[wheel]),
            ]),
            road: None,
        });
    }
    for wheel in 0..4 {
        elements.push(ForceElement {
            label: format!("suspension lateral, wheel {}", wheel + 1),
            stiffness_name: K_WY[wheel],
            damping_name: Some(C_WY[wheel]),
            stiffness: k_wy[wheel],
            damping: c_wy[wheel],
            g: deflection(&[(r_cy, 1.0), (Coordinate::WHEEL_Y[wheel], -1.0)]),
            road: None,
        });
    }
    for wheel in 0..4 {
        elements.push(ForceElement {
            label: format!("tyre, wheel {}", wheel + 1),
            stiffness_name: K_R[wheel],
            damping_name: None,
            stiffness: k_r[wheel],
            damping: 0.0,
            g: deflection(&[(Coordinate::WHEEL_Z[wheel], 1.0)]),
            road: Some(wheel),
        });
    }
    elements
}
