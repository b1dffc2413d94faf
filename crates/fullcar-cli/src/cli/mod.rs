//! The command line: flags parsed by clap, validated into the library's settings, then run.

mod equations;
mod fmu;
mod frf;
mod matrices;
mod modes;
mod optimise;
pub use optimise::Infeasible;
mod params;
mod plot;
mod progress;
mod reproduce;
mod road;
mod serve;
mod shell;
mod simulate;
pub(crate) mod spectral;
mod sweep;
pub mod words;

use std::path::PathBuf;

use clap::builder::PossibleValuesParser;
use clap::{Args, Parser, Subcommand, ValueEnum};
use fullcar::config::RoadRequest;
use fullcar::config::{parse_assignment, read_vehicle_file};
use fullcar::model::{Contact, Control, ModelVariant, Params, Value, Vehicle};
use fullcar::numerics::Method;
use fullcar::road::{PaperSine, RoadSpec, SineSettings};

/// Ride dynamics of a 14-DOF full car with a passenger seat, simulated exactly.
#[derive(Debug, Parser)]
#[command(name = "fullcar", version, about, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
    /// No progress bar, even on a terminal (none is drawn when standard error is not one).
    #[arg(long, global = true)]
    quiet: bool,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// One run over a road (the paper's sine by default): peaks, comfort, road holding, and
    /// with --out the whole time history.
    #[command(after_help = simulate::EXAMPLES)]
    Simulate(simulate::SimulateArgs),
    /// Peaks, comfort and road holding as one parameter, or the speed, takes a range of values.
    #[command(after_help = sweep::EXAMPLES)]
    Sweep(sweep::SweepArgs),
    /// Every study of the paper, as data, figures and a summary, from one command.
    #[command(after_help = reproduce::EXAMPLES)]
    Reproduce(reproduce::ReproduceArgs),
    /// Natural frequencies, damping ratios and mode shapes, and the speeds they make peaks at.
    #[command(after_help = modes::EXAMPLES)]
    Modes(modes::ModesArgs),
    /// Steady-state frequency response from the road to any response, or against speed.
    #[command(after_help = frf::EXAMPLES)]
    Frf(frf::FrfArgs),
    /// Design parameters chosen to minimise a comfort or road-holding column over operating
    /// speeds, subject to constraints (particle swarm).
    #[command(after_help = optimise::EXAMPLES)]
    Optimise(optimise::OptimiseArgs),
    /// The car as an FMI 2.0 or 3.0 co-simulation FMU that other simulators load (FMPy,
    /// OpenModelica, Simulink).
    #[command(after_help = fmu::EXAMPLES)]
    Fmu(fmu::FmuArgs),
    /// The model's matrices M, C, K, F and A, B, C_y, D_y with named rows and columns.
    #[command(after_help = matrices::EXAMPLES)]
    Matrices(matrices::MatricesArgs),
    /// The 14 equations of motion written out from the model, symbolically.
    #[command(after_help = equations::EXAMPLES)]
    Equations(equations::EquationsArgs),
    /// Print a road's settings as TOML, and draw or write its profile.
    #[command(after_help = road::EXAMPLES)]
    Road(road::RoadCommandArgs),
    /// Print the parameters in force, as TOML that `--config` loads back unchanged.
    #[command(after_help = params::EXAMPLES)]
    Params(params::ParamsArgs),
    /// Draw any CSV the tool writes: columns against a column, in the units an engineer reads.
    #[command(after_help = plot::EXAMPLES)]
    Plot(plot::PlotArgs),
    /// The linear car's stationary response on a random road, from the road's PSD: every
    /// r.m.s. exact, no seeds.
    #[command(after_help = spectral::EXAMPLES)]
    Spectral(spectral::SpectralArgs),
    /// The explorer in the browser: the car on sliders, its runs, sweeps, modes and frequency
    /// responses drawn as they change, over a JSON API on a local port.
    #[command(after_help = serve::EXAMPLES)]
    Serve(serve::ServeArgs),
    /// Shell completions for bash, zsh, fish, elvish or PowerShell, on standard output.
    #[command(after_help = shell::COMPLETION_EXAMPLES)]
    Completions(shell::CompletionsArgs),
    /// The manual pages, generated from the same definitions as `--help`.
    #[command(after_help = shell::MAN_EXAMPLES)]
    Man(shell::ManArgs),
}

/// The options that choose the car's settings: a parameter file and single overrides (all a
/// command takes when it reads only the car's geometry, as `road` does).
#[derive(Debug, Args)]
pub struct CarArgs {
    /// TOML file of settings (names as in `fullcar params`); unlisted ones keep their defaults
    /// (Table 1, the paper's linear, passive car).
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    #[arg(long = "set", value_name = "NAME=VALUE", help = set_help())]
    set: Vec<String>,
}

/// The options that choose the car: its settings, and the words for its contact and control.
#[derive(Debug, Args)]
pub struct ModelArgs {
    #[command(flatten)]
    car: CarArgs,
    /// How the tyres meet the road: linear (the paper's model, a tyre can pull) or unilateral
    /// (a tyre only pushes; wheels leave the road), over the config's `contact` [default: the
    /// config's, else linear].
    #[arg(long, value_parser = PossibleValuesParser::new(Contact::NAMES))]
    contact: Option<String>,
    /// The suspension's control at all four corners, over the config's: passive (the paper's
    /// dampers), skyhook, groundhook or hybrid semi-active dampers (c_wz_min, c_wz_max,
    /// c_wz_hook, alpha_wz), or lqr, an active suspension (weights lqr_acceleration,
    /// lqr_travel, lqr_tyre, lqr_force); gains set are kept [default: the config's, else
    /// passive].
    #[arg(long, value_parser = PossibleValuesParser::new(Control::NAMES))]
    control: Option<String>,
}

/// The help of `--set`, from the settings table: every group and setting beyond the paper's.
fn set_help() -> String {
    use fullcar::model::settings::{SETTINGS, Section};
    let paper = fullcar::model::settings::paper_groups();
    // A per-wheel parameter beyond the paper's (`c_r1`..`c_r4`) by its group, once.
    let groups: Vec<(&str, Vec<&str>)> = fullcar::model::settings::groups().collect();
    let mut beyond: Vec<String> = Vec::new();
    for setting in SETTINGS.iter().filter(|s| s.section != Section::Paper) {
        let name = groups
            .iter()
            .find(|(_, members)| members.contains(&setting.name))
            .map_or_else(
                || setting.name.replacen("wn", "w", 1),
                |(g, _)| g.to_string(),
            );
        if !beyond.contains(&name) {
            beyond.push(name);
        }
    }
    format!(
        "Override one setting, SI units: a Table 1 parameter, a group of four wheels ({}), or a setting beyond the paper ({}), each per corner too (k_w1z_stop, alpha_w3z, …) and per axle with _front or _rear (k_wz_front: wheels 1 and 2, c_wz_min_rear: 3 and 4); words as control=skyhook; repeatable, groups before axles before single corners, applied after --config. Names, units and defaults: `fullcar params --list`",
        paper.join(", "),
        beyond.join(", ")
    )
}

impl CarArgs {
    /// The car: the defaults, then the file, then the `--set` flags (one source: groups before
    /// single corners), the settings beyond the paper checked.
    fn vehicle(&self) -> Result<Vehicle, fullcar::Error> {
        self.vehicle_with(&[])
    }

    /// The same, with `words` (`contact`, `control`) set last.
    fn vehicle_with(&self, words: &[(&str, &Option<String>)]) -> Result<Vehicle, fullcar::Error> {
        use fullcar::config::ConfigError;
        let mut vehicle = match &self.config {
            Some(path) => read_vehicle_file(path)?,
            None => Vehicle::default(),
        };
        let sets = self
            .set
            .iter()
            .map(|text| parse_assignment(text, "--set"))
            .collect::<Result<Vec<_>, _>>()?;
        let in_origin = |origin: &str| {
            let origin = origin.to_string();
            move |source| ConfigError::Param { origin, source }
        };
        vehicle.apply(sets).map_err(in_origin("--set"))?;
        for &(name, word) in words {
            if let Some(word) = word {
                vehicle
                    .set_value(name, Value::Word(word.clone()))
                    .map_err(in_origin(&format!("--{name}")))?;
            }
        }
        vehicle.nonlinear.validate()?;
        Ok(vehicle)
    }

    /// Records the parameter file as an input, which no output may replace.
    fn declare_inputs(&self, outputs: &mut crate::output::OutputFiles) {
        if let Some(path) = &self.config {
            outputs.input("--config", path);
        }
    }
}

impl ModelArgs {
    /// The car: [`CarArgs::vehicle`], then `--contact` and `--control`; the parameters not yet
    /// checked (a sweep may override a bad one).
    fn vehicle(&self) -> Result<Vehicle, fullcar::Error> {
        self.car
            .vehicle_with(&[("contact", &self.contact), ("control", &self.control)])
    }

    /// The paper's parameters of the car, for the commands that describe the linear model, and
    /// the note to print (on standard error, once the command has succeeded) if the car has
    /// nonlinear elements, which do not act there.
    fn linear_params(&self, command: &str) -> Result<(Params, LinearNote), fullcar::Error> {
        let vehicle = self.vehicle()?;
        let parts = crate::output::nonlinear_parts(&vehicle.nonlinear);
        let note = (!parts.is_empty()).then(|| {
            format!(
                "fullcar {command}: note: describes the paper's linear, passive model, tyres in contact; it leaves out: {}",
                parts.join(", ")
            )
        });
        Ok((vehicle.params, LinearNote(note)))
    }
}

impl ModelArgs {
    /// The car's linear model for the commands that describe one (modes, frf, matrices): the
    /// closed loop of an active suspension, and the note to print once the command has
    /// succeeded, naming what the linear model leaves out.
    fn linear_model(
        &self,
        command: &str,
        variant: ModelVariant,
    ) -> Result<(fullcar::model::FullCar, Params, LinearNote), fullcar::Error> {
        let vehicle = self.vehicle()?;
        let model = fullcar::analysis::linear_model(&vehicle, variant)?;
        let closed = if model.closed_loop {
            " with the active suspension's loop closed (LQR)"
        } else {
            ""
        };
        let note = (!model.left_out.is_empty()).then(|| {
            format!(
                "fullcar {command}: note: describes the linear model{closed}, tyres in contact; it leaves out: {}",
                model.left_out.join(", ")
            )
        });
        let note = note.or_else(|| {
            model
                .closed_loop
                .then(|| format!("fullcar {command}: note: describes the closed loop of the active suspension (LQR)"))
        });
        Ok((model.car, vehicle.params, LinearNote(note)))
    }
}

/// A note that a linear-only command leaves out the car's nonlinear elements: printed when the
/// command has done its work, so that a refusal stays one line.
struct LinearNote(Option<String>);

impl LinearNote {
    fn print(&self) {
        if let Some(note) = &self.0 {
            eprintln!("{note}");
        }
    }
}

/// The discretisation methods, as the command line names them.
#[derive(Debug, Clone, Copy, ValueEnum)]
enum MethodArg {
    /// First-order hold from one matrix exponential: exact for the sampled road.
    Exact,
    /// Forward Euler, as the paper; first order and only conditionally stable.
    Euler,
    /// Classic fourth-order Runge-Kutta.
    Rk4,
}

impl From<MethodArg> for Method {
    fn from(method: MethodArg) -> Self {
        match method {
            MethodArg::Exact => Method::Exact,
            MethodArg::Euler => Method::Euler,
            MethodArg::Rk4 => Method::Rk4,
        }
    }
}

/// The model variants, as the command line names them.
#[derive(Debug, Clone, Copy, ValueEnum)]
enum ModelArg {
    /// Lagrange's equations of the paper's energies: the model.
    Energy,
    /// Eq. 6-19 as printed, whose roll equation leaves out the seat's lateral element; for
    /// comparison only.
    PaperPrinted,
}

impl From<ModelArg> for ModelVariant {
    fn from(model: ModelArg) -> Self {
        match model {
            ModelArg::Energy => ModelVariant::Energy,
            ModelArg::PaperPrinted => ModelVariant::PaperPrinted,
        }
    }
}

impl ModelArgs {
    /// Records the parameter file as an input, which no output may replace.
    fn declare_inputs(&self, outputs: &mut crate::output::OutputFiles) {
        self.car.declare_inputs(outputs);
    }
}

impl RoadArgs {
    /// The measured profile's path as a road file should name it: absolute, since the road
    /// file may be saved anywhere and its paths are read relative to where it is.
    /// The profile is `--road-csv`'s, or the one the road file (or `--road-set file=…`) names.
    fn profile_path(&self, road_set: &[String]) -> Option<PathBuf> {
        let path = match &self.road_csv {
            Some(path) => path.clone(),
            None => {
                let request = self.request(road_assignments(road_set).ok()?);
                fullcar::config::road_inputs(&request)
                    .into_iter()
                    .find(|path| Some(path) != self.road_file.as_ref())?
            }
        };
        Some(std::fs::canonicalize(&path).unwrap_or(path))
    }

    /// The road as the core's files read it, with these `--road-set` settings.
    fn request(&self, settings: Vec<(String, String)>) -> RoadRequest {
        RoadRequest {
            kind: self.road.clone(),
            file: self.road_file.clone(),
            settings,
            profile: self.road_csv.clone(),
            settings_origin: "--road-set".into(),
            ..RoadRequest::default()
        }
    }

    /// Records every file the road reads as an input: the road file, the measured profile,
    /// and the profile the road file or `--road-set file=…` names.
    fn declare_inputs(&self, road_set: &[String], outputs: &mut crate::output::OutputFiles) {
        let Ok(settings) = road_assignments(road_set) else {
            // A malformed --road-set is refused when the road is built.
            return self.declare_given(outputs);
        };
        for path in fullcar::config::road_inputs(&self.request(settings)) {
            let flag = if Some(&path) == self.road_file.as_ref() {
                "--road-file"
            } else if Some(&path) == self.road_csv.as_ref() {
                "--road-csv"
            } else {
                "file of the road"
            };
            outputs.input(flag, &path);
        }
    }

    fn declare_given(&self, outputs: &mut crate::output::OutputFiles) {
        if let Some(path) = &self.road_file {
            outputs.input("--road-file", path);
        }
        if let Some(path) = &self.road_csv {
            outputs.input("--road-csv", path);
        }
    }
}

/// Where a command's report goes: standard output, or standard error when an output file is
/// standard output (`--out -`), so that the file's bytes are not mixed with words.
fn report(outputs: &crate::output::OutputFiles) -> Box<dyn std::io::Write> {
    if outputs.uses_stdout() {
        Box::new(std::io::stderr())
    } else {
        Box::new(std::io::stdout().lock())
    }
}

/// An output path as the report names it.
fn shown(path: &std::path::Path) -> String {
    if path.as_os_str() == "-" {
        "standard output".into()
    } else {
        path.display().to_string()
    }
}

/// The options of a run other than its speed and length: model, step, method and road.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Which equations: the energy-consistent model, or the paper's as printed.
    #[arg(long, value_enum, default_value_t = ModelArg::Energy)]
    model: ModelArg,
    /// Step and sample interval, s.
    #[arg(
        long,
        default_value_t = 0.001,
        value_name = "S",
        allow_hyphen_values = true
    )]
    dt: f64,
    /// Discretisation method.
    #[arg(long, value_enum, default_value_t = MethodArg::Exact)]
    method: MethodArg,
    /// Change a setting of the road, KEY=VALUE, repeatable: for the paper's sine (eq. 20)
    /// amplitude, lambda (half-wavelength), length, s_1..s_4 (wheel lags), m; for another
    /// --road its own (`fullcar road --road NAME` prints them).
    #[arg(long = "road-set", value_name = "KEY=VALUE")]
    road_set: Vec<String>,
}

impl RunArgs {
    /// The paper's sine road with the `--road-set` changes, checked.
    fn sine_settings(&self) -> Result<SineSettings, fullcar::Error> {
        let settings = road_assignments(&self.road_set)?;
        Ok(fullcar::config::sine_settings(&settings, "--road-set")?)
    }

    /// The paper's road for this car with the `--road-set` changes, checked.
    fn road(&self, params: &Params) -> Result<PaperSine, fullcar::Error> {
        Ok(PaperSine::new(&self.sine_settings()?, params.a + params.b)?)
    }
}

/// How comfort is evaluated (ISO 2631-1).
#[derive(Debug, Args)]
pub struct ComfortArgs {
    /// Comfort factor k_z of the seat's vertical axis in the total value a_v (seat surface: 1).
    #[arg(
        long = "k-z",
        default_value_t = 1.0,
        value_name = "FACTOR",
        allow_hyphen_values = true
    )]
    k_z: f64,
    /// Comfort factor k_y of the seat's lateral axis (seat surface: 1).
    #[arg(
        long = "k-y",
        default_value_t = 1.0,
        value_name = "FACTOR",
        allow_hyphen_values = true
    )]
    k_y: f64,
    /// Integration time of the running r.m.s. for MTVV, s [default: ISO 2631-1's 1 s, or the
    /// whole run if shorter].
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    window: Option<f64>,
}

impl ComfortArgs {
    fn settings(&self) -> fullcar::analysis::ComfortSettings {
        fullcar::analysis::ComfortSettings {
            k_z: self.k_z,
            k_y: self.k_y,
            window: self.window,
        }
    }
}

/// The options that choose a road other than the paper's sine (`simulate`, `sweep`, `road`).
#[derive(Debug, Args)]
pub struct RoadArgs {
    /// The road: paper-sine (eq. 20), bump, step, pothole, iso8608, measured, crg; its
    /// settings go in --road-set KEY=VALUE (`fullcar road --road NAME` lists them) [default:
    /// paper-sine, or measured with --road-csv].
    #[arg(long, value_name = "NAME")]
    road: Option<String>,
    /// A TOML road file instead: `type = "bump"` and its settings; or an OpenCRG surface,
    /// FILE.crg (`--road crg` may be given with it).
    #[arg(long, value_name = "FILE")]
    road_file: Option<PathBuf>,
    /// The profile of a measured road: CSV with a header and columns distance, right, left (m).
    #[arg(long, value_name = "FILE")]
    road_csv: Option<PathBuf>,
    /// Seed of the random phases of --road iso8608.
    #[arg(long, value_name = "N", allow_hyphen_values = true, value_parser = whole_u64)]
    pub(crate) seed: Option<u64>,
}

/// Bad input that only the command line can see (two outputs on one file, an output that is an
/// input, a flag's value out of its range): one line, exit code 2.
#[derive(Debug)]
pub struct Usage(pub String);

impl std::fmt::Display for Usage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Usage {}

/// A whole number for a count or a seed: clap's own message for `-1` or `1e3` says only
/// "invalid digit".
pub(crate) fn whole_u64(text: &str) -> Result<u64, String> {
    text.trim()
        .parse()
        .map_err(|_| format!("it must be a whole number from 0 to {}", u64::MAX))
}

/// A whole number held in memory (a count of particles).
pub(crate) fn whole_usize_parser(text: &str) -> Result<usize, String> {
    text.trim()
        .parse()
        .map_err(|_| format!("it must be a whole number from 0 to {}", usize::MAX))
}

/// Speeds given by `--speeds`, m/s: a list `v1,v2,…` or a range `FROM:TO:STEP` (the last
/// value included when it is on the grid), spelled the same in every command that takes them.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedList(pub Vec<f64>);

/// The value name of `--speeds` in every command.
pub const SPEEDS: &str = "SPEEDS";

/// `--speeds`: the list or the range, each value a finite number; the range's own rules (a
/// step leading from FROM to TO, a bounded count) are the sweep's.
pub(crate) fn speeds_parser(text: &str) -> Result<SpeedList, String> {
    let number = |part: &str| -> Result<f64, String> {
        let value: f64 = part
            .trim()
            .parse()
            .map_err(|_| format!("`{}` is not a number", part.trim()))?;
        if value.is_finite() {
            Ok(value)
        } else {
            Err(format!("`{}` is not a finite number", part.trim()))
        }
    };
    if text.contains(':') {
        let parts: Vec<&str> = text.split(':').collect();
        let [from, to, step] = parts[..] else {
            return Err("a range is FROM:TO:STEP, m/s (3:50:0.1), a list v1,v2,…".into());
        };
        let (from, to, step) = (number(from)?, number(to)?, number(step)?);
        fullcar::analysis::range(from, to, step)
            .map(SpeedList)
            .map_err(|error| match error {
                fullcar::analysis::SweepError::TooManyValues(count) => format!(
                    "the range has {} speeds, more than the {} a sweep takes",
                    fullcar::Num(count.round()),
                    fullcar::analysis::MAX_SWEEP_VALUES
                ),
                _ => format!(
                    "the range {from}:{to}:{step} is empty: the step must be non-zero and lead from FROM to TO"
                ),
            })
    } else {
        text.split(',')
            .map(number)
            .collect::<Result<_, _>>()
            .map(SpeedList)
    }
}

/// A flag's old spelling, kept hidden so that command lines written for an earlier version
/// still run: the value given under either name, with a note on standard error naming the new
/// one; both at once is refused.
pub(crate) fn renamed<T: Clone>(
    command: &str,
    (new_flag, new): (&str, &Option<T>),
    (old_flag, old): (&str, &Option<T>),
) -> Result<Option<T>, Usage> {
    match (new, old) {
        (Some(_), Some(_)) => Err(Usage(format!(
            "{old_flag} is the old name of {new_flag}: give {new_flag} alone"
        ))),
        (None, Some(value)) => {
            note_later(format!(
                "fullcar {command}: note: {old_flag} is now {new_flag}; the old name still works but will go"
            ));
            Ok(Some(value.clone()))
        }
        (new, None) => Ok(new.clone()),
    }
}

/// The `--road-set KEY=VALUE` texts as `(key, value)`, values kept as text: each road parses
/// its own (`side=left`, `height=0.1`).
fn road_assignments(road_set: &[String]) -> Result<Vec<(String, String)>, fullcar::Error> {
    road_set
        .iter()
        .map(|text| match text.split_once('=') {
            Some((key, value)) => Ok((key.trim().to_string(), value.trim().to_string())),
            None => Err(fullcar::config::ConfigError::BadAssignment {
                origin: "--road-set".into(),
                text: text.clone(),
            }
            .into()),
        })
        .collect()
}

impl RoadArgs {
    /// The road chosen, with the `--road-set` settings after the file's and `--seed` last.
    fn spec(&self, road_set: &[String]) -> Result<RoadSpec, fullcar::Error> {
        let mut settings = road_assignments(road_set)?;
        if let Some(seed) = self.seed {
            settings.push(("seed".into(), seed.to_string()));
        }
        let request = RoadRequest {
            kind: self.road.clone(),
            file: self.road_file.clone(),
            settings,
            profile: self.road_csv.clone(),
            settings_origin: "--road-set".into(),
            ..RoadRequest::default()
        };
        Ok(fullcar::config::road(&request)?)
    }
}

/// Warns on standard error when a run at `speed` with step `dt` samples the road too coarsely
/// for its content (samples `v·dt` apart resolve wavenumbers up to `1 / (2 v dt)`), or samples
/// the response too coarsely for its peaks (fewer than 10 samples a period of the car's fastest
/// mode, or of the sine road's frequency).
fn warn_if_undersampled(
    road: &dyn fullcar::road::Road,
    spec: &RoadSpec,
    car: &fullcar::model::FullCar,
    speed: f64,
    dt: f64,
) {
    for warning in fullcar::analysis::sampling_warnings(road, spec, car, speed, dt) {
        print_warning(&warning);
    }
}

/// A run's warning on standard error, its settings named as flags.
fn print_warning(warning: &fullcar::analysis::RunWarning) {
    eprintln!("fullcar: warning: {}", warning.describe(&words::Flags));
}

/// A warning on the track width of an isotropic road (`track_width_warning`), printed once
/// the command has succeeded.
fn warn_on_track_width(spec: &RoadSpec, params: &fullcar::model::Params) {
    if let Some(warning) = fullcar::analysis::track_width_warning(spec, params) {
        note_later(format!(
            "fullcar: warning: {}",
            warning.describe(&words::Flags)
        ));
    }
}

/// The memory the system can give this process now, bytes (`MemAvailable` of
/// `/proc/meminfo`); `None` where that is not known.
fn available_memory() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// Refuses, before it starts, work that needs more memory than is available (with room for the
/// rest of the process: at most 80 % of it).
fn check_memory(needed: f64, what: &str) -> Result<(), Usage> {
    match available_memory() {
        Some(available) if needed > 0.8 * available => Err(Usage(format!(
            "{what} would need about {:.1} GB of memory, more than the {:.1} GB available: use a shorter --duration or a longer --dt",
            needed / 1e9,
            available / 1e9
        ))),
        _ => Ok(()),
    }
}

/// Runs a parsed command line.
/// Notes printed once the command has succeeded (an old spelling used), so that a refusal
/// stays one line.
static NOTES: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());

/// Keeps a note for standard error, printed if the command succeeds.
fn note_later(note: String) {
    if let Ok(mut notes) = NOTES.lock() {
        notes.push(note);
    }
}

pub fn run(cli: Cli) -> anyhow::Result<()> {
    progress::QUIET.store(cli.quiet, std::sync::atomic::Ordering::Relaxed);
    let result = run_command(cli);
    if result.is_ok()
        && let Ok(notes) = NOTES.lock()
    {
        for note in notes.iter() {
            eprintln!("{note}");
        }
    }
    result
}

fn run_command(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Simulate(args) => simulate::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Reproduce(args) => reproduce::run(&args),
        Command::Equations(args) => equations::run(&args),
        Command::Matrices(args) => matrices::run(&args),
        Command::Fmu(args) => fmu::run(&args),
        Command::Optimise(args) => optimise::run(&args),
        Command::Modes(args) => modes::run(&args),
        Command::Frf(args) => frf::run(&args),
        Command::Road(args) => road::run(&args),
        Command::Params(args) => params::run(&args),
        Command::Plot(args) => plot::run(&args),
        Command::Spectral(args) => spectral::run(&args),
        Command::Serve(args) => serve::run(&args),
        Command::Completions(args) => shell::completions(&args),
        Command::Man(args) => shell::man(&args),
    }
}

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    #[test]
    fn the_command_line_definition_is_consistent() {
        // clap checks duplicate names, conflicts and requirements only when asked, or at run
        // time in debug builds; this catches them for every subcommand at once.
        super::Cli::command().debug_assert();
    }
}
