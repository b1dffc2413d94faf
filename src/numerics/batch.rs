//! The batched stepping kernel: many runs that share one model and one discretisation, stepped
//! together so that each step is one matrix-by-matrix product instead of one matrix-by-vector
//! product per run.

use nalgebra::DMatrix;
use rayon::prelude::*;

use super::discretise::Discrete;
use super::simulate::Trajectory;
use super::state_space::{N_STATE, StateSpace};
use crate::model::{N_DOF, N_WHEELS};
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

    /// From one column of the kernel's 42 running maxima: `|x|` (28) then `|q̈|` (14).
    fn from_column(column: &[f64]) -> Self {
        let mut peaks = MaxAbs::default();
        peaks.displacement.copy_from_slice(&column[..N_DOF]);
        peaks.velocity.copy_from_slice(&column[N_DOF..N_STATE]);
        peaks
            .acceleration
            .copy_from_slice(&column[N_STATE..N_STATE + N_DOF]);
        peaks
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

/// Columns of the step matrices: state, input at the start and at the end of the step.
const IN: usize = N_STATE + 2 * N_WHEELS;

/// Peaks of many runs from rest over one road, all with the same model and step.
///
/// Each step is two matrix products over all runs at once,
/// `X' = [Φ Γ0 Γ1] Z` (28 × 36) and `Q̈ = [A_q B_q 0] Z` (14 × 36), where the columns of `Z`
/// are the runs' `[x[k]; u[k]; u[k+1]]`: every run's next state and its accelerations at
/// sample `k`. Runs are split into chunks stepped in parallel; `progress` is called with the
/// number of runs each finished chunk held.
pub fn batch_peaks(
    ss: &StateSpace,
    discrete: &Discrete,
    road: &dyn Road,
    runs: &[BatchRun],
    progress: &(dyn Fn(usize) + Sync),
) -> Vec<MaxAbs> {
    let mut step = DMatrix::<f64>::zeros(N_STATE, IN);
    step.view_mut((0, 0), (N_STATE, N_STATE))
        .copy_from(&discrete.phi);
    step.view_mut((0, N_STATE), (N_STATE, N_WHEELS))
        .copy_from(&discrete.gamma0);
    step.view_mut((0, N_STATE + N_WHEELS), (N_STATE, N_WHEELS))
        .copy_from(&discrete.gamma1);
    let mut acceleration = DMatrix::<f64>::zeros(N_DOF, IN);
    acceleration
        .view_mut((0, 0), (N_DOF, N_STATE))
        .copy_from(&ss.a.fixed_view::<N_DOF, N_STATE>(N_DOF, 0));
    acceleration
        .view_mut((0, N_STATE), (N_DOF, N_WHEELS))
        .copy_from(&ss.b.fixed_view::<N_DOF, N_WHEELS>(N_DOF, 0));
    let kernel = Kernel {
        step,
        acceleration,
        dt: discrete.dt,
    };

    // One chunk per core: each product stays large enough to be efficient.
    let threads = rayon::current_num_threads().max(1);
    let chunk = runs.len().div_ceil(threads).max(16);
    runs.par_chunks(chunk)
        .flat_map_iter(|chunk| {
            let peaks = kernel.run(road, chunk);
            progress(chunk.len());
            peaks
        })
        .collect()
}

/// The two step matrices of the batched kernel.
struct Kernel {
    /// `[Φ Γ0 Γ1]`, 28 × 36.
    step: DMatrix<f64>,
    /// `[A_q B_q 0]`, 14 × 36: the lower half of `A x + B u` at the start of the step.
    acceleration: DMatrix<f64>,
    dt: f64,
}

/// `peak = max(peak, |value|)` element by element; contiguous slices, so it vectorises.
fn raise(peak: &mut [f64], values: &[f64]) {
    for (p, v) in peak.iter_mut().zip(values) {
        *p = p.max(v.abs());
    }
}

impl Kernel {
    fn run(&self, road: &dyn Road, runs: &[BatchRun]) -> Vec<MaxAbs> {
        let n = runs.len();
        let last = runs.iter().map(|r| r.steps).max().unwrap_or(0);
        // Two buffers of columns [x; u[k]; u[k+1]], swapped each step, so that the next
        // states are written where they will be read and never copied.
        let mut z = DMatrix::<f64>::zeros(IN, n);
        let mut z_next = DMatrix::<f64>::zeros(IN, n);
        let mut q_ddot = DMatrix::<f64>::zeros(N_DOF, n);
        // Per run: max |x| (28) then max |q̈| (14).
        let mut peaks = vec![[0.0; N_STATE + N_DOF]; n];
        // Every run starts at x = 0, so all see the same first road heights.
        let u0 = road.heights(0.0);
        for j in 0..n {
            z.view_mut((N_STATE, j), (N_WHEELS, 1)).copy_from_slice(&u0);
        }
        for k in 0..=last {
            let t_next = (k + 1) as f64 * self.dt;
            for (j, run) in runs.iter().enumerate() {
                let u1 = road.heights(run.speed * t_next);
                z.view_mut((N_STATE + N_WHEELS, j), (N_WHEELS, 1))
                    .copy_from_slice(&u1);
            }
            z_next.rows_mut(0, N_STATE).gemm(1.0, &self.step, &z, 0.0);
            q_ddot.gemm(1.0, &self.acceleration, &z, 0.0);
            let states = z_next.as_slice().chunks_exact(IN);
            let accelerations = q_ddot.as_slice().chunks_exact(N_DOF);
            for (((peak, run), x), a) in peaks.iter_mut().zip(runs).zip(states).zip(accelerations) {
                // At step k: x[k+1] and q̈[k]. A run of `steps` steps keeps its states up to
                // x[steps] and its accelerations up to q̈[steps].
                if k < run.steps {
                    raise(&mut peak[..N_STATE], &x[..N_STATE]);
                }
                if k <= run.steps {
                    raise(&mut peak[N_STATE..], a);
                }
            }
            // u[k+1] becomes the next step's u[k].
            for (next, now) in z_next
                .as_mut_slice()
                .chunks_exact_mut(IN)
                .zip(z.as_slice().chunks_exact(IN))
            {
                next[N_STATE..N_STATE + N_WHEELS].copy_from_slice(&now[N_STATE + N_WHEELS..]);
            }
            std::mem::swap(&mut z, &mut z_next);
        }
        peaks
            .iter()
            .map(|column| MaxAbs::from_column(column))
            .collect()
    }
}
