//! Discretisation: the map from one sample to the next, `x[k+1] = Φ x[k] + Γ0 u[k] + Γ1 u[k+1]`.
//!
//! All three methods see the same input: the road sampled at every step and taken as linear
//! in between. `exact` is then exact to rounding; `euler` and `rk4` are the classic explicit
//! methods applied to that same input, written as matrices so they share one stepping loop.

use std::fmt;
use std::str::FromStr;

use nalgebra::{DMatrix, SMatrix};

use super::state_space::{N_STATE, StateSpace};
use super::weighting::Weighting;
use crate::model::{Coordinate, N_DOF, N_WHEELS};
use crate::{Setting, Vocabulary};

/// How the continuous model is turned into a step-to-step map.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Method {
    /// First-order hold from one matrix exponential: exact for an input linear between samples.
    #[default]
    Exact,
    /// Forward Euler on the state-space form, as the paper used; first order, conditionally stable.
    Euler,
    /// Classic fourth-order Runge-Kutta, the input interpolated linearly within the step.
    Rk4,
}

impl Method {
    /// Every method, with the name the command line uses.
    pub const ALL: [(Method, &'static str); 3] = [
        (Method::Exact, "exact"),
        (Method::Euler, "euler"),
        (Method::Rk4, "rk4"),
    ];

    /// The command-line name of the method.
    pub fn name(self) -> &'static str {
        Method::ALL
            .iter()
            .find(|(m, _)| *m == self)
            .map(|(_, n)| *n)
            .expect("listed")
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Method::ALL
            .iter()
            .find(|(_, name)| *name == s)
            .map(|(m, _)| *m)
            .ok_or_else(|| format!("unknown method `{s}`: use exact, euler or rk4"))
    }
}

/// Why a discretisation cannot be used.
#[derive(Debug, Clone, PartialEq)]
pub enum DiscretiseError {
    /// Forward Euler diverges at this step for this model.
    EulerUnstable {
        /// The step asked for, s.
        dt: f64,
        /// The largest stable step, s.
        limit: f64,
    },
    /// The model has an undamped oscillation, on which forward Euler grows at any step.
    EulerNeverStable,
    /// The eigenvalues needed for Euler's stability limit could not be computed.
    EigenvaluesFailed,
}

impl DiscretiseError {
    /// The error in one line, the settings named in `words`.
    pub fn describe(&self, words: &dyn Vocabulary) -> String {
        let exact = words.assignment(Setting::Method, &"exact");
        match self {
            DiscretiseError::EulerUnstable { dt, limit } => format!(
                "{} s is beyond forward Euler's stability limit of {limit:.6} s for this model: use a smaller {} or {exact}",
                words.assignment(Setting::Dt, dt),
                words.name(Setting::Dt)
            ),
            DiscretiseError::EulerNeverStable => format!(
                "forward Euler is unstable at every {} for this model (it has an undamped mode): use {exact} or rk4",
                words.name(Setting::Dt)
            ),
            DiscretiseError::EigenvaluesFailed => format!(
                "the eigenvalues of the state matrix did not converge, so forward Euler's stability limit is unknown: use {exact} or rk4"
            ),
        }
    }
}

crate::error::display_with_plain_names!(DiscretiseError);

/// The step-to-step map `x[k+1] = Φ x[k] + Γ0 u[k] + Γ1 u[k+1]` for one step `dt`.
#[derive(Clone, Debug)]
pub struct Discrete {
    /// The method it was made with.
    pub method: Method,
    /// The step, s.
    pub dt: f64,
    /// State transition `Φ` (28 × 28).
    pub phi: SMatrix<f64, N_STATE, N_STATE>,
    /// Weight of the input at the start of the step, `Γ0` (28 × 4).
    pub gamma0: SMatrix<f64, N_STATE, N_WHEELS>,
    /// Weight of the input at the end of the step, `Γ1` (28 × 4).
    pub gamma1: SMatrix<f64, N_STATE, N_WHEELS>,
    /// The ISO 2631-1 weighting filters on the seat accelerations, discretised with the car.
    pub filters: FilterBlock,
}

/// The seat's ISO 2631-1 weighting filters (`Wk` on `r̈_dz`, `Wd` on `r̈_dy`), appended to the
/// car's state space and discretised with it by one exact matrix exponential:
/// `x_f[k+1] = Φ_x x[k] + Φ_f x_f[k] + Γ0 u[k] + Γ1 u[k+1]`, `a_w = C x_f`.
///
/// The block is always exact (first-order hold of the whole augmented system); with `euler` or
/// `rk4` it is driven by that method's vehicle states.
#[derive(Clone, Debug)]
pub struct FilterBlock {
    /// Number of filter states.
    pub order: usize,
    /// Coupling from the vehicle state, `order × 28`.
    pub phi_x: DMatrix<f64>,
    /// Filter state transition, `order × order`.
    pub phi_f: DMatrix<f64>,
    /// Weight of `u[k]`, `order × 4`.
    pub gamma0: DMatrix<f64>,
    /// Weight of `u[k+1]`, `order × 4`.
    pub gamma1: DMatrix<f64>,
    /// Outputs `a_wz`, `a_wy` from the filter states, `2 × order` (the filters have no
    /// feedthrough, their low-pass factor being strictly proper).
    pub c: DMatrix<f64>,
}

/// The weighted seat axes: `(coordinate, weighting)`, in the order of `a_w`.
pub const SEAT_WEIGHTINGS: [(Coordinate, Weighting); 2] = [
    (Coordinate::r_dz, Weighting::Wk),
    (Coordinate::r_dy, Weighting::Wd),
];

/// The car's state space with the seat filters appended: `(A_aug, B_aug, C_out, order)`.
fn augmented(ss: &StateSpace) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, usize) {
    let filters: Vec<_> = SEAT_WEIGHTINGS
        .iter()
        .map(|(q, w)| (*q, w.filter()))
        .collect();
    let order: usize = filters.iter().map(|(_, f)| f.order()).sum();
    let n = N_STATE + order;
    let mut a = DMatrix::<f64>::zeros(n, n);
    a.view_mut((0, 0), (N_STATE, N_STATE)).copy_from(&ss.a);
    let mut b = DMatrix::<f64>::zeros(n, N_WHEELS);
    b.view_mut((0, 0), (N_STATE, N_WHEELS)).copy_from(&ss.b);
    let mut c = DMatrix::<f64>::zeros(filters.len(), order);
    let mut offset = N_STATE;
    for (axis, (q, filter)) in filters.iter().enumerate() {
        let k = filter.order();
        // The filter's input is the seat acceleration: row N_DOF + q of A x + B u.
        let row = N_DOF + q.index();
        let a_row = ss.a.row(row);
        let b_row = ss.b.row(row);
        a.view_mut((offset, offset), (k, k)).copy_from(&filter.a);
        for i in 0..k {
            for j in 0..N_STATE {
                a[(offset + i, j)] = filter.b[i] * a_row[j];
            }
            for j in 0..N_WHEELS {
                b[(offset + i, j)] = filter.b[i] * b_row[j];
            }
        }
        assert_eq!(filter.d, 0.0, "ISO weightings are strictly proper");
        c.view_mut((axis, offset - N_STATE), (1, k))
            .copy_from(&filter.c);
        offset += k;
    }
    (a, b, c, order)
}

impl Discrete {
    /// Discretises `ss` with step `dt` (s, positive and finite) by `method`.
    ///
    /// For `euler`, fails when `dt` is at or beyond the stability limit.
    pub fn new(ss: &StateSpace, dt: f64, method: Method) -> Result<Self, DiscretiseError> {
        let (a_aug, b_aug, c_out, order) = augmented(ss);
        let (phi_aug, gamma0_aug, gamma1_aug) = first_order_hold(&a_aug, &b_aug, dt);
        let filters = FilterBlock {
            order,
            phi_x: phi_aug.view((N_STATE, 0), (order, N_STATE)).into_owned(),
            phi_f: phi_aug
                .view((N_STATE, N_STATE), (order, order))
                .into_owned(),
            gamma0: gamma0_aug.rows(N_STATE, order).into_owned(),
            gamma1: gamma1_aug.rows(N_STATE, order).into_owned(),
            c: c_out,
        };
        let (phi, gamma0, gamma1) = match method {
            // The vehicle block of the augmented exponential is the vehicle's own exponential.
            Method::Exact => (
                phi_aug.fixed_view::<N_STATE, N_STATE>(0, 0).into_owned(),
                gamma0_aug
                    .fixed_view::<N_STATE, N_WHEELS>(0, 0)
                    .into_owned(),
                gamma1_aug
                    .fixed_view::<N_STATE, N_WHEELS>(0, 0)
                    .into_owned(),
            ),
            Method::Euler => {
                let limit = euler_stability_limit(ss).ok_or(DiscretiseError::EigenvaluesFailed)?;
                if limit == 0.0 {
                    return Err(DiscretiseError::EulerNeverStable);
                }
                if dt >= limit {
                    return Err(DiscretiseError::EulerUnstable { dt, limit });
                }
                (SMatrix::identity() + ss.a * dt, ss.b * dt, SMatrix::zeros())
            }
            Method::Rk4 => runge_kutta_4(ss, dt),
        };
        Ok(Self {
            method,
            dt,
            phi,
            gamma0,
            gamma1,
            filters,
        })
    }
}

type Blocks = (
    SMatrix<f64, N_STATE, N_STATE>,
    SMatrix<f64, N_STATE, N_WHEELS>,
    SMatrix<f64, N_STATE, N_WHEELS>,
);

/// Splits a 28 × 36 block row `[Φ Γa Γb]` into its three blocks.
fn split(row: &DMatrix<f64>) -> Blocks {
    (
        row.fixed_view::<N_STATE, N_STATE>(0, 0).into_owned(),
        row.fixed_view::<N_STATE, N_WHEELS>(0, N_STATE).into_owned(),
        row.fixed_view::<N_STATE, N_WHEELS>(0, N_STATE + N_WHEELS)
            .into_owned(),
    )
}

/// First-order hold. With `u(t) = u[k] + (u[k+1] − u[k])·τ/dt`,
///
/// `exp([[A dt, B dt, 0], [0, 0, I], [0, 0, 0]]) = [[Φ, Θ1, Θ2], [0, I, I], [0, 0, I]]`
///
/// where `Θ1 = ∫₀^dt e^{A(dt−s)} B ds` and `Θ2 = ∫₀^dt e^{A(dt−s)} B s/dt ds`, so
/// `Γ0 = Θ1 − Θ2` and `Γ1 = Θ2`. No inverse of `A` is needed, which matters: `A` is singular.
pub fn first_order_hold(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    dt: f64,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let (n, m) = (a.nrows(), b.ncols());
    let size = n + 2 * m;
    let mut augmented = DMatrix::<f64>::zeros(size, size);
    augmented.view_mut((0, 0), (n, n)).copy_from(&(a * dt));
    augmented.view_mut((0, n), (n, m)).copy_from(&(b * dt));
    augmented.view_mut((n, n + m), (m, m)).fill_with_identity();
    let exponential = augmented.exp();
    let phi = exponential.view((0, 0), (n, n)).into_owned();
    let theta1 = exponential.view((0, n), (n, m)).into_owned();
    let theta2 = exponential.view((0, n + m), (n, m)).into_owned();
    (phi, &theta1 - &theta2, theta2)
}

/// Classic RK4 on `ẋ = A x + B u(t)` with `u` linear over the step, written as matrices by
/// stepping the columns of `[I 0 0]` (the state) with inputs `[0 I 0]` (`u[k]`) and `[0 0 I]`
/// (`u[k+1]`) at once.
fn runge_kutta_4(ss: &StateSpace, dt: f64) -> Blocks {
    let n = N_STATE + 2 * N_WHEELS;
    let a = DMatrix::from_column_slice(N_STATE, N_STATE, ss.a.as_slice());
    let b = DMatrix::from_column_slice(N_STATE, N_WHEELS, ss.b.as_slice());
    let mut x0 = DMatrix::<f64>::zeros(N_STATE, n);
    x0.view_mut((0, 0), (N_STATE, N_STATE)).fill_with_identity();
    let mut u_start = DMatrix::<f64>::zeros(N_WHEELS, n);
    u_start
        .view_mut((0, N_STATE), (N_WHEELS, N_WHEELS))
        .fill_with_identity();
    let mut u_end = DMatrix::<f64>::zeros(N_WHEELS, n);
    u_end
        .view_mut((0, N_STATE + N_WHEELS), (N_WHEELS, N_WHEELS))
        .fill_with_identity();
    let u_mid = (&u_start + &u_end) * 0.5;
    let rate = |x: &DMatrix<f64>, u: &DMatrix<f64>| &a * x + &b * u;
    let k1 = rate(&x0, &u_start);
    let k2 = rate(&(&x0 + &k1 * (dt / 2.0)), &u_mid);
    let k3 = rate(&(&x0 + &k2 * (dt / 2.0)), &u_mid);
    let k4 = rate(&(&x0 + &k3 * dt), &u_end);
    let x1 = &x0 + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
    split(&x1)
}

/// The largest step for which forward Euler does not grow: `|1 + λ dt| < 1` for every
/// eigenvalue `λ` of `A` with a negative real part gives `dt < −2 Re λ / |λ|²`.
///
/// Eigenvalues at zero (the lateral drift) are marginal at any step and are left out. Returns
/// 0 when an eigenvalue away from zero has no negative real part (an undamped mode), `None`
/// when the eigenvalues cannot be computed.
pub fn euler_stability_limit(ss: &StateSpace) -> Option<f64> {
    let eigenvalues = ss.eigenvalues()?;
    let scale = ss.a.abs().max();
    let mut limit = f64::INFINITY;
    for lambda in eigenvalues {
        let size = lambda.norm();
        if size <= 1e-7 * scale {
            continue;
        }
        if lambda.re >= -1e-12 * scale {
            return Some(0.0);
        }
        limit = limit.min(-2.0 * lambda.re / (size * size));
    }
    Some(limit)
}
