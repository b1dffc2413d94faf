//! Roads as a user writes them: a TOML road file (`type = "bump"` and its settings), settings
//! given one by one as `KEY=VALUE`, and the CSV of a measured profile.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::{ConfigError, parse_toml, read_text};
use crate::road::{CrgSettings, CrgSpec, Profile, RoadError, RoadSpec, SineSettings, Surface};

/// How a face chooses a road: a kind or a road file, settings over it, and for a measured road
/// the profile's CSV. With neither kind nor file the road is the paper's sine, unless a profile
/// is given, which makes it `measured`.
#[derive(Clone, Debug, Default)]
pub struct RoadRequest {
    /// The road's kind (`bump`), if not from a file.
    pub kind: Option<String>,
    /// A road file.
    pub file: Option<PathBuf>,
    /// Settings over the file's or the defaults, in order: `(key, value as typed)`.
    pub settings: Vec<(String, String)>,
    /// Settings already typed (a number is a number, a word a string), applied after
    /// `settings`: what a face whose values carry their type (Python) gives, held to it.
    pub typed: Vec<(String, toml::Value)>,
    /// The CSV of a measured profile.
    pub profile: Option<PathBuf>,
    /// A measured profile or an OpenCRG surface already read, in place of a file: what a face
    /// that holds uploads in memory gives (`fullcar serve`). Its road reads no file at all, and
    /// a `file` setting is refused.
    pub loaded: Option<Loaded>,
    /// Where the settings came from, for errors (`--road-set`).
    pub settings_origin: String,
}

/// A road's data already read, for [`RoadRequest::loaded`].
#[derive(Clone, Debug)]
pub enum Loaded {
    /// A measured road's profile.
    Profile(Arc<Profile>),
    /// An OpenCRG surface, and the name it was given (an upload's file name).
    Surface(Arc<Surface>, String),
}

/// A setting typed as text, as TOML would hold it: an integer, a float or a string, in that
/// order of preference. A whole number too large for TOML's integers stays text, which a seed
/// reads as a `u64`.
pub fn setting_value(text: &str) -> toml::Value {
    let text = text.trim();
    let digits = !text.is_empty() && text.bytes().all(|b| b.is_ascii_digit());
    if let Ok(integer) = text.parse::<i64>() {
        toml::Value::Integer(integer)
    } else if digits {
        toml::Value::String(text.to_string())
    } else if let Ok(float) = text.parse::<f64>() {
        toml::Value::Float(float)
    } else {
        toml::Value::String(text.to_string())
    }
}

/// Every file the road a request describes reads: the road file, the measured profile given
/// beside it, and the profile a road file or a `file` setting names (relative to the road
/// file's folder, as [`road`] reads it). A face declares them all as inputs, which no output
/// may replace; a road file that cannot be read names no more (reading it is [`road`]'s error).
pub fn road_inputs(request: &RoadRequest) -> Vec<PathBuf> {
    let mut inputs: Vec<PathBuf> = request
        .file
        .iter()
        .chain(&request.profile)
        .cloned()
        .collect();
    let (table, base) = match &request.file {
        Some(path) => (
            read_text(path)
                .ok()
                .and_then(|text| text.parse::<toml::Table>().ok())
                .unwrap_or_default(),
            path.parent().map(Path::to_path_buf).unwrap_or_default(),
        ),
        None => (toml::Table::new(), PathBuf::new()),
    };
    let named = request
        .settings
        .iter()
        .rev()
        .find(|(key, _)| key.trim() == "file")
        .map(|(_, value)| value.clone())
        .or_else(|| table.get("file").and_then(|v| v.as_str()).map(String::from));
    if let Some(file) = named {
        inputs.push(base.join(file));
    }
    inputs
}

/// The road a request describes, every setting checked.
pub fn road(request: &RoadRequest) -> Result<RoadSpec, ConfigError> {
    // An OpenCRG file given as the road file is the surface itself.
    let crg_file = request.file.as_deref().filter(|path| is_crg(path));
    if let (Some(kind), Some(path)) = (&request.kind, &request.file)
        && !(kind == "crg" && crg_file.is_some())
    {
        return Err(ConfigError::RoadAndFile {
            kind: kind.clone(),
            file: path.to_path_buf(),
        });
    }
    let (mut table, origin, base) = match &request.file {
        Some(path) if crg_file.is_some() => {
            let mut table = toml::Table::new();
            table.insert("type".into(), "crg".into());
            (table, path.display().to_string(), PathBuf::new())
        }
        Some(path) => {
            let origin = path.display().to_string();
            let table = parse_toml(&read_text(path)?, &origin)?;
            let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
            (table, origin, base)
        }
        None => (
            toml::Table::new(),
            request.settings_origin.clone(),
            PathBuf::new(),
        ),
    };
    if let Some(kind) = &request.kind {
        table.insert("type".into(), toml::Value::String(kind.clone()));
    }
    if let Some(profile) = &request.profile {
        match table.get("type") {
            None => {
                table.insert("type".into(), "measured".into());
            }
            Some(toml::Value::String(kind)) if kind == "measured" => {}
            Some(other) => {
                return Err(ConfigError::RoadSetting {
                    origin,
                    road: other.as_str().unwrap_or("?").to_string(),
                    message: format!(
                        "a measured profile ({}) is only for the measured road",
                        profile.display()
                    ),
                });
            }
        }
    }
    for (key, value) in &request.settings {
        table.insert(key.trim().to_string(), setting_value(value));
    }
    for (key, value) in &request.typed {
        table.insert(key.trim().to_string(), value.clone());
    }
    let kind = match table.get("type") {
        None if request.file.is_some() => {
            return Err(ConfigError::RoadKind {
                origin,
                found: "no `type`: a road file names its road (type = \"bump\")".into(),
            });
        }
        None => "paper-sine".to_string(),
        Some(toml::Value::String(kind)) => kind.clone(),
        Some(other) => {
            return Err(ConfigError::RoadKind {
                origin,
                found: format!("`type` must be the road's name, found {other}"),
            });
        }
    };
    table.insert("type".into(), toml::Value::String(kind.clone()));
    if let Some(loaded) = &request.loaded {
        return loaded_road(table, &origin, &kind, loaded);
    }
    if kind == "measured" {
        return measured(table, &origin, &base, request.profile.as_deref());
    }
    if kind == "crg" {
        return crg(table, &origin, &base, crg_file);
    }
    if !RoadSpec::NAMES.contains(&kind.as_str()) {
        return Err(ConfigError::RoadKind {
            origin,
            found: format!("unknown road `{kind}`"),
        });
    }
    let spec: RoadSpec = toml::Value::Table(table.clone())
        .try_into()
        .map_err(|e: toml::de::Error| setting_error(&table, &kind, &origin, &e))?;
    spec.validate(&crate::road::Footprint::of_wheelbase(0.0))
        .map_err(|source| ConfigError::Road {
            origin: origin.clone(),
            source,
        })?;
    Ok(spec)
}

/// The paper's sine road with settings typed as `KEY=VALUE` (`origin` says where they came
/// from, for errors).
pub fn sine_settings(
    settings: &[(String, String)],
    origin: &str,
) -> Result<SineSettings, ConfigError> {
    let request = RoadRequest {
        kind: Some("paper-sine".into()),
        settings: settings.to_vec(),
        settings_origin: origin.to_string(),
        ..RoadRequest::default()
    };
    match road(&request)? {
        RoadSpec::PaperSine(settings) => Ok(settings),
        other => Err(ConfigError::RoadKind {
            origin: origin.to_string(),
            found: format!("`{}` where the paper's sine was asked for", other.name()),
        }),
    }
}

/// Names the setting serde refused: unknown names are in its message; for a value of the wrong
/// type, each setting is tried alone to find the one.
fn setting_error(
    table: &toml::Table,
    kind: &str,
    origin: &str,
    error: &toml::de::Error,
) -> ConfigError {
    let message = error
        .message()
        .trim()
        .replace("unknown field", "unknown setting");
    let failing = table
        .iter()
        .filter(|(key, _)| *key != "type")
        .find(|(key, value)| {
            let mut alone = toml::Table::new();
            alone.insert("type".into(), kind.into());
            alone.insert((*key).clone(), (*value).clone());
            toml::Value::Table(alone).try_into::<RoadSpec>().is_err()
        });
    let message = match failing {
        Some((key, value))
            if message.starts_with("invalid ") || message.starts_with("unknown variant") =>
        {
            // serde says what it expected in Rust's terms.
            let allowed = match message.split_once(", expected ") {
                Some((_, "f64")) => "expected a number".to_string(),
                Some((_, "usize" | "u64")) => "expected a whole number".to_string(),
                Some((_, expected)) => format!("expected {expected}"),
                None => message.clone(),
            };
            format!("{key} = {} is not allowed: {allowed}", value_text(value))
        }
        _ => message,
    };
    ConfigError::RoadSetting {
        origin: origin.to_string(),
        road: kind.to_string(),
        message,
    }
}

/// A setting's value as a person would write it: a huge or tiny float in exponent form.
fn value_text(value: &toml::Value) -> String {
    match value {
        toml::Value::Float(x) if x.is_finite() && *x != 0.0 && !(1e-5..1e16).contains(&x.abs()) => {
            format!("{x:e}")
        }
        other => other.to_string(),
    }
}

/// The road of data already read: a measured profile, or an OpenCRG surface with where the
/// car drives on it; a `file` setting is refused (nothing is read).
fn loaded_road(
    mut table: toml::Table,
    origin: &str,
    kind: &str,
    loaded: &Loaded,
) -> Result<RoadSpec, ConfigError> {
    let setting_error = |message: String| ConfigError::RoadSetting {
        origin: origin.to_string(),
        road: kind.to_string(),
        message,
    };
    if table.contains_key("file") {
        return Err(setting_error(
            "`file` names a file to read, and this road's data is given with it: leave `file` out"
                .into(),
        ));
    }
    match (kind, loaded) {
        ("measured", Loaded::Profile(profile)) => {
            if let Some((key, _)) = table.iter().find(|(k, _)| *k != "type") {
                return Err(setting_error(format!(
                    "unknown setting `{key}`: a measured road has only its profile"
                )));
            }
            Ok(RoadSpec::Measured(profile.clone()))
        }
        ("crg", Loaded::Surface(surface, name)) => {
            table.remove("type");
            crg_spec(table, origin, surface.clone(), name.clone())
        }
        (_, Loaded::Profile(_)) => Err(setting_error(
            "a measured profile is only for the measured road".into(),
        )),
        (_, Loaded::Surface(..)) => Err(setting_error(
            "an OpenCRG surface is only for the crg road".into(),
        )),
    }
}

/// A measured road: the profile from `--road-csv` or from the road file's `file` (relative to
/// the road file), nothing else.
fn measured(
    table: toml::Table,
    origin: &str,
    base: &Path,
    profile: Option<&Path>,
) -> Result<RoadSpec, ConfigError> {
    let setting_error = |message: String| ConfigError::RoadSetting {
        origin: origin.to_string(),
        road: "measured".into(),
        message,
    };
    if let Some((key, _)) = table.iter().find(|(k, _)| *k != "type" && *k != "file") {
        return Err(setting_error(format!(
            "unknown setting `{key}`: a measured road has only `file`, its profile's CSV"
        )));
    }
    let path = match (profile, table.get("file")) {
        (Some(path), _) => path.to_path_buf(),
        (None, Some(toml::Value::String(file))) => base.join(file),
        (None, Some(other)) => {
            return Err(setting_error(format!(
                "`file` must be the profile's path, found {other}"
            )));
        }
        (None, None) => {
            return Err(setting_error(
                "the profile is missing: give its CSV (`file = \"profile.csv\"` in a road file)"
                    .into(),
            ));
        }
    };
    Ok(RoadSpec::Measured(Arc::new(read_profile_csv(&path)?)))
}

/// Whether a road file is an OpenCRG file, by its extension `.crg`.
pub fn is_crg(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("crg"))
}

/// An OpenCRG road: the surface from the `.crg` given as the road file, or from the road
/// file's `file` (relative to the road file), and where the car drives on it (`offset`,
/// `start`).
fn crg(
    mut table: toml::Table,
    origin: &str,
    base: &Path,
    given: Option<&Path>,
) -> Result<RoadSpec, ConfigError> {
    let setting_error = |message: String| ConfigError::RoadSetting {
        origin: origin.to_string(),
        road: "crg".into(),
        message,
    };
    table.remove("type");
    let file = match (given, table.remove("file")) {
        (Some(path), None) => path.to_path_buf(),
        (Some(_), Some(_)) => {
            return Err(setting_error(
                "`file` is the OpenCRG file given as the road file itself".into(),
            ));
        }
        (None, Some(toml::Value::String(file))) => base.join(file),
        (None, Some(other)) => {
            return Err(setting_error(format!(
                "`file` must be the OpenCRG file's path, found {other}"
            )));
        }
        (None, None) => {
            return Err(setting_error(
                "the surface is missing: give its OpenCRG file (`--road-file road.crg`, or `file = \"road.crg\"` in a road file)".into(),
            ));
        }
    };
    let surface = super::read_crg(&file)?;
    // Named absolute, as a measured profile is: the road file that names it again may be
    // saved anywhere, and its paths are read relative to where it is.
    let file = std::fs::canonicalize(&file).unwrap_or(file);
    crg_spec(table, origin, Arc::new(surface), file.display().to_string())
}

/// An OpenCRG road on `surface` (read from `file`) with the settings of `table` (no `type`
/// nor `file`), checked.
fn crg_spec(
    table: toml::Table,
    origin: &str,
    surface: Arc<Surface>,
    file: String,
) -> Result<RoadSpec, ConfigError> {
    let setting_error = |message: String| ConfigError::RoadSetting {
        origin: origin.to_string(),
        road: "crg".into(),
        message,
    };
    let settings: CrgSettings =
        toml::Value::Table(table.clone())
            .try_into()
            .map_err(|e: toml::de::Error| match setting_error_of(&table, &e) {
                Some(message) => setting_error(message),
                None => setting_error(
                    e.message()
                        .trim()
                        .replace("unknown field", "unknown setting"),
                ),
            })?;
    let spec = CrgSpec {
        surface,
        settings,
        file,
    };
    // The settings checked, and the run's start on the surface, for a car of no width.
    crate::road::CrgRoad::new(&spec, &crate::road::Footprint::of_wheelbase(0.0), 0.0).map_err(
        |source| ConfigError::Road {
            origin: origin.to_string(),
            source,
        },
    )?;
    Ok(RoadSpec::Crg(spec))
}

/// The `crg` setting serde refused for a value of the wrong type, named.
fn setting_error_of(table: &toml::Table, error: &toml::de::Error) -> Option<String> {
    if !error.message().starts_with("invalid type") {
        return None;
    }
    table.iter().find_map(|(key, value)| {
        let mut alone = toml::Table::new();
        alone.insert(key.clone(), value.clone());
        toml::Value::Table(alone)
            .try_into::<CrgSettings>()
            .is_err()
            .then(|| {
                format!(
                    "{key} = {} is not allowed: expected a number",
                    value_text(value)
                )
            })
    })
}

/// Reads a TOML road file: `type = "bump"` and the road's settings (`height = 0.08`).
pub fn read_road_file(path: &Path) -> Result<RoadSpec, ConfigError> {
    road(&RoadRequest {
        file: Some(path.to_path_buf()),
        ..RoadRequest::default()
    })
}

/// The road as a road file that [`read_road_file`] loads back to the same road. A measured
/// road names its profile's CSV, `profile`, which the road itself does not remember.
pub fn road_to_toml(spec: &RoadSpec, profile: Option<&Path>) -> String {
    let mut text = String::from("# fullcar road. Load with `--road-file FILE`.\n");
    match spec {
        RoadSpec::Measured(_) => {
            text.push_str("type = \"measured\"\n");
            if let Some(path) = profile {
                let file = toml::Value::String(path.display().to_string());
                text.push_str(&format!("file = {file}\n"));
            }
        }
        RoadSpec::Crg(spec) => {
            text.push_str("type = \"crg\"\n");
            let file = toml::Value::String(spec.file.clone());
            text.push_str(&format!("file = {file}\n"));
            text.push_str(&toml::to_string(&spec.settings).unwrap_or_default());
        }
        other => text.push_str(&toml::to_string(other).unwrap_or_default()),
    }
    text
}

/// The header of the heights `fullcar road --out` writes, which a profile may have instead of
/// three columns.
pub const ROAD_COLUMNS: [&str; 5] = ["x", "r_1", "r_2", "r_3", "r_4"];

/// Reads a measured profile: a CSV with a header and three columns, distance (m), right track
/// height (m), left track height (m), or the five `fullcar road --out` writes
/// (`x, r_1, r_2, r_3, r_4`: the front wheels' are the tracks). Errors name the file and line.
pub fn read_profile_csv(path: &Path) -> Result<Profile, ConfigError> {
    parse_profile_csv(&read_text(path)?, &path.display().to_string())
}

/// A measured profile from the text of its CSV, as [`read_profile_csv`] reads a file; `origin`
/// names it in errors.
pub fn parse_profile_csv(text: &str, origin: &str) -> Result<Profile, ConfigError> {
    let origin = origin.to_string();
    let line_error = |line: usize, message: String| ConfigError::ProfileLine {
        origin: origin.clone(),
        line,
        message,
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    // The heights `fullcar road --out` writes under the four wheels read back as the front
    // wheels' two tracks (the rear ones are the same tracks a wheelbase later).
    let written_by_road = reader
        .headers()
        .is_ok_and(|h| h.iter().eq(ROAD_COLUMNS.iter().copied()));
    let columns = if written_by_road {
        ROAD_COLUMNS.len()
    } else {
        3
    };
    let (mut distance, mut right, mut left) = (Vec::new(), Vec::new(), Vec::new());
    for (row, record) in reader.records().enumerate() {
        let line = row + 2;
        let record = record.map_err(|e| line_error(line, e.to_string()))?;
        if record.len() != columns {
            return Err(line_error(
                line,
                if written_by_road {
                    format!(
                        "expected the {} columns of its header, found {}",
                        columns,
                        record.len()
                    )
                } else {
                    format!(
                        "expected 3 columns (distance, right, left), found {}",
                        record.len()
                    )
                },
            ));
        }
        let mut values = [0.0; 3];
        for (value, field) in values.iter_mut().zip(record.iter()) {
            *value = field.parse().map_err(|_| {
                line_error(
                    line,
                    format!("`{}` is not a number", crate::names::excerpt(field)),
                )
            })?;
        }
        distance.push(values[0]);
        right.push(values[1]);
        left.push(values[2]);
    }
    Profile::new(distance, right, left).map_err(|source| match source {
        // Samples are the data lines: sample k is on line k + 2, after the header.
        RoadError::ProfileNotFinite { sample } => line_error(
            sample + 2,
            "distances must be within ±1e6 m and heights within ±10 m".into(),
        ),
        RoadError::ProfileNotIncreasing {
            sample,
            distance,
            previous,
        } => line_error(
            sample + 2,
            format!(
                "distance {} does not increase (previous {})",
                crate::Num(distance),
                crate::Num(previous)
            ),
        ),
        source => ConfigError::Road {
            origin: origin.clone(),
            source,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::{BumpSettings, Iso8608Settings, PotholeSettings, Side, StepSettings};

    fn from_text(text: &str) -> Result<RoadSpec, ConfigError> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("road.toml");
        std::fs::write(&path, text).unwrap();
        read_road_file(&path)
    }

    #[test]
    fn a_road_of_data_already_read_reads_no_file_and_refuses_one() {
        let text = "distance,right,left\n0,0,0\n10,0.01,0\n";
        let profile = Arc::new(parse_profile_csv(text, "upload").unwrap());
        let request = RoadRequest {
            kind: Some("measured".into()),
            loaded: Some(Loaded::Profile(profile.clone())),
            ..RoadRequest::default()
        };
        match road(&request).unwrap() {
            RoadSpec::Measured(read) => assert!(Arc::ptr_eq(&read, &profile)),
            other => panic!("{other:?}"),
        }
        let with_file = RoadRequest {
            typed: vec![("file".into(), "/etc/passwd".into())],
            ..request.clone()
        };
        let error = road(&with_file).unwrap_err().to_string();
        assert!(error.contains("leave `file` out"), "{error}");
        let other_road = RoadRequest {
            kind: Some("bump".into()),
            ..request
        };
        let error = road(&other_road).unwrap_err().to_string();
        assert!(error.contains("only for the measured road"), "{error}");
    }

    #[test]
    fn every_road_prints_as_a_file_that_loads_back_the_same() {
        let roads = [
            RoadSpec::PaperSine(SineSettings {
                lambda: 2.5,
                s_3: Some(4.0),
                ..SineSettings::default()
            }),
            RoadSpec::Bump(BumpSettings {
                side: Side::Left,
                ..BumpSettings::default()
            }),
            RoadSpec::Step(StepSettings {
                height: -0.03,
                ..StepSettings::default()
            }),
            RoadSpec::Pothole(PotholeSettings::default()),
            RoadSpec::Iso8608(Iso8608Settings {
                seed: u64::MAX,
                ..Iso8608Settings::default()
            }),
            RoadSpec::Iso8608(Iso8608Settings {
                seed: 9_007_199_254_740_993,
                ..Iso8608Settings::default()
            }),
        ];
        for road in roads {
            let text = road_to_toml(&road, None);
            assert_eq!(from_text(&text).unwrap(), road, "{text}");
        }
    }

    #[test]
    fn seeds_beyond_a_double_s_precision_stay_distinct() {
        let seed = |text: &str| {
            let request = RoadRequest {
                kind: Some("iso8608".into()),
                settings: vec![("seed".into(), text.into())],
                ..RoadRequest::default()
            };
            road(&request).unwrap().seed().unwrap()
        };
        assert_eq!(seed("9007199254740992"), 9_007_199_254_740_992);
        assert_eq!(seed("9007199254740993"), 9_007_199_254_740_993);
        assert_eq!(seed("18446744073709551615"), u64::MAX);
    }

    #[test]
    fn bad_road_files_name_what_is_wrong() {
        for (text, needle) in [
            ("height = 0.1\n", "no `type`"),
            ("type = 3\n", "`type` must be the road's name"),
            ("type = \"speedbump\"\n", "unknown road `speedbump`"),
            (
                "type = \"bump\"\nheigth = 0.1\n",
                "unknown setting `heigth`",
            ),
            ("type = \"bump\"\nheight = \"tall\"\n", "height = \"tall\""),
            ("type = \"bump\"\nheight = -1\n", "height = -1"),
            ("type = \"iso8608\"\nseed = -3\n", "seed = -3"),
            ("type = \"iso8608\"\nclass = \"J\"\n", "class `J`"),
            ("type = \"measured\"\n", "the profile is missing"),
        ] {
            let message = from_text(text).unwrap_err().to_string();
            assert!(message.contains(needle), "{text}: {message}");
            assert!(!message.contains('\n'), "one line: {message}");
        }
    }

    #[test]
    fn a_measured_road_file_reads_its_profile_beside_it() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("p.csv"), "x,r,l\n0,0,0\n1,0.01,0\n").unwrap();
        let path = dir.path().join("road.toml");
        std::fs::write(&path, "type = \"measured\"\nfile = \"p.csv\"\n").unwrap();
        let RoadSpec::Measured(profile) = read_road_file(&path).unwrap() else {
            panic!("a measured road");
        };
        assert_eq!(profile.right(), [0.0, 0.01]);
    }
}
