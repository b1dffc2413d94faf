//! `fullcar modes` output: a readable table, JSON or CSV of the undamped and damped modes.

use std::fmt::Write as _;

use serde::Serialize;

use fullcar::analysis::{
    DampedKind, DampedMode, UndampedMode, mode_label_with_wheels, resonant_speed,
};
use fullcar::model::Coordinate;

/// One row of the modes report, undamped or damped, as written to JSON and CSV.
#[derive(Clone, Debug, Serialize)]
pub struct ModeRow {
    /// `undamped` or `damped`.
    pub kind: &'static str,
    /// 1-based number within its kind.
    pub number: usize,
    /// `oscillatory`, `overdamped` or `rigid` (undamped: `elastic` or `rigid`).
    pub character: &'static str,
    /// Frequency, Hz: natural (undamped) or damped `|Im λ|/2π`.
    pub frequency_hz: f64,
    /// Undamped natural frequency `|λ|/2π` of a damped mode, Hz (= `frequency_hz` undamped).
    pub natural_frequency_hz: f64,
    /// Damping ratio (damped modes; 0 for undamped).
    pub damping_ratio: f64,
    /// Real part of the eigenvalue, 1/s (damped modes).
    pub eigenvalue_re: f64,
    /// Imaginary part of the eigenvalue, 1/s (damped modes).
    pub eigenvalue_im: f64,
    /// Speed at which the sine road meets the mode head on, `v = 2 λ f`, m/s (none if rigid
    /// or overdamped).
    pub resonant_speed_m_per_s: Option<f64>,
    /// How many times the eigenvalue occurs.
    pub multiplicity: usize,
    /// The coordinates that hold its energy, in words.
    pub label: String,
    /// Energy share of each coordinate, in the order of eq. 5.
    pub shares: Vec<f64>,
}

/// The rows of the report; `lambda` is the sine road's half-wavelength, m.
pub fn mode_rows(undamped: &[UndampedMode], damped: &[DampedMode], lambda: f64) -> Vec<ModeRow> {
    let mut rows: Vec<ModeRow> = undamped
        .iter()
        .enumerate()
        .map(|(k, m)| ModeRow {
            kind: "undamped",
            number: k + 1,
            character: if m.rigid { "rigid" } else { "elastic" },
            frequency_hz: m.frequency_hz,
            natural_frequency_hz: m.frequency_hz,
            damping_ratio: 0.0,
            eigenvalue_re: 0.0,
            eigenvalue_im: m.omega_squared.max(0.0).sqrt(),
            resonant_speed_m_per_s: (!m.rigid).then(|| resonant_speed(m.frequency_hz, lambda)),
            multiplicity: 1,
            label: mode_label_with_wheels(
                &m.shares,
                std::array::from_fn(|w| m.shape[fullcar::model::Coordinate::r_w1z.index() + w]),
            ),
            shares: shown_shares(&m.shares),
        })
        .collect();
    rows.extend(damped.iter().enumerate().map(|(k, m)| ModeRow {
        kind: "damped",
        number: k + 1,
        character: match m.kind {
            DampedKind::Oscillatory => "oscillatory",
            DampedKind::Overdamped => "overdamped",
            DampedKind::Rigid => "rigid",
        },
        frequency_hz: m.frequency_hz,
        natural_frequency_hz: m.natural_frequency_hz,
        damping_ratio: m.damping_ratio,
        eigenvalue_re: m.eigenvalue.re,
        eigenvalue_im: m.eigenvalue.im,
        resonant_speed_m_per_s:
            (m.kind == DampedKind::Oscillatory).then(|| resonant_speed(m.frequency_hz, lambda)),
        multiplicity: m.multiplicity,
        label: mode_label_with_wheels(&m.shares, m.wheels),
        shares: shown_shares(&m.shares),
    }));
    rows
}

/// The report as a readable table.
pub fn modes_table(rows: &[ModeRow], lambda: f64) -> String {
    let mut text = String::new();
    let _ = writeln!(
        text,
        "Undamped modes of the linear model (tyres in contact), K φ = ω² M φ (v = 2λf: the speed at which the sine road, λ = {lambda} m, meets the mode)"
    );
    let _ = writeln!(
        text,
        "{:>3} {:>9} {:>9}  mode (share of kinetic energy)",
        "#", "f (Hz)", "v (m/s)"
    );
    for row in rows.iter().filter(|r| r.kind == "undamped") {
        let (f, v) = match row.resonant_speed_m_per_s {
            Some(v) => (format!("{:.3}", row.frequency_hz), format!("{v:.1}")),
            None => ("rigid".to_string(), "—".to_string()),
        };
        let label = if row.character == "rigid" {
            format!("lateral drift, a rigid-body mode: {}", row.label)
        } else {
            row.label.clone()
        };
        let _ = writeln!(text, "{:>3} {f:>9} {v:>9}  {label}", row.number);
    }
    let _ = writeln!(
        text,
        "\nDamped modes, eigenvalues λ of A (one of each complex pair)"
    );
    let _ = writeln!(
        text,
        "{:>3} {:>22} {:>8} {:>8} {:>6} {:>8}  mode",
        "#", "λ (1/s)", "f_d (Hz)", "f_n (Hz)", "ζ", "v (m/s)"
    );
    // Three decimals are shown: a rounding-sized value prints as 0, not as "-0.000".
    let shown = |x: f64| if x.abs() < 5e-4 { 0.0 } else { x };
    for row in rows.iter().filter(|r| r.kind == "damped") {
        let eigenvalue = format!(
            "{:.3} {:+.3}i",
            shown(row.eigenvalue_re),
            shown(row.eigenvalue_im)
        );
        let v = row
            .resonant_speed_m_per_s
            .map_or("—".to_string(), |v| format!("{v:.1}"));
        let label = match row.character {
            "rigid" => format!("lateral drift (double zero), rigid-body: {}", row.label),
            "overdamped" => format!("overdamped: {}", row.label),
            _ => row.label.clone(),
        };
        let label = if row.multiplicity > 1 {
            format!("{label} (×{})", row.multiplicity)
        } else {
            label
        };
        let _ = writeln!(
            text,
            "{:>3} {eigenvalue:>22} {:>8.3} {:>8.3} {:>6.3} {v:>8}  {label}",
            row.number,
            row.frequency_hz,
            row.natural_frequency_hz,
            shown(row.damping_ratio)
        );
    }
    text
}

/// The report as JSON.
pub fn modes_json(rows: &[ModeRow]) -> String {
    #[derive(Serialize)]
    struct Report<'a> {
        coordinates: Vec<&'static str>,
        modes: &'a [ModeRow],
    }
    let report = Report {
        coordinates: Coordinate::ALL.iter().map(|q| q.name()).collect(),
        modes: rows,
    };
    serde_json::to_string_pretty(&report).expect("plain data serialises") + "\n"
}

/// The report as CSV, one row per mode, a `share_<q>` column per coordinate.
pub fn modes_csv(rows: &[ModeRow]) -> String {
    let mut writer = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = [
        "kind",
        "number",
        "character",
        "frequency_hz",
        "natural_frequency_hz",
        "damping_ratio",
        "eigenvalue_re",
        "eigenvalue_im",
        "resonant_speed_m_per_s",
        "multiplicity",
        "label",
    ]
    .map(String::from)
    .into();
    header.extend(
        Coordinate::ALL
            .iter()
            .map(|q| format!("share_{}", q.name())),
    );
    writer.write_record(&header).expect("in memory");
    for row in rows {
        let mut record = vec![
            row.kind.to_string(),
            row.number.to_string(),
            row.character.to_string(),
            row.frequency_hz.to_string(),
            row.natural_frequency_hz.to_string(),
            row.damping_ratio.to_string(),
            row.eigenvalue_re.to_string(),
            row.eigenvalue_im.to_string(),
            row.resonant_speed_m_per_s
                .map_or(String::new(), |v| v.to_string()),
            row.multiplicity.to_string(),
            row.label.clone(),
        ];
        record.extend(row.shares.iter().map(|s| s.to_string()));
        writer.write_record(&record).expect("in memory");
    }
    String::from_utf8(writer.into_inner().expect("in memory")).expect("UTF-8")
}

/// Energy shares as a table shows them: they sum to 1, so a share below 1e-12 is the
/// eigensolver's rounding (1.5e-32) and reads 0; the others keep 12 digits.
fn shown_shares(shares: &[f64]) -> Vec<f64> {
    shares
        .iter()
        .map(|&s| {
            if s.abs() < 1e-12 {
                0.0
            } else {
                fullcar::significant(s, 12)
            }
        })
        .collect()
}

/// The model's matrices as long CSV: `matrix,row,column,value`, every entry, shortest
/// round-trip floats.
pub fn matrices_csv(matrices: &[fullcar::analysis::NamedMatrix]) -> String {
    let mut writer = csv::Writer::from_writer(Vec::new());
    let _ = writer.write_record(["matrix", "row", "column", "value"]);
    for m in matrices {
        for (row, values) in m.rows.iter().zip(&m.values) {
            for (column, value) in m.columns.iter().zip(values) {
                let _ = writer.write_record([m.name, row, column, &value.to_string()]);
            }
        }
    }
    String::from_utf8(writer.into_inner().unwrap_or_default()).unwrap_or_default()
}

/// The model's matrices as JSON: one object per matrix.
pub fn matrices_json(matrices: &[fullcar::analysis::NamedMatrix]) -> String {
    let document: serde_json::Map<String, serde_json::Value> = matrices
        .iter()
        .map(|m| {
            (
                m.name.to_string(),
                serde_json::json!({
                    "description": m.description,
                    "rows": m.rows,
                    "columns": m.columns,
                    "values": m.values,
                }),
            )
        })
        .collect();
    let mut text = serde_json::to_string_pretty(&document).unwrap_or_default();
    text.push('\n');
    text
}
