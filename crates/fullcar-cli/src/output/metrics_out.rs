//! Comfort, road-holding and working-space metrics as JSON and as text.

use std::fmt::Write as _;

use serde_json::{Value, json};

use fullcar::analysis::{AxisComfort, CREST_LIMIT, RunSummary, comfort_band};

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

/// The metrics as a JSON document (SI units: m/s², m/s^1.75, N, m); the groups the summary
/// holds.
pub fn metrics_json(m: &RunSummary) -> String {
    let mut document = serde_json::Map::new();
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
                "unloading_ratio": r.unloading_ratio,
                "leaves_road": r.leaves_road.map(|(w, t)| json!({"wheel": w + 1, "time_s": t})),
            }),
        );
    }
    if let Some(w) = &m.working_space {
        let space: serde_json::Map<String, Value> = DEFLECTIONS
            .iter()
            .zip(&w.deflections)
            .map(|(name, (peak, rms))| (name.to_string(), json!({"peak_m": peak, "rms_m": rms})))
            .collect();
        document.insert("working_space".into(), Value::Object(space));
    }
    serde_json::to_string_pretty(&Value::Object(document)).unwrap_or_default() + "\n"
}

/// The metrics as a few lines of text for standard output; the groups the summary holds.
pub fn metrics_text(summary: &RunSummary) -> String {
    let mut text = String::new();
    if let Some(c) = &summary.comfort {
        comfort_text(&mut text, c);
    }
    if let Some(r) = &summary.road_holding {
        road_text(&mut text, r);
    }
    if let Some(w) = &summary.working_space {
        space_text(&mut text, w);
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

fn road_text(text: &mut String, m: &fullcar::analysis::RoadHolding) {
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
}

fn space_text(text: &mut String, m: &fullcar::analysis::WorkingSpace) {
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
}
