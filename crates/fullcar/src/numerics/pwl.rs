//! The piecewise-linear car, stepped exactly between events.
//!
//! With its nonlinear elements (unilateral tyres, stops, dampers with a curve), the car is a
//! linear system with a constant force, `ẋ = A_S x + B_S u + e_S`, on each *mode* `S`: the
//! segment every element's law is on. A step whose elements all stay on their segments is the
//! mode's exact first-order-hold map, computed once per mode met and cached. A step in which
//! an element's variable reaches a breakpoint is split at that instant: the crossing is
//! located on the mode's exact flow, evaluated by its Taylor series in time (which converges
//! to rounding within a step: `|λ| dt` is well below 1 for every mode of a road vehicle, and a
//! series that would not converge is split in halves), the state is carried exactly to it, the
//! mode switches, and the step goes on from there. The element laws are continuous, so a
//! switch changes the force's slope, never its value: no chattering, no Zeno.

use std::collections::HashMap;
use std::sync::Arc;

use nalgebra::{DMatrix, DVector, SVector};

use super::discretise::{DiscretiseError, MAX_EVENT_RATE, MAX_SCALE, first_order_hold};
use super::state_space::{Input, N_STATE};
use super::stepper::Stepper;
use super::system::{ElementRows, Sample, System, Var};
use crate::model::{N_DOF, N_WHEELS};

/// The segment each nonlinear element is on, in the system's order.
pub type Mode = Vec<u16>;

/// One located switch of an element's segment: the instant found on the mode's exact flow.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event {
    /// When, s from the run's start.
    pub time: f64,
    /// The element, an index into the system's nonlinear elements.
    pub element: usize,
    /// The segment it leaves.
    pub from: u16,
    /// The segment it enters.
    pub to: u16,
}

/// One mode of the car: `ẋ = A x + B u + e` over the car and its filters, and its exact step
/// `x[k+1] = Φ x[k] + Γ0 u[k] + Γ1 u[k+1] + d`.
#[derive(Clone, Debug)]
pub struct ModeMap {
    /// `A` of the car and its filters.
    pub a: DMatrix<f64>,
    /// `B`.
    pub b: DMatrix<f64>,
    /// The constant force term `e`.
    pub e: DVector<f64>,
    /// `Φ`.
    pub phi: DMatrix<f64>,
    /// `Γ0`.
    pub gamma0: DMatrix<f64>,
    /// `Γ1`.
    pub gamma1: DMatrix<f64>,
    /// The step's constant term `d = ∫₀^dt e^{A(dt−s)} ds · e`.
    pub d: DVector<f64>,
}

/// The modes met so far and their maps: a mode met once is not paid for twice.
#[derive(Clone, Debug, Default)]
pub struct ModeCache {
    maps: HashMap<Mode, Arc<ModeMap>>,
}

impl ModeCache {
    /// Number of distinct modes met.
    pub fn len(&self) -> usize {
        self.maps.len()
    }

    /// `true` before any mode was met.
    pub fn is_empty(&self) -> bool {
        self.maps.is_empty()
    }

    /// The modes met.
    pub fn modes(&self) -> impl Iterator<Item = &Mode> {
        self.maps.keys()
    }

    fn get(&mut self, model: &PwlModel, mode: &Mode) -> Arc<ModeMap> {
        if let Some(map) = self.maps.get(mode) {
            return map.clone();
        }
        let map = Arc::new(model.build(mode));
        self.maps.insert(mode.clone(), map.clone());
        map
    }
}

/// The most events one step may hold; past it the step ends in its last mode (only a
/// trajectory grazing a breakpoint again and again could reach it).
const MAX_EVENTS_PER_STEP: usize = 64;

/// The piecewise-linear car with its step `dt`: the system and what every mode's map needs.
#[derive(Clone, Debug)]
pub struct PwlModel<'a> {
    system: &'a System,
    dt: f64,
    n: usize,
}

impl<'a> PwlModel<'a> {
    /// The model of a step `dt` that [`PwlModel::new`] has accepted for this `system` before,
    /// without its checks again: a co-simulation's communication steps repeat, and each new one
    /// is checked once.
    pub fn accepted(system: &'a System, dt: f64) -> Self {
        Self {
            system,
            dt,
            n: N_STATE + system.filter_order(),
        }
    }

    /// The model of `system` (with its nonlinear elements) stepped by `dt`, s.
    pub fn new(system: &'a System, dt: f64) -> Result<Self, DiscretiseError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(DiscretiseError::BadStep(dt));
        }
        let model = Self {
            system,
            dt,
            n: N_STATE + system.filter_order(),
        };
        // The stiffest mode bounds |A dt| for all: the linear one and each element's steepest
        // segment at once.
        let steepest: Mode = system
            .nonlinear()
            .iter()
            .map(|e| {
                let steepness =
                    |k: usize| e.laws().map(|l| l.affine(k).0.abs()).fold(0.0, f64::max);
                (0..e.law.segments())
                    .max_by(|&a, &b| steepness(a).total_cmp(&steepness(b)))
                    .unwrap_or(0) as u16
            })
            .collect();
        let (a, _, _) = model.continuous(&steepest);
        let scale = a.abs().max() * dt;
        if !(0.0..=MAX_SCALE).contains(&scale) {
            return Err(DiscretiseError::TooLong { dt, scale });
        }
        if !system.nonlinear().is_empty() {
            // The fastest of the linear mode and the modes with every element on its most and
            // on its least steep segment: stiffening and softening laws both covered.
            let extreme = |pick: fn(f64, f64) -> bool| -> Mode {
                system
                    .nonlinear()
                    .iter()
                    .map(|e| {
                        (0..e.law.segments())
                            .reduce(|best, k| {
                                let (a, b) = (e.law.affine(k).0, e.law.affine(best).0);
                                if pick(a, b) { k } else { best }
                            })
                            .unwrap_or(0) as u16
                    })
                    .collect()
            };
            let mut modes = vec![
                model.linear_mode(),
                extreme(|a, b| a > b),
                extreme(|a, b| a < b),
            ];
            if system.has_gates() {
                // A semi-active damper's slopes are chosen by its switches: every combination
                // of the switches' segments, taken by all corners at once, covers its least and
                // its most damping and the force asked for.
                for code in 0..8usize {
                    let mut mode = model.linear_mode();
                    for e in system.nonlinear() {
                        if let Some(gate) = &e.gate {
                            for (j, &switch) in gate.switches.iter().enumerate() {
                                mode[switch] = ((code >> j) & 1) as u16;
                            }
                        }
                    }
                    modes.push(mode);
                }
            }
            let rate = modes
                .iter()
                .map(|mode| spectral_bound(&model.continuous(mode).0))
                .fold(0.0, f64::max);
            if !(0.0..=MAX_EVENT_RATE).contains(&(rate * dt)) {
                return Err(DiscretiseError::TooStiff { dt, rate });
            }
        }
        Ok(model)
    }

    /// The system.
    pub fn system(&self) -> &System {
        self.system
    }

    /// The step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// States: the car's 28 and the filters'.
    pub fn order(&self) -> usize {
        self.n
    }

    /// The mode of the paper's linear car: every element on its linear segment.
    pub fn linear_mode(&self) -> Mode {
        self.system
            .nonlinear()
            .iter()
            .map(|e| e.linear_segment as u16)
            .collect()
    }

    /// The mode a sample is in: each element's segment at its variable's value.
    pub fn mode_of(&self, u: &[f64], x: &[f64]) -> Mode {
        let sample = Sample {
            u,
            x,
            ..Sample::default()
        };
        self.system
            .nonlinear()
            .iter()
            .map(|e| e.law.segment(e.variable.eval(&sample)) as u16)
            .collect()
    }

    /// `(A, B, e)` of the car and its filters in `mode`.
    fn continuous(&self, mode: &Mode) -> (DMatrix<f64>, DMatrix<f64>, DVector<f64>) {
        let ss = self.system.state_space();
        let (mut a, mut b) = (*ss.a(), *ss.b());
        let mut e = SVector::<f64, N_STATE>::zeros();
        for (element, &segment) in self.system.nonlinear().iter().zip(mode) {
            // q̈ += −M⁻¹ g ψ with ψ = slope·s + intercept on this segment.
            let (slope, intercept) = element.law_in(mode).affine(usize::from(segment));
            for &(var, c) in element.variable.terms() {
                for i in 0..N_DOF {
                    let coefficient = element.acceleration[i] * slope * c;
                    match var {
                        Var::State(j) => a[(N_DOF + i, j)] += coefficient,
                        Var::Road(w) => b[(N_DOF + i, w)] += coefficient,
                        _ => {}
                    }
                }
            }
            for i in 0..N_DOF {
                e[N_DOF + i] += element.acceleration[i] * intercept;
            }
        }
        self.system.augmented_with(&a, &b, &e)
    }

    /// The map of a mode: its continuous form and its exact step (the constant force as a
    /// fifth input held at 1).
    fn build(&self, mode: &Mode) -> ModeMap {
        let (a, b, e) = self.continuous(mode);
        let n = self.n;
        let mut b_ext = DMatrix::<f64>::zeros(n, N_WHEELS + 1);
        b_ext.view_mut((0, 0), (n, N_WHEELS)).copy_from(&b);
        b_ext.column_mut(N_WHEELS).copy_from(&e);
        let (phi, g0, g1) = first_order_hold(&a, &b_ext, self.dt);
        let d = g0.column(N_WHEELS) + g1.column(N_WHEELS);
        ModeMap {
            gamma0: g0.columns(0, N_WHEELS).into_owned(),
            gamma1: g1.columns(0, N_WHEELS).into_owned(),
            phi,
            d,
            a,
            b,
            e,
        }
    }

    /// The linear mode's map: what a batch of runs steps with before the runs that left it are
    /// stepped again on their own.
    pub fn linear_map(&self, cache: &mut ModeCache) -> Arc<ModeMap> {
        cache.get(self, &self.linear_mode())
    }

    /// The bounds `[lo, hi)` of an element's segment.
    pub fn segment_bounds(&self, element: usize, segment: usize) -> (f64, f64) {
        match self.system.nonlinear().get(element) {
            Some(rows) => bounds(rows, segment),
            None => (f64::NEG_INFINITY, f64::INFINITY),
        }
    }

    /// One exact step of a run in `mode` (updated), `x` the car's and filters' state, from
    /// time `t0`; every switch located is pushed on `events`.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &self,
        cache: &mut ModeCache,
        mode: &mut Mode,
        x: &mut [f64],
        u0: &Input,
        u1: &Input,
        t0: f64,
        events: &mut Vec<Event>,
    ) {
        let dt = self.dt;
        let slope: Input = (u1 - u0) / dt;
        let mut t = 0.0;
        let mut state = DVector::from_column_slice(x);
        for _ in 0..=MAX_EVENTS_PER_STEP {
            let map = cache.get(self, mode);
            let remaining = dt - t;
            let u_t: Input = u0 + slope * t;
            let flow = (t > 0.0).then(|| Flow::new(&map, &state, &u_t, &slope, remaining));
            let end = match &flow {
                None => &map.phi * &state + &map.gamma0 * u0 + &map.gamma1 * u1 + &map.d,
                Some(flow) => flow.at(remaining),
            };
            let start_values = self.values(&u_t, &state);
            let end_values = self.values(u1, &end);
            let candidates: Vec<usize> = (0..mode.len())
                .filter(|&e| {
                    let (lo, hi) = self.segment_bounds(e, usize::from(mode[e]));
                    let rates = self
                        .rates(e, &state, &slope)
                        .zip(self.rates(e, &end, &slope))
                        .map(|(a, b)| (a * remaining, b * remaining));
                    may_leave(lo, hi, start_values[e], end_values[e], rates)
                })
                .collect();
            if candidates.is_empty() {
                state = end;
                break;
            }
            let flow = flow.unwrap_or_else(|| Flow::new(&map, &state, &u_t, &slope, remaining));
            match self.earliest(&flow, mode, &candidates, &u_t, &slope, remaining) {
                Some((h, element, segment)) => {
                    state = flow.at(h);
                    t += h;
                    events.push(Event {
                        time: t0 + t,
                        element,
                        from: mode[element],
                        to: segment,
                    });
                    mode[element] = segment;
                    if t >= dt {
                        break;
                    }
                }
                None => {
                    state = end;
                    break;
                }
            }
        }
        x.copy_from_slice(state.as_slice());
    }

    /// Each element's variable at a sample.
    fn values(&self, u: &Input, x: &DVector<f64>) -> Vec<f64> {
        let sample = Sample {
            u: u.as_slice(),
            x: &x.as_slice()[..N_STATE],
            ..Sample::default()
        };
        self.system
            .nonlinear()
            .iter()
            .map(|e| e.variable.eval(&sample))
            .collect()
    }

    /// A deflection's rate at a sample (the road moving at `slope`); `None` for a rate.
    fn rates(&self, element: usize, x: &DVector<f64>, slope: &Input) -> Option<f64> {
        let rows = self.system.nonlinear().get(element)?;
        let rate = rows.rate.as_ref()?;
        let sample = Sample {
            u: slope.as_slice(),
            x: &x.as_slice()[..N_STATE],
            ..Sample::default()
        };
        // The road's part of a deflection is −r, its rate −ṙ.
        let road: f64 = rows
            .variable
            .terms()
            .iter()
            .filter_map(|&(var, c)| match var {
                Var::Road(w) => Some(c * slope[w]),
                _ => None,
            })
            .sum();
        Some(rate.eval(&sample) + road)
    }

    /// The first crossing among the candidates over the flow: `(h, element, new segment)`.
    fn earliest(
        &self,
        flow: &Flow,
        mode: &Mode,
        candidates: &[usize],
        u_t: &Input,
        slope: &Input,
        remaining: f64,
    ) -> Option<(f64, usize, u16)> {
        let mut best: Option<(f64, usize, u16)> = None;
        for &e in candidates {
            let rows = &self.system.nonlinear()[e];
            let segment = usize::from(mode[e]);
            let (lo, hi) = bounds(rows, segment);
            let s = |h: f64| {
                let x = flow.at(h);
                let u: Input = u_t + slope * h;
                let sample = Sample {
                    u: u.as_slice(),
                    x: &x.as_slice()[..N_STATE],
                    ..Sample::default()
                };
                rows.variable.eval(&sample)
            };
            let limit = best.map_or(remaining, |b| b.0);
            if let Some((h, upward)) = first_exit(&s, lo, hi, limit) {
                let next = if upward {
                    segment + 1
                } else {
                    segment.saturating_sub(1)
                };
                if best.is_none_or(|b| h < b.0) {
                    best = Some((h, e, next as u16));
                }
            }
        }
        best
    }
}

/// An upper bound on the spectral radius of `a`, 1/s: `‖a¹⁶‖^(1/16)` in the ∞-norm (every
/// norm of a power bounds the radius, and its root tends to it), by four squarings of `a`
/// scaled to a largest entry of 1, so that no power overflows. An eigenvalue solver would be
/// exact, but may iterate for ever on these badly scaled matrices.
fn spectral_bound(a: &DMatrix<f64>) -> f64 {
    let scale = a.amax();
    if !(scale > 0.0 && scale.is_finite()) {
        return if scale == 0.0 { 0.0 } else { f64::INFINITY };
    }
    let mut power = a / scale;
    for _ in 0..4 {
        power = &power * &power;
    }
    let norm = power
        .row_iter()
        .map(|r| r.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    scale * norm.powf(1.0 / 16.0)
}

/// The bounds `[lo, hi)` of an element's segment.
fn bounds(rows: &ElementRows, segment: usize) -> (f64, f64) {
    let breakpoints = rows.law.breakpoints();
    let lo = if segment == 0 {
        f64::NEG_INFINITY
    } else {
        breakpoints[segment - 1]
    };
    let hi = breakpoints.get(segment).copied().unwrap_or(f64::INFINITY);
    (lo, hi)
}

/// Whether a variable on the segment `[lo, hi)` may have left it during a step: it ends off
/// the segment, or, for a deflection whose rates at the step's ends are known (`m0`, `m1`: the
/// rates times the step), the cubic through its ends and rates could reach a bound in between.
/// The cubic strays from its ends by at most 4/27 of `|m0| + |m1|`; a quarter of the step's
/// whole variation covers that and the cubic's own error with room to spare. A rate (a
/// damper's velocity) is checked at the ends only: it would have to swing through a breakpoint
/// and back within one step.
#[inline]
pub fn may_leave(lo: f64, hi: f64, s0: f64, s1: f64, rates: Option<(f64, f64)>) -> bool {
    if !(lo <= s1 && s1 < hi) {
        return true;
    }
    let Some((m0, m1)) = rates else {
        return false;
    };
    let reach = 0.25 * ((s1 - s0).abs() + m0.abs() + m1.abs());
    s0.max(s1) + reach >= hi || s0.min(s1) - reach < lo
}

/// The first time in `(0, limit]` at which `s` leaves `[lo, hi)`, and whether upward: found
/// on a grid of 32 points, then by the Illinois method to rounding.
///
/// A variable that starts on a breakpoint (at rest, or just switched) and leaves at once is
/// switched at once: the laws are continuous, so the two segments agree where they meet, and
/// the next piece starts inside the segment the variable is moving into.
fn first_exit(s: &dyn Fn(f64) -> f64, lo: f64, hi: f64, limit: f64) -> Option<(f64, bool)> {
    const GRID: usize = 32;
    let outside = |v: f64| !(lo <= v && v < hi);
    let mut previous = 0.0;
    for i in 1..=GRID {
        let h = limit * i as f64 / GRID as f64;
        let v = s(h);
        if outside(v) {
            let upward = v >= hi;
            let boundary = if upward { hi } else { lo };
            let f = |h: f64| s(h) - boundary;
            return Some((illinois(&f, previous, h), upward));
        }
        previous = h;
    }
    None
}

/// A root of `f` in `[a, b]`, `f(a)` taken as inside (its sign opposite to `f(b)`'s), by the
/// Illinois variant of regula falsi, to rounding.
fn illinois(f: &dyn Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let (mut a, mut b) = (a, b);
    let mut fb = f(b);
    let mut fa = f(a);
    if fa == 0.0 {
        return a;
    }
    if fa.signum() == fb.signum() {
        // The start is on the boundary (just switched) or a hair outside: treat it as inside.
        fa = -fb.signum() * f64::MIN_POSITIVE;
    }
    let mut side = 0;
    for _ in 0..100 {
        let c = (a * fb - b * fa) / (fb - fa);
        let c = if c.is_finite() && c > a && c < b {
            c
        } else {
            0.5 * (a + b)
        };
        let fc = f(c);
        if fc == 0.0 || (b - a) <= 4.0 * f64::EPSILON * b.abs().max(1e-300) {
            return c;
        }
        if fc.signum() == fb.signum() {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            a = c;
            fa = fc;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
    }
    0.5 * (a + b)
}

/// The most pieces a flow over one step is cut into: a mode so stiff that it needs more (its
/// `|A| dt` beyond about 1e5) is followed with its leading terms past that point.
const MAX_PIECES: usize = 1 << 13;

/// The exact flow of one mode from a state over part of a step, as pieces of its Taylor
/// series: `x(h) = Σ c_n (h − h_p)^n` on each piece.
struct Flow {
    pieces: Vec<(f64, f64, Vec<DVector<f64>>)>,
}

impl Flow {
    /// The flow over `[0, length]` from `x0`, the road at `u` and moving at `slope`.
    fn new(map: &ModeMap, x0: &DVector<f64>, u: &Input, slope: &Input, length: f64) -> Self {
        let mut pieces = Vec::new();
        Self::cover(map, x0.clone(), *u, slope, 0.0, length, 0, &mut pieces);
        Self { pieces }
    }

    /// Adds the pieces of `[start, start + length]`, split in halves until each piece's series
    /// converges well (its terms fall below rounding within 60, none much larger than the
    /// state).
    #[allow(clippy::too_many_arguments)]
    fn cover(
        map: &ModeMap,
        x0: DVector<f64>,
        u: Input,
        slope: &Input,
        start: f64,
        length: f64,
        depth: usize,
        pieces: &mut Vec<(f64, f64, Vec<DVector<f64>>)>,
    ) {
        let coefficients = match taylor(map, &x0, &u, slope, length) {
            Some(coefficients) => coefficients,
            // A piece a trillionth of the step long, or a state no series converges from (a run
            // that has overflowed), or as many pieces as a step can reasonably need: its first
            // terms are all there is.
            None if depth >= 40
                || pieces.len() >= MAX_PIECES
                || !x0.iter().all(|x| x.is_finite()) =>
            {
                taylor_forced(map, &x0, &u, slope)
            }
            None => {
                let half = 0.5 * length;
                Self::cover(map, x0, u, slope, start, half, depth + 1, pieces);
                let middle = match pieces.last() {
                    Some((s, _, c)) => horner(c, start + half - s),
                    None => return,
                };
                let u_mid: Input = u + slope * half;
                Self::cover(
                    map,
                    middle,
                    u_mid,
                    slope,
                    start + half,
                    half,
                    depth + 1,
                    pieces,
                );
                return;
            }
        };
        pieces.push((start, length, coefficients));
    }

    /// The state at `h` into the flow.
    fn at(&self, h: f64) -> DVector<f64> {
        let piece = self
            .pieces
            .iter()
            .rev()
            .find(|(start, _, _)| *start <= h)
            .or(self.pieces.first());
        match piece {
            Some((start, _, c)) => horner(c, h - start),
            None => DVector::zeros(0),
        }
    }
}

/// `Σ c_n h^n`.
fn horner(c: &[DVector<f64>], h: f64) -> DVector<f64> {
    let mut x = c.last().cloned().unwrap_or_else(|| DVector::zeros(0));
    for coefficient in c.iter().rev().skip(1) {
        x *= h;
        x += coefficient;
    }
    x
}

/// The Taylor coefficients `c_n = x^{(n)}(0) / n!` of the flow over a piece of `length`, if
/// the series converges well there.
fn taylor(
    map: &ModeMap,
    x0: &DVector<f64>,
    u: &Input,
    slope: &Input,
    length: f64,
) -> Option<Vec<DVector<f64>>> {
    let scale = x0.amax().max(1e-300);
    let mut coefficients = vec![x0.clone()];
    // x' = A x + B u + e; x'' = A x' + B u̇; x⁽ⁿ⁾ = A x⁽ⁿ⁻¹⁾.
    let mut derivative = &map.a * x0 + &map.b * u + &map.e;
    let mut factorial = 1.0;
    let mut power = 1.0;
    let mut largest = 0.0_f64;
    let scale = scale.max(derivative.amax() * length);
    for n in 1..=60 {
        factorial *= n as f64;
        power *= length;
        let size = derivative.amax() * power / factorial;
        largest = largest.max(size);
        coefficients.push(&derivative / factorial);
        if size <= 1e-18 * scale && n >= 3 {
            return (largest <= 1e4 * scale).then_some(coefficients);
        }
        derivative = if n == 1 {
            &map.a * &derivative + &map.b * slope
        } else {
            &map.a * &derivative
        };
    }
    None
}

/// The series taken as it is, when halving has gone as far as it reasonably can.
fn taylor_forced(map: &ModeMap, x0: &DVector<f64>, u: &Input, slope: &Input) -> Vec<DVector<f64>> {
    let mut coefficients = vec![x0.clone()];
    let mut derivative = &map.a * x0 + &map.b * u + &map.e;
    let mut factorial = 1.0;
    for n in 1..=8 {
        factorial *= n as f64;
        coefficients.push(&derivative / factorial);
        derivative = if n == 1 {
            &map.a * &derivative + &map.b * slope
        } else {
            &map.a * &derivative
        };
    }
    coefficients
}

/// One run's exact event-driven stepping, as a [`Stepper`].
pub struct PwlStepper<'a> {
    model: PwlModel<'a>,
    cache: ModeCache,
    mode: Option<Mode>,
    events: Vec<Event>,
    steps: usize,
}

impl<'a> PwlStepper<'a> {
    /// Steps `model`, its modes cached as they are met.
    pub fn new(model: PwlModel<'a>) -> Self {
        Self {
            model,
            cache: ModeCache::default(),
            mode: None,
            events: Vec::new(),
            steps: 0,
        }
    }

    /// The switches so far, located on the exact flow, in time order.
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// The switches, given up.
    pub fn into_events(self) -> Vec<Event> {
        self.events
    }

    /// The modes met so far.
    pub fn modes(&self) -> &ModeCache {
        &self.cache
    }
}

impl Stepper for PwlStepper<'_> {
    fn order(&self) -> usize {
        self.model.order()
    }

    fn step(&mut self, x: &mut [f64], u0: &Input, u1: &Input) {
        let mut mode = match self.mode.take() {
            Some(mode) => mode,
            None => self.model.mode_of(u0.as_slice(), &x[..N_STATE]),
        };
        let t0 = self.steps as f64 * self.model.dt;
        self.model
            .step(&mut self.cache, &mut mode, x, u0, u1, t0, &mut self.events);
        self.steps += 1;
        self.mode = Some(mode);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_variable_that_may_reach_a_bound_within_a_step_is_flagged() {
        // Ends well inside, slopes small: no.
        assert!(!may_leave(
            f64::NEG_INFINITY,
            1.0,
            0.0,
            0.1,
            Some((0.1, 0.1))
        ));
        // Ends inside, but rising fast and turning back near the bound: yes.
        assert!(may_leave(
            f64::NEG_INFINITY,
            1.0,
            0.8,
            0.8,
            Some((1.0, -1.0))
        ));
        // Ends outside: yes, whatever the rates.
        assert!(may_leave(f64::NEG_INFINITY, 1.0, 0.0, 1.0, None));
    }

    #[test]
    fn illinois_converges_to_rounding() {
        let f = |x: f64| x * x - 2.0;
        let root = illinois(&f, 0.0, 2.0);
        assert!((root - 2f64.sqrt()).abs() < 1e-15, "{root}");
    }

    #[test]
    fn the_first_exit_is_the_first_not_the_last() {
        // sin leaves [-0.5, 0.5) upward at π/6 first, then returns, then leaves downward.
        let s = |h: f64| h.sin();
        let (h, upward) = first_exit(&s, -0.5, 0.5, 6.0).unwrap();
        assert!((h - std::f64::consts::FRAC_PI_6).abs() < 1e-14 && upward);
    }

    #[test]
    fn the_spectral_bound_bounds_the_radius_and_is_close_to_it() {
        // An oscillator of ω = 1e4 rad/s written as the car's are (stiffness over mass below
        // ones): eigenvalues ±iω, badly scaled; and a decay at −5e6 1/s.
        let omega = 1e4;
        let oscillator = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -omega * omega, 0.0]);
        let bound = spectral_bound(&oscillator);
        assert!((omega..2.0 * omega).contains(&bound), "{bound}");
        let decay = DMatrix::from_row_slice(2, 2, &[-5e6, 0.0, 1.0, -1.0]);
        let bound = spectral_bound(&decay);
        assert!((5e6..1.2 * 5e6).contains(&bound), "{bound}");
        assert_eq!(spectral_bound(&DMatrix::zeros(3, 3)), 0.0);
        assert!(spectral_bound(&DMatrix::from_element(2, 2, f64::NAN)).is_infinite());
    }

    #[test]
    fn a_variable_leaving_from_its_breakpoint_switches_at_once() {
        // A damper at rest sits on its breakpoint v = 0, in the segment above it; when it
        // starts to compress, it must switch now, not stay on the rebound law.
        let s = |h: f64| -h;
        let (h, upward) = first_exit(&s, 0.0, f64::INFINITY, 1e-3).unwrap();
        assert!(h.abs() < 1e-18 && !upward, "{h}");
    }
}
