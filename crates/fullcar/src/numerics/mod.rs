//! Numerics: the state-space form, its discretisation and the stepping loop.

mod batch;
mod discretise;
mod lti;
mod simulate;
mod state_space;
mod weighting;

pub use batch::{
    BatchRun, MaxAbs, N_DEFLECTIONS, RunStats, StatsConfig, TyreStats, WeightedStats, batch_stats,
    deflection_rows,
};
pub use discretise::{
    Discrete, DiscretiseError, FilterBlock, Method, SEAT_WEIGHTINGS, euler_stability_limit,
    first_order_hold,
};
pub use lti::Siso;
pub use simulate::{MAX_SAMPLES, RunError, RunSettings, Trajectory, sample_road, simulate, step};
pub use state_space::{Input, N_STATE, State, StateSpace};
pub use weighting::{Weighting, WeightingParameters};
