//! Analysis: what is read off runs — peaks, and sweeps of peaks over a parameter.

mod peaks;
mod sweep;

pub use peaks::{Peak, ResponsePeaks, peaks};
pub use sweep::{RunLength, SweepBase, SweepError, range, sweep};
