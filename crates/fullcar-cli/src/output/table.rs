//! The plain-text table of peaks printed by `fullcar simulate`.

use std::fmt::Write as _;

use fullcar::analysis::ResponsePeaks;

/// A fixed-width table: one row per coordinate, peak `|q|`, `|q̇|`, `|q̈|` with units and the
/// time of the peak acceleration.
pub fn peaks_table(peaks: &[ResponsePeaks]) -> String {
    let mut text = format!(
        "{:<9} {:>12} {:>12} {:>12} {:>9}  {}\n",
        "response", "max |q|", "max |q_dot|", "max |q_ddot|", "q_ddot at", "units"
    );
    for p in peaks {
        let unit = p.coordinate.unit();
        let _ = writeln!(
            text,
            "{:<9} {:>12.5e} {:>12.5e} {:>12.5e} {:>7.3} s  {unit}, {unit}/s, {unit}/s²",
            p.coordinate.name(),
            p.displacement.value,
            p.velocity.value,
            p.acceleration.value,
            p.acceleration.time,
        );
    }
    text
}
