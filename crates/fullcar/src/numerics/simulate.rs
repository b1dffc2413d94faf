//! Stepping: a run of the car over a road at constant speed, sampled every `dt`.

use nalgebra::{DVector, DVectorView, SVector};

use super::discretise::{Discrete, DiscretiseError, Method};
use super::state_space::{Input, State, StateSpace};
use crate::model::{FullCar, N_DOF};
use crate::road::Road;
use crate::{Setting, Vocabulary};

/// The most samples one run may hold (about 3.7 GB of results): a guard against a typo such
/// as `--dt 1e-9` filling the memory.
pub const MAX_SAMPLES: usize = 10_000_000;

/// Why a run's settings are not usable.
#[derive(Debug, Clone, PartialEq)]
pub enum RunError {
    /// A setting that must be positive and finite is not.
    NotPositive {
        /// [`Setting::Dt`] or [`Setting::Duration`].
        setting: Setting,
        /// Its value, s.
        value: f64,
    },
    /// The speed is negative or not finite.
    BadSpeed(f64),
    /// The step is longer than the run.
    StepLongerThanRun {
        /// The step, s.
        dt: f64,
        /// The run's duration, s.
        duration: f64,
    },
    /// The duration is not a whole number of steps.
    NotWholeSteps {
        /// The step, s.
        dt: f64,
        /// The run's duration, s.
        duration: f64,
        /// `duration / dt`.
        steps: f64,
    },
    /// The run would hold more samples than [`MAX_SAMPLES`].
    TooManySamples {
        /// The step, s.
        dt: f64,
        /// The run's duration, s.
        duration: f64,
        /// How many samples it would be.
        samples: f64,
    },
    /// The discretisation cannot be used (forward Euler beyond its limit).
    Discretise(DiscretiseError),
}

impl RunError {
    /// The error in one line, the settings named in `words`.
    pub fn describe(&self, words: &dyn Vocabulary) -> String {
        match self {
            RunError::NotPositive { setting, value } => format!(
                "{} is not allowed: it must be a finite number of seconds greater than zero",
                words.assignment(*setting, value)
            ),
            RunError::BadSpeed(speed) => format!(
                "{} is not allowed: it must be a finite number of m/s, zero or more",
                words.assignment(Setting::Speed, speed)
            ),
            RunError::StepLongerThanRun { dt, duration } => format!(
                "{} s is larger than {} s: the run would have no step",
                words.assignment(Setting::Dt, dt),
                words.assignment(Setting::Duration, duration)
            ),
            RunError::NotWholeSteps {
                dt,
                duration,
                steps,
            } => format!(
                "{} s is not a whole number of {} s steps ({steps:.4}): choose a {} that divides it",
                words.assignment(Setting::Duration, duration),
                words.assignment(Setting::Dt, dt),
                words.name(Setting::Dt)
            ),
            RunError::TooManySamples {
                dt,
                duration,
                samples,
            } => format!(
                "{} s at {} s is {samples} samples, more than the {MAX_SAMPLES} one run may hold",
                words.assignment(Setting::Duration, duration),
                words.assignment(Setting::Dt, dt)
            ),
            RunError::Discretise(e) => e.describe(words),
        }
    }
}

impl From<DiscretiseError> for RunError {
    fn from(error: DiscretiseError) -> Self {
        RunError::Discretise(error)
    }
}

crate::error::display_with_plain_names!(RunError);

/// The settings of one run at constant speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSettings {
    /// Speed `v`, m/s. Default 20 m/s, the paper's.
    pub speed: f64,
    /// Duration of the run, s. Default 6.25 s, the paper's (125 m at 20 m/s).
    pub duration: f64,
    /// Sample interval and step `dt`, s. Default 1 ms.
    pub dt: f64,
    /// Discretisation method. Default `exact`.
    pub method: Method,
}

impl Default for RunSettings {
    fn default() -> Self {
        Self {
            speed: 20.0,
            duration: 6.25,
            dt: 0.001,
            method: Method::Exact,
        }
    }
}

impl RunSettings {
    /// The number of steps of the run, after checking the settings: `duration / dt`, a whole
    /// number (to 1e-9 relative, so that 6.25 / 0.001 counts as 6250).
    pub fn steps(&self) -> Result<usize, RunError> {
        for (setting, value) in [(Setting::Dt, self.dt), (Setting::Duration, self.duration)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(RunError::NotPositive { setting, value });
            }
        }
        if !(self.speed.is_finite() && self.speed >= 0.0) {
            return Err(RunError::BadSpeed(self.speed));
        }
        if self.dt > self.duration {
            return Err(RunError::StepLongerThanRun {
                dt: self.dt,
                duration: self.duration,
            });
        }
        let steps = self.duration / self.dt;
        if steps + 1.0 > MAX_SAMPLES as f64 {
            return Err(RunError::TooManySamples {
                dt: self.dt,
                duration: self.duration,
                samples: steps.round() + 1.0,
            });
        }
        if (steps - steps.round()).abs() > 1e-9 * steps {
            return Err(RunError::NotWholeSteps {
                dt: self.dt,
                duration: self.duration,
                steps,
            });
        }
        Ok(steps.round() as usize)
    }
}

/// The result of a run: the road, the state and the model's accelerations at every sample.
#[derive(Clone, Debug)]
pub struct Trajectory {
    /// Sample interval, s.
    pub dt: f64,
    /// Speed, m/s.
    pub speed: f64,
    /// Road heights `r_1..r_4` at each sample, m.
    pub inputs: Vec<Input>,
    /// State `[q; q̇]` at each sample (m, rad, m/s, rad/s).
    pub states: Vec<State>,
    /// Accelerations `q̈ = (A x + B u)` lower half, at each sample (m/s², rad/s²).
    pub accelerations: Vec<SVector<f64, N_DOF>>,
    /// The seat accelerations weighted by ISO 2631-1, `[a_wz (Wk), a_wy (Wd)]`, m/s².
    pub weighted: Vec<[f64; 2]>,
}

impl Trajectory {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// `true` when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// Time of sample `k`, s. Computed as `k·dt`, so it does not drift.
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.dt
    }

    /// Distance travelled at sample `k`, `x = v·t`, m.
    pub fn distance(&self, k: usize) -> f64 {
        self.speed * self.time(k)
    }
}

/// The road heights at every sample of a run: `r(v·k·dt)` for `k = 0..=steps`.
pub fn sample_road(road: &dyn Road, speed: f64, dt: f64, steps: usize) -> Vec<Input> {
    (0..=steps)
        .map(|k| Input::from(road.heights(speed * (k as f64 * dt))))
        .collect()
}

/// Steps `x[k+1] = Φ x[k] + Γ0 u[k] + Γ1 u[k+1]` from `x0` through the sampled inputs; returns
/// one state per input.
// clippy prefers `phi * x` by value, but `SMatrix` is `Copy`: by value, each step copies the
// 6 KB transition matrix before multiplying.
#[allow(clippy::op_ref)]
pub fn step(discrete: &Discrete, x0: State, inputs: &[Input]) -> Vec<State> {
    let mut states = Vec::with_capacity(inputs.len());
    let Some(first) = inputs.first() else {
        return states;
    };
    let mut x = x0;
    states.push(x);
    let mut u_previous = first;
    for u in &inputs[1..] {
        x = &discrete.phi * &x + &discrete.gamma0 * u_previous + &discrete.gamma1 * u;
        states.push(x);
        u_previous = u;
    }
    states
}

/// The ISO 2631-1 weighted seat accelerations at every sample: the filter block of `discrete`
/// stepped alongside the vehicle states, from rest.
pub fn weighted_accelerations(
    discrete: &Discrete,
    states: &[State],
    inputs: &[Input],
) -> Vec<[f64; 2]> {
    let filters = &discrete.filters;
    let mut xf = DVector::<f64>::zeros(filters.order);
    let mut next = DVector::<f64>::zeros(filters.order);
    let mut out = Vec::with_capacity(states.len());
    for k in 0..states.len() {
        let a_w = &filters.c * &xf;
        out.push([a_w[0], a_w[1]]);
        if k + 1 == states.len() {
            break;
        }
        let x = DVectorView::from_slice(states[k].as_slice(), states[k].len());
        let u0 = DVectorView::from_slice(inputs[k].as_slice(), inputs[k].len());
        let u1 = DVectorView::from_slice(inputs[k + 1].as_slice(), inputs[k + 1].len());
        next.gemv(1.0, &filters.phi_x, &x, 0.0);
        next.gemv(1.0, &filters.phi_f, &xf, 1.0);
        next.gemv(1.0, &filters.gamma0, &u0, 1.0);
        next.gemv(1.0, &filters.gamma1, &u1, 1.0);
        std::mem::swap(&mut xf, &mut next);
    }
    out
}

/// Runs the car over the road from rest at static equilibrium (`x = 0`): discretises, samples
/// the road, steps, and evaluates the accelerations at every sample.
pub fn simulate(
    car: &FullCar,
    road: &dyn Road,
    settings: &RunSettings,
) -> Result<Trajectory, RunError> {
    let steps = settings.steps()?;
    let ss = StateSpace::new(car);
    let discrete = Discrete::new(&ss, settings.dt, settings.method)?;
    let inputs = sample_road(road, settings.speed, settings.dt, steps);
    let states = step(&discrete, State::zeros(), &inputs);
    let accelerations = states
        .iter()
        .zip(&inputs)
        .map(|(x, u)| ss.accelerations(x, u))
        .collect();
    let weighted = weighted_accelerations(&discrete, &states, &inputs);
    Ok(Trajectory {
        dt: settings.dt,
        speed: settings.speed,
        inputs,
        states,
        accelerations,
        weighted,
    })
}
