//! Analysis: what is read off runs (peaks now; studies, modes and comfort later).

mod peaks;

pub use peaks::{Peak, ResponsePeaks, peaks};
