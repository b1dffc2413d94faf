//! Figures: panels of line series over one shared x axis, drawn as PNG and SVG with an embedded
//! font, and written as the CSV of the data behind them.

use std::io::Write;
use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

/// One line of a panel.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text (`m_c = 500 kg`).
    pub label: String,
    /// Column name in the figure's CSV (`r_dz_500kg`).
    pub column: String,
    /// Values, one per x.
    pub y: Vec<f64>,
}

/// A horizontal reference line, such as the ISO 2631 level.
#[derive(Clone, Debug, PartialEq)]
pub struct Threshold {
    /// Its height, in the panel's unit.
    pub value: f64,
    /// Legend text.
    pub label: String,
}

/// One panel of a figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Caption (`(a) seat vertical displacement`).
    pub title: String,
    /// y-axis label with its unit.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// An optional reference line.
    pub threshold: Option<Threshold>,
    /// A logarithmic y axis (for magnitudes spanning decades).
    pub log_y: bool,
}

/// A figure: a title, up to four panels in a 2 × 2 grid, one shared x axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// File stem (`fig3`).
    pub name: String,
    /// Title drawn above the panels.
    pub title: String,
    /// x-axis label with its unit.
    pub x_label: String,
    /// Name of the x column in the CSV.
    pub x_column: String,
    /// The shared x values.
    pub x: Vec<f64>,
    /// The panels: one fills the figure, two are stacked, three or four make a 2 × 2 grid.
    pub panels: Vec<Panel>,
    /// A logarithmic x axis (for frequencies).
    pub log_x: bool,
}

/// Size of the rendered figures, pixels.
pub const FIGURE_SIZE: (u32, u32) = (1400, 1000);

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// Registers the embedded DejaVu Sans as plotters' "sans-serif", once: a fresh machine has no
/// system fonts, and plotters needs one to measure and draw text.
pub fn register_embedded_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font shipped by the `dejavu` crate.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

/// Tick labels without float noise: 10 significant digits, shortest form, no "-0".
fn tick(value: &f64) -> String {
    if *value == 0.0 || !value.is_finite() {
        return "0".to_string();
    }
    let digits = 9 - value.abs().log10().floor() as i32;
    let scale = 10f64.powi(digits.clamp(-300, 300));
    let rounded = (value * scale).round() / scale;
    if rounded == 0.0 {
        "0".to_string()
    } else {
        rounded.to_string()
    }
}

type DrawResult<T, DB> = Result<T, DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// The y range of a panel with 5 % padding, never empty.
fn y_range(panel: &Panel) -> (f64, f64) {
    let values = panel
        .series
        .iter()
        .flat_map(|s| s.y.iter().copied())
        .chain(panel.threshold.as_ref().map(|t| t.value))
        .filter(|y| y.is_finite());
    let (lo, hi) = values.fold((f64::MAX, f64::MIN), |(lo, hi), y| (lo.min(y), hi.max(y)));
    if lo > hi {
        return (-1.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        lo.abs().max(1e-12) * 0.1
    };
    (lo - pad, hi + pad)
}

/// Draws a figure on any plotters backend.
pub fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: &Figure,
) -> DrawResult<(), DB> {
    register_embedded_font();
    root.fill(&WHITE)?;
    let body = root.titled(&figure.title, ("sans-serif", 28).into_font().color(&BLACK))?;
    let grid = match figure.panels.len() {
        0 | 1 => (1, 1),
        2 => (2, 1),
        _ => (2, 2),
    };
    let areas = body.split_evenly(grid);
    let x_lo = figure.x.first().copied().unwrap_or(0.0);
    let x_hi = figure.x.last().copied().unwrap_or(1.0).max(x_lo + 1e-12);
    for (area, panel) in areas.iter().zip(&figure.panels) {
        let (y_lo, y_hi) = y_range(panel);
        // Each combination of axis kinds is its own coordinate type in plotters.
        match (figure.log_x, panel.log_y) {
            (false, false) => draw_panel(area, figure, panel, x_lo..x_hi, y_lo..y_hi)?,
            (true, false) => draw_panel(area, figure, panel, (x_lo..x_hi).log_scale(), y_lo..y_hi)?,
            (false, true) => {
                let (lo, hi) = positive_range(panel);
                draw_panel(area, figure, panel, x_lo..x_hi, (lo..hi).log_scale())?
            }
            (true, true) => {
                let (lo, hi) = positive_range(panel);
                draw_panel(
                    area,
                    figure,
                    panel,
                    (x_lo..x_hi).log_scale(),
                    (lo..hi).log_scale(),
                )?
            }
        }
    }
    root.present()
}

/// The range of the positive values of a panel, a little wider, for a logarithmic axis.
fn positive_range(panel: &Panel) -> (f64, f64) {
    let (lo, hi) = panel
        .series
        .iter()
        .flat_map(|s| s.y.iter().copied())
        .filter(|y| y.is_finite() && *y > 0.0)
        .fold((f64::MAX, f64::MIN), |(lo, hi), y| (lo.min(y), hi.max(y)));
    if lo > hi {
        (1e-3, 1.0)
    } else {
        (lo / 1.5, hi * 1.5)
    }
}

fn draw_panel<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    figure: &Figure,
    panel: &Panel,
    x_spec: X,
    y_spec: Y,
) -> DrawResult<(), DB>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let x_lo = figure.x.first().copied().unwrap_or(0.0);
    let x_hi = figure.x.last().copied().unwrap_or(1.0);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(x_spec, y_spec)?;
    chart
        .configure_mesh()
        .x_desc(&figure.x_label)
        .y_desc(&panel.y_label)
        .label_style(("sans-serif", 14))
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for (k, series) in panel.series.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let points = figure.x.iter().copied().zip(series.y.iter().copied());
        chart
            .draw_series(LineSeries::new(points, colour.stroke_width(2)))?
            .label(&series.label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(2))
            });
    }
    if let Some(threshold) = &panel.threshold {
        let style = BLACK.stroke_width(1);
        chart
            .draw_series(DashedLineSeries::new(
                [(x_lo, threshold.value), (x_hi, threshold.value)],
                8,
                6,
                style,
            ))?
            .label(&threshold.label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .label_font(("sans-serif", 14))
        .draw()?;
    Ok(())
}

/// Renders the figure as PNG at `path`.
pub fn render_png(figure: &Figure, path: &Path) -> Result<(), String> {
    let root = BitMapBackend::new(path, FIGURE_SIZE).into_drawing_area();
    draw_figure(&root, figure).map_err(|e| e.to_string())
}

/// Renders the figure as SVG at `path`.
pub fn render_svg(figure: &Figure, path: &Path) -> Result<(), String> {
    let root = SVGBackend::new(path, FIGURE_SIZE).into_drawing_area();
    draw_figure(&root, figure).map_err(|e| e.to_string())
}

/// Renders the figure into an output as PNG or SVG (by the extension it was asked with).
pub fn save_figure(
    figure: &Figure,
    outputs: &mut super::OutputFiles,
    slot: super::Slot,
) -> Result<(), super::OutputError> {
    let path = outputs.shown(slot).to_path_buf();
    let extension = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    if extension != "png" && extension != "svg" {
        return Err(super::OutputError {
            path,
            source: std::io::Error::other("a figure file must end in .png or .svg"),
        });
    }
    let png = extension == "png";
    outputs.write_path(slot, &format!(".{extension}"), |temporary| {
        let drawn = if png {
            render_png(figure, temporary)
        } else {
            render_svg(figure, temporary)
        };
        drawn.map_err(std::io::Error::other)
    })
}

/// Writes the data behind the figure: the x column, then every series of every panel.
pub fn write_figure_csv(out: &mut dyn Write, figure: &Figure) -> std::io::Result<()> {
    let mut writer = csv::Writer::from_writer(out);
    let columns: Vec<&Series> = figure.panels.iter().flat_map(|p| &p.series).collect();
    let mut header = vec![figure.x_column.as_str()];
    header.extend(columns.iter().map(|s| s.column.as_str()));
    writer.write_record(&header)?;
    let mut row = Vec::with_capacity(header.len());
    for (k, x) in figure.x.iter().enumerate() {
        row.clear();
        row.push(*x);
        row.extend(columns.iter().map(|s| s.y[k]));
        writer
            .serialize(row.as_slice())
            .map_err(std::io::Error::other)?;
    }
    writer.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Figure {
        let x: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
        let panel = |n: usize| Panel {
            title: format!("({n}) panel"),
            y_label: "y (m)".into(),
            series: vec![Series {
                label: "sine".into(),
                column: format!("y{n}"),
                y: x.iter().map(|v| (v * n as f64).sin()).collect(),
            }],
            threshold: Some(Threshold {
                value: 0.49,
                label: "level".into(),
            }),
            log_y: n == 4,
        };
        Figure {
            name: "test".into(),
            title: "A TITLE IN DARK INK".into(),
            x_label: "t (s)".into(),
            x_column: "t".into(),
            panels: (1..=4).map(panel).collect(),
            x,
            log_x: false,
        }
    }

    #[test]
    fn text_is_drawn_with_the_embedded_font_and_no_system_fonts() {
        // Only the title is drawn in the top strip; if no font were found, plotters would fail
        // or the strip would stay white.
        let (width, height) = (600u32, 400u32);
        let mut buffer = vec![0u8; (width * height * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buffer, (width, height)).into_drawing_area();
            draw_figure(&root, &sample()).expect("drawing with the embedded font");
        }
        let strip = &buffer[..(width * 30 * 3) as usize];
        let dark = strip
            .chunks(3)
            .filter(|p| p.iter().all(|&c| c < 100))
            .count();
        assert!(
            dark > 200,
            "only {dark} dark pixels where the title should be"
        );
    }

    #[test]
    fn tick_labels_have_no_float_noise() {
        assert_eq!(tick(&5.0), "5");
        assert_eq!(tick(&-0.0), "0");
        assert_eq!(tick(&0.30000000000000004), "0.3");
        assert_eq!(tick(&-0.015), "-0.015");
        assert_eq!(tick(&12500.0), "12500");
    }

    #[test]
    fn the_csv_has_the_x_column_and_every_series() {
        let mut out = Vec::new();
        write_figure_csv(&mut out, &sample()).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert_eq!(text.lines().next().unwrap(), "t,y1,y2,y3,y4");
        assert_eq!(text.lines().count(), 51);
    }
}
