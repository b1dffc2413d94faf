//! Sweeps: the peaks of every response as one parameter, or the speed, takes a list of values.

use std::collections::HashMap;
use std::sync::Arc;

use rayon::prelude::*;

use super::comfort::{ComfortError, ComfortSettings};
use super::outputs::{Outputs, Plan, PlanError, RunSummary};
use crate::model::{FullCar, ModelVariant, Nonlinear, ParamError, Params};
use crate::numerics::{
    BatchRun, Discrete, DiscretiseError, Method, PwlModel, RunError, RunSettings, Stepping, Stop,
    batch_reduce_until,
};
use crate::road::{Road, RoadError, RoadSpec};
use crate::{Num, Setting, Vocabulary};

/// How long each run of a sweep lasts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RunLength {
    /// The same time for every run, s (the paper's 6.25 s; see `docs/model.md`).
    Duration(f64),
    /// The same road distance for every run, m; each run's duration is `distance / v`,
    /// rounded to the nearest step.
    Distance(f64),
}

/// What a sweep holds fixed: the car, the road, the run's length, step and method, and what
/// each run reports.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepBase {
    /// Parameters of the car (the swept one is overwritten).
    pub params: Params,
    /// The road (the paper's sine: `RoadSpec::default()`).
    pub road: RoadSpec,
    /// Speed for sweeps of a model parameter, m/s.
    pub speed: f64,
    /// Length of each run.
    pub length: RunLength,
    /// Step, s.
    pub dt: f64,
    /// Discretisation method.
    pub method: Method,
    /// Which equations the car follows.
    pub variant: ModelVariant,
    /// The car's nonlinear elements (default: none, the paper's linear car).
    pub nonlinear: Nonlinear,
    /// How comfort is evaluated.
    pub comfort: ComfortSettings,
    /// What each run reports (default: everything).
    pub outputs: Outputs,
}

/// Why a sweep cannot run.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepError {
    /// The swept name is neither `speed` nor a parameter.
    UnknownParam(ParamError),
    /// A value would make the car invalid.
    InvalidValue {
        /// The swept name.
        name: String,
        /// The offending value.
        value: f64,
        /// Why it is not allowed.
        source: ParamError,
    },
    /// The sweep has no values.
    Empty,
    /// The sweep has more values than [`MAX_SWEEP_VALUES`].
    TooManyValues(f64),
    /// More seeds than [`MAX_SWEEP_VALUES`].
    TooManySeeds(u64),
    /// The runs of the sweep add up to more samples than [`MAX_SWEEP_SAMPLES`].
    TooMuchWork(f64),
    /// The step of a range is zero or not finite.
    BadStep(f64),
    /// A bound of a range is not finite.
    BadBound {
        /// [`Setting::From`] or [`Setting::To`].
        setting: Setting,
        /// Its value.
        value: f64,
    },
    /// The step goes away from `to`.
    WrongSign {
        /// Start.
        from: f64,
        /// End.
        to: f64,
        /// Step.
        step: f64,
    },
    /// A run-length distance with a speed of zero never ends.
    ZeroSpeedDistance {
        /// The distance, m.
        distance: f64,
        /// The speed, m/s.
        speed: f64,
    },
    /// The run-length distance is not positive.
    BadDistance(f64),
    /// The fixed parameters are not valid.
    Params(ParamError),
    /// The road's settings.
    Road(RoadError),
    /// The comfort settings.
    Comfort(ComfortError),
    /// No seeds.
    NoSeeds,
    /// Several seeds asked for on a road that is not random.
    SeedsNeedRandomRoad(String),
    /// The seeds `first, first + 1, …` would run past `u64::MAX`.
    SeedsOverflow {
        /// The first seed.
        first: u64,
        /// How many seeds.
        count: u64,
    },
    /// Given up on request ([`sweep_until`]'s `stop`).
    Stopped,
    /// One run's settings.
    Run {
        /// The swept name.
        name: String,
        /// The value.
        value: f64,
        /// Why the run cannot be done.
        source: RunError,
    },
}

impl SweepError {
    /// The error in one line, the settings named in `words`.
    pub fn describe(&self, words: &dyn Vocabulary) -> String {
        match self {
            SweepError::UnknownParam(e) => format!("{}: {e}", words.name(Setting::Param)),
            SweepError::InvalidValue {
                name,
                value,
                source,
            } => format!("sweep value {} of {name}: {source}", Num(*value)),
            SweepError::Empty => "the sweep has no values".to_string(),
            SweepError::Stopped => "the sweep was stopped on request".to_string(),
            SweepError::TooManyValues(count) => format!(
                "the sweep would have {} values, more than the {MAX_SWEEP_VALUES} one sweep may hold",
                Num(count.round())
            ),
            SweepError::TooManySeeds(count) => format!(
                "{} is not allowed: at most {MAX_SWEEP_VALUES} roads",
                words.assignment(Setting::Seeds, count)
            ),
            SweepError::TooMuchWork(samples) => format!(
                "the sweep's runs add up to {} samples, more than the {MAX_SWEEP_SAMPLES:e} one sweep may compute (hours of work): use fewer values, a shorter run or a longer {}",
                Num(crate::significant(*samples, 4)),
                words.name(Setting::Dt)
            ),
            SweepError::BadStep(step) => format!(
                "{} is not allowed: it must be a finite number other than zero",
                words.assignment(Setting::Step, &Num(*step))
            ),
            SweepError::BadBound { setting, value } => format!(
                "{} is not allowed: it must be a finite number",
                words.assignment(*setting, &Num(*value))
            ),
            SweepError::WrongSign { from, to, step } => format!(
                "{} goes the wrong way from {} to {}: use {}",
                words.assignment(Setting::Step, &Num(*step)),
                words.assignment(Setting::From, &Num(*from)),
                words.assignment(Setting::To, &Num(*to)),
                words.assignment(Setting::Step, &Num(-step))
            ),
            SweepError::ZeroSpeedDistance { distance, speed } => format!(
                "{} m at speed {} m/s: the speed must be greater than zero",
                words.assignment(Setting::Distance, &Num(*distance)),
                Num(*speed)
            ),
            SweepError::BadDistance(distance) => format!(
                "{} is not allowed: it must be a finite number of metres greater than zero",
                words.assignment(Setting::Distance, &Num(*distance))
            ),
            SweepError::Params(e) => e.to_string(),
            SweepError::Road(e) => e.to_string(),
            SweepError::Comfort(e) => e.describe(words),
            SweepError::NoSeeds => format!(
                "{} is not allowed: at least one road",
                words.assignment(Setting::Seeds, &0)
            ),
            SweepError::SeedsOverflow { first, count } => format!(
                "{} with {} runs past the largest seed {}: use a smaller {} or fewer {}",
                words.assignment(Setting::Seed, first),
                words.assignment(Setting::Seeds, count),
                u64::MAX,
                words.name(Setting::Seed),
                words.name(Setting::Seeds)
            ),
            SweepError::SeedsNeedRandomRoad(road) => format!(
                "{} needs {}: the road `{road}` has no seed",
                words.name(Setting::Seeds),
                words.assignment(Setting::Road, &"iso8608")
            ),
            SweepError::Run {
                name,
                value,
                source,
            } => format!("at {name} = {}: {}", Num(*value), source.describe(words)),
        }
    }
}

crate::words::display_with_plain_names!(SweepError);

impl From<ParamError> for SweepError {
    fn from(error: ParamError) -> Self {
        SweepError::Params(error)
    }
}

impl From<RoadError> for SweepError {
    fn from(error: RoadError) -> Self {
        SweepError::Road(error)
    }
}

impl From<ComfortError> for SweepError {
    fn from(error: ComfortError) -> Self {
        SweepError::Comfort(error)
    }
}

impl From<PlanError> for SweepError {
    fn from(error: PlanError) -> Self {
        match error {
            PlanError::Comfort(e) => SweepError::Comfort(e),
            PlanError::Nonlinear(e) => SweepError::Params(e),
        }
    }
}

/// The most values one sweep may hold: a million runs, hours of work.
pub const MAX_SWEEP_VALUES: usize = 1_000_000;

/// The most samples all the runs of one sweep may add up to: 1e10, about ten minutes of the
/// batched kernel on two cores (the 471-speed sweep is 2.9 million samples in 0.2 s), hours
/// for a parameter sweep.
pub const MAX_SWEEP_SAMPLES: f64 = 1e10;

/// The values `from, from + step, …` up to `to`, inclusive when `to` is on the grid (to 1e-9
/// of a step). Each value is rounded to the decimals of `from` and `step`, so 3 to 50 by 0.1
/// gives exactly 471 values 3, 3.1, …, 50 with no floating drift.
pub fn range(from: f64, to: f64, step: f64) -> Result<Vec<f64>, SweepError> {
    for (setting, value) in [(Setting::From, from), (Setting::To, to)] {
        if !value.is_finite() {
            return Err(SweepError::BadBound { setting, value });
        }
    }
    if !step.is_finite() || step == 0.0 {
        return Err(SweepError::BadStep(step));
    }
    // Divided first: `to − from` overflows for bounds near ±f64::MAX.
    let intervals = to / step - from / step;
    if intervals < -1e-9 {
        return Err(SweepError::WrongSign { from, to, step });
    }
    let count = (intervals + 1e-9).floor() + 1.0;
    if !(1.0..=MAX_SWEEP_VALUES as f64).contains(&count) {
        return Err(SweepError::TooManyValues(count));
    }
    let count = count as usize;
    let decimals = decimals(from).max(decimals(step));
    Ok((0..count)
        .map(|i| {
            let value = from + i as f64 * step;
            match decimals {
                Some(d) => format!("{value:.d$}")
                    .parse()
                    .expect("a formatted float parses"),
                None => value,
            }
        })
        .collect())
}

/// Digits after the decimal point in the shortest form of `x`; `None` for exponent forms.
fn decimals(x: f64) -> Option<usize> {
    let text = x.to_string();
    if text.contains('e') {
        return None;
    }
    Some(
        text.split_once('.')
            .map_or(0, |(_, fraction)| fraction.len()),
    )
}

/// The steps of a run at `speed` of the sweep's length.
fn steps_at(base: &SweepBase, name: &str, value: f64, speed: f64) -> Result<usize, SweepError> {
    let duration = match base.length {
        RunLength::Duration(duration) => duration,
        RunLength::Distance(distance) => {
            if !(distance.is_finite() && distance > 0.0) {
                return Err(SweepError::BadDistance(distance));
            }
            if speed <= 0.0 {
                return Err(SweepError::ZeroSpeedDistance { distance, speed });
            }
            // Rounded to the nearest step, then checked like any run.
            (distance / speed / base.dt).round().max(1.0) * base.dt
        }
    };
    let settings = RunSettings {
        speed,
        duration,
        dt: base.dt,
        method: base.method,
    };
    settings.steps().map_err(|source| SweepError::Run {
        name: name.to_string(),
        value,
        source,
    })
}

/// The summary of every response at each value of `name` (`speed`, a parameter, or a group),
/// with the groups of `base.outputs`.
///
/// Every value is checked before any run starts. A speed sweep shares one model and one
/// discretisation and goes through the batched kernel; a parameter sweep builds and
/// discretises the car once per value and runs the values in parallel, each streamed (its
/// memory does not grow with the run's length). A road is built once for every footprint the
/// sweep meets, so sweeping a stiffness over a random road synthesises it once. `progress` is
/// called with the number of runs finished since the last call.
pub fn sweep(
    base: &SweepBase,
    name: &str,
    values: &[f64],
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<RunSummary>, SweepError> {
    sweep_on(base, name, values, progress, None)
}

/// [`sweep`], given up with [`SweepError::Stopped`] soon after `stop` is requested (from
/// another thread: an interrupt): within a few hundred steps of the batched kernel, or when
/// the runs under way of a parameter sweep end.
pub fn sweep_until(
    base: &SweepBase,
    name: &str,
    values: &[f64],
    progress: &(dyn Fn(usize) + Sync),
    stop: &Stop,
) -> Result<Vec<RunSummary>, SweepError> {
    let mut each = sweep_over(base, name, values, progress, Roads::Own, stop)?;
    Ok(each.pop().unwrap_or_default())
}

/// [`sweep`], a speed sweep on a road already built from `base.road` for the car's footprint
/// and at least the sweep's extent (an optimisation runs many sweeps on one random road; its
/// synthesis can cost more than the runs).
pub fn sweep_on(
    base: &SweepBase,
    name: &str,
    values: &[f64],
    progress: &(dyn Fn(usize) + Sync),
    built: Option<&dyn Road>,
) -> Result<Vec<RunSummary>, SweepError> {
    let roads = match built {
        Some(road) => Roads::Built(road),
        None => Roads::Own,
    };
    let mut each = sweep_over(base, name, values, progress, roads, &Stop::default())?;
    Ok(each.pop().unwrap_or_default())
}

/// The roads a sweep drives on.
#[derive(Clone, Copy)]
enum Roads<'a> {
    /// `base.road`, built for the sweep.
    Own,
    /// A road already built.
    Built(&'a dyn Road),
    /// `base.road` with each of these seeds: one sweep per seed.
    Seeds(&'a [u64]),
}

/// The sweep of `name` over `values` on each of `roads`: one list of summaries per road. A
/// speed sweep steps every run on every road together in the batched kernel; a parameter
/// sweep runs each value on its own, in parallel.
fn sweep_over(
    base: &SweepBase,
    name: &str,
    values: &[f64],
    progress: &(dyn Fn(usize) + Sync),
    roads: Roads,
    stop: &Stop,
) -> Result<Vec<Vec<RunSummary>>, SweepError> {
    if values.is_empty() {
        return Err(SweepError::Empty);
    }
    if values.len() > MAX_SWEEP_VALUES {
        return Err(SweepError::TooManyValues(values.len() as f64));
    }
    if name != "speed" {
        if let Roads::Seeds(seeds) = roads {
            // Each seed's sweep on its own road, the seeds in parallel as well as the values.
            return seeds
                .par_iter()
                .map(|seed| {
                    let mut seeded = base.clone();
                    seeded.road = base.road.with_seed(*seed)?;
                    sweep_over(&seeded, name, values, progress, Roads::Own, stop)
                        .map(|mut each| each.pop().unwrap_or_default())
                })
                .collect();
        }
        // What does not act on the car (a damper's coefficient under a semi-active control or
        // a table) is not swept as if it did.
        let vehicle = crate::model::Vehicle {
            params: base.params.clone(),
            nonlinear: base.nonlinear.clone(),
        };
        vehicle.acts(name).map_err(SweepError::UnknownParam)?;
    }
    let car_at = |value: f64| -> Result<(Params, f64), SweepError> {
        let mut params = base.params.clone();
        if name == "speed" {
            return Ok((params, value));
        }
        params.set(name, value).map_err(SweepError::UnknownParam)?;
        params
            .validate()
            .map_err(|source| SweepError::InvalidValue {
                name: name.to_string(),
                value,
                source,
            })?;
        Ok((params, base.speed))
    };
    let mut cars = Vec::with_capacity(values.len());
    for &value in values {
        let (params, speed) = car_at(value)?;
        let steps = steps_at(base, name, value, speed)?;
        cars.push((params, speed, steps));
    }
    let work: f64 = cars.iter().map(|c| c.2 as f64 + 1.0).sum();
    if work > MAX_SWEEP_SAMPLES {
        return Err(SweepError::TooMuchWork(work));
    }
    let run_error = |value: f64, source: RunError| SweepError::Run {
        name: name.to_string(),
        value,
        source,
    };

    // The longest distance any run covers: a random road is synthesised that far.
    let extent = cars
        .iter()
        .map(|(_, speed, steps)| speed * *steps as f64 * base.dt)
        .fold(0.0, f64::max);
    if name == "speed" {
        let car = FullCar::with_variant(&base.params, base.variant)?;
        let owned: Vec<Box<dyn Road>> = match roads {
            Roads::Own => vec![base.road.build(&car.footprint(), extent)?],
            Roads::Built(_) => Vec::new(),
            // Each seed's road synthesised in parallel.
            Roads::Seeds(seeds) => seeds
                .par_iter()
                .map(|seed| {
                    Ok(base
                        .road
                        .with_seed(*seed)?
                        .build(&car.footprint(), extent)?)
                })
                .collect::<Result<_, SweepError>>()?,
        };
        let on: Vec<&dyn Road> = match roads {
            Roads::Built(road) => vec![road],
            _ => owned.iter().map(|r| r.as_ref()).collect(),
        };
        let shortest = cars.iter().map(|c| c.2).min().unwrap_or(0) as f64 * base.dt;
        let plan = Plan::new(
            &car,
            &base.nonlinear,
            &base.outputs,
            &base.comfort,
            shortest,
            base.dt,
        )?;
        let runs: Vec<BatchRun> = (0..on.len())
            .flat_map(|road| {
                cars.iter()
                    .map(move |&(_, speed, steps)| BatchRun { speed, steps, road })
            })
            .collect();
        let outcome = if plan.system().nonlinear().is_empty() {
            let discrete = Discrete::new(plan.system(), base.dt, base.method)
                .map_err(|e| run_error(values[0], e.into()))?;
            batch_reduce_until(
                Stepping::Linear(&discrete),
                &on,
                &runs,
                plan.probes(),
                progress,
                stop,
            )
        } else {
            if base.method != Method::Exact {
                let error = DiscretiseError::NonlinearNeedsExact(base.method);
                return Err(run_error(values[0], error.into()));
            }
            let model = PwlModel::new(plan.system(), base.dt)
                .map_err(|e| run_error(values[0], e.into()))?;
            batch_reduce_until(
                Stepping::Piecewise(&model),
                &on,
                &runs,
                plan.probes(),
                progress,
                stop,
            )
        };
        if outcome.stopped {
            return Err(SweepError::Stopped);
        }
        if let Some(r) = outcome.finite.iter().position(|f| !f) {
            return Err(run_error(values[r % values.len()], RunError::NotFinite));
        }
        let summaries: Vec<RunSummary> = outcome
            .reduced
            .iter()
            .zip(&outcome.events)
            .zip(&runs)
            .map(|((r, events), run)| {
                let mut summary = plan.summary(r, run.steps + 1);
                plan.apply_events(&mut summary, events);
                summary
            })
            .collect();
        return Ok(summaries
            .chunks(values.len())
            .map(|chunk| chunk.to_vec())
            .collect());
    }
    // Roads and plans first (they may depend on the swept values), so that a bad one stops the
    // sweep before any run; one road per footprint (wheelbase and tracks).
    let mut by_footprint: HashMap<[u64; 4], Arc<dyn Road>> = HashMap::new();
    let mut jobs = Vec::with_capacity(cars.len());
    for ((params, speed, steps), &value) in cars.iter().zip(values) {
        let car = FullCar::with_variant(params, base.variant)?;
        let footprint = car.footprint();
        let road = match by_footprint.get(&footprint.key()) {
            Some(road) => road.clone(),
            None => {
                let road: Arc<dyn Road> = Arc::from(base.road.build(&footprint, extent)?);
                by_footprint.insert(footprint.key(), road.clone());
                road
            }
        };
        let duration = *steps as f64 * base.dt;
        let plan = Plan::new(
            &car,
            &base.nonlinear,
            &base.outputs,
            &base.comfort,
            duration,
            base.dt,
        )?;
        let settings = RunSettings {
            speed: *speed,
            duration,
            dt: base.dt,
            method: base.method,
        };
        jobs.push((plan, road, settings, value));
    }
    jobs.par_iter()
        .map(|(plan, road, settings, value)| {
            if stop.requested() {
                return Err(SweepError::Stopped);
            }
            let summary = plan
                .run(road.as_ref(), settings)
                .map_err(|source| run_error(*value, source))?;
            progress(1);
            Ok(summary)
        })
        .collect::<Result<Vec<_>, _>>()
        .map(|summaries| vec![summaries])
}

/// The seeds `first, first + 1, …`, `count` of them: at least one, at most
/// [`MAX_SWEEP_VALUES`], and none past `u64::MAX`.
pub fn seed_range(first: u64, count: u64) -> Result<Vec<u64>, SweepError> {
    if count == 0 {
        return Err(SweepError::NoSeeds);
    }
    if count > MAX_SWEEP_VALUES as u64 {
        return Err(SweepError::TooManySeeds(count));
    }
    if first.checked_add(count - 1).is_none() {
        return Err(SweepError::SeedsOverflow { first, count });
    }
    Ok((0..count).map(|i| first + i).collect())
}

/// The same sweep on one random road per seed (the road's `seed` setting replaced by each):
/// one list of summaries per seed, in the seeds' order.
pub fn sweep_seeds(
    base: &SweepBase,
    name: &str,
    values: &[f64],
    seeds: &[u64],
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<Vec<RunSummary>>, SweepError> {
    sweep_seeds_until(base, name, values, seeds, progress, &Stop::default())
}

/// [`sweep_seeds`], given up with [`SweepError::Stopped`] soon after `stop` is requested, as
/// [`sweep_until`] is.
pub fn sweep_seeds_until(
    base: &SweepBase,
    name: &str,
    values: &[f64],
    seeds: &[u64],
    progress: &(dyn Fn(usize) + Sync),
    stop: &Stop,
) -> Result<Vec<Vec<RunSummary>>, SweepError> {
    if seeds.is_empty() {
        return Err(SweepError::NoSeeds);
    }
    if seeds.len().saturating_mul(values.len()) > MAX_SWEEP_VALUES {
        return Err(SweepError::TooManyValues(
            seeds.len() as f64 * values.len() as f64,
        ));
    }
    if seeds.len() > 1 && base.road.seed().is_none() {
        return Err(SweepError::SeedsNeedRandomRoad(
            base.road.name().to_string(),
        ));
    }
    if base.road.seed().is_none() {
        return sweep_over(base, name, values, progress, Roads::Own, stop);
    }
    // A speed sweep steps every seed's runs together in the batched kernel; a parameter
    // sweep runs the seeds in parallel as well as the values.
    sweep_over(base, name, values, progress, Roads::Seeds(seeds), stop)
}

/// What an ensemble over seeds writes of each column, in order: the mean, the sample standard
/// deviation of one road's value, and the standard error of the mean (`std / √N`).
pub const ENSEMBLE_SUFFIXES: [&str; 3] = ["_mean", "_std", "_se"];

/// The columns of an ensemble: the swept name, then each of `columns`' statistics
/// ([`ENSEMBLE_SUFFIXES`]).
pub fn ensemble_columns(swept: &str, columns: &[String]) -> Vec<String> {
    std::iter::once(swept.to_string())
        .chain(
            columns
                .iter()
                .flat_map(|c| ENSEMBLE_SUFFIXES.map(|suffix| format!("{c}{suffix}"))),
        )
        .collect()
}

/// Each column's mean over `rows` (one row per seed), its sample standard deviation (0 for
/// one row) and the standard error of the mean, in the order of [`ENSEMBLE_SUFFIXES`].
pub fn ensemble_statistics(rows: &[Vec<f64>]) -> Vec<[f64; 3]> {
    let n = rows.len() as f64;
    let width = rows.first().map_or(0, Vec::len);
    (0..width)
        .map(|j| {
            let mean = rows.iter().map(|r| r[j]).sum::<f64>() / n;
            if rows.len() < 2 {
                return [mean, 0.0, 0.0];
            }
            let ss: f64 = rows.iter().map(|r| (r[j] - mean).powi(2)).sum();
            let std = (ss / (n - 1.0)).sqrt();
            [mean, std, std / n.sqrt()]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_s_speed_range_has_471_clean_values() {
        let speeds = range(3.0, 50.0, 0.1).unwrap();
        assert_eq!(speeds.len(), 471);
        assert_eq!(speeds[0], 3.0);
        assert_eq!(speeds[70], 10.0);
        assert_eq!(speeds[7], 3.7);
        assert_eq!(*speeds.last().unwrap(), 50.0);
    }

    #[test]
    fn ranges_count_inclusively_and_refuse_bad_steps() {
        assert_eq!(
            range(500.0, 3000.0, 500.0).unwrap(),
            [500.0, 1000.0, 1500.0, 2000.0, 2500.0, 3000.0]
        );
        assert_eq!(range(1.0, 2.0, 0.3).unwrap(), [1.0, 1.3, 1.6, 1.9]);
        assert_eq!(range(5.0, 5.0, 1.0).unwrap(), [5.0]);
        assert_eq!(range(2.0, 1.0, -0.5).unwrap(), [2.0, 1.5, 1.0]);
        assert_eq!(range(0.0, 1e-3, 2.5e-4).unwrap().len(), 5);
        assert!(matches!(range(1.0, 2.0, 0.0), Err(SweepError::BadStep(_))));
        assert!(matches!(
            range(1.0, 2.0, -0.1),
            Err(SweepError::WrongSign { .. })
        ));
        assert!(matches!(
            range(1.0, f64::NAN, 0.1),
            Err(SweepError::BadBound { .. })
        ));
    }
}
