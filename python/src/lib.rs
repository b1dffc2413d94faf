//! The Python face of fullcar: the core library's runs, sweeps, modes, frequency responses and
//! roads, returning numpy arrays. The Python package `fullcar` (in `python/fullcar/`) wraps this
//! module, `fullcar._fullcar`, in the API users call; errors are the library's, worded with
//! Python's keyword names (`dt=-1`), and every computation runs with the GIL released.

use std::str::FromStr;
use std::sync::Arc;

use fullcar::analysis::{
    ActuatorMetrics, ComfortSettings, Outputs, Response, RoadInput, RoadSpectrum, RunLength,
    SpectralSettings, SweepBase, TimeHistory, check_frequencies, damped_modes, frequency_response,
    mode_label_with_wheels, model_matrices, response_psds, spectral_response, undamped_modes,
};
use fullcar::config::{RoadRequest, vehicle_from_toml, vehicle_to_toml};
use fullcar::model::{
    Coordinate, FullCar, ModelVariant, PARAMETERS, ParamError, Value, Vehicle, settings,
};
use fullcar::numerics::{Method, RunSettings, Stop};
use fullcar::road::{PaperSine, Profile, RoadSpec};
use fullcar::{Error, ErrorKind, Setting, Vocabulary};
use numpy::{IntoPyArray, PyArray2, PyArrayMethods};
use pyo3::exceptions::{PyOSError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

/// Settings named as the keyword arguments of the Python functions: `dt=-1`.
struct Keywords;

impl Vocabulary for Keywords {
    fn name(&self, setting: Setting) -> String {
        match setting {
            Setting::Param => "name".into(),
            Setting::Values => "values".into(),
            other => other.name().into(),
        }
    }

    fn assignment(&self, setting: Setting, value: &dyn std::fmt::Display) -> String {
        format!("{}={value}", self.name(setting))
    }
}

/// A library error as a Python exception: bad input is a `ValueError`, a file that cannot be
/// read an `OSError`; the message names the value in Python's words.
fn python_error(error: impl Into<Error>) -> PyErr {
    let error = error.into();
    let message = error.describe(&Keywords);
    match error.kind() {
        ErrorKind::BadInput => PyValueError::new_err(message),
        ErrorKind::Io => PyOSError::new_err(message),
    }
}

/// A Python value as a setting's value: a bool is refused (it is not a number), a string is a
/// word, a real number (Python's or numpy's) a number, a sequence of pairs a table.
fn setting_value(key: &str, value: &Bound<'_, PyAny>) -> PyResult<Value> {
    if value.is_instance_of::<pyo3::types::PyBool>() {
        return Err(PyTypeError::new_err(format!(
            "{key} must be a number (SI units) or a word, not a bool"
        )));
    }
    if let Ok(word) = value.extract::<String>() {
        return Ok(Value::Word(word));
    }
    if value.hasattr("__float__")? && !value.hasattr("__len__")? {
        return Ok(Value::Number(value.extract::<f64>()?));
    }
    value
        .extract::<Vec<(f64, f64)>>()
        .map(Value::Table)
        .map_err(|_| {
            PyTypeError::new_err(format!(
                "{key} must be a number (SI units), a word, or a list of (velocity, force) pairs"
            ))
        })
}

/// A settings error: a value of the wrong kind is a `TypeError`, anything else as
/// [`python_error`].
fn setting_error(error: ParamError) -> PyErr {
    match error {
        ParamError::WrongType { .. } => PyTypeError::new_err(error.to_string()),
        other => python_error(other),
    }
}

/// A car: the paper's parameters (Table 1) and the elements beyond its linear model.
///
/// Parameters
/// ----------
/// **params : float or str
///     Parameters by the paper's symbols (`m_c=500.0`, `k_w1z=30000.0`, SI units; see
///     `fullcar.parameters()`) and the settings of parameter files (`contact="unilateral"`,
///     `control="skyhook"`, stops, damper laws, gains). A group (`k_wz`) sets its four corners;
///     groups apply before single corners.
///
/// Raises
/// ------
/// ValueError
///     An unknown name or a value out of its range, naming it and what is allowed.
/// TypeError
///     A value of the wrong kind (a string for a number, a bool).
///
/// Notes
/// -----
/// A car does not change: `with_` gives a changed copy, `params` is read-only. Cars compare and
/// hash by their settings and pickle as their parameter file.
///
/// Examples
/// --------
/// >>> car = Car(m_c=500.0, k_wz=30000.0)
/// >>> car.params["k_w3z"]
/// 30000.0
/// >>> car.with_(m_c=600.0) == car
/// False
#[pyclass(module = "fullcar._fullcar", name = "Car", from_py_object)]
#[derive(Clone)]
struct Car {
    vehicle: Vehicle,
}

impl Car {
    /// Applies keyword settings over this car as one source, by the core's rule (groups before
    /// single corners, whatever the order given): every name of the settings table, numbers
    /// for numbers, strings for words (`contact="unilateral"`, `control="lqr"`), lists of
    /// `(velocity, force)` pairs for damper tables.
    fn apply(&mut self, settings: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
        let Some(settings) = settings else {
            return Ok(());
        };
        let mut items = Vec::with_capacity(settings.len());
        for (key, value) in settings.iter() {
            let key: String = key.extract()?;
            items.push((key.clone(), setting_value(&key, &value)?));
        }
        self.vehicle.apply(items).map_err(setting_error)?;
        self.vehicle.validate().map_err(setting_error)?;
        Ok(())
    }

    fn car(&self) -> PyResult<FullCar> {
        FullCar::new(&self.vehicle.params).map_err(python_error)
    }

    /// The car's linear model: the closed loop of an active suspension; a `UserWarning` names
    /// what the linear model leaves out (unilateral tyres, stops, damper laws, semi-active
    /// dampers).
    fn linear(&self, py: Python<'_>) -> PyResult<FullCar> {
        let model = fullcar::analysis::linear_model(&self.vehicle, ModelVariant::Energy)
            .map_err(python_error)?;
        if !model.left_out.is_empty() {
            let message = std::ffi::CString::new(format!(
                "the linear model leaves out: {}",
                model.left_out.join(", ")
            ))
            .unwrap_or_default();
            PyErr::warn(
                py,
                &py.get_type::<pyo3::exceptions::PyUserWarning>(),
                &message,
                1,
            )?;
        }
        Ok(model.car)
    }
}

#[pymethods]
impl Car {
    /// `Car(**params)`: Table 1's car with the given parameters changed (see the class).
    #[new]
    #[pyo3(signature = (**params), text_signature = "(**params)")]
    fn new(params: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut car = Car {
            vehicle: Vehicle::default(),
        };
        car.apply(params)?;
        Ok(car)
    }

    /// A car from a TOML parameter file, as `fullcar params` writes.
    ///
    /// Parameters
    /// ----------
    /// path : str or os.PathLike
    ///     The file: `name = value` lines of the paper's symbols and settings.
    ///
    /// Returns
    /// -------
    /// Car
    ///
    /// Raises
    /// ------
    /// OSError
    ///     The file cannot be read.
    /// ValueError
    ///     A line of the file is not a setting, or a value is out of its range (with its line).
    #[staticmethod]
    fn from_toml(path: std::path::PathBuf) -> PyResult<Self> {
        let vehicle = fullcar::config::read_vehicle_file(&path).map_err(python_error)?;
        vehicle.validate().map_err(python_error)?;
        Ok(Car { vehicle })
    }

    /// A car from the text of a TOML parameter file.
    ///
    /// Parameters
    /// ----------
    /// text : str
    ///     What a parameter file holds.
    ///
    /// Returns
    /// -------
    /// Car
    ///
    /// Examples
    /// --------
    /// >>> Car.from_toml_string('m_c = 500.0\ncontact = "unilateral"\n').contact
    /// 'unilateral'
    #[staticmethod]
    fn from_toml_string(text: &str) -> PyResult<Self> {
        let mut vehicle = Vehicle::default();
        vehicle_from_toml(text, "toml", &mut vehicle).map_err(python_error)?;
        vehicle.validate().map_err(python_error)?;
        Ok(Car { vehicle })
    }

    /// The car as the text of a TOML parameter file (every parameter, and the settings
    /// given): `Car.from_toml_string` reads it back to an equal car.
    ///
    /// Returns
    /// -------
    /// str
    fn to_toml(&self) -> String {
        vehicle_to_toml(&self.vehicle)
    }

    /// A copy with the given parameters changed.
    ///
    /// Parameters
    /// ----------
    /// **params : float or str
    ///     As for `Car`.
    ///
    /// Returns
    /// -------
    /// Car
    ///
    /// Examples
    /// --------
    /// >>> Car().with_(c_wz=1500.0).params["c_w2z"]
    /// 1500.0
    #[pyo3(signature = (**params))]
    fn with_(&self, params: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut car = self.clone();
        car.apply(params)?;
        Ok(car)
    }

    /// Every parameter of the paper's model, by name, SI units: a read-only mapping (a car
    /// does not change; `with_` gives a changed copy).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let dict = PyDict::new(py);
        for p in PARAMETERS {
            dict.set_item(p.name, self.vehicle.params.get(p.name).unwrap_or(f64::NAN))?;
        }
        py.import("types")?
            .getattr("MappingProxyType")?
            .call1((dict,))
    }

    /// How the tyres meet the road: `linear` or `unilateral`.
    #[getter]
    fn contact(&self) -> &'static str {
        self.vehicle.nonlinear.contact.name()
    }

    /// The suspension's control: `passive`, `skyhook`, `groundhook`, `hybrid` or `lqr`.
    #[getter]
    fn control(&self) -> &'static str {
        self.vehicle.nonlinear.control.name()
    }

    /// Every setting given beyond the paper's Table 1 (contact, control, stops, damper laws,
    /// semi-active and LQR settings), by name, as a parameter file holds them.
    #[getter]
    fn settings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for entry in settings::entries() {
            if entry.setting.is_parameter() {
                continue;
            }
            match entry.given(&self.vehicle) {
                Some(Value::Number(x)) => dict.set_item(&entry.name, x)?,
                Some(Value::Word(w)) => dict.set_item(&entry.name, w)?,
                Some(Value::Table(points)) => dict.set_item(&entry.name, points)?,
                None => {}
            }
        }
        Ok(dict)
    }

    /// The static loads of the four tyres, N (wheels 1-4: right front, left front, right
    /// rear, left rear).
    ///
    /// Returns
    /// -------
    /// list of float
    fn static_tyre_loads(&self) -> PyResult<Vec<f64>> {
        Ok(self.car()?.static_tyre_loads().to_vec())
    }

    /// The model's matrices with their rows' and columns' names.
    ///
    /// Returns
    /// -------
    /// list of (str, list of str, list of str, numpy.ndarray)
    ///     `(name, rows, columns, values)` for M, C, K, F (`M q̈ + C q̇ + K q = F r`), and A, B,
    ///     C_y, D_y of the state space (`state_space` names them).
    fn matrices<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyTuple>>> {
        let car = self.linear(py)?;
        model_matrices(&car)
            .into_iter()
            .map(|m| {
                let (n, k) = (m.rows.len(), m.columns.len());
                let flat: Vec<f64> = m.values.into_iter().flatten().collect();
                let array = flat.into_pyarray(py).reshape([n, k])?;
                (m.name, m.rows, m.columns, array).into_pyobject(py)
            })
            .collect()
    }

    /// The car's linear state space.
    ///
    /// Returns
    /// -------
    /// fullcar.StateSpace
    ///     `(A, B, C, D)` with named rows (x = [q; q̇], y = [q; q̇; q̈], the four road heights
    ///     `r_1`..`r_4` in); the same as `fullcar.state_space(car)`.
    fn state_space<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let matrices = self.matrices(py)?;
        py.import("fullcar")?
            .getattr("StateSpace")?
            .call1((matrices,))
    }

    /// Pickles as its parameter file, so that a Dask worker gets the same car.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let constructor = py.get_type::<Car>().getattr("from_toml_string")?;
        Ok((constructor, (self.to_toml(),)))
    }

    fn __eq__(&self, other: &Car) -> bool {
        self.vehicle == other.vehicle
    }

    /// Equal cars hash alike: the hash of the parameter file that builds the car again.
    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut hasher = std::collections::hash_map::DefaultHasher::new();
        self.to_toml().hash(&mut hasher);
        hasher.finish()
    }

    /// `Car(m_c=500.0, contact='unilateral', control='skyhook', c_wz_hook=5000.0)`: every
    /// setting that differs from the default car, as keywords that build it again.
    fn __repr__(&self) -> String {
        let defaults = Vehicle::default();
        let changed: Vec<String> = settings::entries()
            .iter()
            .filter_map(|entry| {
                let value = entry.given(&self.vehicle)?;
                (entry.given(&defaults).as_ref() != Some(&value)).then(|| {
                    let text = match value {
                        Value::Word(w) => format!("'{w}'"),
                        Value::Number(x) => format!("{x:?}"),
                        Value::Table(points) => format!("{points:?}"),
                    };
                    format!("{}={text}", entry.name)
                })
            })
            .collect();
        format!("Car({})", changed.join(", "))
    }
}

/// Runs `work` on a thread of its own, the GIL released, while this thread looks for signals
/// every 50 ms: on Ctrl-C (or a Jupyter interrupt) the work is asked to stop, waited for (a
/// fraction of a second) and the `KeyboardInterrupt` raised. The result comes back as soon as
/// it is ready.
fn interruptible<T: Send>(py: Python<'_>, work: impl FnOnce(&Stop) -> T + Send) -> PyResult<T> {
    let stop = Stop::default();
    std::thread::scope(|scope| {
        let (sender, receiver) = std::sync::mpsc::channel();
        let stop = &stop;
        let mut worker = Some(scope.spawn(move || {
            // The receiver is waiting or gone (interrupted): either way nothing to do.
            let _ = sender.send(work(stop));
        }));
        let wait = std::time::Duration::from_millis(50);
        let mut receiver = receiver;
        loop {
            // The receiver goes into the GIL-free wait and comes back (it is `Send`, not `Sync`).
            let (received, back) = py.detach(move || (receiver.recv_timeout(wait), receiver));
            receiver = back;
            match received {
                Ok(result) => return Ok(result),
                Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                    if let Err(interrupt) = py.check_signals() {
                        stop.request();
                        // The worker gives up within a few steps; joined without the GIL.
                        if let Some(worker) = worker.take() {
                            py.detach(|| worker.join().ok());
                        }
                        return Err(interrupt);
                    }
                }
                Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                    // The work panicked: joined here, so that the scope does not panic too.
                    if let Some(worker) = worker.take() {
                        py.detach(|| worker.join().ok());
                    }
                    return Err(pyo3::exceptions::PyRuntimeError::new_err(
                        "the computation ended without a result (a bug in fullcar)",
                    ));
                }
            }
        }
    })
}

/// The road a Python `Road` object describes (its `kind`, `settings` and, for a measured road,
/// `profile`), or the paper's sine.
fn road_spec(road: Option<&Bound<'_, PyAny>>) -> PyResult<RoadSpec> {
    let Some(road) = road else {
        return Ok(RoadSpec::PaperSine(Default::default()));
    };
    let kind: String = road.getattr("kind")?.extract()?;
    if kind == "measured" {
        let (distance, right, left): (Vec<f64>, Vec<f64>, Vec<f64>) =
            road.getattr("profile")?.extract()?;
        let profile = Profile::new(distance, right, left).map_err(python_error)?;
        return Ok(RoadSpec::Measured(Arc::new(profile)));
    }
    let settings: Bound<'_, PyDict> = road.getattr("settings")?.cast_into()?;
    let mut typed = Vec::new();
    for (key, value) in settings.iter() {
        let key: String = key.extract()?;
        // Each value keeps its type, so that the core's road types judge it as a road file's:
        // a height given as the string "0.05" is refused, as a seed given as 7.5.
        let value = if value.is_instance_of::<pyo3::types::PyBool>() {
            toml::Value::Boolean(value.extract()?)
        } else if let Ok(word) = value.extract::<String>() {
            toml::Value::String(word)
        } else if value.hasattr("__index__")? {
            match value.extract::<i64>() {
                Ok(integer) => toml::Value::Integer(integer),
                // A seed past i64 (up to u64): the core reads its digits.
                Err(_) => toml::Value::String(value.str()?.to_string()),
            }
        } else if value.hasattr("__float__")? && !value.hasattr("__len__")? {
            toml::Value::Float(value.extract()?)
        } else {
            return Err(PyTypeError::new_err(format!(
                "road setting {key} must be a number or a word, not {}",
                value.get_type().name()?
            )));
        };
        typed.push((key, value));
    }
    let request = RoadRequest {
        kind: Some(kind),
        typed,
        settings_origin: "road".into(),
        ..RoadRequest::default()
    };
    fullcar::config::road(&request).map_err(python_error)
}

fn method(name: &str) -> PyResult<Method> {
    Method::from_str(name).map_err(PyValueError::new_err)
}

fn variant(name: &str) -> PyResult<ModelVariant> {
    match name {
        "energy" => Ok(ModelVariant::Energy),
        "paper-printed" => Ok(ModelVariant::PaperPrinted),
        other => Err(PyValueError::new_err(format!(
            "model='{}' is not allowed: use 'energy' or 'paper-printed'",
            other.chars().take(40).collect::<String>()
        ))),
    }
}

/// The car with a `contact` and a `control` given to a run, over the car's own.
fn vehicle_with(car: &Car, contact: Option<&str>, control: Option<&str>) -> PyResult<Vehicle> {
    let mut vehicle = car.vehicle.clone();
    for (name, word) in [("contact", contact), ("control", control)] {
        if let Some(word) = word {
            vehicle
                .set_value(name, Value::Word(word.to_string()))
                .map_err(setting_error)?;
        }
    }
    vehicle.validate().map_err(python_error)?;
    Ok(vehicle)
}

/// One run: `(columns, data, metrics, events, modes, warnings)`, `data` a (samples × columns)
/// array with the columns of the command line's CSV, `metrics` the sweep's columns for this
/// run and the actuators' figures, `warnings` what the user should know, in words.
#[pyfunction]
#[pyo3(signature = (car, speed=20.0, duration=6.25, dt=0.001, method="exact", road=None, contact=None, model="energy", k_z=1.0, k_y=1.0, window=None, control=None))]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
    py: Python<'py>,
    car: &Car,
    speed: f64,
    duration: f64,
    dt: f64,
    method: &str,
    road: Option<&Bound<'py, PyAny>>,
    contact: Option<&str>,
    model: &str,
    k_z: f64,
    k_y: f64,
    window: Option<f64>,
    control: Option<&str>,
) -> PyResult<Bound<'py, PyTuple>> {
    let vehicle = vehicle_with(car, contact, control)?;
    let settings = RunSettings {
        speed,
        duration,
        dt,
        method: self::method(method)?,
    };
    let steps = settings.steps().map_err(python_error)?;
    let variant = variant(model)?;
    let spec = road_spec(road)?;
    let comfort = ComfortSettings { k_z, k_y, window };
    let work = |stop: &Stop| -> Result<_, Error> {
        let run =
            fullcar::analysis::run_until(&vehicle, variant, &spec, &settings, &comfort, stop)?;
        let history = TimeHistory::new(&run.car, &run.trajectory);
        let columns = history.columns();
        let data = history.flat();
        let mut metrics = run.summary.columns();
        if let Some(actuators) = &run.actuators {
            metrics.extend(ActuatorMetrics::columns(actuators));
        }
        let warnings: Vec<String> = run.warnings.iter().map(|w| w.describe(&Keywords)).collect();
        Ok((
            columns,
            data,
            metrics,
            run.trajectory.events,
            run.trajectory.modes,
            warnings,
        ))
    };
    // A short run is over before an interrupt could matter (Python sees it when the call
    // returns): run here, sparing the worker thread's half a millisecond; a long one is
    // interruptible.
    let (columns, data, metrics, events, modes, warnings) = if steps <= INLINE_STEPS {
        py.detach(|| work(&Stop::default()))
    } else {
        interruptible(py, work)?
    }
    .map_err(python_error)?;
    let rows = data.len() / columns.len().max(1);
    let width = columns.len();
    let array: Bound<'py, PyArray2<f64>> = data.into_pyarray(py).reshape([rows, width])?;
    let metrics_dict = PyDict::new(py);
    for (name, value) in metrics {
        metrics_dict.set_item(name, value)?;
    }
    (columns, array, metrics_dict, events, modes, warnings).into_pyobject(py)
}

/// The most steps a `simulate` runs without a worker thread to interrupt it: tens of
/// milliseconds of work (0.9 ms for the paper's car over 500 steps).
const INLINE_STEPS: usize = 20_000;

/// A sweep's columns and its rows (none when only checked).
type SweepTable<'py> = (Vec<String>, Option<Bound<'py, PyArray2<f64>>>);

/// A sweep: `(columns, data)`, the columns of the command line's sweep CSV after the swept
/// name, one row per value, on `threads` threads (default: every core). With `check_only`
/// every value and setting is checked as for the sweep (the roads built) and no run made:
/// `(columns, None)`.
#[pyfunction]
#[pyo3(signature = (car, name, values, speed=20.0, duration=6.25, distance=None, dt=0.001, method="exact", road=None, contact=None, model="energy", outputs=None, k_z=1.0, k_y=1.0, window=None, control=None, threads=None, check_only=false))]
#[allow(clippy::too_many_arguments)]
fn sweep<'py>(
    py: Python<'py>,
    car: &Car,
    name: &str,
    values: Vec<f64>,
    speed: f64,
    duration: f64,
    distance: Option<f64>,
    dt: f64,
    method: &str,
    road: Option<&Bound<'py, PyAny>>,
    contact: Option<&str>,
    model: &str,
    outputs: Option<Vec<String>>,
    k_z: f64,
    k_y: f64,
    window: Option<f64>,
    control: Option<&str>,
    threads: Option<usize>,
    check_only: bool,
) -> PyResult<SweepTable<'py>> {
    let vehicle = vehicle_with(car, contact, control)?;
    let outputs = match outputs {
        Some(names) => {
            Outputs::from_names(names.iter().map(String::as_str)).map_err(python_error)?
        }
        None => Outputs::default(),
    };
    let base = SweepBase {
        params: vehicle.params.clone(),
        nonlinear: vehicle.nonlinear.clone(),
        road: road_spec(road)?,
        speed,
        length: match distance {
            Some(d) => RunLength::Distance(d),
            None => RunLength::Duration(duration),
        },
        dt,
        method: self::method(method)?,
        variant: variant(model)?,
        comfort: ComfortSettings { k_z, k_y, window },
        outputs,
    };
    let columns = base.outputs.column_names();
    let pool = match threads {
        Some(0) => {
            return Err(PyValueError::new_err(
                "threads=0 is not allowed: a whole number of threads, 1 or more",
            ));
        }
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| PyOSError::new_err(format!("threads={n}: {e}")))?,
        ),
        None => None,
    };
    let outcome = interruptible(py, |stop| {
        if check_only {
            // Everything is checked before the first step, which the stop then ends.
            stop.request();
        }
        let run = || fullcar::analysis::sweep_until(&base, name, &values, &|_| {}, stop);
        match &pool {
            Some(pool) => pool.install(run),
            None => run(),
        }
    })?;
    let summaries = match outcome {
        Ok(_) | Err(fullcar::analysis::SweepError::Stopped) if check_only => {
            return Ok((columns, None));
        }
        other => other.map_err(python_error)?,
    };
    let width = columns.len();
    let data: Vec<f64> = summaries
        .iter()
        .flat_map(|s| s.columns().into_iter().map(|(_, v)| v))
        .collect();
    let array = data.into_pyarray(py).reshape([summaries.len(), width])?;
    Ok((columns, Some(array)))
}

/// The road of a spectral response: a Python `Road` (ISO 8608 or measured), or ISO 8608's
/// defaults; its spectrum and its description in words.
fn spectral_road(road: Option<&Bound<'_, PyAny>>) -> PyResult<(RoadSpec, RoadSpectrum, String)> {
    let spec = match road {
        Some(road) => road_spec(Some(road))?,
        None => fullcar::config::road(&RoadRequest {
            kind: Some("iso8608".into()),
            ..RoadRequest::default()
        })
        .map_err(python_error)?,
    };
    let Some((spectrum, words)) = RoadSpectrum::of_road(&spec).map_err(python_error)? else {
        return Err(PyValueError::new_err(format!(
            "road {} is not a random road: the spectral response is of ISO 8608 roads (roads.iso8608()) and measured profiles (roads.measured()); simulate() runs any road",
            spec.name()
        )));
    };
    Ok((spec, spectrum, words))
}

/// The linear car a spectral response is of, and the warnings the road gives for it.
fn spectral_car(
    car: &Car,
    contact: Option<&str>,
    control: Option<&str>,
    model: &str,
    spec: &RoadSpec,
) -> PyResult<(FullCar, Vec<String>)> {
    let vehicle = vehicle_with(car, contact, control)?;
    let linear = match fullcar::analysis::spectral_model(&vehicle, variant(model)?) {
        Err(fullcar::analysis::SpectralError::NotLinear(parts)) => {
            return Err(PyValueError::new_err(format!(
                "the spectral response is of the linear car, and this one has {}: average sweep() over seeds of long roads instead",
                parts.join(", ")
            )));
        }
        other => other.map_err(python_error)?,
    };
    let warnings = fullcar::analysis::track_width_warning(spec, &vehicle.params)
        .map(|w| w.describe(&Keywords))
        .into_iter()
        .collect();
    Ok((linear.car, warnings))
}

/// The stationary response of the linear car on a random road at each of `speeds`:
/// `(columns, rms, errors, band_hz, road, warnings)`, `rms` and `errors` (each variance's
/// relative error estimate) (speeds × columns) arrays, the columns those of `fullcar spectral
/// --out` after `speed`, `band_hz` the band in time at each speed.
#[pyfunction]
#[pyo3(signature = (car, speeds, road=None, contact=None, control=None, model="energy", k_z=1.0, k_y=1.0))]
#[allow(clippy::too_many_arguments)]
fn spectral<'py>(
    py: Python<'py>,
    car: &Car,
    speeds: Vec<f64>,
    road: Option<&Bound<'py, PyAny>>,
    contact: Option<&str>,
    control: Option<&str>,
    model: &str,
    k_z: f64,
    k_y: f64,
) -> PyResult<Bound<'py, PyTuple>> {
    if speeds.is_empty() {
        return Err(PyValueError::new_err(
            "speed=[] is not allowed: one speed or more, m/s",
        ));
    }
    let (spec, spectrum, words) = spectral_road(road)?;
    let (linear, warnings) = spectral_car(car, contact, control, model, &spec)?;
    let comfort = ComfortSettings {
        k_z,
        k_y,
        window: None,
    };
    let results = py
        .detach(|| {
            speeds
                .iter()
                .map(|&speed| {
                    let settings = SpectralSettings {
                        comfort,
                        ..SpectralSettings::new(speed, spectrum.clone())
                    };
                    spectral_response(&linear, &settings)
                })
                .collect::<Result<Vec<_>, _>>()
        })
        .map_err(python_error)?;
    let columns: Vec<String> = results[0].columns.iter().map(|(n, _)| n.clone()).collect();
    let (rows, width) = (results.len(), columns.len());
    let rms: Vec<f64> = results
        .iter()
        .flat_map(|r| r.columns.iter().map(|(_, v)| *v))
        .collect();
    let errors: Vec<f64> = results.iter().flat_map(|r| r.errors.clone()).collect();
    let rms = rms.into_pyarray(py).reshape([rows, width])?;
    let errors = errors.into_pyarray(py).reshape([rows, width])?;
    let bands: Vec<(f64, f64)> = results.iter().map(|r| r.band).collect();
    (columns, rms, errors, bands, words, warnings).into_pyobject(py)
}

/// Every output's response PSD at `speed`: `(f_hz, names, psds, road, warnings)`, `psds` a
/// (frequencies × names) array, at `frequencies` (Hz) or at the 400 log-spaced frequencies
/// over the road's band that `fullcar spectral --psd` writes.
#[pyfunction]
#[pyo3(signature = (car, speed, road=None, contact=None, control=None, model="energy", frequencies=None))]
#[allow(clippy::too_many_arguments)]
fn spectral_psd<'py>(
    py: Python<'py>,
    car: &Car,
    speed: f64,
    road: Option<&Bound<'py, PyAny>>,
    contact: Option<&str>,
    control: Option<&str>,
    model: &str,
    frequencies: Option<Vec<f64>>,
) -> PyResult<Bound<'py, PyTuple>> {
    let (spec, spectrum, words) = spectral_road(road)?;
    let (linear, warnings) = spectral_car(car, contact, control, model, &spec)?;
    let settings = SpectralSettings::new(speed, spectrum);
    let frequencies = match frequencies {
        Some(f) => {
            check_frequencies(&f).map_err(python_error)?;
            f
        }
        None => settings.psd_frequencies().map_err(python_error)?,
    };
    let psds = py
        .detach(|| response_psds(&linear, &settings, &frequencies))
        .map_err(python_error)?;
    let names: Vec<String> = psds.iter().map(|(n, _)| n.clone()).collect();
    let (rows, width) = (frequencies.len(), names.len());
    let mut data = vec![0.0; rows * width];
    for (c, (_, column)) in psds.iter().enumerate() {
        for (r, value) in column.iter().enumerate() {
            data[r * width + c] = *value;
        }
    }
    let data = data.into_pyarray(py).reshape([rows, width])?;
    (frequencies, names, data, words, warnings).into_pyobject(py)
}

/// The undamped and damped modes, as rows of dictionaries; `lambda_` is the sine road's
/// half-wavelength, m, for the speeds at which it meets each mode.
#[pyfunction]
#[pyo3(signature = (car, lambda_=5.0))]
fn modes<'py>(py: Python<'py>, car: &Car, lambda_: f64) -> PyResult<Bound<'py, PyList>> {
    if !(lambda_.is_finite() && lambda_ > 0.0) {
        return Err(PyValueError::new_err(format!(
            "lambda_={lambda_} is not allowed: the sine road's half-wavelength, a positive number of metres"
        )));
    }
    let lam = lambda_;
    let model = car.linear(py)?;
    let rows = PyList::empty(py);
    for (k, m) in undamped_modes(&model).iter().enumerate() {
        let row = PyDict::new(py);
        row.set_item("kind", "undamped")?;
        row.set_item("number", k + 1)?;
        row.set_item("character", if m.rigid { "rigid" } else { "elastic" })?;
        row.set_item("frequency_hz", m.frequency_hz)?;
        row.set_item("natural_frequency_hz", m.frequency_hz)?;
        row.set_item("damping_ratio", 0.0)?;
        let wheels = std::array::from_fn(|w| m.shape[Coordinate::r_w1z.index() + w]);
        row.set_item("label", mode_label_with_wheels(&m.shares, wheels))?;
        row.set_item(
            "resonant_speed_m_per_s",
            (!m.rigid).then_some(2.0 * lam * m.frequency_hz),
        )?;
        rows.append(row)?;
    }
    let damped = damped_modes(&model).ok_or_else(|| {
        PyValueError::new_err("the eigenvalues of the state matrix did not converge")
    })?;
    for (k, m) in damped.iter().enumerate() {
        let row = PyDict::new(py);
        row.set_item("kind", "damped")?;
        row.set_item("number", k + 1)?;
        row.set_item("character", format!("{:?}", m.kind).to_lowercase())?;
        row.set_item("frequency_hz", m.frequency_hz)?;
        row.set_item("natural_frequency_hz", m.natural_frequency_hz)?;
        row.set_item("damping_ratio", m.damping_ratio)?;
        row.set_item(
            "eigenvalue",
            pyo3::types::PyComplex::from_doubles(py, m.eigenvalue.re, m.eigenvalue.im),
        )?;
        row.set_item("multiplicity", m.multiplicity)?;
        row.set_item("label", mode_label_with_wheels(&m.shares, m.wheels))?;
        let oscillatory = m.kind == fullcar::analysis::DampedKind::Oscillatory;
        row.set_item(
            "resonant_speed_m_per_s",
            oscillatory.then_some(2.0 * lam * m.frequency_hz),
        )?;
        rows.append(row)?;
    }
    Ok(rows)
}

/// The frequency response `H(f)` of `response` to the road at `input`, per metre of road, at
/// each frequency (Hz): `(real, imaginary)` arrays.
#[pyfunction]
#[pyo3(signature = (car, freqs, response="r_dz_ddot", input="r_1", speed=20.0))]
fn frf(
    py: Python<'_>,
    car: &Car,
    freqs: Vec<f64>,
    response: &str,
    input: &str,
    speed: f64,
) -> PyResult<(Vec<f64>, Vec<f64>)> {
    let model = car.linear(py)?;
    let response = Response::parse(response).map_err(python_error)?;
    let road = PaperSine::paper(model.wheelbase()).map_err(python_error)?;
    let input = RoadInput::parse(input, &road, speed).map_err(python_error)?;
    check_frequencies(&freqs).map_err(python_error)?;
    let values: Vec<(f64, f64)> = py.detach(|| {
        freqs
            .iter()
            .map(|&f| {
                let h = frequency_response(&model, response, &input, f);
                (h.re, h.im)
            })
            .collect()
    });
    Ok(values.into_iter().unzip())
}

/// The coordinates of eq. 5, in order.
#[pyfunction]
fn coordinates() -> Vec<&'static str> {
    Coordinate::ALL.iter().map(|q| q.name()).collect()
}

/// The parameters: `(name, unit, description)` for each.
#[pyfunction]
fn parameters() -> Vec<(&'static str, &'static str, &'static str)> {
    PARAMETERS
        .iter()
        .map(|p| (p.name, p.kind.unit(), p.description))
        .collect()
}

/// The SI unit of each named column (the core's one table of units), `None` for a name no
/// result is written under.
#[pyfunction]
fn units(names: Vec<String>) -> Vec<Option<&'static str>> {
    names
        .iter()
        .map(|n| fullcar::analysis::column_unit(n))
        .collect()
}

/// The road file of a road of `kind` with every setting at its default, as `fullcar road`
/// writes it (what the docstrings of `fullcar.roads` are checked against).
#[pyfunction]
fn road_defaults(kind: &str) -> PyResult<String> {
    let request = RoadRequest {
        kind: Some(kind.to_string()),
        ..RoadRequest::default()
    };
    let spec = fullcar::config::road(&request).map_err(python_error)?;
    Ok(fullcar::config::road_to_toml(&spec, None))
}

#[pymodule]
fn _fullcar(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Car>()?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(modes, m)?)?;
    m.add_function(wrap_pyfunction!(frf, m)?)?;
    m.add_function(wrap_pyfunction!(spectral, m)?)?;
    m.add_function(wrap_pyfunction!(spectral_psd, m)?)?;
    m.add_function(wrap_pyfunction!(coordinates, m)?)?;
    m.add_function(wrap_pyfunction!(parameters, m)?)?;
    m.add_function(wrap_pyfunction!(units, m)?)?;
    m.add_function(wrap_pyfunction!(road_defaults, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
