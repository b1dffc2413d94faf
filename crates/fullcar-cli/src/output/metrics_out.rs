//! Comfort, road-holding and working-space metrics as columns, as JSON and as text.

use std::fmt::Write as _;

use serde_json::{Value, json};

use fullcar::analysis::{AxisComfort, CREST_LIMIT, Metrics, comfort_band};

const CORNERS: [&str; 4] = ["w1", "w2", "w3", "w4"];
const DEFLECTIONS: [&str; 6] = ["w1", "w2", "w3", "w4", "seat_z", "seat_y"];

/// The metrics as named columns, in a fixed order (the sweep CSV's columns after the peaks).
pub fn metric_columns(m: &Metrics) -> Vec<(String, f64)> {
    let mut columns = Vec::new();
    for (axis, a) in [("z", &m.seat_z), ("y", &m.seat_y)] {
        columns.push((format!("a_w{axis}_rms"), a.rms));
        columns.push((format!("mtvv_{axis}"), a.mtvv));
        columns.push((format!("vdv_{axis}"), a.vdv));
        columns.push((format!("crest_{axis}"), a.crest));
    }
    columns.push(("a_v".into(), m.a_v));
    for (w, corner) in CORNERS.iter().enumerate() {
        columns.push((format!("tyre_load_peak_{corner}"), m.peak_dynamic_load[w]));
    }
    for (w, corner) in CORNERS.iter().enumerate() {
        columns.push((format!("unloading_ratio_{corner}"), m.unloading_ratio[w]));
    }
    columns.push((
        "leaves_road".into(),
        f64::from(u8::from(m.leaves_road.is_some())),
    ));
    for (d, name) in DEFLECTIONS.iter().enumerate() {
        columns.push((format!("deflection_peak_{name}"), m.deflections[d].0));
        columns.push((format!("deflection_rms_{name}"), m.deflections[d].1));
    }
    columns
}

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

/// The metrics as a JSON document (SI units: m/s², m/s^1.75, N, m).
pub fn metrics_json(m: &Metrics) -> String {
    let document = json!({
        "comfort": {
            "weighting": {"seat_z": "Wk", "seat_y": "Wd"},
            "seat_z": axis_json(&m.seat_z),
            "seat_y": axis_json(&m.seat_y),
            "a_v": m.a_v,
            "band": comfort_band(m.a_v),
        },
        "road_holding": {
            "static_load_n": m.static_loads,
            "peak_dynamic_load_n": m.peak_dynamic_load,
            "unloading_ratio": m.unloading_ratio,
            "leaves_road": m.leaves_road.map(|(w, t)| json!({"wheel": w + 1, "time_s": t})),
        },
        "working_space": DEFLECTIONS.iter().zip(&m.deflections).map(|(name, (peak, rms))| {
            (name.to_string(), json!({"peak_m": peak, "rms_m": rms}))
        }).collect::<serde_json::Map<String, Value>>(),
    });
    serde_json::to_string_pretty(&document).expect("plain data serialises") + "\n"
}

/// The metrics as a few lines of text for standard output.
pub fn metrics_text(m: &Metrics) -> String {
    let mut text = String::new();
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
    let _ = writeln!(text, "road holding (dynamic tyre load k_r (r − r_wz)):");
    for w in 0..4 {
        let _ = writeln!(
            text,
            "  wheel {}: static {:.0} N, peak dynamic {:.0} N, largest unloading {:.0} % of static",
            w + 1,
            m.static_loads[w],
            m.peak_dynamic_load[w],
            m.unloading_ratio[w] * 100.0
        );
    }
    match m.leaves_road {
        Some((w, t)) => {
            let _ = writeln!(
                text,
                "  wheel {} leaves the road at t = {t:.3} s: beyond that the linear model does not hold",
                w + 1
            );
        }
        None => {
            let _ = writeln!(text, "  no wheel leaves the road");
        }
    }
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
    text
}
