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
    /// The excursions of `y` below `level`: when it first falls below, how long it stays
    /// below and how many times it falls below (see [`Excursions`]).
    Below {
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

/// The excursions of an output below a level over a run, times in samples.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Excursions {
    /// The first sample below the level, or `None`.
    pub first_sample: Option<usize>,
    /// When it first falls below, interpolated linearly between the samples around the
    /// crossing (0 if it starts below), or `None`.
    pub first_time: Option<f64>,
    /// How long it is below, in sample intervals, each interval's share interpolated.
    pub time: f64,
    /// How many times it falls below: from `≥ level` at one sample to `< level` at the next
    /// (a run that starts below does not count it).
    pub count: usize,
}

impl Excursions {
    /// Adds the interval from the previous sample `p` (sample `k − 1`) to `y` (sample `k`); at
    /// `k = 0`, the first sample alone.
    #[inline]
    pub(crate) fn add(&mut self, k: usize, p: f64, y: f64, level: f64) {
        if y < level && self.first_sample.is_none() {
            self.first_sample = Some(k);
            self.first_time = Some(if k == 0 {
                0.0
            } else {
                (k - 1) as f64 + (level - p) / (y - p)
            });
        }
        if k > 0 {
            self.time += fraction_below(p, y, level);
            self.count += usize::from(p >= level && y < level);
        }
    }
}

/// What a reducer gives at the end of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reduced {
    /// A number (every reducer but [`Reducer::Below`]).
    Value(f64),
    /// The excursions below a level.
    Below(Excursions),
}

impl Reduced {
    /// The number, or `NaN` for excursions.
    pub fn value(self) -> f64 {
        match self {
            Reduced::Value(v) => v,
            Reduced::Below(_) => f64::NAN,
        }
    }

    /// The excursions, or none for a number.
    pub fn excursions(self) -> Excursions {
        match self {
            Reduced::Below(e) => e,
            Reduced::Value(_) => Excursions::default(),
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
    /// Crossings upwards, with the previous sample.
    Above {
        previous: f64,
        count: f64,
    },
    /// Excursions below, with the previous sample.
    Below {
        previous: f64,
        excursions: Excursions,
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
            Reducer::CrossingsAbove { .. } => State::Above {
                previous: f64::NAN,
                count: 0.0,
            },
            Reducer::Below { .. } => State::Below {
                previous: f64::NAN,
                excursions: Excursions::default(),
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
                State::Above { count, .. } => Reduced::Value(count),
                State::Below { excursions, .. } => Reduced::Below(excursions),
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
        (State::Above { previous, count }, Reducer::CrossingsAbove { level }) => {
            if k > 0 {
                *count += f64::from(u8::from(*previous <= *level && y > *level));
            }
            *previous = y;
        }
        (
            State::Below {
                previous,
                excursions,
            },
            Reducer::Below { level },
        ) => {
            excursions.add(k, *previous, y, *level);
            *previous = y;
        }
        _ => {}
    }
}
