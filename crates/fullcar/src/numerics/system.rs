//! Outputs as linear rows `y = C x + D u`, and the car's state space with the weighting filters
//! its outputs need appended.
//!
//! The analysis layer asks for [`Signal`]s in the model's terms (an acceleration, a tyre load,
//! a weighted seat acceleration); a [`System`] turns each into a [`Row`] over the variables of a
//! sample, which the stepping code evaluates without knowing what it means.

use nalgebra::{DMatrix, SVector};

use super::lti::Siso;
use super::state_space::{N_STATE, StateSpace};
use super::weighting::Weighting;
use crate::model::{Coordinate, FullCar, N_DOF, N_WHEELS};

/// A variable a linear output reads at a sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Var {
    /// The road height under a wheel (0-based), m.
    Road(usize),
    /// A state of the car: `q` (0..14), then `q̇` (14..28).
    State(usize),
    /// A state of the appended weighting filters (0-based).
    Filter(usize),
}

/// A linear output `y = Σ c·v`, its terms summed in the order they are listed (so that two
/// paths building the same row add the same numbers in the same order). Zero terms are left out.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Row {
    terms: Vec<(Var, f64)>,
}

impl Row {
    /// A row from its terms, in order; zero coefficients are dropped.
    pub fn new(terms: impl IntoIterator<Item = (Var, f64)>) -> Self {
        Self {
            terms: terms.into_iter().filter(|(_, c)| *c != 0.0).collect(),
        }
    }

    /// The terms, in the order they are summed.
    pub fn terms(&self) -> &[(Var, f64)] {
        &self.terms
    }

    /// The row at a sample: road heights `u`, car state `x` (28) and filter states `xf`.
    /// A variable outside the slices reads as zero.
    pub fn eval(&self, u: &[f64], x: &[f64], xf: &[f64]) -> f64 {
        let mut y = 0.0;
        for &(var, c) in &self.terms {
            let v = match var {
                Var::Road(w) => u.get(w),
                Var::State(j) => x.get(j),
                Var::Filter(j) => xf.get(j),
            };
            y += c * v.copied().unwrap_or(0.0);
        }
        y
    }
}

/// A signal of the car that a run can report, in the model's terms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Signal {
    /// A coordinate `q_i` (m or rad).
    Displacement(Coordinate),
    /// Its rate `q̇_i` (m/s or rad/s).
    Velocity(Coordinate),
    /// Its acceleration `q̈_i` as the model gives it, `(A x + B u)` (m/s² or rad/s²).
    Acceleration(Coordinate),
    /// The deflection `δ = gᵀq − r` of a force element, by its index among the car's elements, m.
    Deflection(usize),
    /// The dynamic load `k_r (r − r_wz)` of a wheel's tyre (0-based wheel), N: positive when the
    /// tyre is compressed more than at rest.
    TyreLoad(usize),
    /// A coordinate's acceleration weighted by an ISO 2631-1 filter, m/s²: the filter is
    /// appended to the system's states.
    Weighted(Coordinate, Weighting),
}

/// A weighting filter appended to the car: its input signal, where its states start, its
/// realisation.
#[derive(Clone, Debug)]
struct Appended {
    input: (Coordinate, Weighting),
    offset: usize,
    filter: Siso,
}

/// The car's state space with the weighting filters of the weighted signals asked for
/// appended to it: `[x; x_f]`, the filters driven by accelerations of the car.
///
/// ```
/// use fullcar::model::{Coordinate, FullCar, Params};
/// use fullcar::numerics::{Signal, System, Weighting};
/// let car = FullCar::new(&Params::default())?;
/// let plain = System::new(&car, &[]);
/// assert_eq!(plain.filter_order(), 0);
/// let seat = Signal::Weighted(Coordinate::r_dz, Weighting::Wk);
/// let weighted = System::new(&car, &[seat]);
/// assert!(weighted.filter_order() > 0 && weighted.row(&seat).is_some());
/// assert!(plain.row(&seat).is_none(), "not appended, so not available");
/// # Ok::<(), fullcar::model::ParamError>(())
/// ```
#[derive(Clone, Debug)]
pub struct System {
    ss: StateSpace,
    appended: Vec<Appended>,
    order: usize,
    elements: Vec<(SVector<f64, N_DOF>, Option<usize>)>,
    k_r: [f64; N_WHEELS],
}

impl System {
    /// The car's state space, with one filter appended for each distinct weighted signal among
    /// `signals`, in the order they first appear.
    pub fn new(car: &FullCar, signals: &[Signal]) -> Self {
        let mut appended: Vec<Appended> = Vec::new();
        let mut order = 0;
        for signal in signals {
            if let Signal::Weighted(q, weighting) = *signal
                && !appended.iter().any(|a| a.input == (q, weighting))
            {
                let filter = weighting.filter();
                let states = filter.order();
                appended.push(Appended {
                    input: (q, weighting),
                    offset: order,
                    filter,
                });
                order += states;
            }
        }
        Self {
            ss: StateSpace::new(car),
            appended,
            order,
            elements: car.elements().iter().map(|e| (*e.g(), e.road())).collect(),
            k_r: car.params().k_r(),
        }
    }

    /// The car's own state space.
    pub fn state_space(&self) -> &StateSpace {
        &self.ss
    }

    /// Number of appended filter states.
    pub fn filter_order(&self) -> usize {
        self.order
    }

    /// The row that gives `signal` at a sample, or `None` for a weighted signal whose filter
    /// was not appended or an element that does not exist.
    pub fn row(&self, signal: &Signal) -> Option<Row> {
        let (a, b) = (self.ss.a(), self.ss.b());
        Some(match *signal {
            Signal::Displacement(q) => Row::new([(Var::State(q.index()), 1.0)]),
            Signal::Velocity(q) => Row::new([(Var::State(N_DOF + q.index()), 1.0)]),
            Signal::Acceleration(q) => {
                let i = N_DOF + q.index();
                let x = (0..N_STATE).map(|j| (Var::State(j), a[(i, j)]));
                let u = (0..N_WHEELS).map(|w| (Var::Road(w), b[(i, w)]));
                Row::new(x.chain(u))
            }
            Signal::Deflection(element) => {
                let (g, road) = self.elements.get(element)?;
                let q = (0..N_DOF).map(|j| (Var::State(j), g[j]));
                Row::new(q.chain(road.map(|w| (Var::Road(w), -1.0))))
            }
            Signal::TyreLoad(w) => {
                let k = *self.k_r.get(w)?;
                let wheel = Coordinate::WHEEL_Z[w].index();
                Row::new([(Var::State(wheel), -k), (Var::Road(w), k)])
            }
            Signal::Weighted(q, weighting) => {
                let appended = self.appended.iter().find(|a| a.input == (q, weighting))?;
                let (c, d) = (appended.filter.c(), appended.filter.d());
                let states = (0..c.len()).map(|j| (Var::Filter(appended.offset + j), c[j]));
                // The ISO weightings are strictly proper (d = 0); a feedthrough would add d
                // times the filter's input, the acceleration.
                let input = self.row(&Signal::Acceleration(q))?;
                let through = input.terms.into_iter().map(|(v, a)| (v, d * a));
                Row::new(states.chain(through))
            }
        })
    }

    /// The augmented state space `[A 0; B_f C_q A_f]`, `[B; B_f D_q]` of the car and its
    /// filters, each filter driven by its coordinate's acceleration (row `N_DOF + q` of
    /// `A x + B u`).
    pub fn augmented(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = N_STATE + self.order;
        let (a_car, b_car) = (self.ss.a(), self.ss.b());
        let mut a = DMatrix::<f64>::zeros(n, n);
        a.view_mut((0, 0), (N_STATE, N_STATE)).copy_from(a_car);
        let mut b = DMatrix::<f64>::zeros(n, N_WHEELS);
        b.view_mut((0, 0), (N_STATE, N_WHEELS)).copy_from(b_car);
        for appended in &self.appended {
            let (filter, offset) = (&appended.filter, N_STATE + appended.offset);
            let k = filter.order();
            let row = N_DOF + appended.input.0.index();
            a.view_mut((offset, offset), (k, k)).copy_from(filter.a());
            for i in 0..k {
                for j in 0..N_STATE {
                    a[(offset + i, j)] = filter.b()[i] * a_car[(row, j)];
                }
                for j in 0..N_WHEELS {
                    b[(offset + i, j)] = filter.b()[i] * b_car[(row, j)];
                }
            }
        }
        (a, b)
    }
}
