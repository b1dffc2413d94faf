//! The paper's Figures 3-7 laid out from the studies' results: which signal goes in which
//! panel, with labels and units. Selection only; nothing is computed here.

use fullcar::analysis::{
    COMFORT_BANDS, ISO_2631_LEVEL, MassStudy, Peaks, STUDY_DURATION, SpeedStudy,
};
use fullcar::model::{Coordinate, N_DOF};

use super::figure::{Band, Figure, Panel, SecondaryX, Series, Threshold};

/// Which signal of a coordinate a panel shows.
#[derive(Clone, Copy)]
enum Signal {
    Displacement,
    Acceleration,
}

/// The paper's symbol of a coordinate, or of its second derivative: `r_dz`, `d²r_dz/dt²`,
/// `θ_cx` (a combining diaeresis, `r̈`, does not sit on its letter in the figures' font).
fn symbol(q: Coordinate, signal: Signal) -> String {
    let name = q.name().replacen("theta", "θ", 1);
    match signal {
        Signal::Displacement => name,
        Signal::Acceleration => format!("d²{name}/dt²"),
    }
}

/// How a signal is drawn: the unit and the factor from SI (millimetres, degrees; the CSV keeps
/// metres and radians).
fn drawn_unit(q: Coordinate, signal: Signal) -> (&'static str, f64) {
    match (signal, q.unit()) {
        (Signal::Displacement, "rad") => ("°", 180.0 / std::f64::consts::PI),
        (Signal::Displacement, _) => ("mm", 1000.0),
        (Signal::Acceleration, "rad") => ("°/s²", 180.0 / std::f64::consts::PI),
        (Signal::Acceleration, _) => ("m/s²", 1.0),
    }
}

fn column(q: Coordinate, signal: Signal) -> String {
    match signal {
        Signal::Displacement => q.name().to_string(),
        Signal::Acceleration => format!("{}_ddot", q.name()),
    }
}

const LETTERS: [&str; 4] = ["(a)", "(b)", "(c)", "(d)"];

/// The four panels of Figures 3-6 for a body: vertical, lateral displacement, then vertical,
/// lateral acceleration.
fn panels_for(
    vertical: Coordinate,
    lateral: Coordinate,
) -> [(Coordinate, Signal, &'static str); 4] {
    [
        (vertical, Signal::Displacement, "vertical displacement"),
        (lateral, Signal::Displacement, "lateral displacement"),
        (vertical, Signal::Acceleration, "vertical acceleration"),
        (lateral, Signal::Acceleration, "lateral acceleration"),
    ]
}

fn mass_figure(
    study: &MassStudy,
    name: &str,
    who: &str,
    vertical: Coordinate,
    lateral: Coordinate,
) -> Figure {
    let first = &study.runs[0];
    let x = (0..first.len()).map(|k| first.time(k)).collect();
    let panels = panels_for(vertical, lateral)
        .iter()
        .zip(LETTERS)
        .map(|(&(q, signal, what), letter)| Panel {
            title: format!("{letter} {who} {what}"),
            y_label: format!("{what} {} ({})", symbol(q, signal), drawn_unit(q, signal).0),
            scale: drawn_unit(q, signal).1,
            series: study
                .masses
                .iter()
                .zip(&study.runs)
                .map(|(m_c, run)| Series {
                    label: format!("m_c = {m_c} kg"),
                    column: format!("{}_{m_c}kg", column(q, signal)),
                    y: match signal {
                        Signal::Displacement => run.states.iter().map(|s| s[q.index()]).collect(),
                        Signal::Acceleration => {
                            run.accelerations.iter().map(|a| a[q.index()]).collect()
                        }
                    },
                })
                .collect(),
            thresholds: Vec::new(),
            bands: Vec::new(),
            spans: Vec::new(),
            span_label: String::new(),
            guides: Vec::new(),
            log_y: false,
            underlay: false,
            points: false,
        })
        .collect();
    Figure {
        name: name.to_string(),
        title: format!(
            "{}: effect of body mass on the {who}, {} m/s",
            name.replace("fig", "Figure "),
            first.speed
        ),
        x_label: "t (s)".into(),
        x_column: "t".into(),
        x,
        panels,
        log_x: false,
        // The paper states its claims in metres of road (60 m, 120 m).
        x2: Some(SecondaryX {
            scale: first.speed,
            label: "distance travelled x = v t (m)".into(),
        }),
    }
}

fn peak(p: &Peaks, q: Coordinate, signal: Signal) -> f64 {
    let values: &[f64; N_DOF] = match signal {
        Signal::Displacement => &p.displacement,
        Signal::Acceleration => &p.acceleration,
    };
    values[q.index()]
}

fn speed_figure(
    study: &SpeedStudy,
    name: &str,
    title: &str,
    panels: [(Coordinate, Signal, &str); 4],
) -> Figure {
    let panels = panels
        .iter()
        .zip(LETTERS)
        .map(|(&(q, signal, what), letter)| {
            let linear_acceleration = matches!(signal, Signal::Acceleration) && q.unit() == "m";
            let (unit, scale) = drawn_unit(q, signal);
            Panel {
                title: format!("{letter} peak {what}"),
                y_label: format!("peak {what} |{}| ({unit})", symbol(q, signal)),
                series: vec![Series {
                    label: format!("peak |{}|", symbol(q, signal)),
                    column: format!("max_abs_{}", column(q, signal)),
                    y: study.peaks().iter().map(|p| peak(p, q, signal)).collect(),
                }],
                bands: Vec::new(),
                spans: Vec::new(),
                span_label: String::new(),
                guides: Vec::new(),
                thresholds: linear_acceleration
                    .then(|| Threshold {
                        value: ISO_2631_LEVEL,
                        label: format!("ISO 2631 level quoted by the paper, {ISO_2631_LEVEL} m/s²"),
                    })
                    .into_iter()
                    .collect(),
                log_y: false,
                scale,
                underlay: false,
                points: false,
            }
        })
        .collect();
    Figure {
        name: name.to_string(),
        title: title.to_string(),
        x_label: "v (m/s)".into(),
        x_column: "speed".into(),
        x: study.speeds.clone(),
        panels,
        log_x: false,
        x2: None,
    }
}

/// Figures 3 to 7, in order.
pub fn paper_figures(mass: &MassStudy, speed: &SpeedStudy) -> Vec<Figure> {
    use Coordinate::*;
    let seat = panels_for(r_dz, r_dy);
    let body = panels_for(r_cz, r_cy);
    vec![
        mass_figure(mass, "fig3", "passenger", r_dz, r_dy),
        mass_figure(mass, "fig4", "car body", r_cz, r_cy),
        speed_figure(
            speed,
            "fig5",
            "Figure 5: peak responses of the passenger against speed",
            seat,
        )
        .with_prefix("passenger"),
        speed_figure(
            speed,
            "fig6",
            "Figure 6: peak responses of the car body against speed",
            body,
        )
        .with_prefix("body"),
        speed_figure(
            speed,
            "fig7",
            "Figure 7: peak roll and pitch of the car body against speed",
            [
                (theta_cx, Signal::Displacement, "roll angle"),
                (theta_cy, Signal::Displacement, "pitch angle"),
                (theta_cx, Signal::Acceleration, "roll acceleration"),
                (theta_cy, Signal::Acceleration, "pitch acceleration"),
            ],
        ),
    ]
}

/// Figure 8 (ours, not the paper's): the seat's ISO 2631-1 weighted r.m.s. and the peak
/// dynamic tyre load against speed.
pub fn comfort_figure(speed: &SpeedStudy) -> Figure {
    let series = |label: &str, column: &str, y: Vec<f64>| Series {
        label: label.to_string(),
        column: column.to_string(),
        y,
    };
    let comfort: Vec<_> = speed
        .summaries
        .iter()
        .map(|s| s.comfort.unwrap_or_default())
        .collect();
    let road: Vec<_> = speed
        .summaries
        .iter()
        .map(|s| s.road_holding.unwrap_or_default())
        .collect();
    let m = &comfort;
    // The reaction bands of ISO 2631-1 Annex C (which overlap), shaded and labelled.
    let bands = COMFORT_BANDS
        .iter()
        .map(|(lo, hi, name)| Band {
            lo: *lo,
            hi: *hi,
            label: if hi.is_finite() {
                format!("{lo}–{hi} m/s²: {name}")
            } else {
                format!("above {lo} m/s²: {name}")
            },
        })
        .collect();
    let weighted = Panel {
        bands,
        ..Panel::new(
            format!(
                "(a) seat weighted r.m.s. acceleration (ISO 2631-1, Annex C bands), each over \
                 the run's {STUDY_DURATION} s"
            ),
            "weighted r.m.s. a_w (m/s²)",
            vec![
                series(
                    "a_wz, vertical (Wk)",
                    "a_wz_rms",
                    m.iter().map(|x| x.seat_z.rms).collect(),
                ),
                series(
                    "a_wy, lateral (Wd)",
                    "a_wy_rms",
                    m.iter().map(|x| x.seat_y.rms).collect(),
                ),
                series("a_v, total", "a_v", m.iter().map(|x| x.a_v).collect()),
            ],
        )
    };
    let tyres = Panel {
        thresholds: vec![Threshold {
            value: 1.0,
            label: "100 %: the tyre's load reaches zero, the wheel lifts".into(),
        }],
        scale: 100.0,
        ..Panel::new(
            "(b) largest unloading of each tyre, as a share of its static load",
            "largest unloading −k_r (r − r_wz) / W (%)",
            (0..4)
                .map(|w| {
                    series(
                        &format!(
                            "wheel {} ({})",
                            w + 1,
                            ["right front", "left front", "right rear", "left rear"][w]
                        ),
                        &format!("unloading_ratio_w{}", w + 1),
                        road.iter().map(|x| x.unloading_ratio[w]).collect(),
                    )
                })
                .collect(),
        )
    };
    Figure {
        name: "fig8".into(),
        title: "Figure 8 (beyond the paper): comfort and road holding against speed".into(),
        x_label: "v (m/s)".into(),
        x_column: "speed".into(),
        x: speed.speeds.clone(),
        panels: vec![weighted, tyres],
        log_x: false,
        x2: None,
    }
}

/// Figure 9 (beyond the paper): the peaks of the speed sweep with the paper's linear tyres and
/// with unilateral ones, side by side: the passenger's and the body's vertical acceleration, the
/// roll and the pitch.
pub fn contact_figure(linear: &SpeedStudy, unilateral: &SpeedStudy) -> Figure {
    use Coordinate::*;
    let panels = [
        (
            r_dz,
            Signal::Acceleration,
            "passenger vertical acceleration",
        ),
        (r_cz, Signal::Acceleration, "body vertical acceleration"),
        (theta_cx, Signal::Displacement, "roll angle"),
        (theta_cy, Signal::Displacement, "pitch angle"),
    ];
    // The speeds at which a wheel of the unilateral car leaves the road, as ranges (each speed
    // standing for half a step either side).
    let half = linear
        .speeds
        .windows(2)
        .next()
        .map_or(0.05, |w| 0.5 * (w[1] - w[0]));
    let mut spans: Vec<(f64, f64)> = Vec::new();
    for (&v, s) in unilateral.speeds.iter().zip(&unilateral.summaries) {
        if !s
            .road_holding
            .is_some_and(|r| r.lift_offs.iter().any(|&n| n > 0.0))
        {
            continue;
        }
        match spans.last_mut() {
            Some(last) if v - half <= last.1 + 1e-9 => last.1 = v + half,
            _ => spans.push((v - half, v + half)),
        }
    }
    let panels = panels
        .iter()
        .zip(LETTERS)
        .map(|(&(q, signal, what), letter)| {
            let series = |study: &SpeedStudy, label: &str, suffix: &str| Series {
                label: label.to_string(),
                column: format!("max_abs_{}_{suffix}", column(q, signal)),
                y: study.peaks().iter().map(|p| peak(p, q, signal)).collect(),
            };
            let (unit, scale) = drawn_unit(q, signal);
            Panel {
                scale,
                underlay: true,
                spans: spans.clone(),
                span_label: "speeds at which a wheel leaves the road (unilateral)".into(),
                ..Panel::new(
                    format!("{letter} peak {what}"),
                    format!("peak {what} |{}| ({unit})", symbol(q, signal)),
                    vec![
                        series(linear, "linear tyres (the paper's)", "linear"),
                        series(unilateral, "unilateral tyres", "unilateral"),
                    ],
                )
            }
        })
        .collect();
    Figure {
        name: "fig9".into(),
        title: "Figure 9 (beyond the paper): tyres that can pull against tyres that leave the road"
            .into(),
        x_label: "v (m/s)".into(),
        x_column: "speed".into(),
        x: linear.speeds.clone(),
        panels,
        log_x: false,
        x2: None,
    }
}

impl Figure {
    /// Puts `who` into the panel titles after the peak word (`peak passenger vertical …`).
    fn with_prefix(mut self, who: &str) -> Self {
        for panel in &mut self.panels {
            panel.title = panel.title.replacen("peak ", &format!("peak {who} "), 1);
        }
        self
    }
}

/// `simulate --plot`: one run's time history in four panels, read off the core's time history
/// by column: the seat's accelerations (and the ISO 2631-1 weighted vertical one), the seat's
/// and the body's vertical displacement with the road under wheel 1, the four dynamic tyre
/// loads, and pitch and roll.
pub fn run_figure(history: &fullcar::analysis::TimeHistory, title: &str, speed: f64) -> Figure {
    let header = fullcar::analysis::TimeHistory::header();
    let mut columns: Vec<Vec<f64>> = vec![Vec::with_capacity(history.len()); header.len()];
    let mut row = Vec::new();
    for k in 0..history.len() {
        history.row(k, &mut row);
        for (column, value) in columns.iter_mut().zip(&row) {
            column.push(*value);
        }
    }
    let column = |name: &str| -> Vec<f64> {
        header
            .iter()
            .position(|h| h == name)
            .map(|i| columns[i].clone())
            .unwrap_or_default()
    };
    let series = |label: &str, name: &str| Series {
        label: label.to_string(),
        column: name.to_string(),
        y: column(name),
    };
    let panels = vec![
        Panel::new(
            "(a) passenger accelerations",
            "acceleration (m/s²)",
            vec![
                series("vertical d²r_dz/dt²", "r_dz_ddot"),
                series("lateral d²r_dy/dt²", "r_dy_ddot"),
                series("vertical, ISO 2631-1 weighted (Wk) a_wz", "a_wz"),
            ],
        ),
        Panel {
            scale: 1000.0,
            ..Panel::new(
                "(b) vertical displacements",
                "displacement (mm)",
                vec![
                    series("passenger r_dz", "r_dz"),
                    series("body r_cz", "r_cz"),
                    series("road under wheel 1, r_1", "r_1"),
                ],
            )
        },
        Panel {
            scale: 1e-3,
            ..Panel::new(
                "(c) dynamic tyre loads k_r (r − r_wz)",
                "dynamic tyre load (kN)",
                (1..=4)
                    .map(|w| series(&format!("wheel {w}"), &format!("tyre_load_w{w}")))
                    .collect(),
            )
        },
        Panel {
            scale: 180.0 / std::f64::consts::PI,
            ..Panel::new(
                "(d) body pitch and roll",
                "angle (°)",
                vec![
                    series("pitch θ_cy", "theta_cy"),
                    series("roll θ_cx", "theta_cx"),
                ],
            )
        },
    ];
    Figure {
        name: "run".into(),
        title: title.to_string(),
        x_label: "t (s)".into(),
        x_column: "t".into(),
        x: column("t"),
        panels,
        log_x: false,
        x2: (speed > 0.0).then(|| SecondaryX {
            scale: speed,
            label: "distance travelled x = v t (m)".into(),
        }),
    }
}
