//! Reducers: what a run keeps of an output, sample by sample, without keeping the samples.
//!
//! A [`Probe`] is a linear output and the reducers applied to it; the kernels evaluate the row
//! at every sample and feed the reducers, knowing nothing of what the output means.

use super::system::Row;

/// What a run keeps of one output `y[k]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reducer {
    /// `max |y|`.
    PeakAbs,
    /// `max y`.
    Max,
    /// `min y`.
    Min,
    /// `Σ y²`.
    SumSquares,
    /// `Σ y⁴`.
    SumFourth,
    /// The largest mean of `y²` over `window` consecutive samples (a running mean square),
    /// counted once the first window is full.
    MaxWindowMeanSquare {
        /// Samples in the window (at least 1).
        window: usize,
    },
    /// The first sample at which `y < level`.
    FirstBelow {
        /// The level.
        level: f64,
    },
}

/// What a reducer gives at the end of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reduced {
    /// A number (every reducer but the crossing).
    Value(f64),
    /// The sample of a crossing, or `None` if it never happened.
    Sample(Option<usize>),
}

impl Reduced {
    /// The number, or `NaN` for a crossing.
    pub fn value(self) -> f64 {
        match self {
            Reduced::Value(v) => v,
            Reduced::Sample(_) => f64::NAN,
        }
    }

    /// The sample of a crossing, or `None`.
    pub fn sample(self) -> Option<usize> {
        match self {
            Reduced::Sample(k) => k,
            Reduced::Value(_) => None,
        }
    }
}

/// A linear output and what to keep of it.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    /// The output.
    pub row: Row,
    /// The reducers, each giving one [`Reduced`] in this order.
    pub reducers: Vec<Reducer>,
}

impl Probe {
    /// An output with its reducers.
    pub fn new(row: Row, reducers: impl Into<Vec<Reducer>>) -> Self {
        Self {
            row,
            reducers: reducers.into(),
        }
    }
}

/// The running state of one reducer over one run.
#[derive(Clone, Debug)]
enum State {
    Fold(f64),
    Window { ring: Vec<f64>, sum: f64, max: f64 },
    First(Option<usize>),
}

impl State {
    fn new(reducer: &Reducer) -> Self {
        match reducer {
            Reducer::PeakAbs | Reducer::SumSquares | Reducer::SumFourth => State::Fold(0.0),
            Reducer::Max => State::Fold(f64::NEG_INFINITY),
            Reducer::Min => State::Fold(f64::INFINITY),
            Reducer::MaxWindowMeanSquare { window } => State::Window {
                ring: vec![0.0; (*window).max(1)],
                sum: 0.0,
                max: 0.0,
            },
            Reducer::FirstBelow { .. } => State::First(None),
        }
    }
}

/// The reducers of a set of probes over one run, fed one sample at a time: the single-run
/// path, which the batched kernel (many runs as matrix columns) is tested against.
#[derive(Clone, Debug)]
pub struct Accumulator {
    probes: Vec<Probe>,
    states: Vec<State>,
}

impl Accumulator {
    /// Empty reducers for `probes`.
    pub fn new(probes: &[Probe]) -> Self {
        let states = probes
            .iter()
            .flat_map(|p| p.reducers.iter().map(State::new))
            .collect();
        Self {
            probes: probes.to_vec(),
            states,
        }
    }

    /// Adds sample `k`: road heights `u`, car state `x`, filter states `xf`.
    pub fn observe(&mut self, k: usize, u: &[f64], x: &[f64], xf: &[f64]) {
        let mut slot = 0;
        for probe in &self.probes {
            let y = probe.row.eval(u, x, xf);
            for reducer in &probe.reducers {
                update(&mut self.states[slot], reducer, k, y);
                slot += 1;
            }
        }
    }

    /// Adds sample `k` given as one value per probe, already evaluated.
    pub fn observe_values(&mut self, k: usize, values: &[f64]) {
        let mut slot = 0;
        for (probe, &y) in self.probes.iter().zip(values) {
            for reducer in &probe.reducers {
                update(&mut self.states[slot], reducer, k, y);
                slot += 1;
            }
        }
    }

    /// What every reducer kept, probe by probe, in the order asked.
    pub fn finish(self) -> Vec<Reduced> {
        self.states
            .into_iter()
            .map(|state| match state {
                State::Fold(v) => Reduced::Value(v),
                // A window longer than the run never fills, and keeps 0.
                State::Window { max, .. } => Reduced::Value(max),
                State::First(k) => Reduced::Sample(k),
            })
            .collect()
    }
}

/// One sample into one reducer. The arithmetic is the batched kernel's, term for term.
fn update(state: &mut State, reducer: &Reducer, k: usize, y: f64) {
    match (state, reducer) {
        (State::Fold(p), Reducer::PeakAbs) => *p = p.max(y.abs()),
        (State::Fold(m), Reducer::Max) => *m = m.max(y),
        (State::Fold(m), Reducer::Min) => *m = m.min(y),
        (State::Fold(s), Reducer::SumSquares) => *s += y * y,
        (State::Fold(s), Reducer::SumFourth) => {
            let y2 = y * y;
            *s += y2 * y2;
        }
        (State::Window { ring, sum, max }, Reducer::MaxWindowMeanSquare { .. }) => {
            let w = ring.len();
            let slot = k % w;
            // The sample leaving the window is taken off as the new one comes in.
            let leaving = if k >= w { ring[slot] * ring[slot] } else { 0.0 };
            *sum += y * y - leaving;
            ring[slot] = y;
            if k + 1 >= w {
                *max = max.max(*sum / w as f64);
            }
        }
        (State::First(first), Reducer::FirstBelow { level }) if first.is_none() && y < *level => {
            *first = Some(k);
        }
        _ => {}
    }
}
