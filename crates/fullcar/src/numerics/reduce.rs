//! Reducers: what a run keeps of an output, sample by sample, without keeping the samples.
//!
//! A [`Probe`] is a linear output and the reducers applied to it; the kernels evaluate the row
//! at every sample and feed the reducers, knowing nothing of what the output means.

use super::system::{Row, Sample};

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
    /// The first time `y` falls below `level`, in samples, linearly interpolated between the
    /// two samples around the crossing (so finer than a sample).
    FirstTimeBelow {
        /// The level.
        level: f64,
    },
    /// How long `y < level`, in sample intervals, each interval's share found by linear
    /// interpolation between its ends.
    TimeBelow {
        /// The level.
        level: f64,
    },
    /// How many times `y` falls below `level` (from `≥ level` at one sample to `< level` at
    /// the next).
    CrossingsBelow {
        /// The level.
        level: f64,
    },
    /// How many times `y` rises above `level` (from `≤ level` to `> level`).
    CrossingsAbove {
        /// The level.
        level: f64,
    },
}

/// The share of the interval from `y0` to `y1` (linear between them) spent below `level`.
pub(crate) fn fraction_below(y0: f64, y1: f64, level: f64) -> f64 {
    match (y0 < level, y1 < level) {
        (true, true) => 1.0,
        (false, false) => 0.0,
        (true, false) => (level - y0) / (y1 - y0),
        (false, true) => 1.0 - (level - y0) / (y1 - y0),
    }
}

/// What a reducer gives at the end of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reduced {
    /// A number (every reducer but the crossing).
    Value(f64),
    /// The sample of a crossing, or `None` if it never happened.
    Sample(Option<usize>),
    /// The time of a crossing in samples (a fraction between two), or `None` if it never
    /// happened.
    Time(Option<f64>),
}

impl Reduced {
    /// The number, or `NaN` for a crossing.
    pub fn value(self) -> f64 {
        match self {
            Reduced::Value(v) => v,
            Reduced::Sample(_) | Reduced::Time(_) => f64::NAN,
        }
    }

    /// The sample of a crossing, or `None`.
    pub fn sample(self) -> Option<usize> {
        match self {
            Reduced::Sample(k) => k,
            Reduced::Value(_) | Reduced::Time(_) => None,
        }
    }

    /// The time of a crossing in samples, or `None`.
    pub fn time(self) -> Option<f64> {
        match self {
            Reduced::Time(t) => t,
            Reduced::Sample(k) => k.map(|k| k as f64),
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
    Window {
        ring: Vec<f64>,
        sum: f64,
        max: f64,
    },
    First(Option<usize>),
    /// A quantity accumulated over intervals, with the previous sample.
    Interval {
        previous: f64,
        total: f64,
    },
    /// An interpolated first crossing, with the previous sample.
    FirstTime {
        previous: f64,
        first: Option<f64>,
    },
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
            Reducer::FirstTimeBelow { .. } => State::FirstTime {
                previous: f64::NAN,
                first: None,
            },
            Reducer::TimeBelow { .. }
            | Reducer::CrossingsBelow { .. }
            | Reducer::CrossingsAbove { .. } => State::Interval {
                previous: f64::NAN,
                total: 0.0,
            },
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

    /// Adds sample `k`.
    pub fn observe(&mut self, k: usize, sample: &Sample) {
        let mut slot = 0;
        for probe in &self.probes {
            let y = probe.row.eval(sample);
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
                State::Interval { total, .. } => Reduced::Value(total),
                State::FirstTime { first, .. } => Reduced::Time(first),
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
        (State::FirstTime { previous, first }, Reducer::FirstTimeBelow { level }) => {
            if first.is_none() && y < *level {
                *first = Some(if k == 0 {
                    0.0
                } else {
                    (k - 1) as f64 + (*level - *previous) / (y - *previous)
                });
            }
            *previous = y;
        }
        (State::Interval { previous, total }, reducer) => {
            if k > 0 {
                let p = *previous;
                *total += match *reducer {
                    Reducer::TimeBelow { level } => fraction_below(p, y, level),
                    Reducer::CrossingsBelow { level } => {
                        f64::from(u8::from(p >= level && y < level))
                    }
                    Reducer::CrossingsAbove { level } => {
                        f64::from(u8::from(p <= level && y > level))
                    }
                    _ => 0.0,
                };
            }
            *previous = y;
        }
        _ => {}
    }
}
