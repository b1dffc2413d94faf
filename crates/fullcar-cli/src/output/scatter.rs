//! A scatter of designs in the plane of two metrics, as the comfort–road-holding front is
//! drawn: every design of the grid as a dot, the front as a line through its designs, one
//! design (the paper's car) as a star.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::figure::{FIGURE_SIZE, register_embedded_font, tick_label};

/// How a group of points is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marker {
    /// Small pale dots: the designs behind the front.
    Dot,
    /// Pale crosses: designs that break a constraint.
    Cross,
    /// Points joined by a line, in the order given: the front.
    Line,
    /// A large triangle: the design to compare against.
    Triangle,
}

/// Points drawn one way, with their legend text.
#[derive(Clone, Debug, PartialEq)]
pub struct Group {
    /// Legend text.
    pub label: String,
    /// `(x, y)`, in the drawn units.
    pub points: Vec<(f64, f64)>,
    /// How.
    pub marker: Marker,
    /// A label beside each point (empty: none).
    pub labels: Vec<String>,
}

/// A scatter plot.
#[derive(Clone, Debug, PartialEq)]
pub struct Scatter {
    /// Title above the plot.
    pub title: String,
    /// x-axis label with its unit.
    pub x_label: String,
    /// y-axis label with its unit.
    pub y_label: String,
    /// The groups, drawn in order (later ones on top).
    pub groups: Vec<Group>,
}

/// The range of the finite values, padded by `pad` of the span below and `top` above.
fn range(values: impl Iterator<Item = f64>, pad: f64, top: f64) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if lo > hi {
        return (0.0, 1.0);
    }
    let span = if hi > lo {
        hi - lo
    } else {
        lo.abs().max(1e-12) * 0.1
    };
    (lo - pad * span, hi + top * span)
}

/// The x and y ranges drawn: the data padded, and room at the top for the legend in the upper
/// right corner (the front runs along the lower left; the room keeps the dots above it clear).
pub fn ranges(scatter: &Scatter) -> ((f64, f64), (f64, f64)) {
    let points = || scatter.groups.iter().flat_map(|g| g.points.iter());
    (
        range(points().map(|p| p.0), 0.05, 0.05),
        range(points().map(|p| p.1), 0.05, 0.35),
    )
}

/// Draws the scatter on any plotters backend.
pub fn draw_scatter<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    scatter: &Scatter,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    register_embedded_font();
    root.fill(&WHITE)?;
    let ((x0, x1), (y0, y1)) = ranges(scatter);
    let (x_span, y_span) = (x1 - x0, y1 - y0);
    let mut chart = ChartBuilder::on(root)
        .margin(20)
        .caption(&scatter.title, ("sans-serif", 24))
        .x_label_area_size(55)
        .y_label_area_size(90)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(&scatter.x_label)
        .y_desc(&scatter.y_label)
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .x_label_formatter(&|v| tick_label(*v, x_span))
        .y_label_formatter(&|v| tick_label(*v, y_span))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    let grey = RGBColor(150, 150, 150);
    let blue = RGBColor(31, 119, 180);
    let red = RGBColor(214, 39, 40);
    for group in &scatter.groups {
        let points = group.points.iter().copied();
        match group.marker {
            Marker::Dot => {
                let style = grey.mix(0.6).filled();
                chart
                    .draw_series(points.map(|p| Circle::new(p, 3, style)))?
                    .label(&group.label)
                    .legend(move |(x, y)| Circle::new((x + 12, y), 3, style));
            }
            Marker::Cross => {
                let style = red.mix(0.35).stroke_width(1);
                chart
                    .draw_series(points.map(|p| Cross::new(p, 4, style)))?
                    .label(&group.label)
                    .legend(move |(x, y)| Cross::new((x + 12, y), 4, style));
            }
            Marker::Line => {
                let style = blue.stroke_width(3);
                chart.draw_series(LineSeries::new(points.clone(), style))?;
                // Each labelled point numbered beside it, its label listed by number in the
                // lower right corner (labels beside crowded points would overlap).
                let labelled: Vec<(usize, (f64, f64), &String)> = group
                    .points
                    .iter()
                    .zip(&group.labels)
                    .filter(|(_, text)| !text.is_empty())
                    .enumerate()
                    .map(|(i, (&p, text))| (i + 1, p, text))
                    .collect();
                let number = ("sans-serif", 14)
                    .into_font()
                    .color(&blue)
                    .pos(Pos::new(HPos::Right, VPos::Bottom));
                chart.draw_series(labelled.iter().map(|&(i, p, _)| {
                    EmptyElement::at(p) + Text::new(format!("{i}"), (-6, -6), number.clone())
                }))?;
                let listed = ("sans-serif", 14)
                    .into_font()
                    .color(&RGBColor(40, 40, 40))
                    .pos(Pos::new(HPos::Right, VPos::Bottom));
                let count = labelled.len() as i32;
                chart.draw_series(labelled.iter().map(|&(i, _, text)| {
                    EmptyElement::at((x1, y0))
                        + Text::new(
                            format!("{i}: {text}"),
                            (-12, -10 - 18 * (count - i as i32)),
                            listed.clone(),
                        )
                }))?;
                chart
                    .draw_series(points.map(|p| Circle::new(p, 5, blue.filled())))?
                    .label(&group.label)
                    .legend(move |(x, y)| {
                        EmptyElement::at((x, y))
                            + PathElement::new(vec![(0, 0), (24, 0)], style)
                            + Circle::new((12, 0), 5, blue.filled())
                    });
            }
            Marker::Triangle => {
                let style = red.filled();
                chart
                    .draw_series(points.map(|p| TriangleMarker::new(p, 11, style)))?
                    .label(&group.label)
                    .legend(move |(x, y)| TriangleMarker::new((x + 12, y), 8, style));
            }
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .margin(10)
        .legend_area_size(30)
        .background_style(WHITE.mix(0.9))
        .border_style(RGBColor(160, 160, 160))
        .label_font(("sans-serif", 16))
        .draw()?;
    root.present()
}

/// Renders the scatter as PNG (`png`) or SVG at `path`.
pub fn render_scatter(scatter: &Scatter, png: bool, path: &Path) -> Result<(), String> {
    if png {
        let root = BitMapBackend::new(path, FIGURE_SIZE).into_drawing_area();
        draw_scatter(&root, scatter).map_err(|e| e.to_string())
    } else {
        let root = SVGBackend::new(path, FIGURE_SIZE).into_drawing_area();
        draw_scatter(&root, scatter).map_err(|e| e.to_string())
    }
}
