//! The JSON API of `fullcar serve`. Each request's body is read into the core's settings as the
//! command line reads its flags and files (the same parsers and checks, the same one-line
//! errors, settings named by the library's own names: `speed`, `dt`), its work is bounded, and
//! the answer is the JSON the command line writes: `simulate --metrics`, `modes --format json`,
//! a sweep's CSV as rows, an FRF's CSV as columns, with the arrays a plot needs.
//!
//! Nothing here reads or writes a file: a parameter file comes as its TOML text, a measured
//! profile as its CSV text and an OpenCRG surface as its text.

use std::sync::Arc;

use serde::Deserialize;
use serde::de::DeserializeOwned;
use serde_json::{Map, Value, json};

use fullcar::analysis::{
    ComfortSettings, Outputs, Response, RoadInput, RunLength, SweepBase, TimeHistory, damped_modes,
    ensemble_columns, ensemble_statistics, frequency_response, log_frequencies, range, seed_range,
};
use fullcar::config::{Loaded, RoadRequest, road_to_toml, vehicle_from_table, vehicle_to_toml};
use fullcar::model::settings::{Kind, SETTINGS, Section};
use fullcar::model::{Coordinate, ModelVariant, Value as Setting, Vehicle};
use fullcar::numerics::{Method, RunSettings, Stop};
use fullcar::road::RoadSpec;

use crate::output::{
    RunMetadata, frf_figure, metadata_value, metrics_value, mode_rows, modes_json, sweep_header,
    sweep_row,
};

/// Bounds on the work of one request, so that no request can hold the server.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Samples of one run (a time history of about 380 bytes a sample is held).
    pub samples: usize,
    /// Road one run covers, m (a random road is synthesised over it).
    pub distance: f64,
    /// Values of one sweep.
    pub sweep_values: usize,
    /// Samples of all the runs of one sweep together.
    pub sweep_samples: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            samples: 200_000,
            distance: 20_000.0,
            sweep_values: 1_000,
            sweep_samples: 2e7,
        }
    }
}

/// A request that cannot be answered: its HTTP status and the one line that says why.
#[derive(Clone, Debug, PartialEq)]
pub struct ApiError {
    /// 400 for a request that is not allowed, 503 for one the server cannot take now.
    pub status: u16,
    /// One line, as the command line would print it after `fullcar: error: `.
    pub message: String,
}

impl ApiError {
    /// A request that is not allowed.
    pub fn bad(message: impl Into<String>) -> Self {
        Self {
            status: 400,
            message: message.into(),
        }
    }
}

impl From<fullcar::Error> for ApiError {
    fn from(error: fullcar::Error) -> Self {
        let status = match error.kind() {
            fullcar::ErrorKind::BadInput => 400,
            // No request reads a file; should one fail to, it is the server's fault.
            fullcar::ErrorKind::Io => 500,
        };
        Self {
            status,
            message: error.describe(&fullcar::Plain),
        }
    }
}

/// Converts any of the library's errors on the way to an [`ApiError`].
fn lib<E: Into<fullcar::Error>>(error: E) -> ApiError {
    ApiError::from(error.into())
}

/// A body read as `T`: empty is `{}`; not JSON, a key not known or a value of the wrong type
/// is refused in one line.
fn parse<T: DeserializeOwned>(body: &[u8]) -> Result<T, ApiError> {
    let body = if body.iter().all(u8::is_ascii_whitespace) {
        &b"{}"[..]
    } else {
        body
    };
    serde_json::from_slice(body).map_err(|e| {
        use serde_json::error::Category;
        let what = match e.classify() {
            Category::Syntax | Category::Eof | Category::Io => "the request's body is not JSON",
            Category::Data => "the request is not allowed",
        };
        ApiError::bad(format!("{what}: {}", e.to_string().replace("field", "key")))
    })
}

/// A JSON value as TOML holds it (what the parameter and road files' parsers read): `key`
/// names it in errors. JSON's `null` has no TOML value and is refused.
fn toml_value(key: &str, value: &Value) -> Result<toml::Value, ApiError> {
    Ok(match value {
        Value::Null => {
            return Err(ApiError::bad(format!(
                "{key} is null: give it a value, or leave it out for its default"
            )));
        }
        Value::Bool(b) => toml::Value::Boolean(*b),
        Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => toml::Value::Integer(i),
            // A seed past i64 (up to u64): the road reads its digits, as from a file.
            (None, Some(u)) => toml::Value::String(u.to_string()),
            (None, None) => toml::Value::Float(n.as_f64().unwrap_or(f64::NAN)),
        },
        Value::String(s) => toml::Value::String(s.clone()),
        Value::Array(items) => toml::Value::Array(
            items
                .iter()
                .map(|item| toml_value(key, item))
                .collect::<Result<_, _>>()?,
        ),
        Value::Object(map) => toml::Value::Table(toml_table(map)?),
    })
}

fn toml_table(map: &Map<String, Value>) -> Result<toml::Table, ApiError> {
    map.iter()
        .map(|(key, value)| Ok((key.clone(), toml_value(key, value)?)))
        .collect()
}

/// The car a request names: Table 1's, with the settings of `car` over it, given as an object
/// of settings (`{"m_c": 1200, "contact": "unilateral"}`, names as in parameter files) or as a
/// parameter file's TOML text; applied as one source (groups before single corners), as a
/// file is.
pub fn vehicle(car: Option<&Value>) -> Result<Vehicle, ApiError> {
    let mut vehicle = Vehicle::default();
    match car {
        None => {}
        Some(Value::Object(map)) => {
            vehicle_from_table(&toml_table(map)?, "car", &mut vehicle).map_err(lib)?
        }
        Some(Value::String(text)) => {
            fullcar::config::vehicle_from_toml(text, "car", &mut vehicle).map_err(lib)?
        }
        Some(_) => {
            return Err(ApiError::bad(
                "car must be an object of settings ({\"m_c\": 1200}) or a parameter file's TOML text",
            ));
        }
    }
    vehicle.nonlinear.validate().map_err(lib)?;
    Ok(vehicle)
}

/// The road a request names: the paper's sine when none is given; else `type` and the road's
/// settings as a road file has them, a measured profile given as `profile_csv` (its CSV's
/// text) and an OpenCRG surface as `crg` (the text of a `.crg` file) with `crg_name`.
pub fn road(road: Option<&Map<String, Value>>) -> Result<RoadSpec, ApiError> {
    let Some(road) = road else {
        return Ok(RoadSpec::default());
    };
    let mut typed = Vec::new();
    let mut kind = None;
    let mut loaded = None;
    let text_of = |key: &str, value: &Value| match value {
        Value::String(text) => Ok(text.clone()),
        _ => Err(ApiError::bad(format!("road {key} must be a file's text"))),
    };
    let crg_name = match road.get("crg_name") {
        None => "upload.crg".to_string(),
        Some(value) => text_of("crg_name", value)?,
    };
    for (key, value) in road {
        match key.as_str() {
            "type" => kind = Some(text_of("type", value)?),
            "profile_csv" => {
                let profile =
                    fullcar::config::parse_profile_csv(&text_of(key, value)?, "profile_csv")
                        .map_err(lib)?;
                loaded = Some(Loaded::Profile(Arc::new(profile)));
            }
            "crg" => {
                let surface =
                    fullcar::config::parse_crg(text_of(key, value)?.as_bytes(), &crg_name)
                        .map_err(lib)?;
                loaded = Some(Loaded::Surface(Arc::new(surface), crg_name.clone()));
            }
            "crg_name" => {}
            "file" => {
                return Err(ApiError::bad(
                    "road setting `file` would read a file on the server, which no request may: give a measured profile's CSV as `profile_csv`, an OpenCRG file's text as `crg`",
                ));
            }
            _ => typed.push((key.clone(), toml_value(key, value)?)),
        }
    }
    let request = RoadRequest {
        kind,
        typed,
        loaded,
        settings_origin: "road".into(),
        ..RoadRequest::default()
    };
    fullcar::config::road(&request).map_err(lib)
}

fn method(name: Option<&str>) -> Result<Method, ApiError> {
    match name {
        None => Ok(RunSettings::default().method),
        Some(name) => name.parse().map_err(|e: String| {
            ApiError::bad(format!("method = {}: {e}", fullcar::excerpt(name)))
        }),
    }
}

fn variant(name: Option<&str>) -> Result<ModelVariant, ApiError> {
    match name {
        None | Some("energy") => Ok(ModelVariant::Energy),
        Some("paper-printed") => Ok(ModelVariant::PaperPrinted),
        Some(other) => Err(ApiError::bad(format!(
            "model = {} is not allowed: energy (the model) or paper-printed (eq. 6-19 as printed)",
            fullcar::excerpt(other)
        ))),
    }
}

/// The body of a run: the car, the road, and the run's settings (each defaulting as the
/// command line's flags do); `signals` are the time history's columns to answer with.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunBody {
    car: Option<Value>,
    road: Option<Map<String, Value>>,
    speed: Option<f64>,
    duration: Option<f64>,
    dt: Option<f64>,
    method: Option<String>,
    model: Option<String>,
    k_z: Option<f64>,
    k_y: Option<f64>,
    window: Option<f64>,
    signals: Option<Vec<String>>,
}

/// The columns a run answers with when the body names none: what the run's figure draws.
pub const DEFAULT_SIGNALS: [&str; 9] = [
    "t",
    "a_wz",
    "a_wy",
    "r_cz_ddot",
    "r_dz",
    "tyre_load_w1",
    "tyre_load_w2",
    "tyre_load_w3",
    "tyre_load_w4",
];

fn comfort(k_z: Option<f64>, k_y: Option<f64>, window: Option<f64>) -> ComfortSettings {
    let defaults = ComfortSettings::default();
    ComfortSettings {
        k_z: k_z.unwrap_or(defaults.k_z),
        k_y: k_y.unwrap_or(defaults.k_y),
        window: window.or(defaults.window),
    }
}

/// `POST /api/simulate`: one run, answered as `simulate --metrics` writes it, with `history`
/// (the signals asked for, one array each), `warnings`, and the car and road as files.
pub fn simulate(body: &[u8], limits: &Limits, stop: &Stop) -> Result<Value, ApiError> {
    let body: RunBody = parse(body)?;
    let vehicle = vehicle(body.car.as_ref())?;
    let defaults = RunSettings::default();
    let settings = RunSettings {
        speed: body.speed.unwrap_or(defaults.speed),
        duration: body.duration.unwrap_or(defaults.duration),
        dt: body.dt.unwrap_or(defaults.dt),
        method: method(body.method.as_deref())?,
    };
    let variant = variant(body.model.as_deref())?;
    // The run's own settings first, as the command line checks them.
    let steps = settings.steps().map_err(lib)?;
    let spec = road(body.road.as_ref())?;
    if steps + 1 > limits.samples {
        return Err(ApiError::bad(format!(
            "the run would have {} samples, more than the {} one request may: use a shorter duration or a longer dt",
            steps + 1,
            limits.samples
        )));
    }
    let covered = settings.speed.abs() * settings.duration;
    if covered > limits.distance {
        return Err(ApiError::bad(format!(
            "the run would cover {} m of road, more than the {} m one request may: use a shorter duration or a lower speed",
            fullcar::Num(fullcar::significant(covered, 6)),
            fullcar::Num(limits.distance)
        )));
    }
    let signals: Vec<String> = match body.signals.clone() {
        Some(signals) => signals,
        None => DEFAULT_SIGNALS.map(String::from).to_vec(),
    };
    let run = fullcar::analysis::run_until(
        &vehicle,
        variant,
        &spec,
        &settings,
        &comfort(body.k_z, body.k_y, body.window),
        stop,
    )
    .map_err(lib)?;
    let history = TimeHistory::new(&run.car, &run.trajectory);
    let columns = history.columns();
    let picked: Vec<usize> = signals
        .iter()
        .map(|name| {
            columns.iter().position(|c| c == name).ok_or_else(|| {
                ApiError::bad(format!(
                    "signal `{}` is not a column of this run's time history: {}",
                    fullcar::excerpt(name),
                    columns.join(", ")
                ))
            })
        })
        .collect::<Result<_, _>>()?;
    let mut arrays: Vec<Vec<f64>> = vec![Vec::with_capacity(history.len()); picked.len()];
    let mut row = Vec::new();
    for k in 0..history.len() {
        history.row(k, &mut row);
        for (array, &c) in arrays.iter_mut().zip(&picked) {
            array.push(row[c]);
        }
    }
    let meta = RunMetadata {
        command: command::simulate(&vehicle, &spec, &settings, variant, &body_comfort(&body)),
        road: spec.name().to_string(),
        road_file: road_to_toml(&spec, None),
        speed: settings.speed,
        duration: Some(settings.duration),
        dt: settings.dt,
        method: settings.method.to_string(),
        model: run.car.variant().to_string(),
        vehicle: vehicle.clone(),
        columns: columns.clone(),
    };
    let mut answer = metrics_value(
        &run.summary,
        &vehicle.nonlinear,
        run.actuators.as_ref(),
        &meta,
    );
    let object = answer.as_object_mut().expect("the metrics are an object");
    let history: Map<String, Value> = signals
        .into_iter()
        .zip(arrays)
        .map(|(name, values)| (name, json!(values)))
        .collect();
    object.insert("history".into(), Value::Object(history));
    object.insert(
        "warnings".into(),
        json!(
            run.warnings
                .iter()
                .map(|w| w.describe(&fullcar::Plain))
                .collect::<Vec<_>>()
        ),
    );
    object.insert(
        "columns".into(),
        Value::Object(
            run.summary
                .columns()
                .into_iter()
                .map(|(name, value)| (name, json!(value)))
                .collect(),
        ),
    );
    object.insert("car_toml".into(), json!(vehicle_to_toml(&vehicle)));
    Ok(answer)
}

/// The comfort settings a body gives, to name in its command line.
fn body_comfort(body: &RunBody) -> ComfortSettings {
    comfort(body.k_z, body.k_y, body.window)
}

/// The body of a sweep: the car, the road, what is swept and over which values, and the runs'
/// settings.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SweepBody {
    car: Option<Value>,
    road: Option<Map<String, Value>>,
    param: Option<String>,
    values: Option<Vec<f64>>,
    from: Option<f64>,
    to: Option<f64>,
    step: Option<f64>,
    speed: Option<f64>,
    duration: Option<f64>,
    distance: Option<f64>,
    dt: Option<f64>,
    method: Option<String>,
    model: Option<String>,
    k_z: Option<f64>,
    k_y: Option<f64>,
    window: Option<f64>,
    outputs: Option<Vec<String>>,
    seeds: Option<u64>,
}

/// `POST /api/sweep`: the summary of every run as `sweep --out` writes it, the CSV's header as
/// `columns` and its rows as `rows` (an ensemble over `seeds` random roads: each column's mean,
/// standard deviation and standard error).
pub fn sweep(body: &[u8], limits: &Limits, stop: &Stop) -> Result<Value, ApiError> {
    let body: SweepBody = parse(body)?;
    let param = body.param.clone().unwrap_or_else(|| "speed".into());
    let values = match (&body.values, body.from, body.to, body.step) {
        (Some(values), None, None, None) => values.clone(),
        (None, Some(from), Some(to), Some(step)) => range(from, to, step).map_err(lib)?,
        _ => {
            return Err(ApiError::bad(
                "a sweep's values are `values` (a list) or `from`, `to` and `step` (a range), one or the other",
            ));
        }
    };
    if values.len() > limits.sweep_values {
        return Err(ApiError::bad(format!(
            "the sweep has {} values, more than the {} one request may",
            values.len(),
            limits.sweep_values
        )));
    }
    if body.duration.is_some() && body.distance.is_some() {
        return Err(ApiError::bad(
            "give a sweep's runs a duration or a distance, not both",
        ));
    }
    let vehicle = vehicle(body.car.as_ref())?;
    let defaults = RunSettings::default();
    let outputs = body.outputs.clone().unwrap_or_else(|| vec!["all".into()]);
    let base = SweepBase {
        params: vehicle.params.clone(),
        nonlinear: vehicle.nonlinear.clone(),
        road: road(body.road.as_ref())?,
        speed: body.speed.unwrap_or(defaults.speed),
        length: match body.distance {
            Some(distance) => RunLength::Distance(distance),
            None => RunLength::Duration(body.duration.unwrap_or(defaults.duration)),
        },
        dt: body.dt.unwrap_or(defaults.dt),
        method: method(body.method.as_deref())?,
        variant: variant(body.model.as_deref())?,
        comfort: comfort(body.k_z, body.k_y, body.window),
        outputs: Outputs::from_names(outputs.iter().map(String::as_str)).map_err(lib)?,
    };
    // Each run's length, bounded before any runs: the speeds a speed sweep takes, else the one.
    let speeds: Vec<f64> = match param.as_str() {
        "speed" => values.clone(),
        _ => vec![base.speed],
    };
    let per_run = |speed: f64| match base.length {
        RunLength::Duration(d) => (d / base.dt, speed.abs() * d),
        RunLength::Distance(x) => (x / speed.abs().max(1e-9) / base.dt, x),
    };
    let mut samples = 0.0;
    for &speed in &speeds {
        let (steps, covered) = per_run(speed);
        if covered > limits.distance {
            return Err(ApiError::bad(format!(
                "a run of the sweep would cover {} m of road, more than the {} m one request may",
                fullcar::Num(fullcar::significant(covered, 6)),
                fullcar::Num(limits.distance)
            )));
        }
        samples += steps + 1.0;
    }
    let seeds = seed_range(base.road.seed().unwrap_or(0), body.seeds.unwrap_or(1)).map_err(lib)?;
    samples *= (values.len() as f64 / speeds.len() as f64) * seeds.len() as f64;
    if samples > limits.sweep_samples {
        return Err(ApiError::bad(format!(
            "the sweep's runs would have {} samples together, more than the {} one request may: sweep fewer values or shorter runs",
            fullcar::Num(fullcar::significant(samples, 4)),
            fullcar::Num(limits.sweep_samples)
        )));
    }
    // Each seed's road is synthesised and held for the sweep: their length together is
    // bounded as one run's is.
    let longest = speeds.iter().map(|&v| per_run(v).1).fold(0.0, f64::max);
    if seeds.len() > 1 && longest * seeds.len() as f64 > limits.distance {
        return Err(ApiError::bad(format!(
            "the sweep's {} random roads of {} m would be {} m of road together, more than the {} m one request may: fewer seeds or shorter runs",
            seeds.len(),
            fullcar::Num(fullcar::significant(longest, 6)),
            fullcar::Num(fullcar::significant(longest * seeds.len() as f64, 6)),
            fullcar::Num(limits.distance)
        )));
    }
    let per_seed =
        fullcar::analysis::sweep_seeds_until(&base, &param, &values, &seeds, &|_| {}, stop)
            .map_err(lib)?;
    let header = sweep_header(&param, &base.outputs);
    let (columns, rows): (Vec<String>, Vec<Vec<f64>>) = if seeds.len() == 1 {
        let rows = values
            .iter()
            .zip(&per_seed[0])
            .map(|(&v, summary)| std::iter::once(v).chain(sweep_row(summary)).collect())
            .collect();
        (header.clone(), rows)
    } else {
        let rows = (0..values.len())
            .map(|k| {
                let runs: Vec<Vec<f64>> = per_seed.iter().map(|r| sweep_row(&r[k])).collect();
                std::iter::once(values[k])
                    .chain(ensemble_statistics(&runs).into_iter().flatten())
                    .collect()
            })
            .collect();
        (ensemble_columns(&header[0], &header[1..]), rows)
    };
    let meta = RunMetadata::of_sweep(
        &base,
        &vehicle,
        command::sweep(&vehicle, &base, &param, &values, seeds.len(), &outputs),
        road_to_toml(&base.road, None),
        columns.clone(),
    );
    Ok(json!({
        "run": metadata_value(&meta),
        "param": param,
        "columns": columns,
        "rows": rows,
        "car_toml": vehicle_to_toml(&vehicle),
    }))
}

/// A road kind's defaults (none for a road that needs its data: measured, crg).
fn road_defaults(kind: &str) -> Option<RoadSpec> {
    fullcar::config::road(&RoadRequest {
        kind: Some(kind.to_string()),
        ..RoadRequest::default()
    })
    .ok()
}

/// The body of a linear analysis: the car, and what the analysis takes.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LinearBody {
    car: Option<Value>,
    model: Option<String>,
    lambda: Option<f64>,
    response: Option<String>,
    input: Option<String>,
    speed: Option<f64>,
    freqs: Option<[f64; 2]>,
    points: Option<usize>,
    road: Option<Map<String, Value>>,
}

/// The car's linear model as the linear commands take it, with the note of what it leaves out.
fn linear(
    body: &LinearBody,
) -> Result<(fullcar::model::FullCar, Vehicle, Option<String>), ApiError> {
    let vehicle = vehicle(body.car.as_ref())?;
    let model =
        fullcar::analysis::linear_model(&vehicle, variant(body.model.as_deref())?).map_err(lib)?;
    let note = (!model.left_out.is_empty())
        .then(|| format!("the linear model leaves out: {}", model.left_out.join(", ")));
    Ok((model.car, vehicle, note))
}

/// `POST /api/modes`: the modes as `modes --format json` writes them, with each undamped mode's
/// shape (scaled to 1 at its largest coordinate) for drawing.
pub fn modes(body: &[u8]) -> Result<Value, ApiError> {
    let body: LinearBody = parse(body)?;
    for (key, given) in [
        ("response", body.response.is_some()),
        ("input", body.input.is_some()),
        ("speed", body.speed.is_some()),
        ("freqs", body.freqs.is_some()),
        ("points", body.points.is_some()),
        ("road", body.road.is_some()),
        ("model", body.model.is_some()),
    ] {
        if given {
            return Err(ApiError::bad(format!(
                "{key} is not one of the modes': they take car and lambda (the energy model's modes, as `fullcar modes` gives)"
            )));
        }
    }
    let (car, vehicle, note) = linear(&body)?;
    let lambda = body.lambda.unwrap_or(5.0);
    if !(lambda.is_finite() && lambda > 0.0) {
        return Err(lib(fullcar::road::RoadError::Invalid {
            name: "lambda".into(),
            value: lambda,
            rule: "the half-wavelength must be finite and greater than zero (m)",
        }));
    }
    let undamped = fullcar::analysis::undamped_modes(&car);
    let damped = damped_modes(&car).ok_or_else(|| ApiError {
        status: 500,
        message: "the eigenvalues of the state matrix did not converge".into(),
    })?;
    let rows = mode_rows(&undamped, &damped, lambda);
    let mut answer: Value =
        serde_json::from_str(&modes_json(&rows)).expect("the modes' JSON reads back");
    let shapes: Vec<Vec<f64>> = undamped
        .iter()
        .map(|mode| {
            let largest = mode.shape.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            mode.shape
                .iter()
                .map(|x| if largest > 0.0 { x / largest } else { 0.0 })
                .collect()
        })
        .collect();
    let object = answer.as_object_mut().expect("the modes are an object");
    object.insert("shapes".into(), json!(shapes));
    let p = &vehicle.params;
    object.insert(
        "geometry".into(),
        json!({"a": p.a, "b": p.b, "c": p.c, "d": p.d, "e": p.e, "f": p.f, "h": p.h}),
    );
    object.insert("note".into(), json!(note));
    object.insert("command".into(), json!(command::modes(&vehicle, lambda)));
    object.insert("car_toml".into(), json!(vehicle_to_toml(&vehicle)));
    Ok(answer)
}

/// `POST /api/frf`: the frequency response of `response` to the road at `input`, as `frf --out`
/// writes it: columns `f_hz`, `magnitude`, `phase_deg`.
pub fn frf(body: &[u8]) -> Result<Value, ApiError> {
    let body: LinearBody = parse(body)?;
    if body.lambda.is_some() {
        return Err(ApiError::bad(
            "lambda is for /api/modes: the paper's road is `road` ({\"lambda\": 2.5})",
        ));
    }
    let response_name = body.response.clone().ok_or_else(|| {
        ApiError::bad(
            "response is missing: name it as in the time history (r_dz_ddot, theta_cx, …)",
        )
    })?;
    let response = Response::parse(&response_name).map_err(lib)?;
    let input_name = body.input.clone().unwrap_or_else(|| "r_1".into());
    let speed = body.speed.unwrap_or(RunSettings::default().speed);
    if body.speed.is_some() && !RoadInput::needs_speed(&input_name) {
        return Err(ApiError::bad(format!(
            "speed {} is for input paper-road (the wheels' delays); the other inputs do not depend on the speed",
            fullcar::Num(speed)
        )));
    }
    let (car, vehicle, note) = linear(&body)?;
    let sine = match road(body.road.as_ref())? {
        RoadSpec::PaperSine(settings) => settings,
        other => {
            return Err(ApiError::bad(format!(
                "the frequency response's road is the paper's sine (its wheels' delays), not {}",
                other.name()
            )));
        }
    };
    let road =
        fullcar::road::PaperSine::new(&sine, vehicle.params.a + vehicle.params.b).map_err(lib)?;
    let input = RoadInput::parse(&input_name, &road, speed).map_err(lib)?;
    let description = match input {
        RoadInput::Delayed(_) => format!("the paper's road pattern at {speed} m/s"),
        _ => input.describe(),
    };
    let [lo, hi] = body.freqs.unwrap_or([0.1, 30.0]);
    let frequencies = log_frequencies(lo, hi, body.points.unwrap_or(400)).map_err(lib)?;
    let values: Vec<_> = frequencies
        .iter()
        .map(|&f| frequency_response(&car, response, &input, f))
        .collect();
    let figure = frf_figure(response, &description, &frequencies, &values);
    let mut columns = Map::new();
    columns.insert(figure.x_column.clone(), json!(figure.x));
    for series in figure.panels.iter().flat_map(|p| &p.series) {
        columns.insert(series.column.clone(), json!(series.y));
    }
    let command = command::frf(
        &vehicle,
        &response.name(),
        &input_name,
        body.speed,
        (lo, hi, frequencies.len()),
        &RoadSpec::PaperSine(sine),
        variant(body.model.as_deref())?,
    );
    Ok(json!({
        "command": command,
        "response": response.name(),
        "unit": response.unit(),
        "input": description,
        "columns": columns,
        "note": note,
        "car_toml": vehicle_to_toml(&vehicle),
    }))
}

/// The body of a stationary response on a random road.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpectralBody {
    car: Option<Value>,
    road: Option<Map<String, Value>>,
    speed: Option<f64>,
    model: Option<String>,
    k_z: Option<f64>,
    k_y: Option<f64>,
}

/// `POST /api/spectral`: the linear car's stationary response on a random road (ISO 8608's PSD,
/// by default class C, or a measured profile's own), as `fullcar spectral` gives it: every
/// r.m.s. (`columns`, as `--out` writes them, with `errors`, each variance's relative error
/// estimate) and every output's PSD at 400 frequencies over the road's band (`psd`, as the CSV
/// of `--psd` writes them).
pub fn spectral(body: &[u8]) -> Result<Value, ApiError> {
    use fullcar::analysis::{SpectralSettings, response_psds, spectral_response};
    let body: SpectralBody = parse(body)?;
    let road_body = body.road.clone().unwrap_or_else(|| {
        let mut map = Map::new();
        map.insert("type".into(), json!("iso8608"));
        map
    });
    let spec = road(Some(&road_body))?;
    let Some((spectrum, words)) = fullcar::analysis::RoadSpectrum::of_road(&spec).map_err(lib)?
    else {
        return Err(ApiError::bad(format!(
            "road {} is not a random road: the spectral response is of ISO 8608 roads (type iso8608) and measured profiles (profile_csv); /api/simulate runs any road",
            spec.name()
        )));
    };
    let vehicle = vehicle(body.car.as_ref())?;
    let variant = variant(body.model.as_deref())?;
    let model = match fullcar::analysis::spectral_model(&vehicle, variant) {
        Err(fullcar::analysis::SpectralError::NotLinear(parts)) => {
            return Err(ApiError::bad(format!(
                "the spectral response is of the linear car, and this one has {}: run an ensemble of runs instead (/api/sweep with seeds)",
                parts.join(", ")
            )));
        }
        other => other.map_err(lib)?,
    };
    let defaults = ComfortSettings::default();
    let speed = body.speed.unwrap_or(RunSettings::default().speed);
    let settings = SpectralSettings {
        comfort: ComfortSettings {
            k_z: body.k_z.unwrap_or(defaults.k_z),
            k_y: body.k_y.unwrap_or(defaults.k_y),
            window: None,
        },
        ..SpectralSettings::new(speed, spectrum)
    };
    let response = spectral_response(&model.car, &settings).map_err(lib)?;
    let frequencies = settings.psd_frequencies().map_err(lib)?;
    let psds = response_psds(&model.car, &settings, &frequencies).map_err(lib)?;
    let mut psd = Map::new();
    psd.insert("f_hz".into(), json!(frequencies));
    for (name, values) in &psds {
        psd.insert(name.clone(), json!(values));
    }
    let columns: Map<String, Value> = response
        .columns
        .iter()
        .map(|(name, value)| (name.clone(), json!(value)))
        .collect();
    Ok(json!({
        "road": words,
        "speed": speed,
        "names": response.columns.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>(),
        "columns": columns,
        "errors": response.errors,
        "band_hz": [response.band.0, response.band.1],
        "psd": psd,
        "command": command::spectral(&vehicle, &spec, speed, &settings.comfort, variant),
        "car_toml": vehicle_to_toml(&vehicle),
    }))
}

/// `POST /api/car`: the car a body's `car` names, as a parameter file (`toml`) and as the
/// value of every setting in force (`settings`), for a page to set its fields from an upload.
pub fn car(body: &[u8]) -> Result<Value, ApiError> {
    #[derive(Deserialize, Default)]
    #[serde(deny_unknown_fields, default)]
    struct CarBody {
        car: Option<Value>,
    }
    let body: CarBody = parse(body)?;
    let vehicle = vehicle(body.car.as_ref())?;
    vehicle.validate().map_err(lib)?;
    let settings: Map<String, Value> = fullcar::model::settings::entries()
        .iter()
        .filter_map(|entry| {
            let value = entry.given(&vehicle)?;
            Some((entry.name.clone(), setting_json(&value)))
        })
        .collect();
    Ok(json!({"toml": vehicle_to_toml(&vehicle), "settings": settings}))
}

fn setting_json(value: &Setting) -> Value {
    match value {
        Setting::Number(x) => json!(x),
        Setting::Word(w) => json!(w),
        Setting::Table(points) => json!(points.iter().map(|&(v, f)| [v, f]).collect::<Vec<_>>()),
    }
}

/// `GET /api/settings`: the core's settings table, which the page's sliders and fields are
/// made from (never a list of its own): each setting's name (per corner, `n` standing for the
/// corner's digit), part of the car, kind, unit, meaning, allowed range or words, and its value
/// on Table 1's car; the groups; the roads and their default settings; the time history's
/// columns and the sweep's outputs.
pub fn settings() -> Value {
    let paper = Vehicle::default();
    let rows: Vec<Value> = SETTINGS
        .iter()
        .map(|s| {
            let (kind, range, words) = match s.kind {
                Kind::Number(r) => (
                    "number",
                    json!({"min": r.min, "max": r.max, "above_min": r.above_min, "rule": r.rule()}),
                    Value::Null,
                ),
                Kind::Word(words) => ("word", Value::Null, json!(words)),
                Kind::Table => ("table", Value::Null, Value::Null),
            };
            let first = s.name.replacen('n', "1", usize::from(s.per_corner));
            let name = if s.per_corner {
                first.clone()
            } else {
                s.name.to_string()
            };
            let default = fullcar::model::settings::entry(&name)
                .and_then(|e| e.in_force(&paper))
                .map(|v| setting_json(&v));
            json!({
                "name": s.name,
                "per_corner": s.per_corner,
                "section": section_name(s.section),
                "section_title": s.section.title(),
                "kind": kind,
                "unit": s.unit,
                "doc": s.doc,
                "range": range,
                "words": words,
                "default": default,
            })
        })
        .collect();
    let groups: Map<String, Value> = fullcar::model::settings::groups()
        .map(|(name, members)| (name.to_string(), json!(members)))
        .collect();
    // In the core's order, the paper's sine first.
    let roads: Vec<Value> = RoadSpec::NAMES
        .iter()
        .map(|&name| {
            let toml = road_defaults(name).map(|spec| road_to_toml(&spec, None));
            json!({"name": name, "toml": toml})
        })
        .collect();
    json!({
        "version": env!("CARGO_PKG_VERSION"),
        "settings": rows,
        "groups": groups,
        "coordinates": Coordinate::ALL.iter().map(|q| q.name()).collect::<Vec<_>>(),
        "roads": roads,
        "signals": TimeHistory::header(),
        "run": {
            "speed": RunSettings::default().speed,
            "duration": RunSettings::default().duration,
            "dt": RunSettings::default().dt,
        },
        "outputs": Outputs::default().column_names(),
        "frf_responses": Response::names(),
        "frf_inputs": RoadInput::NAMES,
        "examples": {
            "car.toml": include_str!("../../../../examples/car.toml"),
            "light_car_unilateral.toml": include_str!("../../../../examples/light_car_unilateral.toml"),
        },
    })
}

fn section_name(section: Section) -> &'static str {
    match section {
        Section::Paper => "paper",
        Section::Beyond => "beyond",
        Section::Contact => "contact",
        Section::Stops => "stops",
        Section::Dampers => "dampers",
        Section::SemiActive => "semi-active",
        Section::Lqr => "lqr",
    }
}

/// The `fullcar` command lines that reproduce a request.
pub mod command {
    use fullcar::analysis::{ComfortSettings, RunLength, SweepBase};
    use fullcar::model::{ModelVariant, Value, Vehicle};
    use fullcar::numerics::RunSettings;
    use fullcar::road::RoadSpec;

    /// Each setting the car is given, as `--set NAME=VALUE`; a damper table, which a flag
    /// cannot hold, by the car's parameter file (`--config car.toml`, the answer's `car_toml`).
    fn car(vehicle: &Vehicle) -> Vec<String> {
        let entries = fullcar::model::settings::entries();
        let given: Vec<(String, Value)> = entries
            .iter()
            .filter_map(|e| e.given(vehicle).map(|v| (e.name.clone(), v)))
            .collect();
        let paper = Vehicle::default();
        if given.iter().any(|(_, v)| matches!(v, Value::Table(_))) {
            return vec!["--config".into(), "car.toml".into()];
        }
        // Table 1's own values are the defaults: not repeated.
        let mut changed: Vec<(String, Value)> = given
            .into_iter()
            .filter(|(name, value)| {
                fullcar::model::settings::entry(name)
                    .and_then(|e| e.given(&paper))
                    .as_ref()
                    != Some(value)
            })
            .collect();
        // Four corners given one value: by their group (`c_wz`, not c_w1z..c_w4z).
        for (group, members) in fullcar::model::settings::groups() {
            let values: Vec<&Value> = members
                .iter()
                .filter_map(|m| changed.iter().find(|(n, _)| n == m).map(|(_, v)| v))
                .collect();
            if values.len() == members.len() && values.windows(2).all(|w| w[0] == w[1]) {
                let value = values[0].clone();
                let at = changed
                    .iter()
                    .position(|(n, _)| n == members[0])
                    .unwrap_or(0);
                changed.retain(|(n, _)| !members.contains(&n.as_str()));
                changed.insert(at.min(changed.len()), (group.to_string(), value));
            }
        }
        changed
            .into_iter()
            .flat_map(|(name, value)| {
                let text = match value {
                    Value::Number(x) => format!("{x}"),
                    Value::Word(w) => w,
                    Value::Table(_) => unreachable!("tables went by the file"),
                };
                ["--set".to_string(), format!("{name}={text}")]
            })
            .collect()
    }

    /// The road as `--road NAME --road-set KEY=VALUE…`, from its file's settings; a measured
    /// or OpenCRG road by its file, as uploaded (`profile.csv`, its `.crg`).
    fn road(spec: &RoadSpec) -> Vec<String> {
        match spec {
            RoadSpec::Measured(_) => return vec!["--road-csv".into(), "profile.csv".into()],
            RoadSpec::Crg(crg) => {
                let mut args = vec!["--road-file".into(), crg.file.clone()];
                args.extend(settings_of(spec, &["type", "file"]));
                return args;
            }
            _ => {}
        }
        let mut args = Vec::new();
        if spec.name() != RoadSpec::default().name() {
            args.extend(["--road".to_string(), spec.name().to_string()]);
        }
        args.extend(settings_of(spec, &["type"]));
        args
    }

    /// The road's settings that differ from its kind's defaults, as `--road-set KEY=VALUE`.
    fn settings_of(spec: &RoadSpec, skip: &[&str]) -> Vec<String> {
        let table = |spec: &RoadSpec| {
            fullcar::config::road_to_toml(spec, None)
                .parse::<toml::Table>()
                .unwrap_or_default()
        };
        let own = table(spec);
        let defaults = super::road_defaults(spec.name())
            .map(|d| table(&d))
            .unwrap_or_default();
        own.iter()
            .filter(|(key, value)| {
                !skip.contains(&key.as_str()) && defaults.get(*key) != Some(value)
            })
            .flat_map(|(key, value)| {
                let text = match value {
                    toml::Value::String(s) => s.clone(),
                    other => other.to_string(),
                };
                ["--road-set".to_string(), format!("{key}={text}")]
            })
            .collect()
    }

    fn run(
        settings: &RunSettings,
        variant: ModelVariant,
        comfort: &ComfortSettings,
    ) -> Vec<String> {
        let defaults = RunSettings::default();
        let mut args = Vec::new();
        if settings.dt != defaults.dt {
            args.extend(["--dt".to_string(), settings.dt.to_string()]);
        }
        if settings.method != defaults.method {
            args.extend(["--method".to_string(), settings.method.to_string()]);
        }
        if variant != ModelVariant::Energy {
            args.extend(["--model".to_string(), variant.to_string()]);
        }
        let paper = ComfortSettings::default();
        if comfort.k_z != paper.k_z {
            args.extend(["--k-z".to_string(), comfort.k_z.to_string()]);
        }
        if comfort.k_y != paper.k_y {
            args.extend(["--k-y".to_string(), comfort.k_y.to_string()]);
        }
        if let Some(window) = comfort.window {
            args.extend(["--window".to_string(), window.to_string()]);
        }
        args
    }

    fn join(args: Vec<String>) -> String {
        args.iter()
            .map(|a| crate::output::shell_quote(a.as_bytes()))
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// `fullcar simulate …` for a run.
    pub fn simulate(
        vehicle: &Vehicle,
        spec: &RoadSpec,
        settings: &RunSettings,
        variant: ModelVariant,
        comfort: &ComfortSettings,
    ) -> String {
        let mut args = vec!["fullcar".to_string(), "simulate".to_string()];
        args.extend(car(vehicle));
        args.extend(road(spec));
        args.extend(["--speed".to_string(), settings.speed.to_string()]);
        args.extend(["--duration".to_string(), settings.duration.to_string()]);
        args.extend(run(settings, variant, comfort));
        join(args)
    }

    /// `fullcar modes …` for the modes.
    pub fn modes(vehicle: &Vehicle, lambda: f64) -> String {
        let mut args = vec!["fullcar".to_string(), "modes".to_string()];
        args.extend(car(vehicle));
        if lambda != 5.0 {
            args.extend(["--lambda".to_string(), lambda.to_string()]);
        }
        args.extend(["--format".to_string(), "json".to_string()]);
        join(args)
    }

    /// `fullcar frf …` for a frequency response.
    pub fn frf(
        vehicle: &Vehicle,
        response: &str,
        input: &str,
        speed: Option<f64>,
        (lo, hi, points): (f64, f64, usize),
        spec: &RoadSpec,
        variant: ModelVariant,
    ) -> String {
        let mut args = vec!["fullcar".to_string(), "frf".to_string()];
        args.extend(car(vehicle));
        args.extend(["--response".to_string(), response.to_string()]);
        args.extend(["--input".to_string(), input.to_string()]);
        if let Some(speed) = speed {
            args.extend(["--speed".to_string(), speed.to_string()]);
        }
        args.extend(["--freqs".to_string(), format!("{lo}:{hi}")]);
        args.extend(["--points".to_string(), points.to_string()]);
        args.extend(road(spec));
        if variant != ModelVariant::Energy {
            args.extend(["--model".to_string(), variant.to_string()]);
        }
        join(args)
    }

    /// `fullcar spectral …` for a stationary response.
    pub fn spectral(
        vehicle: &Vehicle,
        spec: &RoadSpec,
        speed: f64,
        comfort: &ComfortSettings,
        variant: ModelVariant,
    ) -> String {
        let mut args = vec!["fullcar".to_string(), "spectral".to_string()];
        args.extend(car(vehicle));
        args.extend(road(spec));
        args.extend(["--speed".to_string(), speed.to_string()]);
        let settings = RunSettings::default();
        args.extend(run(&settings, variant, comfort));
        args.extend(["--out", "spectral.csv", "--psd", "psd"].map(String::from));
        join(args)
    }

    /// `fullcar sweep …` for a sweep.
    pub fn sweep(
        vehicle: &Vehicle,
        base: &SweepBase,
        param: &str,
        values: &[f64],
        seeds: usize,
        outputs: &[String],
    ) -> String {
        let mut args = vec!["fullcar".to_string(), "sweep".to_string()];
        args.extend(car(vehicle));
        args.extend(road(&base.road));
        let list = values
            .iter()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join(",");
        if param == "speed" {
            args.extend(["--speeds".to_string(), list]);
        } else {
            args.extend(["--param".to_string(), param.to_string()]);
            args.extend(["--values".to_string(), list]);
            args.extend(["--speed".to_string(), base.speed.to_string()]);
        }
        match base.length {
            RunLength::Duration(d) => args.extend(["--duration".to_string(), d.to_string()]),
            RunLength::Distance(x) => args.extend(["--distance".to_string(), x.to_string()]),
        }
        if seeds > 1 {
            args.extend(["--seeds".to_string(), seeds.to_string()]);
        }
        if outputs != ["all"] {
            args.extend(["--outputs".to_string(), outputs.join(",")]);
        }
        let settings = RunSettings {
            speed: base.speed,
            duration: 0.0,
            dt: base.dt,
            method: base.method,
        };
        args.extend(run(&settings, base.variant, &base.comfort));
        join(args)
    }
}
