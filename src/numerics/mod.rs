//! Numerics: the state-space form, its discretisation and the stepping loop.

mod batch;
mod discretise;
mod simulate;
mod state_space;

pub use batch::{BatchRun, MaxAbs, batch_peaks};
pub use discretise::{Discrete, DiscretiseError, Method, euler_stability_limit};
pub use simulate::{MAX_SAMPLES, RunError, RunSettings, Trajectory, sample_road, simulate, step};
pub use state_space::{Input, N_STATE, State, StateSpace};
