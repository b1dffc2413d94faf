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
use std::sync::{Arc, Mutex};

use nalgebra::{DMatrix, DVector, SVector};

use super::discretise::{DiscretiseError, MAX_EVENT_RATE, MAX_SCALE, first_order_hold};
use super::product::Operand;
use super::state_space::{Input, N_STATE};
use super::stepper::Stepper;
use super::system::{Sample, System, Var};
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

/// A run's switches folded as they are located, in memory fixed by the model however many
/// there are: for each element and each of its segments, how often the element left it, when
/// it first did, and how long it was away. Switches after the run's end are not the run's.
#[derive(Clone, Debug, PartialEq)]
pub struct EventTally {
    end: f64,
    count: usize,
    /// Indexed by element, then by segment; grown as they are first met.
    away: Vec<Vec<Away>>,
}

/// An element's absences from one segment over a run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Away {
    /// How many times it left the segment.
    pub departures: usize,
    /// When it first left, s.
    pub first: Option<f64>,
    /// Time spent off the segment, s (an absence still open at the end counts to the end).
    pub time: f64,
    /// When the open absence began.
    since: Option<f64>,
}

impl EventTally {
    /// A tally of a run that ends at `end`, s.
    pub fn until(end: f64) -> Self {
        EventTally {
            end,
            count: 0,
            away: Vec::new(),
        }
    }

    /// The tally of `events` (in time order) up to `end`.
    pub fn of(events: &[Event], end: f64) -> Self {
        let mut tally = Self::until(end);
        events.iter().for_each(|e| tally.add(e));
        tally
    }

    /// Adds the next switch, in time order.
    pub fn add(&mut self, event: &Event) {
        if event.time > self.end {
            return;
        }
        self.count += 1;
        if event.from == event.to {
            return;
        }
        if self.away.len() <= event.element {
            self.away.resize(event.element + 1, Vec::new());
        }
        let segments = &mut self.away[event.element];
        let needed = usize::from(event.from.max(event.to)) + 1;
        if segments.len() < needed {
            segments.resize(needed, Away::default());
        }
        let left = &mut segments[usize::from(event.from)];
        left.departures += 1;
        left.first.get_or_insert(event.time);
        left.since = Some(event.time);
        let entered = &mut segments[usize::from(event.to)];
        if let Some(t) = entered.since.take() {
            entered.time += event.time - t;
        }
    }

    /// Switches counted.
    pub fn count(&self) -> usize {
        self.count
    }

    /// `element`'s absences from `segment`, an open one counted to the run's end.
    pub fn away(&self, element: usize, segment: u16) -> Away {
        let mut away = self
            .away
            .get(element)
            .and_then(|s| s.get(usize::from(segment)))
            .copied()
            .unwrap_or_default();
        if let Some(t) = away.since.take() {
            away.time += self.end - t;
        }
        away
    }
}

/// One mode of the car: `ẋ = A x + B u + B₁ u̇ + e` over the car and its filters (`B₁` zero
/// unless a tyre is damped), and its exact step `x[k+1] = Φ x[k] + Γ0 u[k] + Γ1 u[k+1] + d`,
/// `u̇` the step's slope folded into `Γ0` and `Γ1`.
#[derive(Clone, Debug)]
pub struct ModeMap {
    /// `A` of the car and its filters.
    pub a: DMatrix<f64>,
    /// `B`.
    pub b: DMatrix<f64>,
    /// The constant force term `e`.
    pub e: DVector<f64>,
    /// `B₁`, of the road's rate.
    pub b1: DMatrix<f64>,
    /// `Φ`.
    pub phi: DMatrix<f64>,
    /// `Γ0`.
    pub gamma0: DMatrix<f64>,
    /// `Γ1`.
    pub gamma1: DMatrix<f64>,
    /// The step's constant term `d = ∫₀^dt e^{A(dt−s)} ds · e`.
    pub d: DVector<f64>,
    /// `[A B e B₁]` by its nonzero entries: the rate as one product with `[x; u; 1; u̇]`.
    rate: Sparse,
    /// `[Γ0 Γ1 Φ d]ᵀ`: the steps of many runs in this mode as one matrix product, their
    /// `[u[k] u[k+1] x 1]` as rows.
    step_t: Operand,
}

impl ModeMap {
    /// The end of a step without a switch, `Φ x + Γ0 u[k] + Γ1 u[k+1] + d`, into `end`.
    pub fn step_into(&self, x: &[f64], u0: &[f64], u1: &[f64], end: &mut [f64]) {
        self.step_of([x, u0, u1, &[1.0]], end);
    }

    /// `[Φ Γ0 Γ1 d] [x; u[k]; u[k+1]; 1]` into `end`, the four parts of the vector given.
    fn step_of(&self, parts: [&[f64]; 4], end: &mut [f64]) {
        let matrices = [
            self.phi.as_slice(),
            self.gamma0.as_slice(),
            self.gamma1.as_slice(),
            self.d.as_slice(),
        ];
        product(matrices, parts, end);
    }

    /// `[Γ0 Γ1 Φ d]ᵀ`, `(2·4 + n + 1) × n`, as the batched kernel's product takes it:
    /// [`PwlModel::step_from`]'s end for many runs at once is the product of their
    /// `[u[k] u[k+1] x 1]` rows with it.
    pub(crate) fn step_operand(&self) -> &Operand {
        &self.step_t
    }
}

/// A matrix by its nonzero entries, row by row, in column order. The car's `A` is mostly
/// zeros (its upper half is `[0 I]`, a filter reads one acceleration), so its products cost a
/// tenth of a dense one's. Half its rows are one term (a velocity's row of `[0 I]`, a filter's
/// chain): they are kept apart, so that neither kind of row pays for the other's loop.
#[derive(Clone, Debug, Default)]
struct Sparse {
    /// `(row, column, value)` of each row of one term.
    singles: Vec<(usize, usize, f64)>,
    /// Each other row and the range of its `(column, value)` terms in `entries` (a row of
    /// zeros has none), padded to whole fours by terms `(columns, 0.0)`.
    rows: Vec<(usize, std::ops::Range<usize>)>,
    entries: Vec<(usize, f64)>,
    /// The matrix's columns; `z` holds one entry more, a zero, which the padding reads.
    columns: usize,
}

impl Sparse {
    /// The nonzero entries of the column-major `m` of `rows` rows.
    fn new(m: &[f64], rows: usize) -> Self {
        let columns = m.len() / rows.max(1);
        let mut out = Self {
            columns,
            ..Self::default()
        };
        for i in 0..rows {
            let terms = (0..columns)
                .map(|j| (j, m[j * rows + i]))
                .filter(|(_, v)| *v != 0.0);
            let start = out.entries.len();
            out.entries.extend(terms);
            if let [(j, v)] = out.entries[start..] {
                out.entries.truncate(start);
                out.singles.push((i, j, v));
            } else {
                let len = out.entries.len() - start;
                out.entries
                    .resize(start + len.div_ceil(4) * 4, (columns, 0.0));
                out.rows.push((i, start..out.entries.len()));
            }
        }
        out
    }

    /// `y = M z`, `z` one entry per column and a last entry zero: each row's terms summed in
    /// four interleaved partial sums (term `k` into sum `k mod 4`), added as
    /// `(s0 + s1) + (s2 + s3)`, so that four additions are in flight at once and the result is
    /// the same on every machine. For a row of one term `t` that is `(t + 0) + (0 + 0)`, which
    /// is `t + 0`. The padding adds `0 · 0 = +0` to sums that started at `+0`, which no sum of
    /// terms turns into `−0`: it changes no bit, and spares each row a loop over its remainder.
    #[inline]
    fn product(&self, z: &[f64], y: &mut [f64]) {
        assert!(
            z.len() > self.columns && z[self.columns] == 0.0,
            "z ends in a zero"
        );
        for &(i, j, v) in &self.singles {
            y[i] = v * z[j] + 0.0;
        }
        for (i, range) in &self.rows {
            let row = &self.entries[range.clone()];
            let mut sums = [0.0; 4];
            for quad in row.chunks_exact(4) {
                for (sum, &(j, v)) in sums.iter_mut().zip(quad) {
                    *sum += v * z[j];
                }
            }
            y[*i] = (sums[0] + sums[1]) + (sums[2] + sums[3]);
        }
    }
}

/// `y = Σ M_i z_i`, each `M_i` column-major with `y.len()` rows and one column per entry of its
/// `z_i`: each entry of `y` summed over the columns in order, so that the result does not
/// depend on the vector width the loop compiles to (on x86-64 it takes AVX2's four lanes where
/// the CPU has them, the same arithmetic as SSE2's two).
#[inline]
fn product(m: [&[f64]; 4], z: [&[f64]; 4], y: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the feature the copy was compiled for was just detected.
        unsafe { product_avx2(m, z, y) };
        return;
    }
    product_body(m, z, y);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn product_avx2(m: [&[f64]; 4], z: [&[f64]; 4], y: &mut [f64]) {
    product_body(m, z, y);
}

#[inline(always)]
fn product_body(m: [&[f64]; 4], z: [&[f64]; 4], y: &mut [f64]) {
    y.fill(0.0);
    let n = y.len();
    for (m, z) in m.into_iter().zip(z) {
        for (column, &zj) in m.chunks_exact(n).zip(z) {
            for (yi, mij) in y.iter_mut().zip(column) {
                *yi += mij * zj;
            }
        }
    }
}

/// The modes met so far and their maps: a mode met once is not paid for twice, and modes whose
/// elements follow the same laws (a semi-active damper's switches choosing the same valve
/// setting) share one map. Caches made by [`ModeCache::sharing`] share their maps, so that the
/// threads of one batch build each map once.
#[derive(Clone, Debug, Default)]
pub struct ModeCache {
    maps: HashMap<Mode, Arc<ModeMap>>,
    shared: Arc<Mutex<HashMap<Vec<u64>, Arc<ModeMap>>>>,
    scratch: Scratch,
}

impl ModeCache {
    /// An empty cache of its own modes that shares this one's maps (for the same model).
    pub fn sharing(&self) -> Self {
        Self {
            maps: HashMap::new(),
            shared: self.shared.clone(),
            scratch: Scratch::default(),
        }
    }

    /// Number of distinct modes met.
    pub fn len(&self) -> usize {
        self.maps.len()
    }

    /// Number of distinct maps built, in this cache and those sharing its maps: modes whose
    /// elements follow the same laws share one.
    pub fn maps_built(&self) -> usize {
        self.shared.lock().map_or(0, |maps| maps.len())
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
        // A map depends on a mode through each element's (slope, intercept) only.
        let laws: Vec<u64> = model
            .system
            .nonlinear()
            .iter()
            .zip(mode)
            .flat_map(|(element, &segment)| {
                let (slope, intercept) = element.law_in(mode).affine(usize::from(segment));
                [slope.to_bits(), intercept.to_bits()]
            })
            .collect();
        let known = self
            .shared
            .lock()
            .ok()
            .and_then(|maps| maps.get(&laws).cloned());
        let map = match known {
            Some(map) => map,
            None => {
                let map = Arc::new(model.build(mode));
                match self.shared.lock() {
                    Ok(mut maps) => maps.entry(laws).or_insert(map).clone(),
                    Err(_) => map,
                }
            }
        };
        self.maps.insert(mode.clone(), map.clone());
        map
    }
}

/// What a step reuses from the last: buffers, so that a step allocates nothing.
#[derive(Clone, Debug, Default)]
struct Scratch {
    state: Vec<f64>,
    end: Vec<f64>,
    start_values: Vec<f64>,
    end_values: Vec<f64>,
    candidates: Vec<usize>,
    flow: Flow,
    polynomial: Vec<f64>,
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
    /// Whether an element's variable reads the road's rate (a damped unilateral tyre): then it
    /// may jump where the sampled road bends, and each step starts on the segments its own
    /// rate gives.
    reads_rates: bool,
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
            reads_rates: system.reads_road_rate(),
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
            reads_rates: system.reads_road_rate(),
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
        let (a, _, _, _) = model.continuous(&steepest);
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

    /// The mode a sample is in: each element's segment at its variable's value, the road
    /// moving at `du` (the rate of the step about to be taken).
    pub fn mode_of(&self, u: &[f64], du: &[f64], x: &[f64]) -> Mode {
        let sample = Sample {
            u,
            du,
            x,
            ..Sample::default()
        };
        self.system
            .nonlinear()
            .iter()
            .map(|e| e.law.segment(e.variable.eval(&sample)) as u16)
            .collect()
    }

    /// `(A, B, e, B₁)` of the car and its filters in `mode`.
    fn continuous(&self, mode: &Mode) -> (DMatrix<f64>, DMatrix<f64>, DVector<f64>, DMatrix<f64>) {
        let ss = self.system.state_space();
        let (mut a, mut b, mut b1) = (*ss.a(), *ss.b(), *ss.b1());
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
                        Var::RoadRate(w) => b1[(N_DOF + i, w)] += coefficient,
                        _ => {}
                    }
                }
            }
            for i in 0..N_DOF {
                e[N_DOF + i] += element.acceleration[i] * intercept;
            }
        }
        let (a, b, e) = self.system.augmented_with(&a, &b, &e);
        (a, b, e, self.system.augmented_rate_with(&b1))
    }

    /// The map of a mode: its continuous form and its exact step (the constant force as a
    /// fifth input held at 1; the road's rate, constant over a step, as four more whose
    /// `Γ0 + Γ1 = ∫ e^{As} ds · B₁` spreads `u̇ = (u[k+1] − u[k]) / dt` over `Γ0` and `Γ1`).
    fn build(&self, mode: &Mode) -> ModeMap {
        let (a, b, e, b1) = self.continuous(mode);
        let n = self.n;
        let rated = b1.iter().any(|&v| v != 0.0);
        let columns = if rated {
            2 * N_WHEELS + 1
        } else {
            N_WHEELS + 1
        };
        let mut b_ext = DMatrix::<f64>::zeros(n, columns);
        b_ext.view_mut((0, 0), (n, N_WHEELS)).copy_from(&b);
        b_ext.column_mut(N_WHEELS).copy_from(&e);
        if rated {
            b_ext
                .view_mut((0, N_WHEELS + 1), (n, N_WHEELS))
                .copy_from(&b1);
        }
        let (phi, mut g0, mut g1) = first_order_hold(&a, &b_ext, self.dt);
        let d = g0.column(N_WHEELS) + g1.column(N_WHEELS);
        if rated {
            let spread =
                (g0.columns(N_WHEELS + 1, N_WHEELS) + g1.columns(N_WHEELS + 1, N_WHEELS)) / self.dt;
            let mut g0_u = g0.columns_mut(0, N_WHEELS);
            g0_u -= &spread;
            let mut g1_u = g1.columns_mut(0, N_WHEELS);
            g1_u += &spread;
        }
        let rate = Sparse::new(
            &[a.as_slice(), b.as_slice(), e.as_slice(), b1.as_slice()].concat(),
            n,
        );
        let mut step_t = DMatrix::<f64>::zeros(2 * N_WHEELS + n + 1, n);
        step_t
            .rows_mut(0, N_WHEELS)
            .copy_from(&g0.columns(0, N_WHEELS).transpose());
        step_t
            .rows_mut(N_WHEELS, N_WHEELS)
            .copy_from(&g1.columns(0, N_WHEELS).transpose());
        step_t.rows_mut(2 * N_WHEELS, n).copy_from(&phi.transpose());
        step_t.row_mut(2 * N_WHEELS + n).copy_from(&d.transpose());
        ModeMap {
            step_t: Operand::new(step_t),
            rate,
            gamma0: g0.columns(0, N_WHEELS).into_owned(),
            gamma1: g1.columns(0, N_WHEELS).into_owned(),
            phi,
            d,
            a,
            b,
            e,
            b1,
        }
    }

    /// The map of `mode`, built once and kept in `cache`.
    pub fn map(&self, cache: &mut ModeCache, mode: &Mode) -> Arc<ModeMap> {
        cache.get(self, mode)
    }

    /// The linear mode's map: what a batch of runs steps with before the runs that left it are
    /// stepped again on their own.
    pub fn linear_map(&self, cache: &mut ModeCache) -> Arc<ModeMap> {
        cache.get(self, &self.linear_mode())
    }

    /// The bounds `[lo, hi)` of an element's segment.
    pub fn segment_bounds(&self, element: usize, segment: usize) -> (f64, f64) {
        match self.system.nonlinear().get(element) {
            Some(rows) => rows.law.segment_bounds(segment),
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
        self.step_from(cache, mode, x, None, u0, u1, t0, events);
    }

    /// [`PwlModel::step`], given the end of the step on the mode's map if it is known already
    /// (the product of many runs' steps at once, `ModeMap::step_operand`).
    #[allow(clippy::too_many_arguments)]
    pub fn step_from(
        &self,
        cache: &mut ModeCache,
        mode: &mut Mode,
        x: &mut [f64],
        mapped: Option<&[f64]>,
        u0: &Input,
        u1: &Input,
        t0: f64,
        events: &mut Vec<Event>,
    ) {
        let dt = self.dt;
        let slope: Input = (u1 - u0) / dt;
        let mut t = 0.0;
        let mut scratch = std::mem::take(&mut cache.scratch);
        let Scratch {
            state,
            end,
            start_values,
            end_values,
            candidates,
            flow,
            polynomial,
        } = &mut scratch;
        state.clear();
        state.extend_from_slice(x);
        end.resize(self.n, 0.0);
        // The end given holds for the mode the step starts in only.
        let mut mapped = mapped;
        if self.reads_rates {
            // A variable that reads the road's rate jumps where the road's slope changes: the
            // step starts on the segments this step's rate gives, switched at its start.
            self.values(u0, &slope, state, start_values);
            for (e, &value) in start_values.iter().enumerate() {
                let (lo, hi) = self.segment_bounds(e, usize::from(mode[e]));
                if !(lo <= value && value < hi) {
                    let to = self.system.nonlinear()[e].law.segment(value) as u16;
                    events.push(Event {
                        time: t0,
                        element: e,
                        from: mode[e],
                        to,
                    });
                    mode[e] = to;
                    mapped = None;
                }
            }
        }
        let mut finished = false;
        // The map the flow follows and the time into the step it starts at: a switch that
        // leaves the map as it was (a semi-active damper's switch that keeps its valve's
        // setting) goes on along the same series.
        let mut followed: Option<(Arc<ModeMap>, f64)> = None;
        for _ in 0..=MAX_EVENTS_PER_STEP {
            let remaining = dt - t;
            let u_t: Input = u0 + slope * t;
            // After a switch the rest of the step is the new mode's flow; a whole step is its map.
            let flowing = t > 0.0;
            let mut map = None;
            if flowing {
                let map = map.insert(cache.get(self, mode));
                match &followed {
                    Some((along, _)) if Arc::ptr_eq(along, map) => {}
                    _ => {
                        flow.follow(map, state, &u_t, &slope, remaining);
                        followed = Some((map.clone(), t));
                    }
                }
                let origin = followed.as_ref().map_or(t, |f| f.1);
                flow.at(dt - origin, end);
            } else if let Some(mapped) = mapped.take() {
                end.copy_from_slice(mapped);
            } else {
                let map = map.insert(cache.get(self, mode));
                let parts = [&state[..], u0.as_slice(), u1.as_slice(), &[1.0]];
                map.step_of(parts, end);
            }
            self.values(&u_t, &slope, state, start_values);
            self.values(u1, &slope, end, end_values);
            candidates.clear();
            candidates.extend((0..mode.len()).filter(|&e| {
                let (lo, hi) = self.segment_bounds(e, usize::from(mode[e]));
                let rates = self
                    .rates(e, state, &slope)
                    .zip(self.rates(e, end, &slope))
                    .map(|(a, b)| (a * remaining, b * remaining));
                may_leave(lo, hi, start_values[e], end_values[e], rates)
            }));
            if candidates.is_empty() {
                std::mem::swap(state, end);
                finished = true;
                break;
            }
            if !flowing {
                let map = match map {
                    Some(map) => map,
                    None => cache.get(self, mode),
                };
                flow.follow(&map, state, &u_t, &slope, remaining);
                followed = Some((map, t));
            }
            mapped = None;
            let offset = t - followed.as_ref().map_or(t, |f| f.1);
            let search = (&u_t, &slope, offset, remaining);
            match self.earliest(flow, mode, candidates, search, polynomial) {
                Some((h, element, segment)) => {
                    flow.at(offset + h, state);
                    t += h;
                    events.push(Event {
                        time: t0 + t,
                        element,
                        from: mode[element],
                        to: segment,
                    });
                    mode[element] = segment;
                    if t >= dt {
                        finished = true;
                        break;
                    }
                }
                None => {
                    std::mem::swap(state, end);
                    finished = true;
                    break;
                }
            }
        }
        if !finished {
            // Past the most events a step may hold, the rest of the step is its last mode's
            // flow, unchecked: the state is the step's end, not where the last switch was.
            let remaining = dt - t;
            let u_t: Input = u0 + slope * t;
            let map = cache.get(self, mode);
            flow.follow(&map, state, &u_t, &slope, remaining);
            flow.at(remaining, end);
            std::mem::swap(state, end);
        }
        x.copy_from_slice(state);
        cache.scratch = scratch;
    }

    /// Each element's variable at a sample, the road moving at `slope`, into `out`.
    fn values(&self, u: &Input, slope: &Input, x: &[f64], out: &mut Vec<f64>) {
        let sample = Sample {
            u: u.as_slice(),
            du: slope.as_slice(),
            x: &x[..N_STATE],
            ..Sample::default()
        };
        out.clear();
        out.extend(
            self.system
                .nonlinear()
                .iter()
                .map(|e| e.variable.eval(&sample)),
        );
    }

    /// A deflection's rate at a sample (the road moving at `slope`); `None` for a rate.
    fn rates(&self, element: usize, x: &[f64], slope: &Input) -> Option<f64> {
        let rows = self.system.nonlinear().get(element)?;
        let rate = rows.rate.as_ref()?;
        let sample = Sample {
            u: slope.as_slice(),
            x: &x[..N_STATE],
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

    /// The first crossing among the candidates over the flow: `(h, element, new segment)`, `h`
    /// from now, the flow `offset` past its start and the road at `u_t` moving at `slope`.
    /// Each candidate's variable is a polynomial in time on each piece of the flow (the row
    /// applied to the state's series) plus the road's ramp, so it is searched as a scalar.
    fn earliest(
        &self,
        flow: &Flow,
        mode: &Mode,
        candidates: &[usize],
        (u_t, slope, offset, remaining): (&Input, &Input, f64, f64),
        polynomial: &mut Vec<f64>,
    ) -> Option<(f64, usize, u16)> {
        let mut best: Option<(f64, usize, u16)> = None;
        for &e in candidates {
            let rows = &self.system.nonlinear()[e];
            let segment = usize::from(mode[e]);
            let (lo, hi) = rows.law.segment_bounds(segment);
            flow.project(rows.variable.terms(), polynomial);
            let (mut constant, mut ramp) = (0.0, 0.0);
            for &(var, c) in rows.variable.terms() {
                match var {
                    Var::Road(w) => {
                        constant += c * u_t[w];
                        ramp += c * slope[w];
                    }
                    Var::RoadRate(w) => constant += c * slope[w],
                    Var::One => constant += c,
                    _ => {}
                }
            }
            let s = |h: f64| flow.scalar_at(polynomial, offset + h) + (constant + ramp * h);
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

/// The most terms of a piece's series.
const MAX_TERMS: usize = 60;

/// The exact flow of one mode from a state over part of a step, as pieces of its Taylor
/// series: `x(h) = Σ c_n (h − h_p)^n` on each piece.
#[derive(Clone, Debug, Default)]
struct Flow {
    /// Each piece's start and the range of its coefficients in `coefficients`, `n` each.
    pieces: Vec<(f64, std::ops::Range<usize>)>,
    coefficients: Vec<f64>,
    n: usize,
    /// The derivative the next is the rate of, with the inputs' columns, and the next.
    derivative: Vec<f64>,
    next: Vec<f64>,
}

impl Flow {
    /// Follows the flow over `[0, length]` from `x0`, the road at `u` and moving at `slope`.
    fn follow(&mut self, map: &ModeMap, x0: &[f64], u: &Input, slope: &Input, length: f64) {
        self.pieces.clear();
        self.coefficients.clear();
        self.n = x0.len();
        self.cover(map, x0.to_vec(), *u, slope, 0.0, length, 0);
    }

    /// Adds the pieces of `[start, start + length]`, split in halves until each piece's series
    /// converges well (its terms fall below rounding within 60, none much larger than the
    /// state).
    #[allow(clippy::too_many_arguments)]
    fn cover(
        &mut self,
        map: &ModeMap,
        x0: Vec<f64>,
        u: Input,
        slope: &Input,
        start: f64,
        length: f64,
        depth: usize,
    ) {
        let first = self.coefficients.len();
        if !self.taylor(map, &x0, &u, slope, Some(length)) {
            self.coefficients.truncate(first);
            // A piece a trillionth of the step long, or a state no series converges from (a run
            // that has overflowed), or as many pieces as a step can reasonably need: its first
            // terms are all there is.
            if depth >= 40 || self.pieces.len() >= MAX_PIECES || !x0.iter().all(|x| x.is_finite()) {
                self.taylor(map, &x0, &u, slope, None);
            } else {
                let half = 0.5 * length;
                self.cover(map, x0, u, slope, start, half, depth + 1);
                let mut middle = vec![0.0; self.n];
                match self.pieces.last() {
                    Some((s, range)) => horner(
                        &self.coefficients[range.clone()],
                        start + half - s,
                        &mut middle,
                    ),
                    None => return,
                }
                let u_mid: Input = u + slope * half;
                self.cover(map, middle, u_mid, slope, start + half, half, depth + 1);
                return;
            }
        }
        self.pieces.push((start, first..self.coefficients.len()));
    }

    /// Appends the Taylor coefficients `c_n = x^{(n)}(0) / n!` of the flow from `x0`: over a
    /// piece of `length`, if the series converges well there (`false` if not); without a
    /// length, its first nine terms as they are, when halving has gone as far as it
    /// reasonably can.
    fn taylor(
        &mut self,
        map: &ModeMap,
        x0: &[f64],
        u: &Input,
        slope: &Input,
        length: Option<f64>,
    ) -> bool {
        let n = self.n;
        // The largest magnitude, NaNs passed over as `f64::max` passes them, by a comparison
        // the processor does in one instruction.
        let amax = |v: &[f64]| {
            v.iter()
                .fold(0.0_f64, |m, x| if x.abs() > m { x.abs() } else { m })
        };
        let first = self.coefficients.len();
        self.coefficients.extend_from_slice(x0);
        // x' = A x + B u + e + B₁ u̇; x'' = A x' + B u̇; x⁽ⁿ⁾ = A x⁽ⁿ⁻¹⁾: each a product of
        // `[A B e B₁]` with the last derivative and the inputs' columns `[u; 1; u̇]`,
        // `[u̇; 0; 0]` (the road is linear over a step), then zeros.
        let (mut derivative, mut next) = (
            std::mem::take(&mut self.derivative),
            std::mem::take(&mut self.next),
        );
        derivative.clear();
        derivative.extend(
            x0.iter()
                .chain(u.iter())
                .copied()
                .chain([1.0])
                .chain(slope.iter().copied())
                .chain([0.0]),
        );
        next.resize(n + 2 * N_WHEELS + 2, 0.0);
        map.rate.product(&derivative, &mut next[..n]);
        std::mem::swap(&mut derivative, &mut next);
        derivative[n..n + N_WHEELS].copy_from_slice(slope.as_slice());
        derivative[n + N_WHEELS..].fill(0.0);
        fn head(d: &[f64], n: usize) -> &[f64] {
            &d[..n]
        }
        let mut factorial = 1.0;
        let mut power = 1.0;
        let mut largest = 0.0_f64;
        let scale = amax(x0).max(1e-300);
        let scale = scale.max(amax(head(&derivative, n)) * length.unwrap_or(0.0));
        let terms = if length.is_some() { MAX_TERMS } else { 8 };
        let mut converged = length.is_none();
        for k in 1..=terms {
            factorial *= k as f64;
            // One division a term, not one a state: the coefficient is the derivative times
            // 1/n!, a rounding or two from the quotient.
            let inverse = 1.0 / factorial;
            let start = self.coefficients.len();
            self.coefficients
                .extend(head(&derivative, n).iter().map(|d| d * inverse));
            if let Some(length) = length {
                power *= length;
                let size = amax(&self.coefficients[start..]) * power;
                largest = largest.max(size);
                // Converged when a term is below rounding of the state, or of the largest term
                // (a flow from rest, its state and rate zero, starts with its higher terms);
                // good when no term is much larger than the state or its end (else the sum
                // cancels and loses digits).
                if size <= 1e-18 * scale.max(largest) && k >= 3 {
                    horner(&self.coefficients[first..], length, &mut next[..n]);
                    converged = largest <= 1e4 * scale.max(amax(&next[..n]));
                    break;
                }
            }
            if k == terms {
                break;
            }
            map.rate.product(&derivative, &mut next[..n]);
            // From the third derivative on the inputs' columns are zero.
            next[n..].fill(0.0);
            std::mem::swap(&mut derivative, &mut next);
        }
        (self.derivative, self.next) = (derivative, next);
        converged
    }

    /// The piece holding `h`: the last that starts at or before it, else the first.
    fn piece(&self, h: f64) -> Option<&(f64, std::ops::Range<usize>)> {
        self.pieces
            .iter()
            .rev()
            .find(|(start, _)| *start <= h)
            .or(self.pieces.first())
    }

    /// The state at `h` into the flow, into `out`.
    fn at(&self, h: f64, out: &mut Vec<f64>) {
        out.resize(self.n, 0.0);
        match self.piece(h) {
            Some((start, range)) => horner(&self.coefficients[range.clone()], h - start, out),
            None => out.fill(0.0),
        }
    }

    /// A row's terms on the states applied to every piece's coefficients: `out` holds, piece
    /// by piece, the scalar series of the row (one coefficient per term of the piece's).
    fn project(&self, terms: &[(Var, f64)], out: &mut Vec<f64>) {
        out.clear();
        for (_, range) in &self.pieces {
            for coefficient in self.coefficients[range.clone()].chunks_exact(self.n) {
                let mut y = 0.0;
                for &(var, c) in terms {
                    if let Var::State(j) = var
                        && j < N_STATE
                    {
                        y += c * coefficient[j];
                    }
                }
                out.push(y);
            }
        }
    }

    /// A projected row ([`Flow::project`]) at `h` into the flow.
    fn scalar_at(&self, projected: &[f64], h: f64) -> f64 {
        let Some((start, range)) = self.piece(h) else {
            return 0.0;
        };
        let n = self.n.max(1);
        let series = &projected[range.start / n..range.end / n];
        let h = h - start;
        series.iter().rev().fold(0.0, |y, c| y * h + c)
    }
}

/// `out = Σ c_n h^n`, the coefficients `c` stored one after another, `out.len()` each.
fn horner(c: &[f64], h: f64, out: &mut [f64]) {
    let n = out.len();
    let mut terms = c.chunks_exact(n).rev();
    match terms.next() {
        Some(last) => out.copy_from_slice(last),
        None => return out.fill(0.0),
    }
    for coefficient in terms {
        for (x, c) in out.iter_mut().zip(coefficient) {
            *x = *x * h + c;
        }
    }
}

/// One run's exact event-driven stepping, as a [`Stepper`]: its switches tallied, and kept
/// one by one as well unless it was made [`PwlStepper::tallying`].
pub struct PwlStepper<'a> {
    model: PwlModel<'a>,
    cache: ModeCache,
    mode: Option<Mode>,
    /// Every switch (or, tallying only, the last step's).
    events: Vec<Event>,
    keep: bool,
    tally: EventTally,
    steps: usize,
}

impl<'a> PwlStepper<'a> {
    /// Steps `model`, its modes cached as they are met, every switch kept.
    pub fn new(model: PwlModel<'a>) -> Self {
        Self {
            model,
            cache: ModeCache::default(),
            mode: None,
            events: Vec::new(),
            keep: true,
            tally: EventTally::until(f64::INFINITY),
            steps: 0,
        }
    }

    /// Steps `model` for a run that ends at `end`, s, its switches only tallied: memory that
    /// does not grow with them.
    pub fn tallying(model: PwlModel<'a>, end: f64) -> Self {
        Self {
            keep: false,
            tally: EventTally::until(end),
            ..Self::new(model)
        }
    }

    /// The switches so far, located on the exact flow, in time order (only the last step's
    /// when tallying).
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// The switches, given up.
    pub fn into_events(self) -> Vec<Event> {
        self.events
    }

    /// The switches so far, tallied.
    pub fn tally(&self) -> &EventTally {
        &self.tally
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
            None => {
                let slope = (u1 - u0) / self.model.dt;
                self.model
                    .mode_of(u0.as_slice(), slope.as_slice(), &x[..N_STATE])
            }
        };
        let t0 = self.steps as f64 * self.model.dt;
        if !self.keep {
            self.events.clear();
        }
        let before = self.events.len();
        self.model
            .step(&mut self.cache, &mut mode, x, u0, u1, t0, &mut self.events);
        for event in &self.events[before..] {
            self.tally.add(event);
        }
        self.steps += 1;
        self.mode = Some(mode);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sparse_product_sums_each_row_as_its_definition_says() {
        // Rows of no term, one term and two to nine, in a 10-row, 12-column matrix (row i has
        // i terms): each entry of the product is the row's terms summed into four interleaved
        // partial sums, `(s0 + s1) + (s2 + s3)`, bit for bit, whichever list the row is kept in.
        let (rows, columns) = (10, 12);
        let value = |i: usize, j: usize| {
            if j < i {
                1.0 + (i * 13 + j * 7) as f64 / 17.0
            } else {
                0.0
            }
        };
        let mut m = vec![0.0; rows * columns];
        for i in 0..rows {
            for j in 0..columns {
                m[j * rows + i] = value(i, j);
            }
        }
        let sparse = Sparse::new(&m, rows);
        assert_eq!(sparse.singles.len(), 1, "row 1 is one term");
        let z: Vec<f64> = (0..columns)
            .map(|j| 0.3 - 0.11 * j as f64)
            .chain([0.0])
            .collect();
        let mut y = vec![f64::NAN; rows];
        sparse.product(&z, &mut y);
        for (i, &yi) in y.iter().enumerate() {
            let mut sums = [0.0; 4];
            let terms = (0..columns).filter(|&j| value(i, j) != 0.0);
            for (k, j) in terms.enumerate() {
                sums[k % 4] += value(i, j) * z[j];
            }
            assert_eq!(
                yi.to_bits(),
                ((sums[0] + sums[1]) + (sums[2] + sums[3])).to_bits(),
                "row {i}"
            );
        }
    }

    #[test]
    fn a_tally_counts_absences_as_a_reader_of_the_events_would() {
        // Element 0 leaves segment 1 at 1 s, comes back at 3 s, leaves again at 4 s and is
        // still away when the run ends at 6 s: two departures, the first at 1 s, away 2 + 2 s.
        // From segment 0 it departs once, at 3 s, and is back at 4 s: 1 s (an absence begins
        // at a departure, not at the run's start). Element 1 leaves segment 0 at 2 s for good:
        // 4 s. A switch after the end is not the run's; what was never met has no absences.
        let event = |time, element, from, to| Event {
            time,
            element,
            from,
            to,
        };
        let events = [
            event(1.0, 0, 1, 0),
            event(2.0, 1, 0, 2),
            event(3.0, 0, 0, 1),
            event(4.0, 0, 1, 0),
            event(7.0, 0, 0, 1),
        ];
        let tally = EventTally::of(&events, 6.0);
        assert_eq!(tally.count(), 4);
        let from_1 = tally.away(0, 1);
        assert_eq!(
            (from_1.departures, from_1.first, from_1.time),
            (2, Some(1.0), 4.0)
        );
        let from_0 = tally.away(0, 0);
        assert_eq!(
            (from_0.departures, from_0.first, from_0.time),
            (1, Some(3.0), 1.0)
        );
        let other = tally.away(1, 0);
        assert_eq!(
            (other.departures, other.first, other.time),
            (1, Some(2.0), 4.0)
        );
        assert_eq!(tally.away(2, 0), Away::default());
        assert_eq!(tally.away(1, 7), Away::default());
        // Added one by one, the same.
        let mut one_by_one = EventTally::until(6.0);
        events.iter().for_each(|e| one_by_one.add(e));
        assert_eq!(one_by_one, tally);
    }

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
