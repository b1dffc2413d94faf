//! The plain-text table of peaks printed by `fullcar simulate`.

use std::fmt::Write as _;

use fullcar::analysis::ResponsePeaks;

/// A quantity as a console table shows it: four significant digits in the unit an engineer
/// reads (`71.17 mm`, `5.468 °`, `6.394 kN`; see [`super::engineering`]); the CSV keeps SI.
pub fn quantity(value: f64, unit: &str) -> String {
    let (scale, shown) = super::engineering(unit, value.abs());
    let number = fullcar::Num(fullcar::significant(value * scale, 4));
    match shown.as_str() {
        "" | "1" => number.to_string(),
        shown => format!("{number} {shown}"),
    }
}

/// A fixed-width table: one row per coordinate, peak `|q|`, `|q̇|`, `|q̈|` in engineering units
/// and the time of the peak acceleration.
pub fn peaks_table(peaks: &[ResponsePeaks]) -> String {
    let mut text = format!(
        "{:<9} {:>12} {:>12} {:>13} {:>9}\n",
        "response", "max |q|", "max |q_dot|", "max |q_ddot|", "q_ddot at"
    );
    for p in peaks {
        let unit = p.coordinate.unit();
        let _ = writeln!(
            text,
            "{:<9} {:>12} {:>12} {:>13} {:>7.3} s",
            p.coordinate.name(),
            quantity(p.displacement.value, unit),
            quantity(p.velocity.value, &format!("{unit}/s")),
            quantity(p.acceleration.value, &format!("{unit}/s²")),
            p.acceleration.time,
        );
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantities_read_as_an_engineer_writes_them() {
        assert_eq!(quantity(0.0711725, "m"), "71.17 mm");
        assert_eq!(quantity(4.47721, "m/s²"), "4.477 m/s²");
        assert_eq!(quantity(0.0954407, "rad"), "5.468 °");
        assert_eq!(quantity(6394.2, "N"), "6.394 kN");
        assert_eq!(quantity(0.5230, "m/s"), "0.523 m/s");
        assert_eq!(quantity(0.0063, "m/s"), "6.3 mm/s");
        assert_eq!(quantity(3.0, "1"), "3");
    }
}
