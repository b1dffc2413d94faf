//! The figures as a reader sees them, checked on the real axes of every figure `reproduce`
//! draws (and those of `frf` and `road`):
//!
//! - Tick labels: for each panel's drawn range, plotters' own tick values (the key points its
//!   mesh labels) are formatted as the figure formats them; each label must read back as its
//!   value to a hundredth of a step, carry no more decimals than the step needs, and a tick at
//!   zero must read `0` (not `-0.0000000000000000138`).
//! - Legends: no plotted sample of any series, and no reference line, lies inside a legend's
//!   box; a panel of one series has no legend (its axis label names it).

use fullcar::analysis::{
    Response, RoadInput, StudySettings, frequency_response, log_frequencies, mass_study,
    speed_study, unilateral_study,
};
use fullcar::model::{FullCar, Params};
use fullcar::road::PaperSine;
use fullcar_cli::output::{
    Figure, comfort_figure, contact_figure, figure_layouts, frf_figure, paper_figures, tick_label,
};
use plotters::coord::ranged1d::{KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;

fn all_figures() -> Vec<Figure> {
    let settings = StudySettings::default();
    let mass = mass_study(&settings).unwrap();
    let speed = speed_study(&settings, &|_| {}).unwrap();
    let contrast = unilateral_study(&settings).unwrap();
    let mut figures = paper_figures(&mass, &speed);
    figures.push(comfort_figure(&speed));
    figures.push(contact_figure(&speed, &contrast.speed));
    let car = FullCar::new(&Params::default()).unwrap();
    let road = PaperSine::paper(car.wheelbase()).unwrap();
    let input = RoadInput::paper_road(&road, 20.0).unwrap();
    let frequencies = log_frequencies(0.1, 30.0, 400).unwrap();
    let response = Response::parse("r_dz").unwrap();
    let values: Vec<_> = frequencies
        .iter()
        .map(|&f| frequency_response(&car, response, &input, f))
        .collect();
    figures.push(frf_figure(
        response,
        "the paper's road",
        &frequencies,
        &values,
    ));
    figures
}

/// Decimals written after the point.
fn decimals(label: &str) -> usize {
    label.split_once('.').map_or(0, |(_, f)| f.len())
}

#[test]
fn tick_labels_on_the_real_axes_carry_what_their_step_needs() {
    let mut checked = 0;
    let mut zeros = 0;
    for figure in all_figures() {
        let layouts = figure_layouts(&figure);
        assert_eq!(layouts.len(), figure.panels.len(), "{}", figure.name);
        for (panel, layout) in figure.panels.iter().zip(&layouts) {
            // The drawn axis, and the same in SI units (metres, radians), where the old
            // figures put a tick of -1.39e-17 at zero.
            let si = (layout.y.0 / panel.scale, layout.y.1 / panel.scale);
            let mut axes = vec![(layout.y, panel.log_y, "y"), (si, panel.log_y, "y in SI")];
            let x = (*figure.x.first().unwrap(), *figure.x.last().unwrap());
            axes.push((x, figure.log_x, "x"));
            for ((lo, hi), log, which) in axes {
                if log {
                    continue; // 1-2-5 points, three significant digits: tested below
                }
                let coord: RangedCoordf64 = (lo..hi).into();
                let ticks = coord.key_points(10usize.bold_points());
                assert!(ticks.len() >= 2, "{} {which}: {ticks:?}", panel.title);
                let step = ticks[1] - ticks[0];
                let needed = (-(step.log10().floor()) as i64).max(0) as usize;
                for t in &ticks {
                    let label = tick_label(*t, hi - lo);
                    let back: f64 = label.parse().unwrap();
                    assert!(
                        (back - t).abs() <= step / 100.0,
                        "{} {which}: {t} reads {label}",
                        panel.title
                    );
                    assert!(
                        decimals(&label) <= needed + 1,
                        "{} {which}: {label} for a step of {step}",
                        panel.title
                    );
                    if t.abs() < step * 1e-6 {
                        assert_eq!(label, "0", "{} {which}: zero reads {label}", panel.title);
                        zeros += u64::from(*t != 0.0);
                    }
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 200, "{checked} ticks");
    eprintln!("{checked} ticks, {zeros} of them zeros computed with rounding noise");
    assert_eq!(tick_label(-1.3877787807814457e-17, 0.28), "0");
}

#[test]
fn log_axes_are_labelled_more_than_once_a_decade_and_without_noise() {
    for v in [0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 3e-5, 0.0003] {
        let label = fullcar_cli::output::log_tick_label(v);
        assert!(label.len() <= 6, "{v}: {label}");
        assert_eq!(label.parse::<f64>().unwrap(), v);
    }
}

#[test]
fn legends_cover_no_data_and_a_single_series_has_none() {
    let mut legends = 0;
    for figure in all_figures() {
        let layouts = figure_layouts(&figure);
        let (x_lo, x_hi) = (*figure.x.first().unwrap(), *figure.x.last().unwrap());
        for (panel, layout) in figure.panels.iter().zip(&layouts) {
            let drawn_thresholds = layout.thresholds.len();
            let Some((_, (x0, x1, y0, y1))) = layout.legend else {
                assert!(
                    panel.series.len() == 1 && drawn_thresholds == 0,
                    "{}: a legend is needed for {} series",
                    panel.title,
                    panel.series.len()
                );
                continue;
            };
            assert!(
                panel.series.len() > 1 || drawn_thresholds > 0,
                "{}: a legend for one series",
                panel.title
            );
            legends += 1;
            let (lo, hi) = layout.y;
            let fx = |x: f64| {
                if figure.log_x {
                    (x.ln() - x_lo.ln()) / (x_hi.ln() - x_lo.ln())
                } else {
                    (x - x_lo) / (x_hi - x_lo)
                }
            };
            let fy = |y: f64| {
                if panel.log_y {
                    (y.ln() - lo.ln()) / (hi.ln() - lo.ln())
                } else {
                    (y - lo) / (hi - lo)
                }
            };
            for series in &panel.series {
                for (x, y) in figure.x.iter().zip(&series.y) {
                    let (u, v) = (fx(*x), fy(y * panel.scale));
                    assert!(
                        !(x0 <= u && u <= x1 && y0 <= v && v <= y1),
                        "{} ({}): the point ({x}, {y}) of {} is under the legend",
                        figure.name,
                        panel.title,
                        series.label
                    );
                }
            }
            for t in &layout.thresholds {
                let v = fy(t.value * panel.scale);
                assert!(
                    !(y0 <= v && v <= y1),
                    "{}: {} under the legend",
                    panel.title,
                    t.label
                );
            }
        }
    }
    assert!(legends >= 10, "{legends} legends checked");
}
