//! Grouped bar charts, as the design report compares cars: panels side by side, in each a group
//! of bars per metric and a bar per design, with a dashed reference line.

use std::path::Path;

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::figure::{FIGURE_SIZE, register_embedded_font, tick_label};

/// One panel: its groups of bars.
#[derive(Clone, Debug, PartialEq)]
pub struct BarPanel {
    /// Caption.
    pub title: String,
    /// The groups' labels along the x axis.
    pub groups: Vec<String>,
    /// Each design's label and its value in each group.
    pub series: Vec<(String, Vec<f64>)>,
}

/// A bar chart of panels side by side sharing a y-axis label and a reference line.
#[derive(Clone, Debug, PartialEq)]
pub struct BarChart {
    /// Title above the panels.
    pub title: String,
    /// y-axis label with its unit.
    pub y_label: String,
    /// The reference value drawn dashed across every panel, and its legend text.
    pub reference: Option<(f64, String)>,
    /// The panels.
    pub panels: Vec<BarPanel>,
}

const COLOURS: [RGBColor; 4] = [
    RGBColor(127, 127, 127),
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
];

/// The top of the y axis: the largest bar and the reference, with room above for the legend.
pub fn y_top(chart: &BarChart) -> f64 {
    let largest = chart
        .panels
        .iter()
        .flat_map(|p| p.series.iter().flat_map(|(_, v)| v.iter().copied()))
        .chain(chart.reference.iter().map(|r| r.0))
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    if largest > 0.0 { largest * 1.45 } else { 1.0 }
}

/// Draws the chart on any plotters backend.
pub fn draw_bars<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &BarChart,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    register_embedded_font();
    root.fill(&WHITE)?;
    let root = root.titled(&chart.title, ("sans-serif", 24))?;
    let areas = root.split_evenly((1, chart.panels.len().max(1)));
    let top = y_top(chart);
    for (area, panel) in areas.iter().zip(&chart.panels) {
        let groups = panel.groups.len().max(1);
        let mut plot = ChartBuilder::on(area)
            .margin(15)
            .caption(&panel.title, ("sans-serif", 20))
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..groups as f64, 0.0..top)?;
        let labels = panel.groups.clone();
        plot.configure_mesh()
            .disable_x_mesh()
            .x_labels(groups * 2 + 1)
            .x_label_formatter(&|x| {
                // Labels at the groups' centres only.
                let k = x - 0.5;
                if (k - k.round()).abs() < 1e-9 && k >= 0.0 {
                    labels.get(k.round() as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .y_desc(&chart.y_label)
            .y_label_formatter(&|v| tick_label(*v, top))
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 17))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        let count = panel.series.len().max(1) as f64;
        let width = 0.8 / count;
        for (s, (label, values)) in panel.series.iter().enumerate() {
            let colour = COLOURS[s % COLOURS.len()];
            let bars = values.iter().enumerate().map(move |(g, v)| {
                let x0 = g as f64 + 0.1 + s as f64 * width;
                Rectangle::new([(x0, 0.0), (x0 + width * 0.9, *v)], colour.filled())
            });
            plot.draw_series(bars)?.label(label).legend(move |(x, y)| {
                Rectangle::new([(x, y - 6), (x + 16, y + 6)], colour.filled())
            });
            // Each bar's value above it, to two decimals (the ratios read as 0.71, 1.05).
            let font = ("sans-serif", 12)
                .into_font()
                .color(&RGBColor(40, 40, 40))
                .pos(Pos::new(HPos::Center, VPos::Bottom));
            plot.draw_series(values.iter().enumerate().map(|(g, v)| {
                let x = g as f64 + 0.1 + s as f64 * width + width * 0.45;
                EmptyElement::at((x, *v)) + Text::new(format!("{v:.2}"), (0, -3), font.clone())
            }))?;
        }
        if let Some((value, label)) = &chart.reference {
            let style = BLACK.stroke_width(1);
            plot.draw_series(DashedLineSeries::new(
                [(0.0, *value), (groups as f64, *value)],
                8,
                6,
                style,
            ))?
            .label(label)
            .legend(move |(x, y)| DashedPathElement::new(vec![(x, y), (x + 24, y)], 6, 4, style));
        }
        plot.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .margin(8)
            .legend_area_size(28)
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(160, 160, 160))
            .label_font(("sans-serif", 15))
            .draw()?;
    }
    root.present()
}

/// Renders the chart as PNG (`png`) or SVG at `path`.
pub fn render_bars(chart: &BarChart, png: bool, path: &Path) -> Result<(), String> {
    if png {
        let root = BitMapBackend::new(path, FIGURE_SIZE).into_drawing_area();
        draw_bars(&root, chart).map_err(|e| e.to_string())
    } else {
        let root = SVGBackend::new(path, FIGURE_SIZE).into_drawing_area();
        draw_bars(&root, chart).map_err(|e| e.to_string())
    }
}
