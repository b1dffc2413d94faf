//! The design comparison of an optimisation's report: the base car, the optimised one, and the
//! base car with skyhook dampers and with an active suspension (LQR), each on the paper's sine
//! and on an ISO 8608 class C road at 20 m/s, with what each reports: on the sine one run, on
//! the random road the mean and standard error over an ensemble of roads, and for the linear
//! designs the exact stationary r.m.s. beside it.

use super::comfort::ComfortSettings;
use super::control::ActuatorMetrics;
use super::outputs::RunSummary;
use super::run::run;
use super::spectral::{SpectralResponse, SpectralSettings, TrackSpectrum, spectral_response};
use crate::model::{Control, ModelVariant, Vehicle};
use crate::numerics::{Method, RunSettings};
use crate::road::{Iso8608Settings, RoadSpec};

/// How the designs are run.
#[derive(Clone, Debug)]
pub struct DesignComparison {
    /// The model variant.
    pub variant: ModelVariant,
    /// The ISO 8608 roads' seeds, one run on each.
    pub seeds: Vec<u64>,
    /// Each run's length on the random road, m.
    pub distance: f64,
    /// Each run's duration on the sine, s.
    pub duration: f64,
    /// The step, s.
    pub dt: f64,
    /// How comfort is weighed.
    pub comfort: ComfortSettings,
}

/// One car on one road, for the design report.
#[derive(Clone, Debug)]
pub struct DesignRow {
    /// The design, in words (`passive, base car`, `skyhook`): the base and the optimised cars
    /// are named by their own control.
    pub design: String,
    /// The road, in words.
    pub road: &'static str,
    /// What each run reports (one on the sine, one a seed on the random road), with what the
    /// actuators did if the design has any.
    pub runs: Vec<(RunSummary, Option<[ActuatorMetrics; 4]>)>,
    /// On the random road, a linear design's exact stationary response (`None` otherwise).
    pub exact: Option<SpectralResponse>,
}

/// A mean over runs and its standard error (0 for one run), NaN where the runs have no value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// The mean.
    pub mean: f64,
    /// The standard error of the mean.
    pub se: f64,
}

impl DesignRow {
    fn estimate(&self, f: impl Fn(&RunSummary, Option<&[ActuatorMetrics; 4]>) -> f64) -> Estimate {
        let rows: Vec<Vec<f64>> = self
            .runs
            .iter()
            .map(|(s, a)| vec![f(s, a.as_ref())])
            .collect();
        match super::ensemble_statistics(&rows).first() {
            Some(&[mean, _, se]) => Estimate { mean, se },
            None => Estimate {
                mean: f64::NAN,
                se: f64::NAN,
            },
        }
    }
    /// The seat's ISO 2631-1 weighted vertical r.m.s., m/s².
    pub fn comfort(&self) -> Estimate {
        self.estimate(|s, _| s.comfort.map_or(f64::NAN, |c| c.seat_z.rms))
    }
    /// The total value a_v, m/s².
    pub fn a_v(&self) -> Estimate {
        self.estimate(|s, _| s.comfort.map_or(f64::NAN, |c| c.a_v))
    }
    /// The seat's vertical vibration dose value, m/s^1.75.
    pub fn vdv(&self) -> Estimate {
        self.estimate(|s, _| s.comfort.map_or(f64::NAN, |c| c.seat_z.vdv))
    }
    /// The four tyres' dynamic-load r.m.s., averaged, N.
    pub fn road_holding(&self) -> Estimate {
        self.estimate(|s, _| {
            s.road_holding
                .map_or(f64::NAN, |r| r.rms_dynamic_load.iter().sum::<f64>() / 4.0)
        })
    }
    /// The worst tyre's unloading ratio.
    pub fn unloading(&self) -> Estimate {
        self.estimate(|s, _| {
            s.road_holding.map_or(f64::NAN, |r| {
                r.unloading_ratio.iter().copied().fold(0.0, f64::max)
            })
        })
    }
    /// The largest suspension travel of the four corners, m.
    pub fn travel(&self) -> Estimate {
        self.estimate(|s, _| {
            s.working_space.map_or(f64::NAN, |w| {
                w.deflections[..4].iter().map(|d| d.0).fold(0.0, f64::max)
            })
        })
    }
    /// The largest actuator force r.m.s. of the four corners, N.
    pub fn force_rms(&self) -> Estimate {
        self.estimate(|_, a| {
            a.map_or(f64::NAN, |a| {
                a.iter().map(|m| m.force_rms).fold(0.0, f64::max)
            })
        })
    }
    /// The four actuators' mean power given to the car, summed, W.
    pub fn power_mean(&self) -> Estimate {
        self.estimate(|_, a| a.map_or(f64::NAN, |a| a.iter().map(|m| m.power_mean).sum()))
    }
    /// The exact stationary seat a_w r.m.s., m/s², of a linear design on the random road.
    pub fn exact_comfort(&self) -> f64 {
        self.exact
            .as_ref()
            .and_then(|e| e.get("a_wz_rms"))
            .unwrap_or(f64::NAN)
    }
    /// The exact stationary tyre-load r.m.s., the four averaged, N.
    pub fn exact_road_holding(&self) -> f64 {
        self.exact.as_ref().map_or(f64::NAN, |e| {
            (1..=4)
                .map(|w| e.get(&format!("tyre_load_rms_w{w}")).unwrap_or(f64::NAN))
                .sum::<f64>()
                / 4.0
        })
    }
}

/// How many random roads the report runs each design on.
pub const REPORT_SEEDS: u64 = 8;
/// How long each of them is, m (25 s at 20 m/s).
pub const REPORT_DISTANCE: f64 = 500.0;

/// Runs the four designs on the two roads (see the module), each once.
pub fn compare_designs(
    base: &Vehicle,
    best: &Vehicle,
    settings: &DesignComparison,
) -> Result<Vec<DesignRow>, super::run::AnalysisError> {
    let with = |control: Control| {
        let mut v = base.clone();
        v.nonlinear.control = control;
        if control.is_semi_active() {
            // The semi-active valve replaces whatever passive law the base car has, and its
            // settings are the controls' defaults.
            v.nonlinear.dampers = Default::default();
        } else {
            v.nonlinear.semi_active = Default::default();
        }
        if control != Control::Lqr {
            v.nonlinear.lqr = Default::default();
        }
        v
    };
    let designs = [
        (
            format!("{}, base car", base.nonlinear.control.name()),
            base.clone(),
        ),
        (
            format!("{}, optimised", best.nonlinear.control.name()),
            best.clone(),
        ),
        ("skyhook".to_string(), with(Control::Skyhook)),
        ("LQR".to_string(), with(Control::Lqr)),
    ];
    let random = |seed: u64| {
        RoadSpec::Iso8608(Iso8608Settings {
            seed,
            ..Default::default()
        })
    };
    let sine = RunSettings {
        speed: 20.0,
        duration: settings.duration,
        dt: settings.dt,
        method: Method::Exact,
    };
    let long = RunSettings {
        duration: settings.distance / 20.0,
        ..sine
    };
    // Every run at once, in parallel: each design on the sine, then on each seed's road.
    let jobs: Vec<(usize, usize, RoadSpec, RunSettings)> = (0..designs.len())
        .map(|d| (0, d, RoadSpec::default(), sine))
        .chain((0..designs.len()).flat_map(|d| {
            settings
                .seeds
                .iter()
                .map(move |&seed| (1, d, random(seed), long))
        }))
        .collect();
    use rayon::prelude::*;
    let done = jobs
        .par_iter()
        .map(|(_, d, spec, run_settings)| {
            run(
                &designs[*d].1,
                settings.variant,
                spec,
                run_settings,
                &settings.comfort,
            )
            .map(|r| (r.summary, r.actuators))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut rows = Vec::new();
    for (road, name) in ["the paper's sine", "ISO 8608 class C"].iter().enumerate() {
        for (d, (design, vehicle)) in designs.iter().enumerate() {
            let runs = jobs
                .iter()
                .zip(&done)
                .filter(|((r, k, _, _), _)| *r == road && *k == d)
                .map(|(_, run)| *run)
                .collect();
            let exact = (road == 1)
                .then(|| super::linear_model(vehicle, settings.variant).ok())
                .flatten()
                .filter(|m| m.left_out.is_empty())
                .and_then(|m| {
                    let spectrum = TrackSpectrum::iso8608(&Iso8608Settings::default());
                    let mut on = SpectralSettings::new(20.0, spectrum);
                    on.comfort = settings.comfort;
                    spectral_response(&m.car, &on).ok()
                });
            rows.push(DesignRow {
                design: design.clone(),
                road: name,
                runs,
                exact,
            });
        }
    }
    Ok(rows)
}
