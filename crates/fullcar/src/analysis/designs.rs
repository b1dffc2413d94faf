//! The design comparison of an optimisation's report: the base car, the optimised one, and the
//! base car with skyhook dampers and with an active suspension (LQR), each on the paper's sine
//! and on an ISO 8608 class C road at 20 m/s, with what each reports.

use super::comfort::ComfortSettings;
use super::control::ActuatorMetrics;
use super::outputs::RunSummary;
use super::run::run;
use crate::model::{Control, ModelVariant, Vehicle};
use crate::numerics::{Method, RunSettings};
use crate::road::{Iso8608Settings, RoadSpec};

/// How the designs are run.
#[derive(Clone, Debug)]
pub struct DesignComparison {
    /// The model variant.
    pub variant: ModelVariant,
    /// The ISO 8608 road's seed.
    pub seed: u64,
    /// Each run's duration, s.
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
    /// What the run reports.
    pub summary: RunSummary,
    /// What the actuators did, if the design has any.
    pub actuators: Option<[ActuatorMetrics; 4]>,
}

impl DesignRow {
    /// The seat's ISO 2631-1 weighted vertical r.m.s., m/s².
    pub fn comfort(&self) -> f64 {
        self.summary.comfort.map_or(f64::NAN, |c| c.seat_z.rms)
    }
    /// The total value a_v, m/s².
    pub fn a_v(&self) -> f64 {
        self.summary.comfort.map_or(f64::NAN, |c| c.a_v)
    }
    /// The seat's vertical vibration dose value, m/s^1.75.
    pub fn vdv(&self) -> f64 {
        self.summary.comfort.map_or(f64::NAN, |c| c.seat_z.vdv)
    }
    /// The four tyres' dynamic-load r.m.s., averaged, N.
    pub fn road_holding(&self) -> f64 {
        self.summary
            .road_holding
            .map_or(f64::NAN, |r| r.rms_dynamic_load.iter().sum::<f64>() / 4.0)
    }
    /// The worst tyre's unloading ratio.
    pub fn unloading(&self) -> f64 {
        self.summary.road_holding.map_or(f64::NAN, |r| {
            r.unloading_ratio.iter().copied().fold(0.0, f64::max)
        })
    }
    /// The largest suspension travel of the four corners, m.
    pub fn travel(&self) -> f64 {
        self.summary.working_space.map_or(f64::NAN, |w| {
            w.deflections[..4].iter().map(|d| d.0).fold(0.0, f64::max)
        })
    }
    /// The largest actuator force r.m.s. of the four corners, N.
    pub fn force_rms(&self) -> f64 {
        self.actuators.map_or(f64::NAN, |a| {
            a.iter().map(|m| m.force_rms).fold(0.0, f64::max)
        })
    }
    /// The four actuators' mean power given to the car, summed, W.
    pub fn power_mean(&self) -> f64 {
        self.actuators
            .map_or(f64::NAN, |a| a.iter().map(|m| m.power_mean).sum())
    }
}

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
    let roads = [
        ("the paper's sine", RoadSpec::default()),
        (
            "ISO 8608 class C",
            RoadSpec::Iso8608(Iso8608Settings {
                seed: settings.seed,
                ..Default::default()
            }),
        ),
    ];
    let run_settings = RunSettings {
        speed: 20.0,
        duration: settings.duration,
        dt: settings.dt,
        method: Method::Exact,
    };
    let mut rows = Vec::new();
    for (road, spec) in &roads {
        for (design, vehicle) in &designs {
            let done = run(
                vehicle,
                settings.variant,
                spec,
                &run_settings,
                &settings.comfort,
            )?;
            rows.push(DesignRow {
                design: design.clone(),
                road,
                summary: done.summary,
                actuators: done.actuators,
            });
        }
    }
    Ok(rows)
}
