//! The paper's two studies — the mass study (Figures 3-4) and the speed sweep (Figures 5-7) —
//! and the findings the paper states about them, checked against what we compute.

use super::comfort::ComfortSettings;
use super::outputs::{Outputs, Peaks, Plan, RunSummary};
use crate::model::{Coordinate, FullCar, ModelVariant, Params};
use crate::numerics::{Method, RunSettings, Trajectory, simulate};
use crate::road::{PaperSine, RoadSpec, SineSettings};

use super::sweep::{RunLength, SweepBase, SweepError, range, sweep};

/// Body masses of the mass study, kg (only `m_c` changes; `shared/domain.md`, point 6).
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
    /// How comfort is evaluated.
    pub comfort: ComfortSettings,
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
            &Outputs::default(),
            &settings.comfort,
            STUDY_DURATION,
            settings.dt,
        )?;
        let run = simulate(&car, &road, &run_settings).map_err(|source| SweepError::Run {
            name: "m_c".into(),
            value: m_c,
            source,
        })?;
        let summary = plan.summarise(&run);
        runs.push(run);
        summaries.push(summary);
    }
    Ok(MassStudy {
        masses: STUDY_MASSES.to_vec(),
        runs,
        summaries,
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
        comfort: settings.comfort,
        outputs: Outputs::default(),
    };
    let summaries = sweep(&base, "speed", &speeds, progress)?;
    Ok(SpeedStudy { speeds, summaries })
}

/// One statement of the paper beside what we computed.
#[derive(Clone, Debug, PartialEq)]
pub struct Finding {
    /// Which figure it is read from.
    pub figure: &'static str,
    /// What the paper says.
    pub claim: &'static str,
    /// The paper's value, as read off its text or figure.
    pub paper: String,
    /// Our value.
    pub computed: String,
    /// The tolerance within which the two are taken to agree, and why.
    pub tolerance: String,
    /// Whether they agree within it.
    pub agrees: bool,
}

/// Peak of one signal of a run.
fn run_peak(run: &Trajectory, signal: impl Fn(usize) -> f64) -> f64 {
    (0..run.len())
        .map(signal)
        .fold(0.0, |m, y: f64| m.max(y.abs()))
}

/// The distance after which `|r_dz|` stays below 2 % of its peak: the seat's motion "has died
/// out". `None` if it has not by the end of the run.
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

/// The speed at which a swept peak is largest.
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

/// Every finding of the paper listed in `shared/domain.md`, each with our value.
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
    let index_of = |m: f64| {
        mass.masses
            .iter()
            .position(|&x| x == m)
            .expect("study mass")
    };
    let (light, heavy) = (index_of(500.0), index_of(3000.0));

    let seat_acc = by_mass(r_dz, true);
    let figure_reading = "±20 %: read off the paper's figure".to_string();
    for (i, paper) in [(light, 18.0), (heavy, 6.0)] {
        let computed = seat_acc[i];
        out.push(Finding {
            figure: "Fig. 3c",
            claim: if i == light {
                "seat vertical acceleration peaks near 18 m/s² at m_c = 500 kg"
            } else {
                "seat vertical acceleration peaks near 6 m/s² at m_c = 3000 kg"
            },
            paper: format!("≈ {paper} m/s²"),
            computed: format!("{computed:.2} m/s²"),
            tolerance: figure_reading.clone(),
            agrees: (computed / paper - 1.0).abs() <= 0.2,
        });
    }
    let ratio = seat_acc[light] / seat_acc[heavy];
    out.push(Finding {
        figure: "Fig. 3c",
        claim: "from 500 to 3000 kg the seat's vertical acceleration falls about 3 times",
        paper: "≈ 3×".into(),
        computed: format!("{ratio:.2}×"),
        tolerance: "±20 %: a ratio of two figure readings".into(),
        agrees: (ratio / 3.0 - 1.0).abs() <= 0.2,
    });
    let body_acc = by_mass(r_cz, true);
    let ratio = body_acc[light] / body_acc[heavy];
    out.push(Finding {
        figure: "Fig. 4c",
        claim: "the body's vertical acceleration also falls about 3 times with mass",
        paper: "≈ 3×".into(),
        computed: format!(
            "{ratio:.2}× ({:.2} → {:.2} m/s²)",
            body_acc[light], body_acc[heavy]
        ),
        tolerance: "±20 %: a ratio of two figure readings".into(),
        agrees: (ratio / 3.0 - 1.0).abs() <= 0.2,
    });

    let settle = |i: usize| settling_distance(&mass.runs[i], r_dz);
    let describe = |d: Option<f64>, run: &Trajectory| match d {
        Some(d) => format!("{d:.1} m"),
        None => format!(
            "not by the end of the run ({:.0} m)",
            run.distance(run.len() - 1)
        ),
    };
    let light_settle = settle(light);
    out.push(Finding {
        figure: "Fig. 3a",
        claim: "at 500 kg the seat's vertical motion has died out after about 60 m",
        paper: "≈ 60 m".into(),
        computed: format!(
            "{} (|r_dz| below 2 % of its peak)",
            describe(light_settle, &mass.runs[light])
        ),
        tolerance: "±20 m: 'died out' read by eye".into(),
        agrees: light_settle.is_some_and(|d| (d - 60.0).abs() <= 20.0),
    });
    let heavy_settle = settle(heavy);
    out.push(Finding {
        figure: "Fig. 3a",
        claim: "at 3000 kg it needs more than 120 m",
        paper: "> 120 m".into(),
        computed: describe(heavy_settle, &mass.runs[heavy]),
        tolerance: "the same 2 % band; agreement means not settled before 120 m".into(),
        agrees: heavy_settle.is_none_or(|d| d > 120.0),
    });

    let seat_lateral = by_mass(r_dy, false);
    let (lo, hi) = seat_lateral
        .iter()
        .fold((f64::MAX, f64::MIN), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    let spread = (hi - lo) / hi;
    out.push(Finding {
        figure: "Fig. 3b",
        claim: "the seat's lateral displacement hardly changes with mass",
        paper: "almost unchanged".into(),
        computed: format!(
            "peaks {:.2}–{:.2} mm, spread {:.1} %",
            lo * 1e3,
            hi * 1e3,
            spread * 100.0
        ),
        tolerance: "spread below 15 % of the largest".into(),
        agrees: spread < 0.15,
    });
    let body_lateral = by_mass(r_cy, false);
    let falling = body_lateral.windows(2).all(|w| w[1] < w[0]);
    out.push(Finding {
        figure: "Fig. 4b",
        claim: "the body's lateral response falls as the mass rises",
        paper: "falls with mass".into(),
        computed: format!(
            "peaks {} mm",
            body_lateral
                .iter()
                .map(|x| format!("{:.3}", x * 1e3))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        tolerance: "strictly falling over 500, 1000, 2000, 3000 kg".into(),
        agrees: falling,
    });

    let near = |figure, claim, paper_speed: f64, q: Coordinate| {
        let i = q.index();
        let (v_d, _) = speed_of_largest(speed, |p| p.displacement[i]);
        let (v_a, _) = speed_of_largest(speed, |p| p.acceleration[i]);
        Finding {
            figure,
            claim,
            paper: format!("≈ {paper_speed} m/s"),
            computed: format!("displacement {v_d} m/s, acceleration {v_a} m/s"),
            tolerance: "±2 m/s: read off a broad peak".into(),
            agrees: (v_d - paper_speed).abs() <= 2.0 && (v_a - paper_speed).abs() <= 2.0,
        }
    };
    out.push(near(
        "Fig. 5",
        "the seat's vertical response peaks near 10 m/s",
        10.0,
        r_dz,
    ));
    out.push(near(
        "Fig. 5",
        "the seat's lateral response peaks near 9 m/s",
        9.0,
        r_dy,
    ));
    out.push(near("Fig. 7", "roll peaks near 10 m/s", 10.0, theta_cx));
    out.push(near("Fig. 7", "pitch peaks near 20 m/s", 20.0, theta_cy));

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
    out.push(Finding {
        figure: "Fig. 6c",
        claim: "the body's vertical acceleration rises again above about 27 m/s",
        paper: "minimum ≈ 27 m/s, rising after".into(),
        computed: format!(
            "minimum {:.2} m/s² at {} m/s, {:.2} m/s² at {} m/s",
            minimum.1, minimum.0, last.1, last.0
        ),
        tolerance: "minimum within ±5 m/s of 27 and the end of the range above it".into(),
        agrees: (minimum.0 - 27.0).abs() <= 5.0 && last.1 > minimum.1,
    });

    for (figure, q, what) in [("Fig. 5c", r_dz, "seat"), ("Fig. 6c", r_cz, "body")] {
        let i = q.index();
        let (v_min, lowest) = speed
            .speeds
            .iter()
            .zip(&speed.peaks())
            .map(|(&v, p)| (v, p.acceleration[i]))
            .fold((f64::NAN, f64::MAX), |m, x| if x.1 < m.1 { x } else { m });
        out.push(Finding {
            figure,
            claim: if what == "seat" {
                "the seat's peak vertical acceleration exceeds ISO 2631's 0.49 m/s² at every speed"
            } else {
                "the body's peak vertical acceleration exceeds ISO 2631's 0.49 m/s² at every speed"
            },
            paper: format!("> {ISO_2631_LEVEL} m/s²"),
            computed: format!("lowest {lowest:.2} m/s² (at {v_min} m/s)"),
            tolerance: "none: a threshold".into(),
            agrees: lowest > ISO_2631_LEVEL,
        });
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
