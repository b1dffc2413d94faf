//! The batched stepping kernel: many runs that share one model and one discretisation, stepped
//! together so that each step is a matrix-by-matrix product instead of one matrix-by-vector
//! product per run, with the reducers of every probe applied on the way.
//!
//! The kernel knows rows and reducers, not what they mean: the analysis layer asks for them.

use nalgebra::DMatrix;
use rayon::prelude::*;

use super::discretise::Discrete;
use super::reduce::{Probe, Reduced, Reducer};
use super::state_space::N_STATE;
use super::system::Var;
use crate::model::N_WHEELS;
use crate::road::Road;

/// One run of a batch: its speed and its number of steps (samples − 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BatchRun {
    /// Speed, m/s.
    pub speed: f64,
    /// Steps of `dt`; the run has `steps + 1` samples.
    pub steps: usize,
}

/// Columns of the kernel's per-run variables: `[u[k] (4) | u[k+1] (4) | x (28) | x_f]`. The
/// inputs come first so that, once the road is behind every run of a chunk, the products can
/// skip them by starting at column `X`.
const U0: usize = 0;
const U1: usize = N_WHEELS;
const X: usize = 2 * N_WHEELS;
const XF: usize = X + N_STATE;

/// A probe's row as `(column, coefficient)` terms over the kernel's variables.
type Sparse = Vec<(usize, f64)>;

fn column(var: Var) -> usize {
    match var {
        Var::Road(w) => U0 + w,
        Var::State(j) => X + j,
        Var::Filter(j) => XF + j,
    }
}

/// What the probes of many runs from rest over one road keep, all runs with the same model and
/// step: one list of [`Reduced`] per run, in the order of the probes and their reducers, as
/// [`super::Accumulator`] gives for one run.
///
/// Variables are stored runs-by-columns: column `j` holds variable `j` of every run, so that
/// each step is two matrix products, `X' = Z[x, u] [Φ Γ0 Γ1]ᵀ` and
/// `X_f' = Z [Φ_x Γ0_f Γ1_f Φ_f]ᵀ`, and every probe is a few vectorised sums over columns.
/// Runs are split into chunks stepped in parallel; `progress` is called with the number of runs
/// each chunk held.
pub fn batch_reduce(
    discrete: &Discrete,
    road: &dyn Road,
    runs: &[BatchRun],
    probes: &[Probe],
    progress: &(dyn Fn(usize) + Sync),
) -> Vec<Vec<Reduced>> {
    let filters = discrete.filters();
    let order = filters.order;
    let mut step_t = DMatrix::<f64>::zeros(XF, N_STATE);
    step_t
        .view_mut((X, 0), (N_STATE, N_STATE))
        .copy_from(&discrete.phi().transpose());
    step_t
        .view_mut((U0, 0), (N_WHEELS, N_STATE))
        .copy_from(&discrete.gamma0().transpose());
    step_t
        .view_mut((U1, 0), (N_WHEELS, N_STATE))
        .copy_from(&discrete.gamma1().transpose());
    let mut filter_t = DMatrix::<f64>::zeros(XF + order, order);
    if order > 0 {
        filter_t
            .view_mut((X, 0), (N_STATE, order))
            .copy_from(&filters.phi_x.transpose());
        filter_t
            .view_mut((U0, 0), (N_WHEELS, order))
            .copy_from(&filters.gamma0.transpose());
        filter_t
            .view_mut((U1, 0), (N_WHEELS, order))
            .copy_from(&filters.gamma1.transpose());
        filter_t
            .view_mut((XF, 0), (order, order))
            .copy_from(&filters.phi_f.transpose());
    }
    let probes: Vec<(Sparse, Vec<Reducer>)> = probes
        .iter()
        .map(|p| {
            let terms = p
                .row
                .terms()
                .iter()
                .map(|&(var, c)| (column(var), c))
                .filter(|(j, _)| *j < XF + order)
                .collect();
            (terms, p.reducers.clone())
        })
        .collect();
    let kernel = Kernel {
        step_t,
        filter_t,
        probes,
        dt: discrete.dt(),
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
    let results: Vec<Vec<Vec<Reduced>>> = groups
        .par_iter()
        .map(|group| {
            let chunk: Vec<BatchRun> = group.iter().map(|&i| runs[i]).collect();
            let reduced = kernel.run(road, &chunk);
            progress(chunk.len());
            reduced
        })
        .collect();
    let mut out = vec![Vec::new(); runs.len()];
    for (group, reduced) in groups.iter().zip(results) {
        for (&i, r) in group.iter().zip(reduced) {
            out[i] = r;
        }
    }
    out
}

struct Kernel {
    /// `[Φ Γ0 Γ1]ᵀ`, 36 × 28.
    step_t: DMatrix<f64>,
    /// `[Φ_x Γ0_f Γ1_f Φ_f]ᵀ`, (36 + F) × F.
    filter_t: DMatrix<f64>,
    probes: Vec<(Sparse, Vec<Reducer>)>,
    dt: f64,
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
    First(Vec<Option<usize>>),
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
            Reducer::FirstBelow { .. } => Slots::First(vec![None; n]),
        }
    }

    fn get(&self, r: usize) -> Reduced {
        match self {
            Slots::Fold(v) => Reduced::Value(v[r]),
            Slots::Window { max, .. } => Reduced::Value(max[r]),
            Slots::First(k) => Reduced::Sample(k[r]),
        }
    }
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

impl Kernel {
    fn run(&self, road: &dyn Road, runs: &[BatchRun]) -> Vec<Vec<Reduced>> {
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
            },
        );
        let runs = &padded[..];
        let n = runs.len();
        let order = self.filter_t.ncols();
        let columns = XF + order;
        let mut slots: Vec<Vec<Slots>> = self
            .probes
            .iter()
            .map(|(_, reducers)| reducers.iter().map(|r| Slots::new(r, n)).collect())
            .collect();
        let mut z = DMatrix::<f64>::zeros(n, columns);
        let mut z_next = DMatrix::<f64>::zeros(n, columns);
        let mut buffer = vec![0.0; n];
        // Every run starts at x = 0, so all see the same first road heights.
        let u0 = road.heights(0.0);
        for (wheel, height) in u0.iter().enumerate() {
            z.column_mut(U0 + wheel).fill(*height);
        }
        let end = road.zero_beyond();
        // Whether each run's road heights are non-zero at the start and the end of the step.
        let mut at_start = vec![u0.iter().any(|&h| h != 0.0); n];
        let mut at_end = vec![false; n];
        for k in 0..=longest {
            self.accumulate(k, runs, z.as_slice(), &mut slots, &mut buffer);
            if k == longest {
                break;
            }
            let t_next = (k + 1) as f64 * self.dt;
            let inputs = &mut z.as_mut_slice()[U1 * n..X * n];
            for (r, run) in runs.iter().enumerate() {
                let x = run.speed * t_next;
                if end.is_some_and(|end| x > end) {
                    for wheel in 0..N_WHEELS {
                        inputs[wheel * n + r] = 0.0;
                    }
                    at_end[r] = false;
                    continue;
                }
                let u1 = road.heights(x);
                for (wheel, height) in u1.into_iter().enumerate() {
                    inputs[wheel * n + r] = height;
                }
                at_end[r] = u1.iter().any(|&h| h != 0.0);
            }
            // The leading runs whose road heights are zero all through the step take the
            // products without the input columns (their terms would add exact zeros); the
            // split falls on a multiple of the product's eight-run micro-kernel.
            let behind = (0..n).position(|r| at_start[r] || at_end[r]).unwrap_or(n) / 8 * 8;
            std::mem::swap(&mut at_start, &mut at_end);
            for (rows, first) in [(0..behind, X), (behind..n, U0)] {
                if rows.is_empty() {
                    continue;
                }
                let m = rows.len();
                z_next.view_mut((rows.start, X), (m, N_STATE)).gemm(
                    1.0,
                    &z.view((rows.start, first), (m, XF - first)),
                    &self.step_t.rows(first, XF - first),
                    0.0,
                );
                if order > 0 {
                    z_next.view_mut((rows.start, XF), (m, order)).gemm(
                        1.0,
                        &z.view((rows.start, first), (m, columns - first)),
                        &self.filter_t.rows(first, columns - first),
                        0.0,
                    );
                }
            }
            // u[k+1] becomes the next step's u[k].
            let (from, to) = (U1 * n, U0 * n);
            z_next.as_mut_slice()[to..to + N_WHEELS * n]
                .copy_from_slice(&z.as_slice()[from..from + N_WHEELS * n]);
            std::mem::swap(&mut z, &mut z_next);
        }
        (0..wanted)
            .map(|r| {
                slots
                    .iter()
                    .flat_map(|probe| probe.iter().map(move |s| s.get(r)))
                    .collect()
            })
            .collect()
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
        for ((terms, reducers), probe_slots) in self.probes.iter().zip(slots.iter_mut()) {
            // A row that reads one variable as it is uses its column directly.
            let values: &[f64] = match terms.as_slice() {
                [(j, c)] if *c == 1.0 => &z[j * n..(j + 1) * n],
                _ => {
                    evaluate(buffer, z, n, terms, r.clone());
                    buffer
                }
            };
            let values = &values[r.clone()];
            for (reducer, slot) in reducers.iter().zip(probe_slots.iter_mut()) {
                reduce_columns(reducer, slot, values, r.clone(), k, n);
            }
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
    r: std::ops::Range<usize>,
    k: usize,
    n: usize,
) {
    match (reducer, slot) {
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
        (Reducer::FirstBelow { level }, Slots::First(first))
            if values.iter().any(|&v| v < *level) =>
        {
            for (f, &v) in first[r].iter_mut().zip(values) {
                if v < *level && f.is_none() {
                    *f = Some(k);
                }
            }
        }
        _ => {}
    }
}
