//! The batched stepping kernel: many runs that share one model and one discretisation, stepped
//! together so that each step is a matrix-by-matrix product instead of one matrix-by-vector
//! product per run, with the reducers of every probe applied on the way.
//!
//! The kernel knows rows and reducers, not what they mean: the analysis layer asks for them.

use std::sync::Arc;

use nalgebra::{DMatrix, SMatrix};
use rayon::prelude::*;

use super::discretise::Discrete;
use super::product::Operand;
use super::pwl::{Event, EventTally, Mode, ModeCache, ModeMap, PwlModel};
use super::reduce::{Excursions, Probe, Reduced, Reducer};
use super::state_space::{Input, N_STATE};
use super::system::Var;
use crate::model::N_WHEELS;
use crate::road::Road;

/// A request, from another thread, that a long computation stop early (an interrupt): the
/// computation looks at it every few hundred steps and gives up its work.
#[derive(Debug, Default)]
pub struct Stop(std::sync::atomic::AtomicBool);

impl Stop {
    /// Asks the computation to stop.
    pub fn request(&self) {
        self.0.store(true, std::sync::atomic::Ordering::Relaxed);
    }

    /// Whether a stop has been asked for.
    pub fn requested(&self) -> bool {
        self.0.load(std::sync::atomic::Ordering::Relaxed)
    }
}

/// Steps between two looks at a [`Stop`]: a fraction of a millisecond of a batch's work.
const STOP_EVERY: usize = 256;

/// How many steps of a run's road heights are asked for at once ([`Road::heights_along`]): a
/// sine road then takes a `sin` every 16 steps instead of every step.
const AHEAD: usize = 16;

/// One run of a batch: its speed, its number of steps (samples − 1) and its road.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BatchRun {
    /// Speed, m/s.
    pub speed: f64,
    /// Steps of `dt`; the run has `steps + 1` samples.
    pub steps: usize,
    /// Which of the batch's roads it drives on (an ensemble's seeds are several roads).
    pub road: usize,
}

/// How a batch steps: one linear discretisation, or the piecewise-linear car.
#[derive(Clone, Copy)]
pub enum Stepping<'a> {
    /// Every run on the same linear map.
    Linear(&'a Discrete),
    /// The piecewise-linear car: the products take the linear mode's map, and every run that is
    /// off it, or leaves it during a step, is stepped again on its own, exactly.
    Piecewise(&'a PwlModel<'a>),
}

/// What a batch gives: the reductions of every run, and for a piecewise-linear car the tally
/// of each run's events and the distinct modes all runs met.
#[derive(Clone, Debug, Default)]
pub struct BatchOutcome {
    /// One list of [`Reduced`] per run, in the order of the probes and their reducers.
    pub reduced: Vec<Vec<Reduced>>,
    /// The switches of each run, located on the exact flow, tallied up to the run's end.
    pub events: Vec<EventTally>,
    /// Distinct modes met over the batch.
    pub modes: usize,
    /// Whether each run's state stayed finite (a run that overflows stays non-finite to its end).
    pub finite: Vec<bool>,
    /// Whether the batch stopped early on request (its reductions then are not the runs').
    pub stopped: bool,
}

/// What one group of runs gives: per run its reductions, its events and whether it stayed
/// finite; and the modes the group met.
type GroupOutcome = (Vec<Vec<Reduced>>, Vec<EventTally>, ModeCache, Vec<bool>);

/// Columns of the kernel's per-run variables: `[u[k] (4) | u[k+1] (4) | x (28) | x_f | ψ | 1]`.
/// The inputs come first so that, once the road is behind a run, the products can skip them by
/// starting at column `X`; the corrections `ψ` and the constant are read by the probes only.
const U0: usize = 0;
const U1: usize = N_WHEELS;
const X: usize = 2 * N_WHEELS;
const XF: usize = X + N_STATE;

/// Where the variables past the filters start: the corrections, the constant, then the road's
/// rates (of the step that ended at the sample, written only when a probe reads them).
#[derive(Clone, Copy, Debug)]
struct Layout {
    /// First column of `ψ`.
    psi: usize,
    /// The constant's column.
    one: usize,
}

impl Layout {
    /// First column of the road's rates.
    fn rate(&self) -> usize {
        self.one + 1
    }
}

impl Layout {
    fn column(&self, var: Var) -> usize {
        match var {
            Var::Road(w) => U0 + w,
            Var::State(j) => X + j,
            Var::Filter(j) => XF + j,
            Var::Nonlinear(e) => self.psi + e,
            Var::One => self.one,
            Var::RoadRate(w) => self.rate() + w,
        }
    }

    fn columns(&self) -> usize {
        self.rate() + N_WHEELS
    }
}

/// A probe's row as `(column, coefficient)` terms over the kernel's variables.
type Sparse = Vec<(usize, f64)>;

/// What the probes of many runs from rest keep, each over its own one of `roads`
/// ([`BatchRun::road`]), all runs with the same model and step, as [`super::Accumulator`]
/// gives for one run.
///
/// Variables are stored runs-by-columns: column `j` holds variable `j` of every run, so that
/// each step is two matrix products, `X' = Z[x, u] [Φ Γ0 Γ1]ᵀ` and
/// `X_f' = Z [Φ_x Γ0_f Γ1_f Φ_f]ᵀ`, and every probe is a few vectorised sums over columns.
/// Runs are split into groups stepped in parallel; `progress` is called with the number of runs
/// each group held.
pub fn batch_reduce(
    stepping: Stepping,
    roads: &[&dyn Road],
    runs: &[BatchRun],
    probes: &[Probe],
    progress: &(dyn Fn(usize) + Sync),
) -> BatchOutcome {
    batch_reduce_until(stepping, roads, runs, probes, progress, &Stop::default())
}

/// [`batch_reduce`], stopping early when `stop` is requested ([`BatchOutcome::stopped`]).
pub fn batch_reduce_until(
    stepping: Stepping,
    roads: &[&dyn Road],
    runs: &[BatchRun],
    probes: &[Probe],
    progress: &(dyn Fn(usize) + Sync),
    stop: &Stop,
) -> BatchOutcome {
    let (car, filters, dt) = match stepping {
        Stepping::Linear(discrete) => {
            let f = discrete.filters();
            let car = (*discrete.phi(), *discrete.gamma0(), *discrete.gamma1());
            let filters = (
                f.phi_x.clone(),
                f.phi_f.clone(),
                f.gamma0.clone(),
                f.gamma1.clone(),
            );
            (car, filters, discrete.dt())
        }
        Stepping::Piecewise(model) => {
            let map = model.linear_map(&mut ModeCache::default());
            let n = model.order();
            let order = n - N_STATE;
            let car = (
                map.phi.fixed_view::<N_STATE, N_STATE>(0, 0).into_owned(),
                map.gamma0
                    .fixed_view::<N_STATE, N_WHEELS>(0, 0)
                    .into_owned(),
                map.gamma1
                    .fixed_view::<N_STATE, N_WHEELS>(0, 0)
                    .into_owned(),
            );
            let filters = (
                map.phi.view((N_STATE, 0), (order, N_STATE)).into_owned(),
                map.phi
                    .view((N_STATE, N_STATE), (order, order))
                    .into_owned(),
                map.gamma0.rows(N_STATE, order).into_owned(),
                map.gamma1.rows(N_STATE, order).into_owned(),
            );
            (car, filters, model.dt())
        }
    };
    let (phi, gamma0, gamma1): (
        SMatrix<f64, N_STATE, N_STATE>,
        SMatrix<f64, N_STATE, N_WHEELS>,
        SMatrix<f64, N_STATE, N_WHEELS>,
    ) = car;
    let (phi_x, phi_f, gamma0_f, gamma1_f) = filters;
    let order = phi_f.nrows();
    let elements = match stepping {
        Stepping::Piecewise(model) => model.system().nonlinear().len(),
        Stepping::Linear(_) => 0,
    };
    let layout = Layout {
        psi: XF + order,
        one: XF + order + elements,
    };
    let mut step_t = DMatrix::<f64>::zeros(XF, N_STATE);
    step_t
        .view_mut((X, 0), (N_STATE, N_STATE))
        .copy_from(&phi.transpose());
    step_t
        .view_mut((U0, 0), (N_WHEELS, N_STATE))
        .copy_from(&gamma0.transpose());
    step_t
        .view_mut((U1, 0), (N_WHEELS, N_STATE))
        .copy_from(&gamma1.transpose());
    let mut filter_t = DMatrix::<f64>::zeros(XF + order, order);
    if order > 0 {
        filter_t
            .view_mut((X, 0), (N_STATE, order))
            .copy_from(&phi_x.transpose());
        filter_t
            .view_mut((U0, 0), (N_WHEELS, order))
            .copy_from(&gamma0_f.transpose());
        filter_t
            .view_mut((U1, 0), (N_WHEELS, order))
            .copy_from(&gamma1_f.transpose());
        filter_t
            .view_mut((XF, 0), (order, order))
            .copy_from(&phi_f.transpose());
    }
    // The corrections that are zero whatever the state (a semi-active damper's switches,
    // whose laws exert nothing): a term on one adds `c · 0`, a signed zero, to a sum that
    // starts at +0 and so can never be −0, which changes no bit; it is left out.
    let nothing: Vec<usize> = match stepping {
        Stepping::Piecewise(model) => model
            .system()
            .nonlinear()
            .iter()
            .enumerate()
            .filter(|(_, e)| e.gate.is_none() && e.law.is_zero())
            .map(|(e, _)| layout.psi + e)
            .collect(),
        Stepping::Linear(_) => Vec::new(),
    };
    let sparse = |terms: &[(Var, f64)]| -> Sparse {
        terms
            .iter()
            .map(|&(var, c)| (layout.column(var), c))
            .filter(|(j, _)| *j < layout.columns() && !nothing.contains(j))
            .collect()
    };
    let reads_rates = probes.iter().any(|p| {
        p.row
            .terms()
            .iter()
            .any(|(var, _)| matches!(var, Var::RoadRate(_)))
    }) || matches!(stepping, Stepping::Piecewise(model) if model.system().reads_road_rate());
    let probes: Vec<Probed> = probes
        .iter()
        .map(|p| Probed {
            terms: sparse(p.row.terms()),
            reducers: p.reducers.clone(),
            between: p
                .between
                .as_ref()
                .map(|b| (sparse(b.velocity.terms()), sparse(b.road.terms()))),
        })
        .collect();
    // Whether a probe reads column `column` of the batch.
    let read = |column: usize| {
        probes.iter().any(|p| {
            let reads = |terms: &Sparse| terms.iter().any(|&(j, _)| j == column);
            reads(&p.terms)
                || p.between
                    .as_ref()
                    .is_some_and(|(v, d)| reads(v) || reads(d))
        })
    };
    let piecewise = match stepping {
        Stepping::Piecewise(model) => Some(Piecewise {
            model,
            // Only the corrections `ψ` a probe reads (a stop's force) are written: a
            // semi-active damper's switches exert no force, and no probe's row keeps theirs.
            corrections: (0..model.system().nonlinear().len())
                .filter(|&e| read(layout.psi + e))
                .collect(),
            variables: model
                .system()
                .nonlinear()
                .iter()
                .map(|e| {
                    let rate = e.rate.as_ref().map(|r| sparse(r.terms()));
                    // The road's part of a deflection's rate: the coefficients of its heights.
                    let road: Vec<(usize, f64)> = e
                        .variable
                        .terms()
                        .iter()
                        .filter_map(|&(var, c)| match var {
                            Var::Road(w) => Some((w, c)),
                            _ => None,
                        })
                        .collect();
                    (sparse(e.variable.terms()), rate, road)
                })
                .collect(),
            maps: ModeCache::default(),
        }),
        Stepping::Linear(_) => None,
    };
    let kernel = Kernel {
        step_t: Operand::new(step_t),
        filter_t: Operand::new(filter_t),
        probes,
        dt,
        layout,
        reads_rates,
        piecewise,
        stop,
    };

    // One group of runs per core, dealt round-robin so that each holds slow and fast runs alike
    // and the cores finish together; within a group the fastest runs come first, so that the
    // runs the road is already behind form a prefix that the products can take without the
    // input columns. (Smaller groups, many per core, measured slower: the products shrink.)
    let threads = rayon::current_num_threads().max(1);
    let groups: Vec<Vec<usize>> = (0..threads)
        .map(|g| {
            let mut group: Vec<usize> = (g..runs.len()).step_by(threads).collect();
            group.sort_by(|&a, &b| runs[b].speed.total_cmp(&runs[a].speed));
            group
        })
        .filter(|g| !g.is_empty())
        .collect();
    let results: Vec<GroupOutcome> = groups
        .par_iter()
        .map(|group| {
            let chunk: Vec<BatchRun> = group.iter().map(|&i| runs[i]).collect();
            let outcome = kernel.run(roads, &chunk);
            progress(chunk.len());
            outcome
        })
        .collect();
    let mut out = BatchOutcome {
        reduced: vec![Vec::new(); runs.len()],
        events: vec![EventTally::until(0.0); runs.len()],
        modes: 0,
        finite: vec![true; runs.len()],
        stopped: stop.requested(),
    };
    let mut modes: std::collections::HashSet<Mode> = std::collections::HashSet::new();
    for (group, (reduced, events, cache, finite)) in groups.iter().zip(results) {
        for (((&i, r), e), f) in group.iter().zip(reduced).zip(events).zip(finite) {
            out.reduced[i] = r;
            out.events[i] = e;
            out.finite[i] = f;
        }
        modes.extend(cache.modes().cloned());
    }
    out.modes = modes.len();
    out
}

/// The piecewise-linear part of a kernel: the model, and each element's variable, rate and
/// road coefficients over the kernel's columns.
struct Piecewise<'a> {
    model: &'a PwlModel<'a>,
    /// The elements whose corrections `ψ` a probe reads.
    corrections: Vec<usize>,
    variables: Vec<Columns>,
    /// The maps the cores' groups share: a mode met on both cores is built once.
    maps: ModeCache,
}

/// An element's variable, its rate (for a deflection) and its road coefficients `(wheel, c)`,
/// over the kernel's columns.
type Columns = (Sparse, Option<Sparse>, Vec<(usize, f64)>);

struct Kernel<'a> {
    /// `[Φ Γ0 Γ1]ᵀ`, 36 × 28.
    step_t: Operand,
    /// `[Φ_x Γ0_f Γ1_f Φ_f]ᵀ`, (36 + F) × F.
    filter_t: Operand,
    probes: Vec<Probed>,
    dt: f64,
    layout: Layout,
    /// Whether a probe reads the road's rate (a damped tyre's force).
    reads_rates: bool,
    piecewise: Option<Piecewise<'a>>,
    stop: &'a Stop,
}

/// One reducer's accumulators, one slot per run.
enum Slots {
    Fold(Vec<f64>),
    Window {
        /// `window` rows of one value per run.
        ring: Vec<f64>,
        sum: Vec<f64>,
        max: Vec<f64>,
    },
    /// Crossings upwards and the previous sample of each run.
    Above {
        previous: Vec<f64>,
        count: Vec<f64>,
    },
    /// Excursions below and the previous sample of each run.
    Below {
        previous: Vec<f64>,
        excursions: Vec<Excursions>,
    },
    /// The extreme between samples and the previous sample (value, state rate, road part) of
    /// each run.
    Between {
        previous: Vec<[f64; 3]>,
        extreme: Vec<f64>,
    },
}

impl Slots {
    fn new(reducer: &Reducer, n: usize) -> Self {
        match reducer {
            Reducer::PeakAbs | Reducer::SumSquares | Reducer::SumFourth => {
                Slots::Fold(vec![0.0; n])
            }
            Reducer::Max => Slots::Fold(vec![f64::NEG_INFINITY; n]),
            Reducer::Min => Slots::Fold(vec![f64::INFINITY; n]),
            Reducer::MaxWindowMeanSquare { window } => Slots::Window {
                ring: vec![0.0; n * (*window).max(1)],
                sum: vec![0.0; n],
                max: vec![0.0; n],
            },
            Reducer::CrossingsAbove { .. } => Slots::Above {
                previous: vec![f64::NAN; n],
                count: vec![0.0; n],
            },
            Reducer::Below { .. } => Slots::Below {
                previous: vec![f64::NAN; n],
                excursions: vec![Excursions::default(); n],
            },
            Reducer::MaxBetween { .. } => Slots::Between {
                previous: vec![[f64::NAN; 3]; n],
                extreme: vec![f64::NEG_INFINITY; n],
            },
            Reducer::MinBetween { .. } => Slots::Between {
                previous: vec![[f64::NAN; 3]; n],
                extreme: vec![f64::INFINITY; n],
            },
        }
    }

    fn get(&self, r: usize) -> Reduced {
        match self {
            Slots::Fold(v) => Reduced::Value(v[r]),
            Slots::Window { max, .. } => Reduced::Value(max[r]),
            Slots::Above { count, .. } => Reduced::Value(count[r]),
            Slots::Below { excursions, .. } => Reduced::Below(excursions[r]),
            Slots::Between { extreme, .. } => Reduced::Value(extreme[r]),
        }
    }
}

/// A probe as the kernel evaluates it: its terms over the columns, its reducers, and the
/// rows a reducer between samples needs (the state rate's and the road part's terms).
struct Probed {
    terms: Sparse,
    reducers: Vec<Reducer>,
    between: Option<(Sparse, Sparse)>,
}

/// Runs summed together in registers: one AVX-512 vector of doubles per block, four blocks at
/// a time so that four independent additions are in flight while each waits on the last.
const LANES: usize = 8;
const BLOCKS: usize = 4;

/// `out = Σ c · column(j)` over the terms, for the runs `rows`; columns of length `n` in `z`.
/// Runs are taken `BLOCKS × LANES` at a time, each sum kept in a local array the compiler
/// holds in registers, so that a term costs one load rather than a load and a store of `out`.
/// Every run's sum adds the same terms in the same order as a plain loop would.
#[inline(always)]
fn evaluate(out: &mut [f64], z: &[f64], n: usize, terms: &Sparse, rows: std::ops::Range<usize>) {
    const WIDE: usize = LANES * BLOCKS;
    let mut start = rows.start;
    while start + WIDE <= rows.end {
        let mut sum = [0.0; WIDE];
        for &(j, c) in terms {
            let Some(column) = z.get(j * n + start..j * n + start + WIDE) else {
                continue;
            };
            for (s, v) in sum.iter_mut().zip(column) {
                *s += c * v;
            }
        }
        out[start..start + WIDE].copy_from_slice(&sum);
        start += WIDE;
    }
    if start < rows.end {
        let out = &mut out[start..rows.end];
        out.fill(0.0);
        for &(j, c) in terms {
            let column = &z[j * n + start..j * n + rows.end];
            for (o, v) in out.iter_mut().zip(column) {
                *o += c * v;
            }
        }
    }
}

impl Kernel<'_> {
    fn run(&self, roads: &[&dyn Road], runs: &[BatchRun]) -> GroupOutcome {
        // The product's micro-kernel takes runs eight at a time: pad with runs standing still
        // (speed 0, as long as the longest) so that no ragged edge is left, and drop them after.
        let wanted = runs.len();
        let longest = runs.iter().map(|r| r.steps).max().unwrap_or(0);
        let mut padded = runs.to_vec();
        padded.resize(
            wanted.div_ceil(8) * 8,
            BatchRun {
                speed: 0.0,
                steps: longest,
                road: runs.first().map_or(0, |r| r.road),
            },
        );
        let runs = &padded[..];
        let n = runs.len();
        let order = self.filter_t.matrix().ncols();
        let columns = XF + order;
        let mut slots: Vec<Vec<Slots>> = self
            .probes
            .iter()
            .map(|p| p.reducers.iter().map(|r| Slots::new(r, n)).collect())
            .collect();
        let width = self.layout.columns();
        let mut z = DMatrix::<f64>::zeros(n, width);
        let mut z_next = DMatrix::<f64>::zeros(n, width);
        z.column_mut(self.layout.one).fill(1.0);
        z_next.column_mut(self.layout.one).fill(1.0);
        // One column for a probe's values, two for the rows a reducer between samples reads.
        let mut buffer = vec![0.0; 3 * n];
        // Every run starts at x = 0 of its road.
        let starts: Vec<[f64; N_WHEELS]> =
            runs.iter().map(|r| roads[r.road].heights(0.0)).collect();
        for (r, u0) in starts.iter().enumerate() {
            for (wheel, height) in u0.iter().enumerate() {
                z[(r, U0 + wheel)] = *height;
            }
        }
        let mut state = self
            .piecewise
            .as_ref()
            .map(|p| PiecewiseState::new(p, runs, self.dt));
        // A car with semi-active dampers steps every run by its own mode's map.
        let gated = self
            .piecewise
            .as_ref()
            .is_some_and(|p| p.model.system().has_gates());
        if let (Some(p), Some(st)) = (&self.piecewise, &mut state) {
            st.start(p, z.as_slice(), n);
            st.write_corrections(p, z.as_mut_slice(), n, self.layout, None);
        }
        let ends: Vec<Option<f64>> = runs.iter().map(|r| roads[r.road].zero_beyond()).collect();
        // Whether each run's road heights are non-zero at the start and the end of the step.
        let mut at_start: Vec<bool> = starts
            .iter()
            .map(|u0| u0.iter().any(|&h| h != 0.0))
            .collect();
        let mut at_end = vec![false; n];
        // Each run's heights for the steps to come, asked of its road [`AHEAD`] steps at a time.
        let mut ahead = vec![[0.0; N_WHEELS]; n * AHEAD];
        // The ranges of runs the products step, in whole blocks of eight.
        let mut blocks: Vec<std::ops::Range<usize>> = Vec::new();
        for k in 0..=longest {
            self.accumulate(k, runs, z.as_slice(), &mut slots, &mut buffer);
            if k == longest || (k % STOP_EVERY == 0 && self.stop.requested()) {
                break;
            }
            let t_next = (k + 1) as f64 * self.dt;
            let inputs = &mut z.as_mut_slice()[U1 * n..X * n];
            for (r, run) in runs.iter().enumerate() {
                let x = run.speed * t_next;
                if ends[r].is_some_and(|end| x > end) {
                    for wheel in 0..N_WHEELS {
                        inputs[wheel * n + r] = 0.0;
                    }
                    at_end[r] = false;
                    continue;
                }
                let (step, slot) = (k + 1, (k + 1) % AHEAD);
                let own = &mut ahead[r * AHEAD..(r + 1) * AHEAD];
                if slot == 0 || k == 0 {
                    roads[run.road].heights_along(run.speed, self.dt, step, &mut own[slot..]);
                }
                let u1 = own[slot];
                for (wheel, height) in u1.into_iter().enumerate() {
                    inputs[wheel * n + r] = height;
                }
                at_end[r] = u1.iter().any(|&h| h != 0.0);
            }
            if self.reads_rates {
                // The rate of this step, read at its end (`simulate::road_rate`).
                let (from, to) = (z.as_slice(), z_next.as_mut_slice());
                for w in 0..N_WHEELS {
                    let (start, end) = ((U0 + w) * n, (U1 + w) * n);
                    let rate = (self.layout.rate() + w) * n;
                    for r in 0..n {
                        to[rate + r] = (from[end + r] - from[start + r]) / self.dt;
                    }
                }
            }
            // The leading runs whose road heights are zero all through the step take the
            // products without the input columns (their terms would add exact zeros); the
            // split falls on a multiple of the product's eight-run micro-kernel.
            let behind = (0..n).position(|r| at_start[r] || at_end[r]).unwrap_or(n) / 8 * 8;
            std::mem::swap(&mut at_start, &mut at_end);
            // The products step the blocks of eight runs that hold a run on the linear mode; a
            // block of runs all off it (or every block, with semi-active dampers) is left to
            // their own modes' maps in `fix_up`, which would overwrite its products. (Stepping
            // the linear runs too by their map, as one group, where they are few measured no
            // faster, and gives the same bits.)
            blocks.clear();
            for start in (0..n).step_by(8) {
                let on_linear = !gated
                    && state
                        .as_ref()
                        .is_none_or(|st| st.modes[start..start + 8].contains(&st.linear));
                match blocks.last_mut() {
                    Some(last) if on_linear && last.end == start => last.end = start + 8,
                    _ if on_linear => blocks.push(start..start + 8),
                    _ => {}
                }
            }
            for block in &blocks {
                let split = behind.clamp(block.start, block.end);
                for (rows, first) in [(block.start..split, X), (split..block.end, U0)] {
                    if rows.is_empty() {
                        continue;
                    }
                    let (to, from) = (z_next.as_mut_slice(), z.as_slice());
                    self.step_t.product(to, X, from, n, first, rows.clone());
                    if order > 0 {
                        self.filter_t.product(to, XF, from, n, first, rows);
                    }
                }
            }
            // u[k+1] becomes the next step's u[k].
            let (from, to) = (U1 * n, U0 * n);
            z_next.as_mut_slice()[to..to + N_WHEELS * n]
                .copy_from_slice(&z.as_slice()[from..from + N_WHEELS * n]);
            if let (Some(p), Some(st)) = (&self.piecewise, &mut state) {
                st.fix_up(
                    p,
                    &z,
                    &mut z_next,
                    n,
                    order,
                    (self.dt, k as f64 * self.dt),
                    self.layout,
                    &mut buffer,
                );
            }
            std::mem::swap(&mut z, &mut z_next);
        }
        let (mut events, cache) = match state {
            Some(st) => (st.events, st.cache),
            None => (tallies(runs, self.dt), ModeCache::default()),
        };
        let reduced = (0..wanted)
            .map(|r| {
                slots
                    .iter()
                    .flat_map(|probe| probe.iter().map(move |s| s.get(r)))
                    .collect()
            })
            .collect();
        let finite = (0..wanted)
            .map(|r| (X..columns).all(|c| z[(r, c)].is_finite()))
            .collect();
        events.truncate(wanted);
        (reduced, events, cache, finite)
    }

    /// Adds sample `k` of every run still running to the accumulators.
    fn accumulate(
        &self,
        k: usize,
        runs: &[BatchRun],
        z: &[f64],
        slots: &mut [Vec<Slots>],
        buffer: &mut [f64],
    ) {
        let n = runs.len();
        if runs.iter().all(|r| k <= r.steps) {
            // Every run takes this sample: whole columns at once, which vectorises.
            self.accumulate_columns(k, 0..n, z, n, slots, buffer);
        } else {
            // Only a distance sweep has runs that end early: one run at a time.
            for (r, run) in runs.iter().enumerate() {
                if k <= run.steps {
                    self.accumulate_columns(k, r..r + 1, z, n, slots, buffer);
                }
            }
        }
    }

    /// Adds sample `k` of the runs `rows` (a range of runs) to the accumulators.
    ///
    /// These column loops are most of the kernel's instructions. The crate is built for the
    /// baseline x86-64 (two doubles per instruction); where the processor has AVX2 and FMA, a
    /// copy compiled for them does four, and with AVX-512 eight. Every copy does the same
    /// arithmetic in the same order (Rust never fuses a multiply and an add on its own), so the
    /// results are the same bit for bit.
    fn accumulate_columns(
        &self,
        k: usize,
        rows: std::ops::Range<usize>,
        z: &[f64],
        n: usize,
        slots: &mut [Vec<Slots>],
        buffer: &mut [f64],
    ) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx512f") {
                // SAFETY: the features the copy was compiled for were just detected.
                unsafe { self.accumulate_columns_avx512(k, rows, z, n, slots, buffer) };
                return;
            }
            if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
                // SAFETY: as above.
                unsafe { self.accumulate_columns_avx2(k, rows, z, n, slots, buffer) };
                return;
            }
        }
        self.accumulate_columns_body(k, rows, z, n, slots, buffer);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn accumulate_columns_avx512(
        &self,
        k: usize,
        rows: std::ops::Range<usize>,
        z: &[f64],
        n: usize,
        slots: &mut [Vec<Slots>],
        buffer: &mut [f64],
    ) {
        self.accumulate_columns_body(k, rows, z, n, slots, buffer);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn accumulate_columns_avx2(
        &self,
        k: usize,
        rows: std::ops::Range<usize>,
        z: &[f64],
        n: usize,
        slots: &mut [Vec<Slots>],
        buffer: &mut [f64],
    ) {
        self.accumulate_columns_body(k, rows, z, n, slots, buffer);
    }

    #[inline(always)]
    fn accumulate_columns_body(
        &self,
        k: usize,
        rows: std::ops::Range<usize>,
        z: &[f64],
        n: usize,
        slots: &mut [Vec<Slots>],
        buffer: &mut [f64],
    ) {
        let r = rows;
        let (buffer, aux) = buffer.split_at_mut(n);
        let (velocity, road) = aux.split_at_mut(n);
        for (probe, probe_slots) in self.probes.iter().zip(slots.iter_mut()) {
            // A row that reads one variable as it is uses its column directly.
            let values: &[f64] = match probe.terms.as_slice() {
                [(j, c)] if *c == 1.0 => &z[j * n..(j + 1) * n],
                _ => {
                    evaluate(buffer, z, n, &probe.terms, r.clone());
                    buffer
                }
            };
            let values = &values[r.clone()];
            let between = match &probe.between {
                Some((v, d)) if probe.reducers.iter().any(Reducer::between) => {
                    evaluate(velocity, z, n, v, r.clone());
                    evaluate(road, z, n, d, r.clone());
                    Some((&velocity[r.clone()], &road[r.clone()]))
                }
                _ => None,
            };
            for (reducer, slot) in probe.reducers.iter().zip(probe_slots.iter_mut()) {
                reduce_columns(reducer, slot, values, between, r.clone(), k, n);
            }
        }
    }
}

/// An empty tally of switches for each run, each ending at the run's end.
fn tallies(runs: &[BatchRun], dt: f64) -> Vec<EventTally> {
    runs.iter()
        .map(|r| EventTally::until(r.steps as f64 * dt))
        .collect()
}

/// The fewest runs in one mode stepped by one matrix product of their rows rather than run by
/// run. A product packs its operands, which for one or two rows costs more than it saves; from
/// four on it saves (the 471-speed skyhook sweep, alternating runs on 2 cores: 4 and 8 take
/// 11-13 % less CPU than 16, 2 no less than 4). A run alone takes its row's arithmetic
/// ([`Operand::product_row`]), so the choice changes no result: measured again with that, 2 and
/// 8 gave the same bytes as 4 and no less CPU on the skyhook and stops sweeps.
const GROUPED: usize = 4;

/// One force's law in each run's mode, one value per run: the bounds, slope and intercept of
/// its segment there, which is the law at the run's variables while they and its switches'
/// are on their mode's segments (the bounds empty where that cannot be so).
#[derive(Clone)]
struct Laws {
    lo: Vec<f64>,
    hi: Vec<f64>,
    slope: Vec<f64>,
    intercept: Vec<f64>,
}

impl Laws {
    /// Laws that hold nowhere, for `n` runs.
    fn new(n: usize) -> Self {
        Laws {
            lo: vec![f64::INFINITY; n],
            hi: vec![f64::NEG_INFINITY; n],
            slope: vec![0.0; n],
            intercept: vec![0.0; n],
        }
    }
}

/// Each run's mode, events and element variables in a piecewise-linear batch.
struct PiecewiseState {
    modes: Vec<Mode>,
    /// The map of each run's mode, once looked up (cleared when the mode changes).
    maps: Vec<Option<Arc<ModeMap>>>,
    linear: Mode,
    /// Each run's switches, tallied up to its end.
    events: Vec<EventTally>,
    /// The switches of the step being taken again.
    step_events: Vec<Event>,
    cache: ModeCache,
    /// Each element's variable at the current sample, one value per run.
    values: Vec<Vec<f64>>,
    /// The same at the end of the step being taken.
    ends: Vec<Vec<f64>>,
    /// A deflection's rate at the start and the end of the step.
    rates: [Vec<f64>; 2],
    /// The bounds of each element's segments, element by element.
    bounds: Vec<Vec<(f64, f64)>>,
    /// Each element's segment bounds in each run's mode, one value per run.
    lo: Vec<Vec<f64>>,
    hi: Vec<Vec<f64>>,
    /// For each correction a probe reads (in [`Piecewise::corrections`]' order), each run's
    /// law in its mode.
    laws: Vec<Laws>,
    /// A group's `[u[k] u[k+1] x 1]` rows and the ends of their step, kept between steps.
    rows: Vec<f64>,
    products: Vec<f64>,
}

impl PiecewiseState {
    fn new(p: &Piecewise, runs: &[BatchRun], dt: f64) -> Self {
        let n = runs.len();
        let elements = p.variables.len();
        let linear = p.model.linear_mode();
        let bounds = p
            .model
            .system()
            .nonlinear()
            .iter()
            .enumerate()
            .map(|(e, rows)| {
                (0..rows.law.segments())
                    .map(|k| p.model.segment_bounds(e, k))
                    .collect()
            })
            .collect();
        Self {
            modes: vec![linear.clone(); n],
            maps: vec![None; n],
            linear,
            events: tallies(runs, dt),
            step_events: Vec::new(),
            cache: p.maps.sharing(),
            values: vec![vec![0.0; n]; elements],
            ends: vec![vec![0.0; n]; elements],
            rates: [vec![0.0; n], vec![0.0; n]],
            bounds,
            lo: vec![vec![f64::NEG_INFINITY; n]; elements],
            hi: vec![vec![f64::INFINITY; n]; elements],
            laws: vec![Laws::new(n); p.corrections.len()],
            rows: Vec::new(),
            products: Vec::new(),
        }
    }

    /// Each element's variable at the sample held in `z` (road heights in its `u[k]` columns).
    fn values_at(p: &Piecewise, z: &[f64], n: usize, out: &mut [Vec<f64>]) {
        for ((variable, _, _), values) in p.variables.iter().zip(out) {
            evaluate(values, z, n, variable, 0..n);
        }
    }

    /// The modes the runs start in, from their first sample.
    fn start(&mut self, p: &Piecewise, z: &[f64], n: usize) {
        Self::values_at(p, z, n, &mut self.values);
        let nonlinear = p.model.system().nonlinear();
        for (r, mode) in self.modes.iter_mut().enumerate() {
            for (e, segment) in mode.iter_mut().enumerate() {
                *segment = nonlinear[e].law.segment(self.values[e][r]) as u16;
            }
        }
        for r in 0..n {
            self.settle(p, r);
        }
    }

    /// Run `r`'s bounds and laws ([`PiecewiseState::lo`], [`PiecewiseState::laws`]) from its
    /// mode, which has just changed.
    fn settle(&mut self, p: &Piecewise, r: usize) {
        let mode = &self.modes[r];
        for (e, segments) in self.bounds.iter().enumerate() {
            let (lo, hi) = segments[usize::from(mode[e]).min(segments.len() - 1)];
            (self.lo[e][r], self.hi[e][r]) = (lo, hi);
        }
        let elements = p.model.system().nonlinear();
        for (laws, &e) in self.laws.iter_mut().zip(&p.corrections) {
            let element = &elements[e];
            let law = element.law_in(mode);
            let k = usize::from(mode[e]);
            // A switch's mode past its last segment reads as its last one: not the law here.
            let mut switches = element.gate.iter().flat_map(|g| &g.switches);
            let within = k < law.segments()
                && switches.all(|&j| usize::from(mode[j]) < elements[j].law.segments());
            let ((lo, hi), (slope, intercept)) = if within {
                (law.segment_bounds(k), law.affine(k))
            } else {
                ((f64::INFINITY, f64::NEG_INFINITY), (0.0, 0.0))
            };
            (laws.lo[r], laws.hi[r]) = (lo, hi);
            (laws.slope[r], laws.intercept[r]) = (slope, intercept);
        }
    }

    /// The corrections `ψ` at the current sample into their columns, those a probe reads.
    ///
    /// `followed` marks the runs whose variables may be off their mode's segments (those just
    /// followed again, switched or not; `None`: any run): every other run's variables were
    /// checked on them by [`may_leave`](super::pwl::may_leave) against the same bounds, so its
    /// switches need no second look.
    fn write_corrections(
        &self,
        p: &Piecewise,
        z: &mut [f64],
        n: usize,
        layout: Layout,
        followed: Option<&[bool]>,
    ) {
        let elements = p.model.system().nonlinear();
        for (&e, laws) in p.corrections.iter().zip(&self.laws) {
            let column = &mut z[(layout.psi + e) * n..(layout.psi + e + 1) * n];
            let (element, own) = (&elements[e], &self.values[e][..n]);
            // `ElementRows::value` run by run, its switches' laws and values looked up once.
            let switches: Vec<_> = element
                .gate
                .iter()
                .flat_map(|g| &g.switches)
                .map(|&j| {
                    (
                        &elements[j].law,
                        &self.values[j][..n],
                        &self.lo[j],
                        &self.hi[j],
                    )
                })
                .collect();
            // Every run by its mode's law, which vectorises; then the runs it may not hold for.
            let Laws {
                lo,
                hi,
                slope,
                intercept,
            } = laws;
            for (((c, s), slope), intercept) in column.iter_mut().zip(own).zip(slope).zip(intercept)
            {
                *c = slope * s + intercept;
            }
            for (r, (c, &s)) in column.iter_mut().zip(own).enumerate() {
                if lo[r] <= s
                    && s < hi[r]
                    && (followed.is_some_and(|f| !f[r])
                        || switches
                            .iter()
                            .all(|(_, values, lo, hi)| lo[r] <= values[r] && values[r] < hi[r]))
                {
                    continue;
                }
                let law = match &element.gate {
                    Some(gate) => gate
                        .law(
                            switches
                                .iter()
                                .map(|(law, values, ..)| law.segment(values[r])),
                        )
                        .unwrap_or(&element.law),
                    None => &element.law,
                };
                *c = law.value(s);
            }
        }
    }

    /// After the products have stepped every run on the linear mode (or none, with
    /// semi-active dampers): every run off it is stepped on its own mode's map, the runs in one
    /// mode by one product of their rows; then every run that may have left its segments during
    /// the step is followed again on its own from the end its map gave, exactly, its switches
    /// located; then the new sample's variables and corrections. `z` holds the step's start
    /// (road heights at both ends), `z_next` its end (`u[k+1]` already in its `u[k]` columns).
    #[allow(clippy::too_many_arguments)]
    fn fix_up(
        &mut self,
        p: &Piecewise,
        z: &DMatrix<f64>,
        z_next: &mut DMatrix<f64>,
        n: usize,
        order: usize,
        (dt, t0): (f64, f64),
        layout: Layout,
        buffer: &mut [f64],
    ) {
        let gated = p.model.system().has_gates();
        let states = N_STATE + order;
        // The runs off the linear mode (with semi-active dampers, all), by their mode's map.
        let mut groups: Vec<(Arc<ModeMap>, Vec<usize>)> = Vec::new();
        for r in 0..n {
            if !gated && self.modes[r] == self.linear {
                continue;
            }
            let map = match &self.maps[r] {
                Some(map) => map.clone(),
                None => {
                    let map = p.model.map(&mut self.cache, &self.modes[r]);
                    self.maps[r] = Some(map.clone());
                    map
                }
            };
            match groups.iter_mut().find(|(m, _)| Arc::ptr_eq(m, &map)) {
                Some((_, runs)) => runs.push(r),
                None => groups.push((map, vec![r])),
            }
        }
        // Their ends on their maps: `[u[k] u[k+1] x 1]` rows times `[Γ0 Γ1 Φ d]ᵀ`, as one
        // product for the runs of a mode that many share, else run by run.
        let inputs = 2 * N_WHEELS + states;
        let (mut x, mut end) = (vec![0.0; states], vec![0.0; states]);
        // One run's `[u[k] u[k+1] x 1]`.
        let mut row = vec![1.0; inputs + 1];
        for (map, runs) in &groups {
            if runs.len() >= GROUPED {
                // The group's rows, padded with zero rows to the micro-kernel's eight.
                let m = runs.len().div_ceil(8) * 8;
                let (rows, ends) = (&mut self.rows, &mut self.products);
                rows.clear();
                rows.resize(m * (inputs + 1), 0.0);
                ends.resize(m * states, 0.0);
                gather(
                    &mut rows[..inputs * m],
                    m,
                    &z.as_slice()[..inputs * n],
                    n,
                    runs,
                );
                rows[inputs * m..].fill(1.0);
                map.step_operand().product(ends, 0, rows, m, 0, 0..m);
                let next = &mut z_next.as_mut_slice()[X * n..(X + states) * n];
                scatter(next, n, &ends[..states * m], m, runs);
                continue;
            }
            // Run by run, by the same arithmetic as a row of the product: a run's step does not
            // depend on how many others share its mode, nor so on which runs it is swept with.
            for &r in runs {
                for (c, value) in row.iter_mut().take(inputs).enumerate() {
                    *value = z[(r, c)];
                }
                map.step_operand().product_row(&row, &mut end);
                for (j, value) in end.iter().enumerate() {
                    z_next[(r, X + j)] = *value;
                }
            }
        }
        // Which runs may have left a segment of their mode during the step.
        Self::values_at(p, z_next.as_slice(), n, &mut self.ends);
        let mut restep = vec![false; n];
        for (e, (_, rate, road)) in p.variables.iter().enumerate() {
            let (lo, hi) = (&self.lo[e], &self.hi[e]);
            match rate {
                Some(rate) => {
                    // ṡ = g·q̇ + (road coefficients)·(u[k+1] − u[k]) / dt at both ends.
                    for (end, zz) in [(0, z.as_slice()), (1, z_next.as_slice())] {
                        evaluate(buffer, zz, n, rate, 0..n);
                        self.rates[end].copy_from_slice(&buffer[..n]);
                    }
                    for r in 0..n {
                        let road_rate: f64 = road
                            .iter()
                            .map(|&(w, c)| c * (z[(r, U1 + w)] - z[(r, U0 + w)]) / dt)
                            .sum();
                        let (m0, m1) = (
                            (self.rates[0][r] + road_rate) * dt,
                            (self.rates[1][r] + road_rate) * dt,
                        );
                        let (s0, s1) = (self.values[e][r], self.ends[e][r]);
                        restep[r] |= super::pwl::may_leave(lo[r], hi[r], s0, s1, Some((m0, m1)));
                    }
                }
                None => {
                    // Run by run over the zipped columns, which vectorises.
                    let ends = self.values[e].iter().zip(&self.ends[e]);
                    for (((again, (&s0, &s1)), &lo), &hi) in
                        restep.iter_mut().zip(ends).zip(lo).zip(hi)
                    {
                        *again |= super::pwl::may_leave(lo, hi, s0, s1, None);
                    }
                }
            }
        }
        // A variable that reads the road's rate may jump at the step's start (where the road's
        // slope changes), which only the step run by run sees: every run is stepped so.
        if p.model.system().reads_road_rate() {
            restep.fill(true);
        }
        for r in (0..n).filter(|&r| restep[r]) {
            for (j, value) in x.iter_mut().enumerate() {
                *value = z[(r, X + j)];
            }
            // The step's end on its mode's map, from the products above: the step need not
            // be taken again to be checked.
            for (j, value) in end.iter_mut().enumerate() {
                *value = z_next[(r, X + j)];
            }
            let u0 = Input::from_fn(|w, _| z[(r, U0 + w)]);
            let u1 = Input::from_fn(|w, _| z[(r, U1 + w)]);
            let mut mode = std::mem::take(&mut self.modes[r]);
            self.step_events.clear();
            p.model.step_from(
                &mut self.cache,
                &mut mode,
                &mut x,
                Some(&end),
                &u0,
                &u1,
                t0,
                &mut self.step_events,
            );
            if !self.step_events.is_empty() {
                self.maps[r] = None;
            }
            for event in &self.step_events {
                self.events[r].add(event);
            }
            self.modes[r] = mode;
            if !self.step_events.is_empty() {
                self.settle(p, r);
            }
            for (j, value) in x.iter().enumerate() {
                z_next[(r, X + j)] = *value;
            }
        }
        // The variables of the runs followed again, at their new ends (a run's sums are the
        // same whichever runs they are evaluated with).
        for r in (0..n).filter(|&r| restep[r]) {
            for ((variable, _, _), values) in p.variables.iter().zip(&mut self.ends) {
                evaluate(values, z_next.as_slice(), n, variable, r..r + 1);
            }
        }
        std::mem::swap(&mut self.values, &mut self.ends);
        self.write_corrections(p, z_next.as_mut_slice(), n, layout, Some(&restep));
    }
}

/// Columns of `m` rows (`to`) from the rows `runs` of columns of `n` (`from`).
fn gather(to: &mut [f64], m: usize, from: &[f64], n: usize, runs: &[usize]) {
    copy_columns(to, m, from, n, runs, |i, r| (i, r));
}

/// The inverse of [`gather`]: columns of `m` rows (`from`) into the rows `runs` of columns of
/// `n` (`to`).
fn scatter(to: &mut [f64], n: usize, from: &[f64], m: usize, runs: &[usize]) {
    copy_columns(to, n, from, m, runs, |i, r| (r, i));
}

/// Row `pair(i, runs[i]).1` of every column of `from` (columns of `from_rows`) into row
/// `.0` of the same column of `to` (columns of `to_rows`), four columns at a time so that each
/// run's index is read once for four values.
#[inline(always)]
fn copy_columns(
    to: &mut [f64],
    to_rows: usize,
    from: &[f64],
    from_rows: usize,
    runs: &[usize],
    pair: impl Fn(usize, usize) -> (usize, usize),
) {
    let mut to = to.chunks_exact_mut(4 * to_rows);
    let mut from = from.chunks_exact(4 * from_rows);
    for (to, from) in (&mut to).zip(&mut from) {
        let (t0, rest) = to.split_at_mut(to_rows);
        let (t1, rest) = rest.split_at_mut(to_rows);
        let (t2, t3) = rest.split_at_mut(to_rows);
        let (f0, rest) = from.split_at(from_rows);
        let (f1, rest) = rest.split_at(from_rows);
        let (f2, f3) = rest.split_at(from_rows);
        for (i, &r) in runs.iter().enumerate() {
            let (t, f) = pair(i, r);
            (t0[t], t1[t], t2[t], t3[t]) = (f0[f], f1[f], f2[f], f3[f]);
        }
    }
    let rest = to.into_remainder().chunks_mut(to_rows);
    for (to, from) in rest.zip(from.remainder().chunks(from_rows)) {
        for (i, &r) in runs.iter().enumerate() {
            let (t, f) = pair(i, r);
            to[t] = from[f];
        }
    }
}

/// Applies one reducer to sample `k` of the runs `r`, `values[i]` being run `r.start + i`.
/// The arithmetic is [`super::Accumulator`]'s, term for term.
#[inline(always)]
fn reduce_columns(
    reducer: &Reducer,
    slot: &mut Slots,
    values: &[f64],
    between: Option<(&[f64], &[f64])>,
    r: std::ops::Range<usize>,
    k: usize,
    n: usize,
) {
    match (reducer, slot) {
        (
            Reducer::MaxBetween { dt } | Reducer::MinBetween { dt },
            Slots::Between { previous, extreme },
        ) => {
            let sign = if matches!(reducer, Reducer::MaxBetween { .. }) {
                1.0
            } else {
                -1.0
            };
            for (i, &y) in values.iter().enumerate() {
                let run = r.start + i;
                let now = match between {
                    Some((v, d)) => [y, v[i], d[i]],
                    None => [y, f64::NAN, f64::NAN],
                };
                extreme[run] =
                    super::reduce::between_step(extreme[run], previous[run], now, k, *dt, sign);
                previous[run] = now;
            }
        }
        (Reducer::PeakAbs, Slots::Fold(peak)) => {
            for (p, v) in peak[r].iter_mut().zip(values) {
                // `max` and an unconditional store: a conditional assignment compiles to
                // masked stores, which are slow.
                *p = p.max(v.abs());
            }
        }
        (Reducer::Max, Slots::Fold(m)) => {
            for (m, v) in m[r].iter_mut().zip(values) {
                *m = m.max(*v);
            }
        }
        (Reducer::Min, Slots::Fold(m)) => {
            for (m, v) in m[r].iter_mut().zip(values) {
                *m = m.min(*v);
            }
        }
        (Reducer::SumSquares, Slots::Fold(s)) => {
            for (s, v) in s[r].iter_mut().zip(values) {
                *s += v * v;
            }
        }
        (Reducer::SumFourth, Slots::Fold(s)) => {
            for (s, v) in s[r].iter_mut().zip(values) {
                let v2 = v * v;
                *s += v2 * v2;
            }
        }
        (Reducer::MaxWindowMeanSquare { .. }, Slots::Window { ring, sum, max }) => {
            let w = ring.len() / n;
            let slot = k % w;
            let row = &mut ring[slot * n..(slot + 1) * n];
            // Two copies of the loop, so that neither tests `leaving` per run and both vectorise.
            let running = values
                .iter()
                .zip(&mut sum[r.clone()])
                .zip(&mut row[r.clone()]);
            if k >= w {
                for ((v, sum), old) in running {
                    *sum += v * v - *old * *old;
                    *old = *v;
                }
            } else {
                for ((v, sum), old) in running {
                    *sum += v * v - 0.0;
                    *old = *v;
                }
            }
            if k + 1 >= w {
                for (m, sum) in max[r.clone()].iter_mut().zip(&sum[r]) {
                    *m = m.max(sum / w as f64);
                }
            }
        }
        (Reducer::CrossingsAbove { level }, Slots::Above { previous, count }) => {
            let level = *level;
            if k > 0 && values.iter().any(|&v| v > level) {
                for ((c, p), &v) in count[r.clone()]
                    .iter_mut()
                    .zip(&previous[r.clone()])
                    .zip(values)
                {
                    *c += f64::from(u8::from(*p <= level && v > level));
                }
            }
            previous[r].copy_from_slice(values);
        }
        (
            Reducer::Below { level },
            Slots::Below {
                previous,
                excursions,
            },
        ) => {
            let level = *level;
            // Nothing to add unless a run is below the level at either end of the step (the
            // usual case, tyres rarely lifting, costs two comparisons and a copy per run).
            let quiet = |x: &[f64]| x.iter().all(|&v| v >= level);
            if !(quiet(values) && (k == 0 || quiet(&previous[r.clone()]))) {
                for ((e, &p), &v) in excursions[r.clone()]
                    .iter_mut()
                    .zip(&previous[r.clone()])
                    .zip(values)
                {
                    e.add(k, p, v, level);
                }
            }
            previous[r].copy_from_slice(values);
        }
        _ => {}
    }
}
