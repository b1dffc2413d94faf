//! Figures: panels of line series over one shared x axis, drawn as PNG and SVG with an embedded
//! font, and written as the CSV of the data behind them.

use std::io::Write;
use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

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

/// A horizontal reference line, such as the ISO 2631 level, drawn dashed.
#[derive(Clone, Debug, PartialEq)]
pub struct Threshold {
    /// Its height, in the panel's SI unit (as the series).
    pub value: f64,
    /// Legend text.
    pub label: String,
}

/// A labelled range of the y axis drawn shaded behind the lines (a comfort band of ISO 2631-1
/// Annex C). Bands may overlap; each is labelled at its lower edge, on the left.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    /// Its lower edge, in the panel's SI unit.
    pub lo: f64,
    /// Its upper edge (may be infinite).
    pub hi: f64,
    /// Its label.
    pub label: String,
}

/// One panel of a figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Caption (`(a) seat vertical displacement`).
    pub title: String,
    /// y-axis label with its unit.
    pub y_label: String,
    /// The lines, in SI units (as the CSV has them).
    pub series: Vec<Series>,
    /// Reference lines; one outside the data's range is left out rather than stretch the axis.
    pub thresholds: Vec<Threshold>,
    /// Shaded, labelled ranges behind the lines; they never stretch the axis.
    pub bands: Vec<Band>,
    /// Ranges of x shaded grey the panel's full height, with one legend entry: where
    /// something holds (a wheel in the air).
    pub spans: Vec<(f64, f64)>,
    /// The legend entry of the spans.
    pub span_label: String,
    /// Thin grey reference curves, each labelled at its right end and not in the legend (the
    /// ISO 8608 classes' lines under a road's PSD), in the panel's SI unit.
    pub guides: Vec<(Vec<(f64, f64)>, String)>,
    /// A logarithmic y axis (for magnitudes spanning decades).
    pub log_y: bool,
    /// The factor from the SI values to the unit drawn (1000 for mm, 180/π for degrees); the
    /// CSV keeps SI.
    pub scale: f64,
    /// The first series drawn wide and pale under the others, so that where two curves are
    /// equal both still show (two models side by side).
    pub underlay: bool,
    /// Each series as dots, unjoined (a cloud of designs, an x out of order).
    pub points: bool,
}

impl Panel {
    /// A panel of linear axes in SI units with no reference line.
    pub fn new(title: impl Into<String>, y_label: impl Into<String>, series: Vec<Series>) -> Self {
        Self {
            title: title.into(),
            y_label: y_label.into(),
            series,
            thresholds: Vec::new(),
            bands: Vec::new(),
            spans: Vec::new(),
            span_label: String::new(),
            guides: Vec::new(),
            log_y: false,
            scale: 1.0,
            underlay: false,
            points: false,
        }
    }
}

/// A second x axis along the top, a multiple of the first (distance `v·t` over time).
#[derive(Clone, Debug, PartialEq)]
pub struct SecondaryX {
    /// Its values per unit of the first axis (the speed, for metres over seconds).
    pub scale: f64,
    /// Its label with its unit.
    pub label: String,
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
    /// A second x axis along the top of every panel.
    pub x2: Option<SecondaryX>,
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

/// A tick label on a linear axis spanning `span`: as many decimals as a step of that axis
/// needs (a tenth of the span, one more digit), trailing zeros cut, no "-0". A tick computed as
/// `lo + k·step` that should be 0 reads `0`, not `-1.387e-17`.
pub fn tick_label(value: f64, span: f64) -> String {
    if !value.is_finite() {
        return value.to_string();
    }
    let step = if span.is_finite() && span > 0.0 {
        span / 10.0
    } else {
        value.abs().max(1e-300)
    };
    let decimals = (1 - step.log10().floor() as i32).clamp(0, 17) as usize;
    let text = format!("{value:.decimals$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    };
    if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".to_string()
    } else {
        text
    }
}

/// A tick label on a logarithmic axis: three significant digits, shortest form (0.002, 50,
/// 1e-5).
pub fn log_tick_label(value: f64) -> String {
    fullcar::Num(fullcar::significant(value, 3)).to_string()
}

/// The 1-2-5 points of a logarithmic axis from `lo` to `hi`, for its labels: plotters labels
/// only the decades, which leaves one or two labels on a short axis.
fn log_key_points(lo: f64, hi: f64) -> Vec<f64> {
    let mut points = Vec::new();
    if !(lo > 0.0 && hi > lo && lo.is_finite() && hi.is_finite()) {
        return points;
    }
    let decades = (hi / lo).log10();
    let mantissas: &[f64] = if decades > 6.0 {
        &[1.0]
    } else if decades > 2.5 {
        &[1.0, 3.0]
    } else {
        &[1.0, 2.0, 5.0]
    };
    let mut decade = 10f64.powi(lo.log10().floor() as i32);
    while decade <= hi {
        for m in mantissas {
            let v = m * decade;
            if v >= lo && v <= hi {
                points.push(fullcar::significant(v, 3));
            }
        }
        decade *= 10.0;
    }
    points
}

type DrawResult<T, DB> = Result<T, DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Fixed parts of a panel's chart, pixels.
const MARGIN: u32 = 12;
const CAPTION: u32 = 32;
const X_LABELS: u32 = 45;
const Y_LABELS: u32 = 80;
const LEGEND_FONT: u32 = 14;
/// plotters' legend: the sample line's area, the margin inside the box, the offset from the
/// plot's corner.
const LEGEND_SAMPLE: u32 = 30;
const LEGEND_MARGIN: u32 = 10;
const LEGEND_OFFSET: u32 = 5;
/// Room above the plot for a second x axis: its tick labels and its description.
const X2_ROOM: u32 = 34;

/// A corner of the plot for the legend.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Corner {
    /// Top right.
    UpperRight,
    /// Top left.
    UpperLeft,
    /// Bottom right.
    LowerRight,
    /// Bottom left.
    LowerLeft,
}

/// How a panel is laid out: its drawn y range and where its legend goes.
#[derive(Clone, Debug, PartialEq)]
pub struct PanelLayout {
    /// The y range drawn, in the drawn unit (`scale` applied).
    pub y: (f64, f64),
    /// The reference lines drawn (those inside the data's range).
    pub thresholds: Vec<Threshold>,
    /// The legend's corner and its box as fractions of the plot, `(x0, x1, y0, y1)` from the
    /// bottom left; none for a single series, which its axis label names.
    pub legend: Option<(Corner, (f64, f64, f64, f64))>,
}

/// The plot's size in pixels inside a panel area of `area` pixels.
fn plot_size(area: (u32, u32), figure: &Figure) -> (f64, f64) {
    let top = if figure.x2.is_some() { X2_ROOM } else { 0 };
    let w = area.0.saturating_sub(2 * MARGIN + Y_LABELS).max(1);
    let h = area
        .1
        .saturating_sub(2 * MARGIN + CAPTION + X_LABELS + top)
        .max(1);
    (w as f64, h as f64)
}

/// Where `v` falls between `lo` and `hi`, 0 to 1, on a linear or logarithmic axis.
fn fraction(v: f64, lo: f64, hi: f64, log: bool) -> f64 {
    if log {
        (v.max(f64::MIN_POSITIVE).ln() - lo.ln()) / (hi.ln() - lo.ln())
    } else {
        (v - lo) / (hi - lo)
    }
}

/// Whether the segment from `a` to `b` meets the rectangle `(x0, x1, y0, y1)` (Liang–Barsky).
fn segment_meets(a: (f64, f64), b: (f64, f64), r: (f64, f64, f64, f64)) -> bool {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - r.0),
        (dx, r.1 - a.0),
        (-dy, a.1 - r.2),
        (dy, r.3 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// The drawn y values of a panel's series: scaled, finite (positive on a log axis).
fn drawn_values(panel: &Panel) -> impl Iterator<Item = f64> + '_ {
    panel
        .series
        .iter()
        .flat_map(|s| s.y.iter().map(|y| y * panel.scale))
        .filter(move |y| y.is_finite() && (!panel.log_y || *y > 0.0))
}

/// Lays a panel out in a plot of `plot` pixels: the y range of its data (padded), its
/// reference lines that fall inside it, and a legend in the first corner that no line passes
/// through; if every corner is crossed, the range grows at the top to leave room above the data.
pub fn layout_panel(figure: &Figure, panel: &Panel, plot: (f64, f64)) -> PanelLayout {
    let (lo, hi) =
        drawn_values(panel).fold((f64::MAX, f64::MIN), |(lo, hi), y| (lo.min(y), hi.max(y)));
    let (mut lo, mut hi) = if lo > hi {
        if panel.log_y {
            (1e-3, 1.0)
        } else {
            (-1.0, 1.0)
        }
    } else if panel.log_y {
        (lo / 1.5, hi * 1.5)
    } else {
        let pad = if hi > lo {
            0.05 * (hi - lo)
        } else {
            lo.abs().max(1e-12) * 0.1
        };
        (lo - pad, hi + pad)
    };
    let thresholds: Vec<Threshold> = panel
        .thresholds
        .iter()
        .filter(|t| (lo..=hi).contains(&(t.value * panel.scale)))
        .cloned()
        .collect();
    let labels: Vec<&str> = panel
        .series
        .iter()
        .map(|s| s.label.as_str())
        .chain(thresholds.iter().map(|t| t.label.as_str()))
        .collect();
    if panel.series.len() < 2 && thresholds.is_empty() {
        return PanelLayout {
            y: (lo, hi),
            thresholds,
            legend: None,
        };
    }
    register_embedded_font();
    let font = ("sans-serif", LEGEND_FONT).into_font();
    let text_width = labels
        .iter()
        .map(|l| {
            font.box_size(l)
                .map_or(l.chars().count() as f64 * 8.5, |(w, _)| w as f64)
        })
        .fold(0.0, f64::max);
    let line = LEGEND_FONT as f64 * 1.35;
    // A tenth more than plotters draws, so that a line grazing the box counts as crossing it.
    let width = 1.1 * (text_width + (LEGEND_SAMPLE + 2 * LEGEND_MARGIN) as f64);
    let height = 1.1 * (labels.len() as f64 * line + (2 * LEGEND_MARGIN) as f64);
    let (fx, fy) = ((width / plot.0).min(1.0), (height / plot.1).min(1.0));
    let (ox, oy) = (LEGEND_OFFSET as f64 / plot.0, LEGEND_OFFSET as f64 / plot.1);
    let boxes = [
        (
            Corner::UpperRight,
            (1.0 - ox - fx, 1.0 - ox, 1.0 - oy - fy, 1.0 - oy),
        ),
        (Corner::UpperLeft, (ox, ox + fx, 1.0 - oy - fy, 1.0 - oy)),
        (Corner::LowerRight, (1.0 - ox - fx, 1.0 - ox, oy, oy + fy)),
        (Corner::LowerLeft, (ox, ox + fx, oy, oy + fy)),
    ];
    let x_lo = figure.x.first().copied().unwrap_or(0.0);
    let x_hi = figure.x.last().copied().unwrap_or(1.0).max(x_lo + 1e-12);
    let clear = |r: (f64, f64, f64, f64), lo: f64, hi: f64| {
        let at = |x: f64, y: f64| {
            (
                fraction(x, x_lo, x_hi, figure.log_x),
                fraction(y, lo, hi, panel.log_y),
            )
        };
        let lines = panel.series.iter().all(|s| {
            let points: Vec<(f64, f64)> = figure
                .x
                .iter()
                .zip(&s.y)
                .map(|(&x, &y)| (x, y * panel.scale))
                .filter(|(_, y)| y.is_finite() && (!panel.log_y || *y > 0.0))
                .map(|(x, y)| at(x, y))
                .collect();
            !points.windows(2).any(|w| segment_meets(w[0], w[1], r))
                && !points.first().is_some_and(|&p| segment_meets(p, p, r))
        });
        lines
            && thresholds.iter().all(|t| {
                let y = fraction(t.value * panel.scale, lo, hi, panel.log_y);
                !segment_meets((0.0, y), (1.0, y), r)
            })
    };
    if let Some((corner, r)) = boxes.iter().find(|(_, r)| clear(*r, lo, hi)) {
        return PanelLayout {
            y: (lo, hi),
            thresholds,
            legend: Some((*corner, *r)),
        };
    }
    // Room above the data: the top of the axis moves up until the data stay below the box.
    let room = 1.0 - fy - 2.0 * oy;
    if panel.log_y {
        hi = (lo.ln() + (hi.ln() - lo.ln()) / room.max(0.2)).exp();
    } else {
        hi = lo + (hi - lo) / room.max(0.2);
    }
    if !panel.log_y && lo > 0.0 && lo < 0.05 * hi {
        lo = 0.0f64.min(lo);
    }
    PanelLayout {
        y: (lo, hi),
        thresholds,
        legend: Some((Corner::UpperRight, boxes[0].1)),
    }
}

/// The panel areas of a figure under its title, as it is drawn.
fn panel_areas<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: &Figure,
) -> DrawResult<Vec<DrawingArea<DB, Shift>>, DB> {
    // A long title (a measured road in words) is set smaller until it fits the figure's width.
    let room = f64::from(root.dim_in_pixel().0.saturating_sub(40).max(1));
    let width = ("sans-serif", 28.0)
        .into_font()
        .box_size(&figure.title)
        .map_or(0.0, |(w, _)| f64::from(w));
    let size = if width > room {
        (28.0 * room / width).max(14.0)
    } else {
        28.0
    };
    let body = root.titled(
        &figure.title,
        ("sans-serif", size).into_font().color(&BLACK),
    )?;
    let grid = match figure.panels.len() {
        0 | 1 => (1, 1),
        2 => (2, 1),
        _ => (2, 2),
    };
    Ok(body.split_evenly(grid))
}

/// The layout of each panel of a figure drawn at [`FIGURE_SIZE`], as [`draw_figure`] makes it.
pub fn figure_layouts(figure: &Figure) -> Vec<PanelLayout> {
    register_embedded_font();
    let mut svg = String::new();
    let root = SVGBackend::with_string(&mut svg, FIGURE_SIZE).into_drawing_area();
    match panel_areas(&root, figure) {
        Ok(areas) => areas
            .iter()
            .zip(&figure.panels)
            .map(|(area, panel)| {
                layout_panel(figure, panel, plot_size(area.dim_in_pixel(), figure))
            })
            .collect(),
        Err(_) => Vec::new(),
    }
}

/// Draws a figure on any plotters backend.
pub fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: &Figure,
) -> DrawResult<(), DB> {
    register_embedded_font();
    root.fill(&WHITE)?;
    let areas = panel_areas(root, figure)?;
    let x_lo = figure.x.first().copied().unwrap_or(0.0);
    let x_hi = figure.x.last().copied().unwrap_or(1.0).max(x_lo + 1e-12);
    for (area, panel) in areas.iter().zip(&figure.panels) {
        let layout = layout_panel(figure, panel, plot_size(area.dim_in_pixel(), figure));
        let (y_lo, y_hi) = layout.y;
        // Each combination of axis kinds is its own coordinate type in plotters.
        let x_keys = log_key_points(x_lo, x_hi);
        let y_keys = log_key_points(y_lo, y_hi);
        match (figure.log_x, panel.log_y) {
            (false, false) => draw_panel(area, figure, panel, &layout, x_lo..x_hi, y_lo..y_hi)?,
            (true, false) => draw_panel(
                area,
                figure,
                panel,
                &layout,
                (x_lo..x_hi).log_scale().with_key_points(x_keys),
                y_lo..y_hi,
            )?,
            (false, true) => draw_panel(
                area,
                figure,
                panel,
                &layout,
                x_lo..x_hi,
                (y_lo..y_hi).log_scale().with_key_points(y_keys),
            )?,
            (true, true) => draw_panel(
                area,
                figure,
                panel,
                &layout,
                (x_lo..x_hi).log_scale().with_key_points(x_keys),
                (y_lo..y_hi).log_scale().with_key_points(y_keys),
            )?,
        }
    }
    root.present()
}

fn draw_panel<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    figure: &Figure,
    panel: &Panel,
    layout: &PanelLayout,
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
    let (y_lo, y_hi) = layout.y;
    let x_span = x_hi - x_lo;
    let y_span = y_hi - y_lo;
    let x_label = |v: &f64| {
        if figure.log_x {
            log_tick_label(*v)
        } else {
            tick_label(*v, x_span)
        }
    };
    let y_label = |v: &f64| {
        if panel.log_y {
            log_tick_label(*v)
        } else {
            tick_label(*v, y_span)
        }
    };
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS);
    if figure.x2.is_some() {
        // The caption drawn here, and room under it for the second axis's labels.
        let font = ("sans-serif", 20).into_font();
        let width = font.box_size(&panel.title).map_or(0, |(w, _)| w as i32);
        let centre = area.dim_in_pixel().0 as i32 / 2;
        area.draw(&Text::new(
            panel.title.clone(),
            (centre - width / 2, MARGIN as i32),
            font,
        ))?;
        builder.margin_top(MARGIN + CAPTION + X2_ROOM);
    } else {
        builder.caption(&panel.title, ("sans-serif", 20));
    }
    let mut chart = builder.build_cartesian_2d(x_spec, y_spec)?;
    chart
        .configure_mesh()
        .x_desc(&figure.x_label)
        .y_desc(&panel.y_label)
        .label_style(("sans-serif", 14))
        .x_label_formatter(&x_label)
        .y_label_formatter(&y_label)
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    // The bands, alternately tinted so that overlapping ones show as darker strips, each
    // labelled at its lower edge on the left.
    let tints = [RGBColor(255, 200, 120), RGBColor(120, 170, 255)];
    for (k, band) in panel.bands.iter().enumerate() {
        let (lo, hi) = (band.lo * panel.scale, (band.hi * panel.scale).min(y_hi));
        if lo >= y_hi || hi <= y_lo {
            continue;
        }
        let lo = lo.max(y_lo);
        chart.draw_series(std::iter::once(Rectangle::new(
            [(x_lo, lo), (x_hi, hi)],
            tints[k % 2].mix(0.16).filled(),
        )))?;
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(x_lo, lo), (x_hi, lo)],
            tints[k % 2].mix(0.9).stroke_width(1),
        )))?;
        let font = ("sans-serif", 13)
            .into_font()
            .color(&RGBColor(60, 60, 60))
            .pos(Pos::new(HPos::Left, VPos::Bottom));
        chart.draw_series(std::iter::once(
            EmptyElement::at((x_lo, lo)) + Text::new(band.label.clone(), (6, -3), font),
        ))?;
    }
    let grey = RGBColor(120, 120, 120).mix(0.15);
    for (k, &(from, to)) in panel.spans.iter().enumerate() {
        let drawn = chart.draw_series(std::iter::once(Rectangle::new(
            [(from.max(x_lo), y_lo), (to.min(x_hi), y_hi)],
            grey.filled(),
        )))?;
        if k == 0 && layout.legend.is_some() {
            drawn
                .label(&panel.span_label)
                .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 24, y + 6)], grey.filled()));
        }
    }
    let guide_style = RGBColor(140, 140, 140).stroke_width(1);
    for (points, label) in &panel.guides {
        let visible: Vec<(f64, f64)> = points
            .iter()
            .map(|&(x, y)| (x, y * panel.scale))
            .filter(|&(x, y)| x >= x_lo && x <= x_hi && y >= y_lo && y <= y_hi)
            .collect();
        let Some(&end) = visible.last() else {
            continue;
        };
        chart.draw_series(DashedLineSeries::new(visible, 6, 4, guide_style))?;
        let font = ("sans-serif", 14)
            .into_font()
            .color(&RGBColor(90, 90, 90))
            .pos(Pos::new(HPos::Right, VPos::Bottom));
        chart.draw_series(std::iter::once(
            EmptyElement::at(end) + Text::new(label.clone(), (-4, -2), font),
        ))?;
    }
    for (k, series) in panel.series.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let style = if panel.underlay && k == 0 {
            colour.mix(0.45).stroke_width(6)
        } else {
            colour.stroke_width(2)
        };
        let points = figure
            .x
            .iter()
            .copied()
            .zip(series.y.iter().map(|y| y * panel.scale));
        // Each line its own dash as well as its colour, so that lines lying on each other
        // (and a print in grey) are still told apart: solid, dashed, dotted, long dashes.
        let dash = match (panel.underlay, k % 4) {
            (true, _) | (false, 0) => None,
            (false, 1) => Some((10, 6)),
            (false, 2) => Some((3, 4)),
            _ => Some((18, 5)),
        };
        if panel.points {
            let dots = points
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .map(move |p| Circle::new(p, 4, colour.filled()));
            let drawn = chart.draw_series(dots)?;
            if layout.legend.is_some() {
                drawn
                    .label(&series.label)
                    .legend(move |(x, y)| Circle::new((x + 12, y), 4, colour.filled()));
            }
            continue;
        }
        // A value that cannot be drawn (not finite, or not positive on a log axis) breaks
        // the line rather than pulling it to the axis' edge.
        let drawable = |y: f64| y.is_finite() && (!panel.log_y || y > 0.0);
        let mut segments: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for (x, y) in points {
            if x.is_finite() && drawable(y) {
                if let Some(last) = segments.last_mut() {
                    last.push((x, y));
                }
            } else if segments.last().is_some_and(|s| !s.is_empty()) {
                segments.push(Vec::new());
            }
        }
        segments.retain(|s| !s.is_empty());
        for (n, segment) in segments.into_iter().enumerate() {
            let drawn = match dash {
                None => chart.draw_series(LineSeries::new(segment, style))?,
                Some((size, gap)) => {
                    chart.draw_series(DashedLineSeries::new(segment, size, gap, style))?
                }
            };
            if n == 0 && layout.legend.is_some() {
                drawn.label(&series.label).legend(move |(x, y)| {
                    let (size, gap) = dash.unwrap_or((24, 0));
                    DashedPathElement::new(vec![(x, y), (x + 24, y)], size, gap, style)
                });
            }
        }
    }
    for threshold in &layout.thresholds {
        let style = BLACK.stroke_width(1);
        let y = threshold.value * panel.scale;
        let drawn =
            chart.draw_series(DashedLineSeries::new([(x_lo, y), (x_hi, y)], 8, 6, style))?;
        if layout.legend.is_some() {
            // Dashed in the legend as in the plot.
            drawn.label(&threshold.label).legend(move |(x, y)| {
                DashedPathElement::new(vec![(x, y), (x + 24, y)], 6, 4, style)
            });
        }
    }
    if let Some((corner, _)) = layout.legend {
        chart
            .configure_series_labels()
            .position(match corner {
                Corner::UpperRight => SeriesLabelPosition::UpperRight,
                Corner::UpperLeft => SeriesLabelPosition::UpperLeft,
                Corner::LowerRight => SeriesLabelPosition::LowerRight,
                Corner::LowerLeft => SeriesLabelPosition::LowerLeft,
            })
            .margin(LEGEND_MARGIN)
            .legend_area_size(LEGEND_SAMPLE)
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(160, 160, 160))
            .label_font(("sans-serif", LEGEND_FONT))
            .draw()?;
    }
    if let Some(x2) = &figure.x2 {
        // The same axis in the other unit along the top (distance over time): ticks at round
        // values of it, placed through the chart's own mapping, and its description above them.
        let (a, b) = (x_lo * x2.scale, x_hi * x2.scale);
        let span = b - a;
        let raw = span / 6.0;
        let magnitude = 10f64.powi(raw.log10().floor() as i32);
        let step = [1.0, 2.0, 2.5, 5.0, 10.0]
            .iter()
            .map(|m| m * magnitude)
            .find(|s| *s >= raw)
            .unwrap_or(10.0 * magnitude);
        let base = area.get_base_pixel();
        let font = ("sans-serif", 14).into_font();
        let mut value = (a / step).ceil() * step;
        while value <= b + 1e-9 * span {
            let (px, py) = chart.backend_coord(&(value / x2.scale, y_hi));
            let (px, py) = (px - base.0, py - base.1);
            area.draw(&PathElement::new(
                vec![(px, py), (px, py - 5)],
                BLACK.stroke_width(1),
            ))?;
            let text = tick_label(value, span);
            let width = font.box_size(&text).map_or(0, |(w, _)| w as i32);
            area.draw(&Text::new(text, (px - width / 2, py - 20), font.clone()))?;
            value += step;
        }
        let (left, top) = chart.backend_coord(&(x_lo, y_hi));
        let (right, _) = chart.backend_coord(&(x_hi, y_hi));
        let desc = ("sans-serif", 14).into_font();
        let width = desc.box_size(&x2.label).map_or(0, |(w, _)| w as i32);
        area.draw(&Text::new(
            x2.label.clone(),
            ((left + right) / 2 - base.0 - width / 2, top - base.1 - 36),
            desc,
        ))?;
    }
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
    save_drawing(outputs, slot, |png, path| {
        if png {
            render_png(figure, path)
        } else {
            render_svg(figure, path)
        }
    })
}

/// Renders a drawing into an output, `render(png, temporary path)` drawing PNG or SVG by the
/// extension the output was asked with.
pub fn save_drawing(
    outputs: &mut super::OutputFiles,
    slot: super::Slot,
    render: impl Fn(bool, &Path) -> Result<(), String>,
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
        render(png, temporary).map_err(std::io::Error::other)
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
            thresholds: vec![Threshold {
                value: 0.49,
                label: "level".into(),
            }],
            bands: Vec::new(),
            spans: Vec::new(),
            span_label: String::new(),
            guides: Vec::new(),
            log_y: n == 4,
            scale: 1.0,
            underlay: false,
            points: false,
        };
        Figure {
            name: "test".into(),
            title: "A TITLE IN DARK INK".into(),
            x_label: "t (s)".into(),
            x_column: "t".into(),
            panels: (1..=4).map(panel).collect(),
            x,
            log_x: false,
            x2: None,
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
    fn tick_labels_have_the_decimals_of_their_step() {
        assert_eq!(tick_label(5.0, 20.0), "5");
        assert_eq!(tick_label(-0.0, 1.0), "0");
        assert_eq!(tick_label(0.30000000000000004, 1.0), "0.3");
        assert_eq!(tick_label(-0.015, 0.1), "-0.015");
        assert_eq!(tick_label(12500.0, 40000.0), "12500");
        assert_eq!(tick_label(-1.3877787807814457e-17, 0.28), "0");
        assert_eq!(
            log_key_points(0.1, 30.0),
            [0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0]
        );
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
