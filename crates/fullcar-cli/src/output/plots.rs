//! Figures of any table of columns the tool writes: `fullcar plot FILE.csv`, and `sweep
//! --plot`. Each column is drawn in the unit an engineer reads (mm, °, kN where they fit), the
//! unit named from the core's table of column units.

use fullcar::analysis::column_unit;

use super::{Figure, Panel, Series};

/// A CSV table as columns of numbers (`NaN` where a cell is not a number).
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// The column names, in order.
    pub header: Vec<String>,
    /// The columns, each as long as the table.
    pub columns: Vec<Vec<f64>>,
    /// Per column: every cell is a number (`NaN` and `inf` count).
    pub numeric: Vec<bool>,
}

/// Why a table cannot be drawn as asked: each names the bad value and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    #[error("{0}")]
    Format(String),
    #[error("no column `{name}`: the columns are {columns}")]
    NoColumn { name: String, columns: String },
    #[error("column `{name}` holds text, not numbers: the numeric columns are {columns}")]
    NotNumeric { name: String, columns: String },
    #[error("{panels} panels asked for: a figure holds at most 4 (one per --y)")]
    TooManyPanels { panels: usize },
    #[error("{series} series in one panel: at most {MAX_SERIES} (split them over several --y)")]
    TooManySeries { series: usize },
    #[error("the table has no rows to draw")]
    Empty,
}

/// The most series one panel draws, so that its legend stays readable.
pub const MAX_SERIES: usize = 8;

impl Table {
    /// Reads a CSV with a header row.
    pub fn from_csv(text: &str) -> Result<Self, PlotError> {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .from_reader(text.as_bytes());
        let header: Vec<String> = reader
            .headers()
            .map_err(|e| PlotError::Format(format!("not a CSV table: {e}")))?
            .iter()
            .map(|h| h.trim().to_string())
            .collect();
        if header.is_empty() || header.iter().all(String::is_empty) {
            return Err(PlotError::Format("not a CSV table: no header row".into()));
        }
        let mut columns = vec![Vec::new(); header.len()];
        let mut numeric = vec![true; header.len()];
        for (line, record) in reader.records().enumerate() {
            let record = record
                .map_err(|e| PlotError::Format(format!("line {}: not a CSV row: {e}", line + 2)))?;
            for (k, column) in columns.iter_mut().enumerate() {
                let cell = record.get(k).unwrap_or("").trim();
                let value = cell.parse::<f64>().unwrap_or_else(|_| {
                    numeric[k] = false;
                    f64::NAN
                });
                column.push(value);
            }
        }
        if columns[0].is_empty() {
            return Err(PlotError::Empty);
        }
        Ok(Self {
            header,
            columns,
            numeric,
        })
    }

    fn index(&self, name: &str) -> Result<usize, PlotError> {
        let k = self
            .header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| PlotError::NoColumn {
                name: fullcar::excerpt(name),
                columns: listing(self.header.iter()),
            })?;
        if self.numeric[k] {
            Ok(k)
        } else {
            Err(PlotError::NotNumeric {
                name: name.to_string(),
                columns: listing(
                    self.header
                        .iter()
                        .zip(&self.numeric)
                        .filter(|(_, n)| **n)
                        .map(|(h, _)| h),
                ),
            })
        }
    }

    /// The first numeric column, and the first after it: what is drawn when nothing is named.
    fn defaults(&self) -> (Option<usize>, Option<usize>) {
        let mut numeric = (0..self.header.len()).filter(|&k| self.numeric[k]);
        (numeric.next(), numeric.next())
    }
}

/// Names for a message: the first dozen, then how many more.
fn listing<'a>(names: impl Iterator<Item = &'a String>) -> String {
    let names: Vec<&String> = names.collect();
    let shown: Vec<String> = names.iter().take(12).map(|n| format!("`{n}`")).collect();
    match names.len() {
        0 => "none".into(),
        n if n > 12 => format!("{} and {} more", shown.join(", "), n - 12),
        _ => shown.join(", "),
    }
}

/// How a quantity in `unit` is shown when its largest magnitude is `largest`: the factor the
/// SI value is multiplied by, and the unit shown. Metres below a metre are millimetres,
/// radians are degrees, newtons from a kilonewton are kilonewtons; the rest stays SI.
pub fn engineering(unit: &str, largest: f64) -> (f64, String) {
    let degrees = 180.0 / std::f64::consts::PI;
    match unit {
        "m" if largest < 1.0 => (1000.0, "mm".into()),
        "m/s" if largest < 0.1 => (1000.0, "mm/s".into()),
        "rad" => (degrees, "°".into()),
        "rad/s" => (degrees, "°/s".into()),
        "rad/s²" => (degrees, "°/s²".into()),
        "N" if largest >= 1000.0 => (1e-3, "kN".into()),
        other => (1.0, other.to_string()),
    }
}

/// The largest finite magnitude of some columns.
fn largest(columns: &[&[f64]]) -> f64 {
    columns
        .iter()
        .flat_map(|c| c.iter())
        .filter(|v| v.is_finite())
        .fold(0.0, |m, v| m.max(v.abs()))
}

/// What to draw: the x column, the panels (each a list of columns), and the axes.
#[derive(Clone, Debug, Default)]
pub struct PlotRequest {
    /// The x column [default: the first numeric column].
    pub x: Option<String>,
    /// One list of columns per panel [default: the numeric column after x].
    pub panels: Vec<Vec<String>>,
    /// Logarithmic axes.
    pub log_x: bool,
    pub log_y: bool,
    /// The figure's title.
    pub title: String,
    /// The panels' titles [default: their columns].
    pub titles: Vec<String>,
    /// Dots instead of lines (also when x is not in order, as in a front's designs).
    pub points: bool,
}

/// The figure of `table` as `request` asks: one shared x, up to four panels, each series in
/// the engineering unit of its column; rows whose x is not a finite number are left out.
pub fn table_figure(table: &Table, request: &PlotRequest) -> Result<Figure, PlotError> {
    // A table with one numeric column (the matrices' long form) is drawn against its row
    // number when no x is named.
    let (first, second) = table.defaults();
    let with_rows;
    let (table, x) = match (&request.x, first, second) {
        (Some(name), ..) => (table, table.index(name)?),
        (None, Some(_), None) => {
            let mut t = table.clone();
            t.header.insert(0, "row".into());
            t.columns
                .insert(0, (1..=table.columns[0].len()).map(|r| r as f64).collect());
            t.numeric.insert(0, true);
            with_rows = t;
            (&with_rows, 0)
        }
        (None, Some(first), _) => (table, first),
        (None, None, _) => {
            return Err(PlotError::NotNumeric {
                name: table.header[0].clone(),
                columns: "none".into(),
            });
        }
    };
    let panels: Vec<Vec<usize>> = if request.panels.is_empty() {
        let y = (0..table.header.len())
            .find(|&k| k != x && table.numeric[k])
            .ok_or(PlotError::NoColumn {
                name: "(a numeric column besides x)".into(),
                columns: listing(table.header.iter()),
            })?;
        vec![vec![y]]
    } else {
        request
            .panels
            .iter()
            .map(|names| names.iter().map(|n| table.index(n)).collect())
            .collect::<Result<_, _>>()?
    };
    if panels.len() > 4 {
        return Err(PlotError::TooManyPanels {
            panels: panels.len(),
        });
    }
    if let Some(p) = panels.iter().find(|p| p.len() > MAX_SERIES) {
        return Err(PlotError::TooManySeries { series: p.len() });
    }
    let keep: Vec<usize> = (0..table.columns[x].len())
        .filter(|&r| table.columns[x][r].is_finite())
        .collect();
    if keep.is_empty() {
        return Err(PlotError::Empty);
    }
    let pick = |k: usize| -> Vec<f64> { keep.iter().map(|&r| table.columns[k][r]).collect() };
    let xs = pick(x);
    let ordered = xs.windows(2).all(|w| w[0] <= w[1]) || xs.windows(2).all(|w| w[0] >= w[1]);
    let points = request.points || !ordered;
    let x_name = &table.header[x];
    let x_unit = column_unit(x_name).unwrap_or("");
    let panels = panels
        .iter()
        .enumerate()
        .map(|(i, columns)| {
            let data: Vec<Vec<f64>> = columns.iter().map(|&k| pick(k)).collect();
            let units: Vec<&str> = columns
                .iter()
                .map(|&k| column_unit(&table.header[k]).unwrap_or(""))
                .collect();
            // One unit per panel when its columns share it; else SI, named per column.
            let shared = units.iter().all(|u| *u == units[0]);
            let slices: Vec<&[f64]> = data.iter().map(Vec::as_slice).collect();
            let (scale, unit) = if shared {
                engineering(units[0], largest(&slices))
            } else {
                (1.0, String::new())
            };
            let names: Vec<&str> = columns.iter().map(|&k| table.header[k].as_str()).collect();
            // The columns by name while that fits along the axis; the legend names them too.
            let joined = names.join(", ");
            let what = if joined.chars().count() > 40 {
                "value"
            } else {
                joined.as_str()
            };
            let y_label = match (shared, unit.as_str()) {
                (true, "" | "1") => what.to_string(),
                (true, unit) => format!("{what} ({unit})"),
                (false, _) => format!("{what} (SI)"),
            };
            let letter = (b'a' + i as u8) as char;
            Panel {
                scale,
                points,
                log_y: request.log_y,
                ..Panel::new(
                    format!(
                        "({letter}) {}",
                        request
                            .titles
                            .get(i)
                            .cloned()
                            .unwrap_or_else(|| names.join(", "))
                    ),
                    y_label,
                    columns
                        .iter()
                        .zip(data)
                        .zip(&units)
                        .map(|((&k, y), u)| Series {
                            label: match (shared, *u) {
                                (false, u) if !u.is_empty() && u != "1" => {
                                    format!("{} ({u})", table.header[k])
                                }
                                _ => table.header[k].clone(),
                            },
                            column: table.header[k].clone(),
                            y,
                        })
                        .collect(),
                )
            }
        })
        .collect();
    let x_label = match x_unit {
        "" | "1" => x_name.clone(),
        unit => format!("{x_name} ({unit})"),
    };
    Ok(Figure {
        name: "plot".into(),
        title: request.title.clone(),
        x_label,
        x_column: x_name.clone(),
        x: xs,
        panels,
        log_x: request.log_x,
        x2: None,
    })
}

/// The panels a sweep's figure draws, of the columns the sweep wrote (each `_mean` over
/// seeds), with their titles: the seat's peaks, the body's, then comfort or road holding.
pub fn sweep_panels(header: &[String]) -> (Vec<String>, Vec<Vec<String>>) {
    let mean = header.iter().any(|h| h.ends_with("_mean"));
    let name = |base: &str| {
        if mean {
            format!("{base}_mean")
        } else {
            base.to_string()
        }
    };
    let wanted: [(&str, &[&str]); 8] = [
        (
            "passenger: peak displacements",
            &["max_abs_r_dz", "max_abs_r_dy"],
        ),
        (
            "passenger: peak accelerations",
            &["max_abs_r_dz_ddot", "max_abs_r_dy_ddot"],
        ),
        (
            "body and wheels: peak vertical displacements",
            &["max_abs_r_cz", "max_abs_r_w1z", "max_abs_r_w3z"],
        ),
        (
            "seat comfort: ISO 2631-1 weighted r.m.s.",
            &["a_wz_rms", "a_wy_rms"],
        ),
        (
            "road holding: peak dynamic tyre loads",
            &[
                "tyre_load_peak_w1",
                "tyre_load_peak_w2",
                "tyre_load_peak_w3",
                "tyre_load_peak_w4",
            ],
        ),
        // A spectral sweep has r.m.s. columns alone.
        (
            "road holding: dynamic tyre load r.m.s.",
            &[
                "tyre_load_rms_w1",
                "tyre_load_rms_w2",
                "tyre_load_rms_w3",
                "tyre_load_rms_w4",
            ],
        ),
        (
            "working space: suspension deflection r.m.s.",
            &["deflection_rms_w1", "deflection_rms_w3"],
        ),
        (
            "body and seat: vertical displacement r.m.s.",
            &["r_cz_rms", "r_dz_rms"],
        ),
    ];
    wanted
        .iter()
        .map(|(title, group)| {
            let columns: Vec<String> = group
                .iter()
                .map(|c| name(c))
                .filter(|c| header.contains(c))
                .collect();
            (title.to_string(), columns)
        })
        .filter(|(_, group)| !group.is_empty())
        .take(4)
        .unzip()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_reads_numbers_and_marks_text() {
        let t = Table::from_csv("a,b,c\n1,x,NaN\n2,y,3\n").unwrap();
        assert_eq!(t.header, ["a", "b", "c"]);
        assert_eq!(t.numeric, [true, false, true]);
        assert_eq!(t.columns[0], [1.0, 2.0]);
        assert!(t.columns[2][0].is_nan());
        assert_eq!(Table::from_csv("a,b\n"), Err(PlotError::Empty));
    }

    #[test]
    fn units_shown_are_the_engineer_s() {
        assert_eq!(engineering("m", 0.2), (1000.0, "mm".into()));
        assert_eq!(engineering("m", 2.0), (1.0, "m".into()));
        assert_eq!(engineering("N", 3000.0), (1e-3, "kN".into()));
        assert_eq!(engineering("N", 300.0), (1.0, "N".into()));
        assert_eq!(engineering("rad", 0.01).1, "°");
        assert_eq!(engineering("m/s²", 5.0), (1.0, "m/s²".into()));
    }

    #[test]
    fn a_figure_names_its_columns_and_units_and_refuses_what_it_cannot_draw() {
        let t =
            Table::from_csv("t,r_dz,r_cz,tyre_load_w1,name\n0,0.1,0.2,2000,a\n1,0.2,0.1,-1500,b\n")
                .unwrap();
        let f = table_figure(
            &t,
            &PlotRequest {
                panels: vec![
                    vec!["r_dz".into(), "r_cz".into()],
                    vec!["tyre_load_w1".into()],
                ],
                ..PlotRequest::default()
            },
        )
        .unwrap();
        assert_eq!(f.x_label, "t (s)");
        assert_eq!(f.panels[0].y_label, "r_dz, r_cz (mm)");
        assert_eq!(f.panels[0].scale, 1000.0);
        assert_eq!(f.panels[1].y_label, "tyre_load_w1 (kN)");
        // Nothing named: the first numeric column against the next.
        let f = table_figure(&t, &PlotRequest::default()).unwrap();
        assert_eq!(f.panels[0].series[0].column, "r_dz");
        let ask = |y: &str| {
            table_figure(
                &t,
                &PlotRequest {
                    panels: vec![vec![y.into()]],
                    ..PlotRequest::default()
                },
            )
        };
        assert!(matches!(ask("nope"), Err(PlotError::NoColumn { .. })));
        assert!(matches!(ask("name"), Err(PlotError::NotNumeric { .. })));
        let five = PlotRequest {
            panels: vec![vec!["r_dz".into()]; 5],
            ..PlotRequest::default()
        };
        assert!(matches!(
            table_figure(&t, &five),
            Err(PlotError::TooManyPanels { panels: 5 })
        ));
    }

    #[test]
    fn a_sweep_draws_the_columns_it_has() {
        let header: Vec<String> = ["speed", "max_abs_r_dz", "max_abs_r_dz_ddot", "a_wz_rms"]
            .map(String::from)
            .to_vec();
        let (titles, panels) = sweep_panels(&header);
        assert_eq!(
            panels,
            [
                vec!["max_abs_r_dz".to_string()],
                vec!["max_abs_r_dz_ddot".to_string()],
                vec!["a_wz_rms".to_string()]
            ]
        );
        assert_eq!(titles[2], "seat comfort: ISO 2631-1 weighted r.m.s.");
        let seeds: Vec<String> = ["speed", "max_abs_r_dz_mean", "max_abs_r_dz_std"]
            .map(String::from)
            .to_vec();
        assert_eq!(
            sweep_panels(&seeds).1,
            [vec!["max_abs_r_dz_mean".to_string()]]
        );
    }
}
