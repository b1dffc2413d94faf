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
    /// `max y` over the run, between samples too: on each step, the cubic through the two
    /// samples' values and rates (Hermite), whose error is `O(dt⁴)`. Needs the probe's
    /// `Between` rows; without them, `max y` over the samples.
    MaxBetween {
        /// The step, s.
        dt: f64,
    },
    /// `min y` over the run, between samples too (as [`Reducer::MaxBetween`]).
    MinBetween {
        /// The step, s.
        dt: f64,
    },
}

impl Reducer {
    /// Whether it reads between samples ([`Reducer::MaxBetween`], [`Reducer::MinBetween`]).
    pub fn between(&self) -> bool {
        matches!(
            self,
            Reducer::MaxBetween { .. } | Reducer::MinBetween { .. }
        )
    }
}

/// What a reducer between samples needs beside `y`: its rate, split into the part the
/// state gives at a sample (`c·q̇` for `y = c·q + d·r + e`) and the road part `d·r`, whose rate
/// over a step is its difference over the step (the road is linear between samples).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Between {
    /// `c·q̇`: the row's displacement coefficients on the matching velocities.
    pub velocity: Row,
    /// `d·r`: the row's road terms.
    pub road: Row,
}

impl Between {
    /// The rows for `row`, if it reads displacements, road heights and constants only (a
    /// velocity, a filter or a nonlinear correction in it would need more than the state to
    /// give its rate).
    pub fn of(row: &Row) -> Option<Self> {
        use super::state_space::N_STATE;
        use super::system::Var;
        let half = N_STATE / 2;
        let mut velocity = Vec::new();
        let mut road = Vec::new();
        for &(var, c) in row.terms() {
            match var {
                Var::State(i) if i < half => velocity.push((Var::State(i + half), c)),
                Var::Road(w) => road.push((Var::Road(w), c)),
                Var::One => {}
                _ => return None,
            }
        }
        Some(Self {
            velocity: Row::new(velocity),
            road: Row::new(road),
        })
    }
}

/// The largest (`sign` 1) or smallest (−1) value of the cubic Hermite interpolant on a step
/// of `h` from `(y0, m0)` to `(y1, m1)` (values and rates), at the ends or inside.
#[inline]
pub(crate) fn hermite_extreme(y0: f64, m0: f64, y1: f64, m1: f64, h: f64, sign: f64) -> f64 {
    let ends = if sign > 0.0 { y0.max(y1) } else { y0.min(y1) };
    let (a0, a1) = (h * m0, h * m1);
    // p'(τ)/1 = a τ² + b τ + c on τ ∈ [0, 1].
    let a = 6.0 * (y0 - y1) + 3.0 * (a0 + a1);
    let b = 6.0 * (y1 - y0) - 4.0 * a0 - 2.0 * a1;
    let c = a0;
    let p = |t: f64| {
        let (t2, t3) = (t * t, t * t * t);
        (2.0 * t3 - 3.0 * t2 + 1.0) * y0
            + (t3 - 2.0 * t2 + t) * a0
            + (-2.0 * t3 + 3.0 * t2) * y1
            + (t3 - t2) * a1
    };
    let mut best = ends;
    let mut consider = |t: f64| {
        if t > 0.0 && t < 1.0 {
            let v = p(t);
            best = if sign > 0.0 { best.max(v) } else { best.min(v) };
        }
    };
    if a.abs() < 1e-300 {
        if b != 0.0 {
            consider(-c / b);
        }
    } else {
        let d = b * b - 4.0 * a * c;
        if d >= 0.0 {
            // The stable form of the two roots.
            let q = -0.5 * (b + b.signum() * d.sqrt());
            consider(q / a);
            if q != 0.0 {
                consider(c / q);
            }
        }
    }
    best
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

/// One step of a reducer between samples: the extreme so far with the step from `previous`
/// to `now` (each `[y, c·q̇, d·r]`) taken in; at `k = 0`, the first sample alone. Without the
/// rates (`NaN`), the samples alone.
#[inline]
pub(crate) fn between_step(
    extreme: f64,
    previous: [f64; 3],
    now: [f64; 3],
    k: usize,
    dt: f64,
    sign: f64,
) -> f64 {
    let pick = |a: f64, b: f64| if sign > 0.0 { a.max(b) } else { a.min(b) };
    if k == 0 || now[1].is_nan() || previous[1].is_nan() {
        return pick(extreme, now[0]);
    }
    let slope = (now[2] - previous[2]) / dt;
    let (m0, m1) = (previous[1] + slope, now[1] + slope);
    // The cubic strays from the chord's ends by at most 4/27 (|h m0| + |h m1|) (the largest
    // of its two rate weights on [0, 1]): a step that cannot reach past the extreme so far is
    // passed over, which is most of them.
    let reach = (4.0 / 27.0) * dt * (m0.abs() + m1.abs());
    let passed = if sign > 0.0 {
        previous[0].max(now[0]) + reach <= extreme
    } else {
        previous[0].min(now[0]) - reach >= extreme
    };
    if passed {
        return extreme;
    }
    let peak = hermite_extreme(previous[0], m0, now[0], m1, dt, sign);
    pick(extreme, peak)
}

/// A linear output and what to keep of it.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    /// The output.
    pub row: Row,
    /// The reducers, each giving one [`Reduced`] in this order.
    pub reducers: Vec<Reducer>,
    /// The rows the reducers between samples need, when the row has them.
    pub between: Option<Between>,
}

impl Probe {
    /// An output with its reducers.
    pub fn new(row: Row, reducers: impl Into<Vec<Reducer>>) -> Self {
        let reducers: Vec<Reducer> = reducers.into();
        let needs = reducers.iter().any(Reducer::between);
        let between = if needs { Between::of(&row) } else { None };
        Self {
            row,
            reducers,
            between,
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
    /// The extreme between samples, with the previous sample's value, state rate and road
    /// part.
    Between {
        previous: [f64; 3],
        extreme: f64,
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
            Reducer::MaxBetween { .. } => State::Between {
                previous: [f64::NAN; 3],
                extreme: f64::NEG_INFINITY,
            },
            Reducer::MinBetween { .. } => State::Between {
                previous: [f64::NAN; 3],
                extreme: f64::INFINITY,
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
            let aux = probe.between.as_ref().map_or([f64::NAN; 2], |b| {
                [b.velocity.eval(sample), b.road.eval(sample)]
            });
            for reducer in &probe.reducers {
                update(&mut self.states[slot], reducer, k, y, aux);
                slot += 1;
            }
        }
    }

    /// Adds sample `k` given as one value per probe, already evaluated, with the sample for
    /// the rows a reducer between samples needs.
    pub fn observe_values(&mut self, k: usize, values: &[f64], sample: &Sample) {
        let mut slot = 0;
        for (probe, &y) in self.probes.iter().zip(values) {
            let aux = probe.between.as_ref().map_or([f64::NAN; 2], |b| {
                [b.velocity.eval(sample), b.road.eval(sample)]
            });
            for reducer in &probe.reducers {
                update(&mut self.states[slot], reducer, k, y, aux);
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
                State::Between { extreme, .. } => Reduced::Value(extreme),
            })
            .collect()
    }
}

/// One sample into one reducer, `aux` the state rate and road part of a probe between
/// samples. The arithmetic is the batched kernel's, term for term.
fn update(state: &mut State, reducer: &Reducer, k: usize, y: f64, aux: [f64; 2]) {
    match (state, reducer) {
        (
            State::Between { previous, extreme },
            Reducer::MaxBetween { dt } | Reducer::MinBetween { dt },
        ) => {
            let sign = if matches!(reducer, Reducer::MaxBetween { .. }) {
                1.0
            } else {
                -1.0
            };
            *extreme = between_step(*extreme, *previous, [y, aux[0], aux[1]], k, *dt, sign);
            *previous = [y, aux[0], aux[1]];
        }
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
