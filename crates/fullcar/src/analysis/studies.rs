//! The paper's two studies — the mass study (Figures 3-4) and the speed sweep (Figures 5-7) —
//! and the findings the paper states about them, checked against what we compute.

use super::comfort::ComfortSettings;
use super::outputs::{Outputs, Peaks, Plan, RunSummary};
use crate::model::{Contact, Coordinate, FullCar, ModelVariant, Nonlinear, Params};
use crate::numerics::{Method, RunSettings, Trajectory, simulate_nonlinear};
use crate::road::{PaperSine, RoadSpec, SineSettings};

use super::ledger::{ClaimCheck, ledger};
use super::sweep::{RunLength, SweepBase, SweepError, range, sweep};

/// Body masses of the mass study, kg (only `m_c` changes; `docs/model.md`).
pub const STUDY_MASSES: [f64; 4] = [500.0, 1000.0, 2000.0, 3000.0];
/// Speed of the mass study, m/s.
pub const STUDY_SPEED: f64 = 20.0;
/// Duration of every run of both studies, s (the paper's 6.25 s, kept for the speed sweep).
pub const STUDY_DURATION: f64 = 6.25;
/// The speed range of the sweep, m/s: 3 to 50 by 0.1.
pub const STUDY_SPEEDS: (f64, f64, f64) = (3.0, 50.0, 0.1);
/// The acceleration the paper quotes from ISO 2631 as uncomfortable, m/s².
pub const ISO_2631_LEVEL: f64 = 0.49;

/// What both studies share: the car (before `m_c` is changed), the road settings, the step
/// and the method.
#[derive(Clone, Debug, PartialEq)]
pub struct StudySettings {
    /// The car; the mass study overrides `m_c`.
    pub params: Params,
    /// The sine road's settings.
    pub road: SineSettings,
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
    /// Whether the mass study scales `I_cx` and `I_cy` with `m_c` (constant radii of
    /// gyration); the paper changes `m_c` alone.
    pub scale_inertia: bool,
}

impl Default for StudySettings {
    /// The paper's studies: Table 1, its sine road, 1 ms exact steps, the energy model with
    /// linear tyres, ISO 2631-1's comfort settings.
    fn default() -> Self {
        Self {
            params: Params::default(),
            road: SineSettings::default(),
            dt: 0.001,
            method: Method::Exact,
            variant: ModelVariant::Energy,
            nonlinear: Nonlinear::default(),
            comfort: ComfortSettings::default(),
            scale_inertia: false,
        }
    }
}

/// Figures 3-4: one run per body mass at 20 m/s for 6.25 s.
#[derive(Clone, Debug)]
pub struct MassStudy {
    /// The masses, kg.
    pub masses: Vec<f64>,
    /// One run per mass, in the same order.
    pub runs: Vec<Trajectory>,
    /// Everything each run reports: peaks, comfort, road holding and working space.
    pub summaries: Vec<RunSummary>,
    /// The car the masses were set on.
    pub params: Params,
    /// The car of each run: `params` with its `m_c` (and, with
    /// [`StudySettings::scale_inertia`], its inertias scaled with it).
    pub cars: Vec<Params>,
}

/// Figures 5-7: the peaks of every response at each speed.
#[derive(Clone, Debug)]
pub struct SpeedStudy {
    /// The speeds, m/s.
    pub speeds: Vec<f64>,
    /// Everything each run reports, at each speed.
    pub summaries: Vec<RunSummary>,
}

impl SpeedStudy {
    /// The peaks at each speed (a speed study always asks for them).
    pub fn peaks(&self) -> Vec<Peaks> {
        self.summaries
            .iter()
            .map(|s| s.peaks.unwrap_or_default())
            .collect()
    }
}

/// Runs the mass study.
pub fn mass_study(settings: &StudySettings) -> Result<MassStudy, SweepError> {
    let mut runs = Vec::with_capacity(STUDY_MASSES.len());
    let mut summaries = Vec::with_capacity(STUDY_MASSES.len());
    let mut cars = Vec::with_capacity(STUDY_MASSES.len());
    for m_c in STUDY_MASSES {
        let params = study_car(settings, m_c);
        cars.push(params.clone());
        let car = FullCar::with_variant(&params, settings.variant)?;
        let road = PaperSine::new(&settings.road, car.wheelbase())?;
        let run_settings = RunSettings {
            speed: STUDY_SPEED,
            duration: STUDY_DURATION,
            dt: settings.dt,
            method: settings.method,
        };
        let plan = Plan::new(
            &car,
            &settings.nonlinear,
            &Outputs::default(),
            &settings.comfort,
            STUDY_DURATION,
            settings.dt,
        )?;
        let elements = settings.nonlinear.elements(&car, &car.static_tyre_loads());
        let run = simulate_nonlinear(&car, &elements, &road, &run_settings).map_err(|source| {
            SweepError::Run {
                name: "m_c".into(),
                value: m_c,
                source,
            }
        })?;
        let summary = plan.summarise(&run);
        runs.push(run);
        summaries.push(summary);
    }
    Ok(MassStudy {
        masses: STUDY_MASSES.to_vec(),
        runs,
        summaries,
        params: settings.params.clone(),
        cars,
    })
}

/// The mass study's car of body mass `m_c`: the settings' car with `m_c` set, and with
/// [`StudySettings::scale_inertia`] its `I_cx`, `I_cy` scaled by `m_c / m_c₀` (the radii of
/// gyration of the settings' car kept).
pub fn study_car(settings: &StudySettings, m_c: f64) -> Params {
    let mut params = settings.params.clone();
    if settings.scale_inertia {
        let scale = m_c / params.m_c;
        params.I_cx *= scale;
        params.I_cy *= scale;
    }
    params.m_c = m_c;
    params
}

/// Runs the speed sweep, with `progress` as in [`sweep`].
pub fn speed_study(
    settings: &StudySettings,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SpeedStudy, SweepError> {
    let (from, to, step) = STUDY_SPEEDS;
    let speeds = range(from, to, step)?;
    let base = SweepBase {
        params: settings.params.clone(),
        road: RoadSpec::PaperSine(settings.road.clone()),
        speed: STUDY_SPEED,
        length: RunLength::Duration(STUDY_DURATION),
        dt: settings.dt,
        method: settings.method,
        variant: settings.variant,
        nonlinear: settings.nonlinear.clone(),
        comfort: settings.comfort,
        outputs: Outputs::default(),
    };
    let summaries = sweep(&base, "speed", &speeds, progress)?;
    Ok(SpeedStudy { speeds, summaries })
}

/// The paper's two studies again with unilateral tyres (Figure 9): what becomes of its findings
/// when a wheel may leave the road.
#[derive(Clone, Debug)]
pub struct UnilateralStudy {
    /// The studies' settings, with unilateral tyres (and whatever other elements were given).
    pub settings: StudySettings,
    /// The mass study.
    pub mass: MassStudy,
    /// The speed sweep.
    pub speed: SpeedStudy,
    /// The paper's claims checked on them, with the same rules.
    pub ledger: Vec<ClaimCheck>,
}

/// Runs both studies with `settings`' car on unilateral tyres (its stops and dampers kept).
/// The unilateral car is stepped exactly only: with another method, a
/// [`DiscretiseError::NonlinearNeedsExact`](crate::numerics::DiscretiseError) error.
pub fn unilateral_study(settings: &StudySettings) -> Result<UnilateralStudy, SweepError> {
    let mut settings = settings.clone();
    settings.nonlinear.contact = Contact::Unilateral;
    let mass = mass_study(&settings)?;
    let speed = speed_study(&settings, &|_| {})?;
    let ledger = ledger(&settings, &mass, &speed);
    Ok(UnilateralStudy {
        settings,
        mass,
        speed,
        ledger,
    })
}

/// Peak of one signal of a run.
fn run_peak(run: &Trajectory, signal: impl Fn(usize) -> f64) -> f64 {
    (0..run.len())
        .map(signal)
        .fold(0.0, |m, y: f64| m.max(y.abs()))
}

/// The distance after which `|q|` stays below 2 % of its peak: the motion "has died out".
/// `None` if it has not by the end of the run.
pub fn settling_distance(run: &Trajectory, q: Coordinate) -> Option<f64> {
    let i = q.index();
    let peak = run_peak(run, |k| run.states[k][i]);
    let last_above = (0..run.len())
        .rev()
        .find(|&k| run.states[k][i].abs() > 0.02 * peak)?;
    if last_above + 1 >= run.len() {
        return None;
    }
    Some(run.distance(last_above + 1))
}

/// The speed at which a swept peak is largest, and the peak.
fn speed_of_largest(study: &SpeedStudy, peak: impl Fn(&Peaks) -> f64) -> (f64, f64) {
    study
        .speeds
        .iter()
        .zip(&study.peaks())
        .map(|(&v, p)| (v, peak(p)))
        .fold((study.speeds[0], f64::MIN), |best, next| {
            if next.1 > best.1 { next } else { best }
        })
}

/// A peak of the speed sweep beside the lightly damped mode the sine road meets nearest to it.
#[derive(Clone, Debug, PartialEq)]
pub struct PeakExplanation {
    /// The response whose peak it is (`r_dz`).
    pub response: Coordinate,
    /// The speed of its largest peak, m/s.
    pub peak_speed: f64,
    /// The mode, in words (`body bounce 84 %, seat vertical 15 %`).
    pub mode: String,
    /// The mode's damped frequency, Hz.
    pub frequency_hz: f64,
    /// Its damping ratio.
    pub damping_ratio: f64,
    /// The speed at which the road meets it head on, `v = 2 λ f_d`, m/s.
    pub mode_speed: f64,
}

/// For the displacement peak of each body and seat coordinate, the oscillatory mode with
/// damping ratio below 0.5 whose resonant speed `2 λ f_d` is nearest the peak's speed.
pub fn explain_peaks(
    settings: &StudySettings,
    speed: &SpeedStudy,
) -> Result<Vec<PeakExplanation>, SweepError> {
    use Coordinate::*;
    let car = FullCar::with_variant(&settings.params, settings.variant)?;
    let road = PaperSine::new(&settings.road, car.wheelbase())?;
    let modes = super::damped_modes(&car).unwrap_or_default();
    let candidates: Vec<_> = modes
        .iter()
        .filter(|m| m.kind == super::DampedKind::Oscillatory && m.damping_ratio < 0.5)
        .collect();
    let mut out = Vec::new();
    for q in [r_dz, r_dy, r_cz, r_cy, theta_cy, theta_cx] {
        let i = q.index();
        let (peak_speed, _) = speed_of_largest(speed, |p| p.displacement[i]);
        let nearest = candidates.iter().min_by(|a, b| {
            let da = (super::resonant_speed(a.frequency_hz, road.lambda()) - peak_speed).abs();
            let db = (super::resonant_speed(b.frequency_hz, road.lambda()) - peak_speed).abs();
            da.total_cmp(&db)
        });
        if let Some(mode) = nearest {
            out.push(PeakExplanation {
                response: q,
                peak_speed,
                mode: super::mode_label(&mode.shares),
                frequency_hz: mode.frequency_hz,
                damping_ratio: mode.damping_ratio,
                mode_speed: super::resonant_speed(mode.frequency_hz, road.lambda()),
            });
        }
    }
    Ok(out)
}
