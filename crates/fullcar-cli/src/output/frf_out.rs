//! Figures (and, through them, the CSV) of frequency responses.

use nalgebra::Complex;

use super::figure::{Figure, Panel, Series};
use fullcar::analysis::{Derivative, Response, unwrapped_phase_deg};

/// A response in words, with its name: `seat vertical acceleration r_dz_ddot`.
fn words(response: Response) -> String {
    let what = match response {
        Response::Coordinate {
            coordinate,
            derivative,
        } => {
            let kind = match derivative {
                Derivative::Displacement => "",
                Derivative::Velocity => " velocity",
                Derivative::Acceleration => " acceleration",
            };
            format!("{}{kind}", coordinate.motion())
        }
        Response::TyreLoad(w) => format!("dynamic load of tyre {}", w + 1),
        Response::Deflection(w) => format!("deflection of suspension corner {}", w + 1),
        Response::Weighted(fullcar::model::Coordinate::r_dy) => {
            "seat lateral acceleration weighted by Wd".into()
        }
        Response::Weighted(_) => "seat vertical acceleration weighted by Wk".into(),
    };
    format!("{what} {}", response.name())
}

/// Magnitude (log-log) and phase of a frequency response per metre of road.
pub fn frf_figure(
    response: Response,
    input: &str,
    frequencies: &[f64],
    values: &[Complex<f64>],
) -> Figure {
    let unit = format!("({})/m", response.unit());
    let name = response.name();
    Figure {
        name: "frf".into(),
        title: format!("Frequency response of {name} to {input}"),
        x_label: "f (Hz)".into(),
        x_column: "f_hz".into(),
        x: frequencies.to_vec(),
        panels: vec![
            Panel {
                title: format!("|H|, {} per metre of road", words(response)),
                y_label: format!("|H| {unit}"),
                series: vec![Series {
                    label: format!("|H| {name}"),
                    column: "magnitude".into(),
                    y: values.iter().map(|h| h.norm()).collect(),
                }],
                thresholds: Vec::new(),
                bands: Vec::new(),
                spans: Vec::new(),
                span_label: String::new(),
                guides: Vec::new(),
                log_y: true,
                scale: 1.0,
                underlay: false,
                points: false,
            },
            Panel {
                title: "phase, unwrapped".into(),
                y_label: "phase (°)".into(),
                series: vec![Series {
                    label: format!("arg H {name}"),
                    column: "phase_deg".into(),
                    y: unwrapped_phase_deg(values),
                }],
                thresholds: Vec::new(),
                bands: Vec::new(),
                spans: Vec::new(),
                span_label: String::new(),
                guides: Vec::new(),
                log_y: false,
                scale: 1.0,
                underlay: false,
                points: false,
            },
        ],
        log_x: true,
        x2: None,
    }
}

/// The steady-state amplitude on the endless sine road beside the transient peak of the
/// paper's finite road, against speed.
pub fn speed_response_figure(
    response: Response,
    speeds: &[f64],
    steady: &[f64],
    transient: &[f64],
) -> Figure {
    let name = response.name();
    Figure {
        name: "frf_speed".into(),
        title: format!("{name} against speed on the paper's sine road"),
        x_label: "v (m/s)".into(),
        x_column: "speed".into(),
        x: speeds.to_vec(),
        panels: vec![Panel {
            title: format!("steady-state amplitude and transient peak of {name}"),
            y_label: format!("{} ({})", words(response), response.unit()),
            series: vec![
                Series {
                    label: "steady-state amplitude, endless sine".into(),
                    column: "steady_amplitude".into(),
                    y: steady.to_vec(),
                },
                Series {
                    label: "transient peak over the finite sine road (as in the sweep)".into(),
                    column: "transient_peak".into(),
                    y: transient.to_vec(),
                },
            ],
            thresholds: Vec::new(),
            bands: Vec::new(),
            spans: Vec::new(),
            span_label: String::new(),
            guides: Vec::new(),
            log_y: false,
            scale: 1.0,
            underlay: false,
            points: false,
        }],
        log_x: false,
        x2: None,
    }
}
