//! The batched stepping kernel: many runs that share one model and one discretisation, stepped
//! together so that each step is a matrix-by-matrix product instead of one matrix-by-vector
//! product per run, with every output the sweeps report accumulated on the way.

use nalgebra::DMatrix;
use rayon::prelude::*;

use super::discretise::Discrete;
use super::simulate::Trajectory;
use super::state_space::{N_STATE, StateSpace};
use crate::model::{FullCar, N_DOF, N_WHEELS};
use crate::road::Road;

/// The largest absolute value over a run of each displacement, velocity and acceleration.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct MaxAbs {
    /// `max |q_i|` for each coordinate of eq. 5 (m or rad).
    pub displacement: [f64; N_DOF],
    /// `max |q̇_i|` (m/s or rad/s).
    pub velocity: [f64; N_DOF],
    /// `max |q̈_i|` (m/s² or rad/s²).
    pub acceleration: [f64; N_DOF],
}

impl MaxAbs {
    /// The peaks of a run computed one sample at a time: the slow, obviously-right path.
    pub fn of(trajectory: &Trajectory) -> Self {
        let mut peaks = MaxAbs::default();
        for (x, a) in trajectory.states.iter().zip(&trajectory.accelerations) {
            for i in 0..N_DOF {
                peaks.displacement[i] = peaks.displacement[i].max(x[i].abs());
                peaks.velocity[i] = peaks.velocity[i].max(x[N_DOF + i].abs());
                peaks.acceleration[i] = peaks.acceleration[i].max(a[i].abs());
            }
        }
        peaks
    }
}

/// Number of suspension deflections accumulated: four corners, then the seat vertical and
/// lateral.
pub const N_DEFLECTIONS: usize = 6;

/// Running statistics of one weighted seat acceleration.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct WeightedStats {
    /// `max |a_w|`, m/s².
    pub peak: f64,
    /// `Σ a_w²` over the samples, (m/s²)².
    pub sum_squares: f64,
    /// `Σ a_w⁴` over the samples, (m/s²)⁴.
    pub sum_fourth: f64,
    /// Largest mean of `a_w²` over a window of samples, (m/s²)².
    pub max_window_mean_square: f64,
}

/// Running statistics of one dynamic tyre load `k_r (r − r_wz)`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct TyreStats {
    /// Largest load increase, N.
    pub max: f64,
    /// Largest load decrease (most negative), N.
    pub min: f64,
    /// First sample at which the load fell below the unloading threshold.
    pub first_unloaded: Option<usize>,
}

/// What a sweep keeps of each run: peaks, weighted accelerations, tyre loads, deflections.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct RunStats {
    /// Peaks of every displacement, velocity and acceleration.
    pub peaks: MaxAbs,
    /// `a_wz` (Wk) and `a_wy` (Wd).
    pub weighted: [WeightedStats; 2],
    /// Dynamic tyre loads of wheels 1-4.
    pub tyres: [TyreStats; N_WHEELS],
    /// `(max |δ|, Σ δ²)` of each suspension corner, then the seat vertical and lateral, m.
    pub deflections: [(f64, f64); N_DEFLECTIONS],
    /// Number of samples of the run.
    pub samples: usize,
}

/// Settings of the accumulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StatsConfig {
    /// Samples in the running-r.m.s. window (`τ / dt`).
    pub window: usize,
    /// The load (N, negative) below which each tyre counts as unloaded: minus its static load.
    pub unload_threshold: [f64; N_WHEELS],
}

/// The suspension elements whose deflections are accumulated, by stiffness name, in order.
const DEFLECTION_ELEMENTS: [&str; N_DEFLECTIONS] =
    ["k_w1z", "k_w2z", "k_w3z", "k_w4z", "k_dz", "k_dy"];

/// The deflections `g·q` of the accumulated elements (corners, seat z, seat y) at `q`.
pub fn deflection_rows(car: &FullCar) -> [nalgebra::SVector<f64, N_DOF>; N_DEFLECTIONS] {
    DEFLECTION_ELEMENTS.map(|name| {
        car.elements
            .iter()
            .find(|e| e.stiffness_name == name)
            .expect("the paper's elements")
            .g
    })
}

impl RunStats {
    /// The statistics of a run computed sample by sample from its trajectory: the slow,
    /// obviously-right path the batched kernel is tested against.
    pub fn of(car: &FullCar, trajectory: &Trajectory, config: &StatsConfig) -> Self {
        let mut stats = RunStats {
            peaks: MaxAbs::of(trajectory),
            samples: trajectory.len(),
            ..RunStats::default()
        };
        let rows = deflection_rows(car);
        let k_r = car.params.k_r();
        let w = config.window;
        for axis in 0..2 {
            let values: Vec<f64> = trajectory.weighted.iter().map(|a| a[axis]).collect();
            let s = &mut stats.weighted[axis];
            let mut window_sum = 0.0;
            for (k, a) in values.iter().enumerate() {
                let a2 = a * a;
                s.peak = s.peak.max(a.abs());
                s.sum_squares += a2;
                s.sum_fourth += a2 * a2;
                // The sample leaving the window is taken off as the new one comes in.
                let old = if k >= w {
                    values[k - w] * values[k - w]
                } else {
                    0.0
                };
                window_sum += a2 - old;
                if k + 1 >= w {
                    s.max_window_mean_square = s.max_window_mean_square.max(window_sum / w as f64);
                }
            }
        }
        for (k, (x, u)) in trajectory.states.iter().zip(&trajectory.inputs).enumerate() {
            for wheel in 0..N_WHEELS {
                let load = k_r[wheel] * (u[wheel] - x[6 + wheel]);
                let t = &mut stats.tyres[wheel];
                t.max = t.max.max(load);
                t.min = t.min.min(load);
                if t.first_unloaded.is_none() && load < config.unload_threshold[wheel] {
                    t.first_unloaded = Some(k);
                }
            }
            let q = x.fixed_rows::<N_DOF>(0);
            for (d, row) in stats.deflections.iter_mut().zip(&rows) {
                let delta = row.dot(&q);
                d.0 = d.0.max(delta.abs());
                d.1 += delta * delta;
            }
        }
        stats
    }
}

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

/// A linear output as sparse `(column, coefficient)` terms over the kernel's variables.
type Sparse = Vec<(usize, f64)>;

fn sparse(row: impl IntoIterator<Item = (usize, f64)>) -> Sparse {
    row.into_iter().filter(|(_, c)| *c != 0.0).collect()
}

/// The statistics of many runs from rest over one road, all with the same model and step.
///
/// Variables are stored runs-by-columns: column `j` holds variable `j` of every run, so that
/// each step is two matrix products, `X' = Z[x, u] [Φ Γ0 Γ1]ᵀ` and
/// `X_f' = Z [Φ_x Γ0_f Γ1_f Φ_f]ᵀ`, and every output (accelerations, weighted accelerations,
/// tyre loads, deflections) is a few vectorised sums over columns. Runs are split into chunks
/// stepped in parallel; `progress` is called with the number of runs each chunk held.
pub fn batch_stats(
    car: &FullCar,
    discrete: &Discrete,
    road: &dyn Road,
    runs: &[BatchRun],
    config: &StatsConfig,
    progress: &(dyn Fn(usize) + Sync),
) -> Vec<RunStats> {
    let ss = StateSpace::new(car);
    let filters = &discrete.filters;
    let order = filters.order;
    let mut step_t = DMatrix::<f64>::zeros(XF, N_STATE);
    step_t
        .view_mut((X, 0), (N_STATE, N_STATE))
        .copy_from(&discrete.phi.transpose());
    step_t
        .view_mut((U0, 0), (N_WHEELS, N_STATE))
        .copy_from(&discrete.gamma0.transpose());
    step_t
        .view_mut((U1, 0), (N_WHEELS, N_STATE))
        .copy_from(&discrete.gamma1.transpose());
    let mut filter_t = DMatrix::<f64>::zeros(XF + order, order);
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

    let accelerations: Vec<Sparse> = (0..N_DOF)
        .map(|i| {
            let a = (0..N_STATE).map(|j| (X + j, ss.a[(N_DOF + i, j)]));
            let b = (0..N_WHEELS).map(|w| (U0 + w, ss.b[(N_DOF + i, w)]));
            sparse(a.chain(b))
        })
        .collect();
    let weighted: Vec<Sparse> = (0..2)
        .map(|axis| sparse((0..order).map(|j| (XF + j, filters.c[(axis, j)]))))
        .collect();
    let k_r = car.params.k_r();
    let tyres: Vec<Sparse> = (0..N_WHEELS)
        .map(|w| sparse([(X + 6 + w, -k_r[w]), (U0 + w, k_r[w])]))
        .collect();
    let deflections: Vec<Sparse> = deflection_rows(car)
        .iter()
        .map(|g| sparse((0..N_DOF).map(|j| (X + j, g[j]))))
        .collect();
    let kernel = Kernel {
        step_t,
        filter_t,
        accelerations,
        weighted,
        tyres,
        deflections,
        dt: discrete.dt,
        config: *config,
    };

    // One chunk per core, a multiple of the product's eight-run micro-kernel: the products stay
    // large and efficient. (Smaller chunks, which would let fast runs skip the road inputs
    // sooner, measured slower.)
    let threads = rayon::current_num_threads().max(1);
    let chunk = (runs.len().div_ceil(threads).div_ceil(8) * 8).max(8);
    runs.par_chunks(chunk)
        .flat_map_iter(|chunk| {
            let stats = kernel.run(road, chunk);
            progress(chunk.len());
            stats
        })
        .collect()
}

struct Kernel {
    /// `[Φ Γ0 Γ1]ᵀ`, 36 × 28.
    step_t: DMatrix<f64>,
    /// `[Φ_x Γ0_f Γ1_f Φ_f]ᵀ`, (36 + F) × F.
    filter_t: DMatrix<f64>,
    accelerations: Vec<Sparse>,
    weighted: Vec<Sparse>,
    tyres: Vec<Sparse>,
    deflections: Vec<Sparse>,
    dt: f64,
    config: StatsConfig,
}

/// `out = Σ c · column(j)` over the terms, for the runs `rows`; columns of length `n` in `z`.
#[inline(always)]
fn evaluate(out: &mut [f64], z: &[f64], n: usize, terms: &Sparse, rows: std::ops::Range<usize>) {
    let out = &mut out[rows.clone()];
    out.fill(0.0);
    for &(j, c) in terms {
        let column = &z[j * n + rows.start..j * n + rows.end];
        for (o, v) in out.iter_mut().zip(column) {
            *o += c * v;
        }
    }
}

/// Per-run accumulators of the kernel, one slot per run in each vector.
struct Accumulators {
    state_peak: Vec<Vec<f64>>,
    acceleration_peak: Vec<Vec<f64>>,
    weighted: Vec<[Vec<f64>; 4]>,
    window: Vec<Vec<f64>>,
    window_sum: Vec<Vec<f64>>,
    tyre: Vec<[Vec<f64>; 2]>,
    unloaded: Vec<Vec<Option<usize>>>,
    deflection: Vec<[Vec<f64>; 2]>,
}

impl Kernel {
    fn run(&self, road: &dyn Road, runs: &[BatchRun]) -> Vec<RunStats> {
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
        let last = runs.iter().map(|r| r.steps).max().unwrap_or(0);
        let w = self.config.window.max(1);
        let zeros = || vec![0.0; n];
        let mut acc = Accumulators {
            state_peak: (0..N_STATE).map(|_| zeros()).collect(),
            acceleration_peak: (0..N_DOF).map(|_| zeros()).collect(),
            weighted: (0..2)
                .map(|_| [zeros(), zeros(), zeros(), zeros()])
                .collect(),
            window: (0..2).map(|_| vec![0.0; n * w]).collect(),
            window_sum: (0..2).map(|_| zeros()).collect(),
            tyre: (0..N_WHEELS).map(|_| [zeros(), zeros()]).collect(),
            unloaded: (0..N_WHEELS).map(|_| vec![None; n]).collect(),
            deflection: (0..N_DEFLECTIONS).map(|_| [zeros(), zeros()]).collect(),
        };
        let mut z = DMatrix::<f64>::zeros(n, columns);
        let mut z_next = DMatrix::<f64>::zeros(n, columns);
        let mut buffer = zeros();
        // Every run starts at x = 0, so all see the same first road heights.
        let u0 = road.heights(0.0);
        for (wheel, height) in u0.iter().enumerate() {
            z.column_mut(U0 + wheel).fill(*height);
        }
        for k in 0..=last {
            self.accumulate(k, runs, z.as_slice(), &mut acc, &mut buffer);
            if k == last {
                break;
            }
            let t_next = (k + 1) as f64 * self.dt;
            for (r, run) in runs.iter().enumerate() {
                let u1 = road.heights(run.speed * t_next);
                for wheel in 0..N_WHEELS {
                    z[(r, U1 + wheel)] = u1[wheel];
                }
            }
            // Once the road is behind every run of the chunk, the input columns are zero and
            // the products start at the state columns.
            let first = if z.columns(U0, X).iter().all(|u| *u == 0.0) {
                X
            } else {
                U0
            };
            z_next.columns_mut(X, N_STATE).gemm(
                1.0,
                &z.columns(first, XF - first),
                &self.step_t.rows(first, XF - first),
                0.0,
            );
            z_next.columns_mut(XF, order).gemm(
                1.0,
                &z.columns(first, columns - first),
                &self.filter_t.rows(first, columns - first),
                0.0,
            );
            // u[k+1] becomes the next step's u[k].
            let (from, to) = (U1 * n, U0 * n);
            z_next.as_mut_slice()[to..to + N_WHEELS * n]
                .copy_from_slice(&z.as_slice()[from..from + N_WHEELS * n]);
            std::mem::swap(&mut z, &mut z_next);
        }
        (0..wanted)
            .map(|r| acc.stats(r, runs[r].steps + 1))
            .collect()
    }

    /// Adds sample `k` of every run still running to the accumulators.
    fn accumulate(
        &self,
        k: usize,
        runs: &[BatchRun],
        z: &[f64],
        acc: &mut Accumulators,
        buffer: &mut [f64],
    ) {
        let n = runs.len();
        if runs.iter().all(|r| k <= r.steps) {
            // Every run takes this sample: whole columns at once, which vectorises.
            self.accumulate_columns(k, 0..n, z, n, acc, buffer);
        } else {
            // Only a distance sweep has runs that end early: one run at a time.
            for (r, run) in runs.iter().enumerate() {
                if k <= run.steps {
                    self.accumulate_columns(k, r..r + 1, z, n, acc, buffer);
                }
            }
        }
    }

    /// Adds sample `k` of the runs `rows` (a range of runs) to the accumulators.
    ///
    /// These column loops are most of the kernel's instructions. The crate is built for the
    /// baseline x86-64 (two doubles per instruction); where the processor has AVX2 and FMA, a
    /// copy compiled for them does four. Both copies do the same arithmetic in the same order.
    fn accumulate_columns(
        &self,
        k: usize,
        rows: std::ops::Range<usize>,
        z: &[f64],
        n: usize,
        acc: &mut Accumulators,
        buffer: &mut [f64],
    ) {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
            // SAFETY: the features the copy was compiled for were just detected.
            unsafe { self.accumulate_columns_avx2(k, rows, z, n, acc, buffer) };
            return;
        }
        self.accumulate_columns_body(k, rows, z, n, acc, buffer);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn accumulate_columns_avx2(
        &self,
        k: usize,
        rows: std::ops::Range<usize>,
        z: &[f64],
        n: usize,
        acc: &mut Accumulators,
        buffer: &mut [f64],
    ) {
        self.accumulate_columns_body(k, rows, z, n, acc, buffer);
    }

    #[inline(always)]
    fn accumulate_columns_body(
        &self,
        k: usize,
        rows: std::ops::Range<usize>,
        z: &[f64],
        n: usize,
        acc: &mut Accumulators,
        buffer: &mut [f64],
    ) {
        let r = rows.clone();
        #[inline(always)]
        fn raise_range(peak: &mut [f64], values: &[f64], r: std::ops::Range<usize>) {
            for (p, v) in peak[r.clone()].iter_mut().zip(&values[r]) {
                // `max` and an unconditional store: a conditional assignment compiles to
                // masked stores, which are slow.
                *p = p.max(v.abs());
            }
        }
        let raise = |peak: &mut [f64], values: &[f64]| raise_range(peak, values, r.clone());
        for (j, peak) in acc.state_peak.iter_mut().enumerate() {
            raise(peak, &z[(X + j) * n..(X + j + 1) * n]);
        }
        for (i, terms) in self.accelerations.iter().enumerate() {
            evaluate(buffer, z, n, terms, r.clone());
            raise(&mut acc.acceleration_peak[i], buffer);
        }
        let w = self.config.window.max(1);
        let slot = k % w;
        let (leaving, full) = (k >= w, k + 1 >= w);
        for (axis, terms) in self.weighted.iter().enumerate() {
            evaluate(buffer, z, n, terms, r.clone());
            raise(&mut acc.weighted[axis][0], buffer);
            let [_, squares, fourth, max_ms] = &mut acc.weighted[axis];
            let ring = &mut acc.window[axis][slot * n..(slot + 1) * n];
            let sums = &mut acc.window_sum[axis];
            // Two copies of the loop, so that neither tests `leaving` per run and both vectorise.
            let samples = buffer[r.clone()]
                .iter()
                .zip(&mut squares[r.clone()])
                .zip(&mut fourth[r.clone()]);
            let running = samples.zip(&mut sums[r.clone()]).zip(&mut ring[r.clone()]);
            if leaving {
                for ((((a, square), fourth), sum), slot) in running {
                    let a2 = a * a;
                    *square += a2;
                    *fourth += a2 * a2;
                    *sum += a2 - *slot * *slot;
                    *slot = *a;
                }
            } else {
                for ((((a, square), fourth), sum), slot) in running {
                    let a2 = a * a;
                    *square += a2;
                    *fourth += a2 * a2;
                    *sum += a2 - 0.0;
                    *slot = *a;
                }
            }
            if full {
                for (m, sum) in max_ms[r.clone()].iter_mut().zip(&sums[r.clone()]) {
                    *m = m.max(sum / w as f64);
                }
            }
        }
        for (wheel, terms) in self.tyres.iter().enumerate() {
            evaluate(buffer, z, n, terms, r.clone());
            let [max, min] = &mut acc.tyre[wheel];
            for ((hi, lo), load) in max[r.clone()]
                .iter_mut()
                .zip(&mut min[r.clone()])
                .zip(&buffer[r.clone()])
            {
                *hi = hi.max(*load);
                *lo = lo.min(*load);
            }
            let threshold = self.config.unload_threshold[wheel];
            if buffer[r.clone()].iter().any(|&load| load < threshold) {
                for i in r.clone() {
                    if buffer[i] < threshold && acc.unloaded[wheel][i].is_none() {
                        acc.unloaded[wheel][i] = Some(k);
                    }
                }
            }
        }
        for (i, terms) in self.deflections.iter().enumerate() {
            evaluate(buffer, z, n, terms, r.clone());
            raise(&mut acc.deflection[i][0], buffer);
            for (sq, d) in acc.deflection[i][1][r.clone()]
                .iter_mut()
                .zip(&buffer[r.clone()])
            {
                *sq += d * d;
            }
        }
    }
}

impl Accumulators {
    fn stats(&self, r: usize, samples: usize) -> RunStats {
        let mut stats = RunStats {
            samples,
            ..RunStats::default()
        };
        for i in 0..N_DOF {
            stats.peaks.displacement[i] = self.state_peak[i][r];
            stats.peaks.velocity[i] = self.state_peak[N_DOF + i][r];
            stats.peaks.acceleration[i] = self.acceleration_peak[i][r];
        }
        for axis in 0..2 {
            let [peak, squares, fourth, max_ms] = &self.weighted[axis];
            stats.weighted[axis] = WeightedStats {
                peak: peak[r],
                sum_squares: squares[r],
                sum_fourth: fourth[r],
                max_window_mean_square: max_ms[r],
            };
        }
        for wheel in 0..N_WHEELS {
            stats.tyres[wheel] = TyreStats {
                max: self.tyre[wheel][0][r],
                min: self.tyre[wheel][1][r],
                first_unloaded: self.unloaded[wheel][r],
            };
        }
        for i in 0..N_DEFLECTIONS {
            stats.deflections[i] = (self.deflection[i][0][r], self.deflection[i][1][r]);
        }
        stats
    }
}
