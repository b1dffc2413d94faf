//! The paper's Figures 3-7 laid out from the studies' results: which signal goes in which
//! panel, with labels and units. Selection only; nothing is computed here.

use fullcar::analysis::{ISO_2631_LEVEL, MassStudy, Peaks, SpeedStudy};
use fullcar::model::{Coordinate, N_DOF};

use super::figure::{Figure, Panel, Series, Threshold};

/// Which signal of a coordinate a panel shows.
#[derive(Clone, Copy)]
enum Signal {
    Displacement,
    Acceleration,
}

fn unit(q: Coordinate, signal: Signal) -> String {
    match signal {
        Signal::Displacement => q.unit().to_string(),
        Signal::Acceleration => format!("{}/s²", q.unit()),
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
            y_label: format!("{} ({})", column(q, signal), unit(q, signal)),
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
            threshold: None,
            log_y: false,
        })
        .collect();
    Figure {
        name: name.to_string(),
        title: format!(
            "{}: effect of body mass on the {who}, 20 m/s",
            name.replace("fig", "Figure ")
        ),
        x_label: "t (s)".into(),
        x_column: "t".into(),
        x,
        panels,
        log_x: false,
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
            Panel {
                title: format!("{letter} peak {what}"),
                y_label: format!("max |{}| ({})", column(q, signal), unit(q, signal)),
                series: vec![Series {
                    label: format!("max |{}|", column(q, signal)),
                    column: format!("max_abs_{}", column(q, signal)),
                    y: study.peaks().iter().map(|p| peak(p, q, signal)).collect(),
                }],
                threshold: linear_acceleration.then(|| Threshold {
                    value: ISO_2631_LEVEL,
                    label: format!("ISO 2631 level quoted by the paper, {ISO_2631_LEVEL} m/s²"),
                }),
                log_y: false,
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
    let weighted = Panel {
        title: "(a) seat weighted r.m.s. acceleration (ISO 2631-1)".into(),
        y_label: "a_w (m/s²)".into(),
        series: vec![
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
        threshold: Some(Threshold {
            value: 0.315,
            label: "0.315 m/s²: below it, not uncomfortable (Annex C)".into(),
        }),
        log_y: false,
    };
    let tyres = Panel {
        title: "(b) peak dynamic tyre load".into(),
        y_label: "max |k_r (r − r_wz)| (N)".into(),
        series: (0..4)
            .map(|w| {
                series(
                    &format!("wheel {}", w + 1),
                    &format!("tyre_load_peak_w{}", w + 1),
                    road.iter().map(|x| x.peak_dynamic_load[w]).collect(),
                )
            })
            .chain([series(
                "smallest static load",
                "static_load_min",
                road.iter()
                    .map(|x| x.static_loads.iter().copied().fold(f64::MAX, f64::min))
                    .collect(),
            )])
            .collect(),
        threshold: None,
        log_y: false,
    };
    Figure {
        name: "fig8".into(),
        title: "Figure 8 (beyond the paper): comfort and road holding against speed".into(),
        x_label: "v (m/s)".into(),
        x_column: "speed".into(),
        x: speed.speeds.clone(),
        panels: vec![weighted, tyres],
        log_x: false,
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
    let panels = panels
        .iter()
        .zip(LETTERS)
        .map(|(&(q, signal, what), letter)| {
            let series = |study: &SpeedStudy, label: &str, suffix: &str| Series {
                label: label.to_string(),
                column: format!("max_abs_{}_{suffix}", column(q, signal)),
                y: study.peaks().iter().map(|p| peak(p, q, signal)).collect(),
            };
            Panel {
                title: format!("{letter} peak {what}"),
                y_label: format!("max |{}| ({})", column(q, signal), unit(q, signal)),
                series: vec![
                    series(linear, "linear tyres (the paper's)", "linear"),
                    series(unilateral, "unilateral tyres", "unilateral"),
                ],
                threshold: None,
                log_y: false,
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
