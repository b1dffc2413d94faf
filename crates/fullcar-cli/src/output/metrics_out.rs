//! Comfort, road-holding and working-space metrics as JSON and as text.

use std::fmt::Write as _;

use serde_json::{Value, json};

use fullcar::analysis::{ActuatorMetrics, AxisComfort, CREST_LIMIT, RunSummary, comfort_band};
use fullcar::model::{Contact, Nonlinear};

const DEFLECTIONS: [&str; 6] = ["w1", "w2", "w3", "w4", "seat_z", "seat_y"];

fn axis_json(a: &AxisComfort) -> Value {
    json!({
        "a_w_rms": a.rms,
        "mtvv": a.mtvv,
        "vdv": a.vdv,
        "peak": a.peak,
        "crest_factor": a.crest,
        "crest_factor_above_9": a.crest > CREST_LIMIT,
    })
}

/// The car's elements beyond the paper's linear ones, in a few words: "linear tyres",
/// "unilateral tyres, bump and rebound stops, asymmetric dampers".
pub fn describe_nonlinear(nonlinear: &Nonlinear) -> String {
    nonlinear.describe()
}

/// What differs from the paper's linear car (empty for the paper's car).
pub fn nonlinear_parts(nonlinear: &Nonlinear) -> Vec<String> {
    nonlinear.parts()
}

fn has_stops(nonlinear: &Nonlinear) -> bool {
    nonlinear
        .stops
        .iter()
        .any(fullcar::model::BumpStop::is_engaged)
}

/// What a run or a sweep was made from, for the JSON beside its results: the version, the
/// command line, the road, the step and method, and every parameter.
#[derive(Clone, Debug, Default)]
pub struct RunMetadata {
    /// The command line, as typed.
    pub command: String,
    /// The road's name (`paper-sine`).
    pub road: String,
    /// The road as a road file (`fullcar road` prints the same).
    pub road_file: String,
    /// Speed, m/s (the base speed of a parameter sweep).
    pub speed: f64,
    /// Each run's duration, s (or none, for a sweep that keeps the distance).
    pub duration: Option<f64>,
    /// Step, s.
    pub dt: f64,
    /// Discretisation method.
    pub method: String,
    /// Model variant.
    pub model: String,
    /// The car: every parameter and the nonlinear elements.
    pub vehicle: fullcar::model::Vehicle,
    /// The columns of the CSV beside it, in order, whose units the metadata names.
    pub columns: Vec<String>,
}

impl RunMetadata {
    /// The metadata of a sweep over `base` (of the car `vehicle`): `command` the command line,
    /// `road_file` the road as a road file, `columns` those of its table.
    pub fn of_sweep(
        base: &fullcar::analysis::SweepBase,
        vehicle: &fullcar::model::Vehicle,
        command: String,
        road_file: String,
        columns: Vec<String>,
    ) -> Self {
        Self {
            command,
            road: base.road.name().to_string(),
            road_file,
            speed: base.speed,
            duration: match base.length {
                fullcar::analysis::RunLength::Duration(d) => Some(d),
                fullcar::analysis::RunLength::Distance(_) => None,
            },
            dt: base.dt,
            method: base.method.to_string(),
            model: base.variant.to_string(),
            vehicle: vehicle.clone(),
            columns,
        }
    }
}

/// The metadata as a JSON value.
pub fn metadata_value(meta: &RunMetadata) -> serde_json::Value {
    let parameters: serde_json::Map<String, serde_json::Value> = fullcar::model::PARAMETERS
        .iter()
        .map(|p| {
            (
                p.name.to_string(),
                json!(meta.vehicle.params.get(p.name).unwrap_or(f64::NAN)),
            )
        })
        .collect();
    json!({
        "fullcar": env!("CARGO_PKG_VERSION"),
        "command": meta.command,
        "road": {"type": meta.road, "file": meta.road_file},
        "speed_m_per_s": meta.speed,
        "duration_s": meta.duration,
        "dt_s": meta.dt,
        "method": meta.method,
        "model": meta.model,
        "contact": meta.vehicle.nonlinear.contact.name(),
        "elements": describe_nonlinear(&meta.vehicle.nonlinear),
        "parameters": parameters,
        "vehicle_toml": fullcar::config::vehicle_to_toml(&meta.vehicle),
        "columns": meta.columns,
        "units": meta
            .columns
            .iter()
            .map(|c| (c.clone(), json!(fullcar::analysis::column_unit(c).unwrap_or(""))))
            .collect::<serde_json::Map<String, serde_json::Value>>(),
    })
}

/// The metadata as a JSON document.
pub fn metadata_json(meta: &RunMetadata) -> String {
    let mut text = serde_json::to_string_pretty(&metadata_value(meta)).unwrap_or_default();
    text.push('\n');
    text
}

/// The command line as typed, the program named `fullcar`, each argument quoted as a POSIX
/// shell reads it back: bare when it is plain, in single quotes when it has spaces or shell
/// characters, as `$'…'` with `\xNN` escapes when it has control characters or bytes that are
/// not UTF-8 (a file name may be any bytes).
pub fn command_line() -> String {
    std::iter::once(std::ffi::OsString::from("fullcar"))
        .chain(std::env::args_os().skip(1))
        .map(|a| shell_quote(a.as_encoded_bytes()))
        .collect::<Vec<_>>()
        .join(" ")
}

/// One argument as a POSIX shell would read it back.
pub fn shell_quote(bytes: &[u8]) -> String {
    let plain = |b: &u8| b.is_ascii_alphanumeric() || b"_-./=:,+@%".contains(b);
    if !bytes.is_empty() && bytes.iter().all(plain) {
        return String::from_utf8_lossy(bytes).into_owned();
    }
    match std::str::from_utf8(bytes) {
        Ok(text) if !text.chars().any(char::is_control) => {
            format!("'{}'", text.replace('\'', r"'\''"))
        }
        _ => {
            let mut out = String::from("$'");
            for &b in bytes {
                match b {
                    b'\'' | b'\\' => {
                        out.push('\\');
                        out.push(b as char);
                    }
                    0x20..=0x7e => out.push(b as char),
                    _ => out.push_str(&format!("\\x{b:02x}")),
                }
            }
            out.push('\'');
            out
        }
    }
}

/// The metrics as a JSON document (SI units: m/s², m/s^1.75, N, m, s); the groups the summary
/// holds, and the model they were computed with.
pub fn metrics_json(
    m: &RunSummary,
    nonlinear: &Nonlinear,
    actuators: Option<&[ActuatorMetrics; 4]>,
    meta: &RunMetadata,
) -> String {
    serde_json::to_string_pretty(&metrics_value(m, nonlinear, actuators, meta)).unwrap_or_default()
        + "\n"
}

/// The same document as a JSON value (what `fullcar serve` answers a run with, arrays added).
pub fn metrics_value(
    m: &RunSummary,
    nonlinear: &Nonlinear,
    actuators: Option<&[ActuatorMetrics; 4]>,
    meta: &RunMetadata,
) -> Value {
    let mut document = serde_json::Map::new();
    document.insert("run".into(), metadata_value(meta));
    document.insert(
        "model".into(),
        json!({
            "contact": nonlinear.contact.name(),
            "elements": describe_nonlinear(nonlinear),
            "events": m.events,
        }),
    );
    if let Some(c) = &m.comfort {
        document.insert(
            "comfort".into(),
            json!({
                "weighting": {"seat_z": "Wk", "seat_y": "Wd"},
                "seat_z": axis_json(&c.seat_z),
                "seat_y": axis_json(&c.seat_y),
                "a_v": c.a_v,
                "band": comfort_band(c.a_v),
            }),
        );
    }
    if let Some(r) = &m.road_holding {
        document.insert(
            "road_holding".into(),
            json!({
                "static_load_n": r.static_loads,
                "peak_dynamic_load_n": r.peak_dynamic_load,
                "rms_dynamic_load_n": r.rms_dynamic_load,
                "unloading_ratio": r.unloading_ratio,
                "leaves_road": r.leaves_road.map(|(w, t)| json!({"wheel": w + 1, "time_s": t})),
                "airborne_s": r.airborne,
                "lift_offs": r.lift_offs.map(|n| n as u64),
                "first_lift_off_s": r.first_lift_off,
            }),
        );
    }
    if let Some(w) = &m.working_space {
        let mut space: serde_json::Map<String, Value> = DEFLECTIONS
            .iter()
            .zip(&w.deflections)
            .map(|(name, (peak, rms))| (name.to_string(), json!({"peak_m": peak, "rms_m": rms})))
            .collect();
        if has_stops(nonlinear) {
            space.insert(
                "stops".into(),
                json!({
                    "contacts": w.stop_contacts.map(|n| n as u64),
                    "first_contact_s": w.first_stop_contact,
                    "peak_force_n": w.peak_stop_force,
                }),
            );
        }
        document.insert("working_space".into(), Value::Object(space));
    }
    if let Some(actuators) = actuators {
        let per = |f: fn(&ActuatorMetrics) -> f64| actuators.iter().map(f).collect::<Vec<f64>>();
        document.insert(
            "actuators".into(),
            json!({
                "kind": actuator_kind(nonlinear),
                "force_peak_n": per(|a| a.force_peak),
                "force_rms_n": per(|a| a.force_rms),
                "power_peak_w": per(|a| a.power_peak),
                "power_rms_w": per(|a| a.power_rms),
                "power_mean_w": per(|a| a.power_mean),
            }),
        );
    }
    Value::Object(document)
}

/// What the actuators of a controlled car are, in words.
fn actuator_kind(nonlinear: &Nonlinear) -> &'static str {
    if nonlinear.active().is_some() {
        "active suspension (LQR): the actuators' forces, positive pushing body and wheel apart; power given to the car"
    } else {
        "semi-active dampers: each damper's whole force; power given to the car (negative: dissipated)"
    }
}

/// The actuators' metrics as a table for standard output.
pub fn actuators_text(actuators: &[ActuatorMetrics; 4], nonlinear: &Nonlinear) -> String {
    let mut text = format!("actuators, {}:\n", actuator_kind(nonlinear));
    text.push_str(
        "corner   force peak (N)  force rms (N)  power peak (W)  power rms (W)  power mean (W)\n",
    );
    for (corner, a) in actuators.iter().enumerate() {
        text.push_str(&format!(
            "w{}       {:>14.1} {:>14.1} {:>15.1} {:>14.1} {:>15.1}\n",
            corner + 1,
            a.force_peak,
            a.force_rms,
            a.power_peak,
            a.power_rms,
            a.power_mean
        ));
    }
    text
}

/// The metrics as a few lines of text for standard output; the groups the summary holds,
/// worded for the model they were computed with.
pub fn metrics_text(summary: &RunSummary, nonlinear: &Nonlinear) -> String {
    let mut text = String::new();
    if let Some(c) = &summary.comfort {
        comfort_text(&mut text, c);
    }
    if let Some(r) = &summary.road_holding {
        road_text(&mut text, r, nonlinear.contact);
    }
    if let Some(w) = &summary.working_space {
        space_text(&mut text, w, has_stops(nonlinear));
    }
    text
}

fn comfort_text(text: &mut String, m: &fullcar::analysis::Comfort) {
    let _ = writeln!(text, "comfort (ISO 2631-1, seat):");
    for (name, a, weighting) in [("vertical", &m.seat_z, "Wk"), ("lateral", &m.seat_y, "Wd")] {
        let flag = if a.crest > CREST_LIMIT {
            "  crest factor above 9: the r.m.s. alone understates it"
        } else {
            ""
        };
        let _ = writeln!(
            text,
            "  {name:<8} ({weighting}) a_w = {:.4} m/s², MTVV = {:.4} m/s², VDV = {:.4} m/s^1.75, crest factor {:.2}{flag}",
            a.rms, a.mtvv, a.vdv, a.crest
        );
    }
    let _ = writeln!(
        text,
        "  total value a_v = {:.4} m/s²: {}",
        m.a_v,
        comfort_band(m.a_v)
    );
}

fn road_text(text: &mut String, m: &fullcar::analysis::RoadHolding, contact: Contact) {
    let heading = match contact {
        Contact::Linear => "road holding (linear tyres; dynamic tyre load k_r (r − r_wz)):",
        Contact::Unilateral => {
            "road holding (unilateral tyres: contact force max(0, W + k_r (r − r_wz))):"
        }
    };
    let _ = writeln!(text, "{heading}");
    for w in 0..4 {
        let mut line = format!(
            "  wheel {}: static {:.0} N, peak dynamic {:.0} N, largest unloading {:.0} % of static",
            w + 1,
            m.static_loads[w],
            m.peak_dynamic_load[w],
            m.unloading_ratio[w] * 100.0
        );
        if m.lift_offs[w] > 0.0 {
            let first = m.first_lift_off[w].unwrap_or(f64::NAN);
            let times = if m.lift_offs[w] == 1.0 {
                "once"
            } else {
                "times"
            };
            let count = if m.lift_offs[w] == 1.0 {
                String::new()
            } else {
                format!("{} ", m.lift_offs[w])
            };
            line += &match contact {
                Contact::Unilateral => format!(
                    "; airborne {:.6} s, leaving {count}{times} (first at t = {first:.6} s; instants located on the exact flow)",
                    m.airborne[w]
                ),
                Contact::Linear => format!(
                    "; its tyre pulls on the road for {:.4} s, {count}{times} (first at t = {first:.4} s)",
                    m.airborne[w]
                ),
            };
        }
        let _ = writeln!(text, "{line}");
        if m.static_loads[w].is_nan() || m.static_loads[w] <= 0.0 {
            let _ = writeln!(
                text,
                "  wheel {}'s static load is not positive: this car cannot stand on its wheels",
                w + 1
            );
        }
    }
    match (m.leaves_road, contact) {
        (Some((w, t)), Contact::Linear) => {
            let _ = writeln!(
                text,
                "  wheel {} leaves the road at t = {t:.3} s: beyond that the linear model does not hold \
                 (--contact unilateral lets the wheels leave the road)",
                w + 1
            );
        }
        (Some((w, t)), Contact::Unilateral) => {
            let _ = writeln!(
                text,
                "  wheel {} is the first to leave the road, at t = {t:.6} s",
                w + 1
            );
        }
        (None, _) => {
            let _ = writeln!(text, "  no wheel leaves the road");
        }
    }
}

fn space_text(text: &mut String, m: &fullcar::analysis::WorkingSpace, stops: bool) {
    let _ = writeln!(text, "working space (peak / r.m.s. deflection):");
    let described = [
        "corner 1",
        "corner 2",
        "corner 3",
        "corner 4",
        "seat vertical",
        "seat lateral",
    ];
    let parts: Vec<String> = described
        .iter()
        .zip(&m.deflections)
        .map(|(name, (peak, rms))| format!("{name} {:.1}/{:.1} mm", peak * 1e3, rms * 1e3))
        .collect();
    let _ = writeln!(text, "  {}", parts.join(", "));
    if stops {
        let parts: Vec<String> = (0..4)
            .map(|c| {
                let contacts = match (m.stop_contacts[c], m.first_stop_contact[c]) {
                    (1.0, Some(t)) => format!("1 contact (at {t:.6} s)"),
                    (n, Some(t)) => format!("{n} contacts (first at {t:.6} s)"),
                    (n, None) => format!("{n} contacts"),
                };
                format!(
                    "corner {} {contacts}, peak {:.0} N",
                    c + 1,
                    m.peak_stop_force[c]
                )
            })
            .collect();
        let _ = writeln!(text, "  stops: {}", parts.join("; "));
    }
}

#[cfg(test)]
mod quoting_tests {
    use super::shell_quote;

    #[test]
    fn arguments_are_quoted_as_a_shell_reads_them_back() {
        assert_eq!(shell_quote(b"--set"), "--set");
        assert_eq!(shell_quote(b"k_wz=3e4"), "k_wz=3e4");
        assert_eq!(shell_quote(b"a b"), "'a b'");
        assert_eq!(shell_quote(b"it's"), r"'it'\''s'");
        assert_eq!(shell_quote(b""), "''");
        assert_eq!(shell_quote(b"\xff.csv"), r"$'\xff.csv'");
        assert_eq!(shell_quote(b"a\nb"), r"$'a\x0ab'");
        assert_eq!(shell_quote("Eroğlu".as_bytes()), "'Eroğlu'");
    }
}
