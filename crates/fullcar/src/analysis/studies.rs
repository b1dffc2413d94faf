//! The paper's two studies — the mass study (Figures 3-4) and the speed sweep (Figures 5-7) —
//! and the findings the paper states about them, checked against what we compute.

use super::comfort::ComfortSettings;
use super::outputs::{Outputs, Peaks, Plan, RunSummary};
use crate::model::{Contact, Coordinate, FullCar, ModelVariant, Nonlinear, Params};
use crate::numerics::{Method, RunSettings, Trajectory, simulate_nonlinear};
use crate::road::{PaperSine, RoadSpec, SineSettings};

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
    for m_c in STUDY_MASSES {
        let mut params = settings.params.clone();
        params.m_c = m_c;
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
    })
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
    /// The paper's findings checked on them, with the same tolerances.
    pub findings: Vec<Finding>,
}

/// Runs both studies with `settings`' car on unilateral tyres (its stops and dampers kept).
/// The unilateral car is stepped exactly only: with another method, a
/// [`DiscretiseError::NonlinearNeedsExact`](crate::numerics::DiscretiseError) error.
pub fn unilateral_study(settings: &StudySettings) -> Result<UnilateralStudy, SweepError> {
    let mut settings = settings.clone();
    settings.nonlinear.contact = Contact::Unilateral;
    let mass = mass_study(&settings)?;
    let speed = speed_study(&settings, &|_| {})?;
    let findings = findings(&mass, &speed);
    Ok(UnilateralStudy {
        settings,
        mass,
        speed,
        findings,
    })
}

/// A statement the paper makes about its studies, each checked by [`findings`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Claim {
    /// Fig. 3c: the seat's vertical acceleration peaks near 18 m/s² at 500 kg.
    SeatAccelerationLight,
    /// Fig. 3c: … and near 6 m/s² at 3000 kg.
    SeatAccelerationHeavy,
    /// Fig. 3c: from 500 to 3000 kg it falls about 3 times.
    SeatAccelerationFalls,
    /// Fig. 4c: the body's vertical acceleration also falls about 3 times.
    BodyAccelerationFalls,
    /// Fig. 3a: at 500 kg the seat's vertical motion has died out after about 60 m.
    SeatSettlesLight,
    /// Fig. 3a: at 3000 kg it needs more than 120 m.
    SeatSettlesHeavy,
    /// Fig. 3b: the seat's lateral displacement hardly changes with mass.
    SeatLateralUnchanged,
    /// Fig. 4b: the body's lateral response falls as the mass rises.
    BodyLateralFalls,
    /// Fig. 5: the seat's vertical response peaks near 10 m/s.
    SeatVerticalPeakSpeed,
    /// Fig. 5: the seat's lateral response peaks near 9 m/s.
    SeatLateralPeakSpeed,
    /// Fig. 7: roll peaks near 10 m/s.
    RollPeakSpeed,
    /// Fig. 7: pitch peaks near 20 m/s.
    PitchPeakSpeed,
    /// Fig. 6c: the body's vertical acceleration rises again above about 27 m/s.
    BodyAccelerationRises,
    /// Fig. 5c: the seat's peak vertical acceleration exceeds 0.49 m/s² at every speed.
    SeatAboveIsoLevel,
    /// Fig. 6c: the body's peak vertical acceleration exceeds 0.49 m/s² at every speed.
    BodyAboveIsoLevel,
}

/// How a computed value is held against the paper's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tolerance {
    /// `|value / reference − 1| ≤ r`.
    Relative(f64),
    /// `|value − reference| ≤ a`, in the value's unit.
    Absolute(f64),
    /// `value > reference`.
    Above,
    /// `value < reference`.
    Below,
}

/// One number held against the paper's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Check {
    /// What we computed (`+∞` for "not by the end of the run").
    pub value: f64,
    /// The paper's value, or the threshold.
    pub reference: f64,
    /// How the two are compared.
    pub tolerance: Tolerance,
}

impl Check {
    /// How far inside its tolerance the value is, in the tolerance's terms (a share for
    /// [`Tolerance::Relative`], the value's unit otherwise): positive inside, negative outside.
    pub fn margin(&self) -> f64 {
        let (v, r) = (self.value, self.reference);
        let margin = match self.tolerance {
            Tolerance::Relative(tolerance) => tolerance - (v / r - 1.0).abs(),
            Tolerance::Absolute(tolerance) => tolerance - (v - r).abs(),
            Tolerance::Above => v - r,
            Tolerance::Below => r - v,
        };
        if margin.is_nan() {
            f64::NEG_INFINITY
        } else {
            margin
        }
    }

    /// Whether the value is within the tolerance (a margin of zero counts as inside).
    pub fn passes(&self) -> bool {
        match self.tolerance {
            Tolerance::Above | Tolerance::Below => self.margin() > 0.0,
            _ => self.margin() >= 0.0,
        }
    }
}

/// One statement of the paper beside what we computed: numbers only, the words are the output
/// layer's.
#[derive(Clone, Debug, PartialEq)]
pub struct Finding {
    /// The statement.
    pub claim: Claim,
    /// The numbers held against the paper's; the finding agrees when every one passes.
    pub checks: Vec<Check>,
    /// Further numbers that explain it, claim by claim (documented at [`findings`]).
    pub details: Vec<f64>,
}

impl Finding {
    /// Whether every check passes.
    pub fn agrees(&self) -> bool {
        self.checks.iter().all(Check::passes)
    }

    /// The smallest margin of its checks.
    pub fn margin(&self) -> f64 {
        self.checks
            .iter()
            .map(Check::margin)
            .fold(f64::INFINITY, f64::min)
    }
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

/// The fifteen findings the paper states, each with our numbers. The checks and details, claim
/// by claim (accelerations in m/s², distances in m, speeds in m/s):
///
/// - seat acceleration at 500 / 3000 kg: the peak against 18 / 6, ±20 % (read off a figure);
/// - seat and body acceleration fall: the ratio 500/3000 kg against 3, ±20 %; details: the two
///   peaks (for the body, then the two peaks of the body's acceleration under the seat,
///   `r_cz − e θ_cy + f θ_cx`);
/// - seat settles at 500 kg: the distance after which `|r_dz|` stays below 2 % of its peak,
///   against 60 ± 20; at 3000 kg, against more than 120 (`+∞` when not by the run's end);
///   detail: the run's length;
/// - seat lateral unchanged: the spread of the four peaks (a share of the largest) below 0.15;
///   details: the smallest and largest peak;
/// - body lateral falls: the largest ratio of one mass's peak to the lighter one's, below 1;
///   details: the four peaks;
/// - peak speeds: the speeds of the displacement and the acceleration peaks against 10, 9, 10,
///   20, ±2 each;
/// - body acceleration rises: the speed of its minimum above the resonance against 27 ± 5, and
///   its value at the highest speed above that minimum; details: the minimum, the highest speed
///   and the value there;
/// - above the ISO level: the lowest peak over the sweep above 0.49; detail: its speed.
pub fn findings(mass: &MassStudy, speed: &SpeedStudy) -> Vec<Finding> {
    use Coordinate::*;
    let mut out = Vec::new();
    let by_mass = |q: Coordinate, acceleration: bool| -> Vec<f64> {
        mass.runs
            .iter()
            .map(|run| {
                let i = q.index();
                if acceleration {
                    run_peak(run, |k| run.accelerations[k][i])
                } else {
                    run_peak(run, |k| run.states[k][i])
                }
            })
            .collect()
    };
    let index_of = |m: f64| mass.masses.iter().position(|&x| x == m);
    let (Some(light), Some(heavy)) = (index_of(500.0), index_of(3000.0)) else {
        return out;
    };
    let check = |value: f64, reference: f64, tolerance: Tolerance| Check {
        value,
        reference,
        tolerance,
    };
    let finding = |claim, checks: Vec<Check>, details: Vec<f64>| Finding {
        claim,
        checks,
        details,
    };
    // A figure read by eye: ±20 %.
    let read = Tolerance::Relative(0.2);

    let seat = by_mass(r_dz, true);
    out.push(finding(
        Claim::SeatAccelerationLight,
        vec![check(seat[light], 18.0, read)],
        vec![],
    ));
    out.push(finding(
        Claim::SeatAccelerationHeavy,
        vec![check(seat[heavy], 6.0, read)],
        vec![],
    ));
    out.push(finding(
        Claim::SeatAccelerationFalls,
        vec![check(seat[light] / seat[heavy], 3.0, read)],
        vec![seat[light], seat[heavy]],
    ));
    let body = by_mass(r_cz, true);
    // The body where the seat stands on it, r_cz − e θ_cy + f θ_cx (the seat element's body
    // end): the point a passenger-side accelerometer would read.
    let (e, f) = (mass.params.e, mass.params.f);
    let under_seat: Vec<f64> = mass
        .runs
        .iter()
        .map(|run| {
            run_peak(run, |k| {
                let a = &run.accelerations[k];
                a[r_cz.index()] - e * a[theta_cy.index()] + f * a[theta_cx.index()]
            })
        })
        .collect();
    out.push(finding(
        Claim::BodyAccelerationFalls,
        vec![check(body[light] / body[heavy], 3.0, read)],
        vec![
            body[light],
            body[heavy],
            under_seat[light],
            under_seat[heavy],
        ],
    ));

    let settled = |i: usize| settling_distance(&mass.runs[i], r_dz).unwrap_or(f64::INFINITY);
    let length = |i: usize| {
        let run = &mass.runs[i];
        run.distance(run.len().saturating_sub(1))
    };
    out.push(finding(
        Claim::SeatSettlesLight,
        vec![check(settled(light), 60.0, Tolerance::Absolute(20.0))],
        vec![length(light)],
    ));
    out.push(finding(
        Claim::SeatSettlesHeavy,
        vec![check(settled(heavy), 120.0, Tolerance::Above)],
        vec![length(heavy)],
    ));

    let lateral = by_mass(r_dy, false);
    let (lo, hi) = lateral
        .iter()
        .fold((f64::MAX, f64::MIN), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    out.push(finding(
        Claim::SeatLateralUnchanged,
        vec![check((hi - lo) / hi, 0.15, Tolerance::Below)],
        vec![lo, hi],
    ));
    let body_lateral = by_mass(r_cy, false);
    let steepest = body_lateral
        .windows(2)
        .map(|w| w[1] / w[0])
        .fold(f64::MIN, f64::max);
    out.push(finding(
        Claim::BodyLateralFalls,
        vec![check(steepest, 1.0, Tolerance::Below)],
        body_lateral,
    ));

    for (claim, paper_speed, q) in [
        (Claim::SeatVerticalPeakSpeed, 10.0, r_dz),
        (Claim::SeatLateralPeakSpeed, 9.0, r_dy),
        (Claim::RollPeakSpeed, 10.0, theta_cx),
        (Claim::PitchPeakSpeed, 20.0, theta_cy),
    ] {
        let i = q.index();
        let (v_d, _) = speed_of_largest(speed, |p| p.displacement[i]);
        let (v_a, _) = speed_of_largest(speed, |p| p.acceleration[i]);
        let broad = Tolerance::Absolute(2.0);
        out.push(finding(
            claim,
            vec![
                check(v_d, paper_speed, broad),
                check(v_a, paper_speed, broad),
            ],
            vec![],
        ));
    }

    // Body vertical acceleration: where, above the resonance, it stops falling and rises again.
    let i = r_cz.index();
    let (v_peak, _) = speed_of_largest(speed, |p| p.acceleration[i]);
    let after: Vec<(f64, f64)> = speed
        .speeds
        .iter()
        .zip(&speed.peaks())
        .filter(|(v, _)| **v > v_peak)
        .map(|(&v, p)| (v, p.acceleration[i]))
        .collect();
    let minimum = after
        .iter()
        .copied()
        .fold((f64::NAN, f64::MAX), |m, x| if x.1 < m.1 { x } else { m });
    let last = after.last().copied().unwrap_or(minimum);
    out.push(finding(
        Claim::BodyAccelerationRises,
        vec![
            check(minimum.0, 27.0, Tolerance::Absolute(5.0)),
            check(last.1, minimum.1, Tolerance::Above),
        ],
        vec![minimum.1, last.0, last.1],
    ));

    for (claim, q) in [
        (Claim::SeatAboveIsoLevel, r_dz),
        (Claim::BodyAboveIsoLevel, r_cz),
    ] {
        let i = q.index();
        let (v_min, lowest) = speed
            .speeds
            .iter()
            .zip(&speed.peaks())
            .map(|(&v, p)| (v, p.acceleration[i]))
            .fold((f64::NAN, f64::MAX), |m, x| if x.1 < m.1 { x } else { m });
        out.push(finding(
            claim,
            vec![check(lowest, ISO_2631_LEVEL, Tolerance::Above)],
            vec![v_min],
        ));
    }
    out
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn margins_say_how_far_inside_each_tolerance_a_value_is() {
        let relative = Check {
            value: 17.92,
            reference: 18.0,
            tolerance: Tolerance::Relative(0.2),
        };
        assert!((relative.margin() - (0.2 - 0.08 / 18.0)).abs() < 1e-12);
        assert!(relative.passes());
        let outside = Check {
            value: 5.26,
            reference: 3.0,
            tolerance: Tolerance::Relative(0.2),
        };
        assert!(outside.margin() < 0.0 && !outside.passes());
        let absolute = Check {
            value: 8.4,
            reference: 10.0,
            tolerance: Tolerance::Absolute(2.0),
        };
        assert!((absolute.margin() - 0.4).abs() < 1e-12 && absolute.passes());
        let never = Check {
            value: f64::INFINITY,
            reference: 120.0,
            tolerance: Tolerance::Above,
        };
        assert!(never.passes(), "not settled by the end is more than 120 m");
        let undefined = Check {
            value: f64::NAN,
            reference: 1.0,
            tolerance: Tolerance::Below,
        };
        assert!(
            !undefined.passes(),
            "a value that could not be computed never agrees"
        );
        let finding = Finding {
            claim: Claim::BodyAccelerationRises,
            checks: vec![absolute, outside],
            details: vec![],
        };
        assert!(!finding.agrees());
        assert_eq!(finding.margin(), outside.margin());
    }
}
