//! One step of a run: the [`Stepper`] trait every stepping method implements, and the linear
//! methods' [`LinearStepper`]. Both the run (`simulate`) and the piecewise-linear solver
//! (`pwl`) build on it; neither needs the other.

use nalgebra::{DVector, DVectorView};

use super::discretise::Discrete;
use super::state_space::{Input, N_STATE, State};
use crate::model::N_WHEELS;

/// A map from one sample of a run to the next: the one place a stepping method meets the run.
///
/// The state is the car's `[q; q̇]` (28) followed by the states of any appended filters. The
/// linear methods (exact, Euler, RK4) are [`LinearStepper`]s over a [`Discrete`] map; a method
/// that switches between linear systems implements the same trait.
pub trait Stepper {
    /// Length of the state: 28 and the filter states.
    fn order(&self) -> usize;
    /// Advances `x` by one sample interval, the road going linearly from `u0` to `u1`.
    fn step(&mut self, x: &mut [f64], u0: &Input, u1: &Input);
}

/// The step of a linear discretisation, the car and its filters.
pub struct LinearStepper<'a> {
    discrete: &'a Discrete,
    next: DVector<f64>,
}

impl<'a> LinearStepper<'a> {
    /// Steps by `discrete`.
    pub fn new(discrete: &'a Discrete) -> Self {
        Self {
            discrete,
            next: DVector::zeros(discrete.filters().order),
        }
    }
}

impl Stepper for LinearStepper<'_> {
    fn order(&self) -> usize {
        N_STATE + self.discrete.filters().order
    }

    fn step(&mut self, x: &mut [f64], u0: &Input, u1: &Input) {
        let (car, filter) = x.split_at_mut(N_STATE);
        let blocks = self.discrete.filters();
        if blocks.order > 0 {
            // The filters read the car's state at the start of the step.
            let xv = DVectorView::from_slice(car, N_STATE);
            let xf = DVectorView::from_slice(filter, blocks.order);
            let u0v = DVectorView::from_slice(u0.as_slice(), N_WHEELS);
            let u1v = DVectorView::from_slice(u1.as_slice(), N_WHEELS);
            self.next.gemv(1.0, &blocks.phi_x, &xv, 0.0);
            self.next.gemv(1.0, &blocks.phi_f, &xf, 1.0);
            self.next.gemv(1.0, &blocks.gamma0, &u0v, 1.0);
            self.next.gemv(1.0, &blocks.gamma1, &u1v, 1.0);
            filter.copy_from_slice(self.next.as_slice());
        }
        let state = State::from_column_slice(car);
        car.copy_from_slice(car_step(self.discrete, &state, u0, u1).as_slice());
    }
}

/// One step of the car: `Φ x + Γ0 u0 + Γ1 u1`.
// clippy prefers `phi * x` by value, but `SMatrix` is `Copy`: by value, each step copies the
// 6 KB transition matrix before multiplying.
#[allow(clippy::op_ref)]
pub(crate) fn car_step(discrete: &Discrete, x: &State, u0: &Input, u1: &Input) -> State {
    discrete.phi() * x + discrete.gamma0() * u0 + discrete.gamma1() * u1
}
