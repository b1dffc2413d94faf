//! The ledger of the paper's claims: every statement of its results (§3) and conclusions (§4)
//! split into atomic claims, each with the paper's sentence verbatim, what is compared, the
//! rule and its tolerance, the computed values and a verdict with its reason in the model's
//! terms.
//!
//! The rules, and why each tolerance (every one is stated in the claim's `tolerance`):
//! - a value read off a figure ("approximately 18 m/s²") or a ratio of two ("3 times"):
//!   ±20 %, what a reader of a printed plot can tell apart;
//! - a location ("about 10 m/s"): ±2 m/s, the width of the broad peaks read;
//! - a trend ("decrease as the mass increases", "increases when the speed exceeds 27 m/s"): the
//!   curve over the stated range, every point of it. A move against the trend counts once it
//!   exceeds 5 % of the running extreme (a smaller wiggle is within the line width of the
//!   paper's figures). It holds with none, holds in part when the curve still ends on the
//!   stated side of where it starts (the stretches against it are named), fails otherwise;
//! - "similar" curves: each divided by its own largest value, they differ by at most 0.2 at
//!   every point: shapes a reader would call alike in a printed figure;
//! - a level crossed at every speed: every speed; in part when only some cross.

use std::f64::consts::PI;

use super::comfort::COMFORT_BANDS;
use super::modes::{DampedKind, DampedMode, damped_modes, mode_label, resonant_speed};
use super::studies::{ISO_2631_LEVEL, MassStudy, SpeedStudy, StudySettings, settling_distance};
use crate::model::{Coordinate, FullCar};
use crate::numerics::Trajectory;

/// How a claim fares against what we compute.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Verdict {
    /// It holds as written.
    Holds,
    /// It holds over part of what it states (the reason says which part).
    Partly,
    /// It does not hold.
    Fails,
}

impl Verdict {
    /// The word `findings.json` uses: `holds`, `partly`, `fails`.
    pub const fn word(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::Partly => "partly",
            Verdict::Fails => "fails",
        }
    }

    /// Every verdict, in the order counts are given.
    pub const ALL: [Verdict; 3] = [Verdict::Holds, Verdict::Partly, Verdict::Fails];
}

/// Which of the paper's studies a claim is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Study {
    /// The mass study (Figures 3-4).
    Mass,
    /// The speed sweep (Figures 5-7).
    Speed,
}

/// One computed number of a claim, in SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct Quantity {
    /// What it is (`peak |r_dz| at 500 kg`).
    pub name: String,
    /// The value (`+∞` for "not by the end of the run").
    pub value: f64,
    /// Its unit (`m`, `m/s²`, `rad`, `m/s`, empty for a ratio).
    pub unit: &'static str,
}

/// How far what we compute is from the paper's value or rule, beside the tolerance.
#[derive(Clone, Debug, PartialEq)]
pub struct Margin {
    /// What is measured (`differs by`, `largest move against the trend`).
    pub measure: &'static str,
    /// The amount, in `unit`.
    pub amount: f64,
    /// The amount's unit (`%`, `m/s`, `m/s²`, `m`, `×`).
    pub unit: &'static str,
    /// The tolerance or limit, in words with its unit (`±20 %`, `at most 5 %`).
    pub limit: String,
}

/// One atomic claim of the paper, checked.
#[derive(Clone, Debug, PartialEq)]
pub struct ClaimCheck {
    /// A stable name (`3.1-seat-z-falls-with-mass`).
    pub id: &'static str,
    /// The paper's section (`3.1`, `3.2`, `4`).
    pub section: &'static str,
    /// The figure panels compared (`3a`, `6c vs 5c`).
    pub figure: &'static str,
    /// The paper's sentence, verbatim.
    pub quote: &'static str,
    /// The study it rests on.
    pub study: Study,
    /// What is compared: signal, masses or speed range.
    pub compared: String,
    /// The rule applied.
    pub rule: String,
    /// The tolerance and why.
    pub tolerance: String,
    /// The numbers computed.
    pub values: Vec<Quantity>,
    /// The distance to the paper's value or rule, beside the tolerance.
    pub margin: Option<Margin>,
    /// The verdict.
    pub verdict: Verdict,
    /// Why, in the model's terms: what holds and what does not.
    pub reason: String,
}

/// A move against a trend counts once it exceeds this share of the running extreme.
pub const TREND_TOLERANCE: f64 = 0.05;
/// A value or ratio read off a figure: this share either side.
pub const READING_TOLERANCE: f64 = 0.2;
/// A peak's speed read off a figure: m/s either side.
pub const LOCATION_TOLERANCE: f64 = 2.0;
/// Two curves, each over its own largest value, are alike within this difference.
pub const SIMILARITY_TOLERANCE: f64 = 0.2;

const Q_MASS_DISPLACEMENT: &str = "It can be seen from the graphs that while the vertical \
    displacement of the passenger decrease as the vehicle mass increases, the lateral \
    displacements almost do not change.";
const Q_MASS_DAMPING: &str = "However, with the increase in vehicle mass, it takes time to \
    dampen the vertical displacements.";
const Q_MASS_SETTLING: &str = "For example, if the vehicle mass is 500 kg, the vertical \
    displacements are damped when the vehicle travels approximately 60 m, while if the vehicle \
    mass is 3000 kg, the vehicle must move more than 120 m for full damping.";
const Q_MASS_SEAT_ACCELERATION: &str = "When Figure 3c is examined, the vertical acceleration \
    of the passenger increases to approximately 18 m/s^2 if the vehicle mass is 500 kg, while \
    the maximum vertical acceleration of the passenger is approximately 6 m/s^2 if the vehicle \
    mass is 3000 kg.";
const Q_MASS_THREE_TIMES: &str = "In other words, with the increase in vehicle mass, the \
    vertical acceleration value decreases 3 times.";
const Q_MASS_BODY: &str = "When Figure 4 is examined, both the lateral and vertical dynamic \
    responses of the vehicle decrease with the increase in vehicle mass.";
const Q_MASS_BODY_LIKE_SEAT: &str = "The vertical displacement graphs of the vehicle in Figure \
    4a are similar to those in Figure 3a.";
const Q_MASS_BODY_THREE_TIMES: &str = "Similarly, according to the vertical acceleration graph \
    of the vehicle, the acceleration of the vehicle decrease 3 times as the vehicle mass \
    increases.";
const Q_MASS_BODY_LATERAL: &str = "In addition, the lateral dynamic responses of the vehicle in \
    Figure 4 are also highly affected by the vehicle mass.";
const Q_SPEED_PEAKS: &str = "When Figure 5 is examined, the maximum dynamic responses of the \
    passenger in the vertical direction occur when the vehicle speed is about 10 m/s, while the \
    maximum dynamic responses in the lateral direction occur when the vehicle speed is about 9 \
    m/s.";
const Q_SPEED_FALLS: &str = "In all graphs, the maximum displacement and acceleration of the \
    passenger decrease as the vehicle speed exceed 10 m/s.";
const Q_SPEED_SIMILAR: &str = "The lateral and vertical displacement and acceleration graphs of \
    the vehicle in Figure 6 are quite similar to the ones in Figure 5.";
const Q_SPEED_RISES: &str = "However, in Figure 6c, it is seen that the vertical acceleration \
    value of the vehicle increases when the vehicle speed exceeds 27 m/s.";
const Q_SPEED_UNCOMFORTABLE: &str = "In addition, the maximum vertical acceleration values \
    affecting the passenger and the vehicle exceed the uncomfortable acceleration value that \
    affects the human being.";
const Q_SPEED_ISO: &str = "The uncomfortable acceleration value affecting the human is 0.49 \
    m/s^2 according to the ISO 2631 standard [15].";
const Q_SPEED_ROLL: &str = "While the roll response of the car increases until the car velocity \
    is about 10 m/s, it is seen that the maximum roll motion decreases as the car velocity \
    increase after this velocity.";
const Q_SPEED_PITCH: &str = "In Figures 7b and 7d, the car's maximum pitch motion occurred when \
    the car velocity was 20 m/s.";
const Q_END_MASS: &str = "With the increase in the mass of the vehicle, the vertical \
    displacements of the vehicle and the passenger decrease considerably, while the lateral \
    displacement of the passenger almost does not change.";
const Q_END_LATERAL: &str = "However, the lateral displacement of the vehicle decreases as the \
    mass increases.";
const Q_END_TEN: &str = "In addition, the vehicle's maximum dynamic response occurs when the \
    car speed is approximately 10 m/s.";
const Q_END_SUMMARY: &str = "Finally, The effect of car mass and car speed on these dynamic \
    responses has been examined with graphics, and as the car mass increases, the vertical \
    displacement and acceleration values of the car decrease, while the damping of these values \
    is delayed.";
const Q_END_CERTAIN: &str = "At certain values of the car velocity, the car's maximum dynamic \
    responses occur.";

/// One response the figures plot: a coordinate's displacement or acceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Signal {
    q: Coordinate,
    acceleration: bool,
}

const fn disp(q: Coordinate) -> Signal {
    Signal {
        q,
        acceleration: false,
    }
}

const fn acc(q: Coordinate) -> Signal {
    Signal {
        q,
        acceleration: true,
    }
}

impl Signal {
    /// `peak |r_dz|`, `peak |d²r_dz/dt²|`.
    fn name(self) -> String {
        if self.acceleration {
            format!("peak |d²{}/dt²|", self.q.name())
        } else {
            format!("peak |{}|", self.q.name())
        }
    }

    fn unit(self) -> &'static str {
        match (self.q.unit(), self.acceleration) {
            ("rad", false) => "rad",
            ("rad", true) => "rad/s²",
            (_, false) => "m",
            (_, true) => "m/s²",
        }
    }

    /// The value as the figures show it: mm, °, °/s², m/s².
    fn show(self, x: f64) -> String {
        match (self.q.unit(), self.acceleration) {
            ("rad", false) => format!("{:.2}°", x * 180.0 / PI),
            ("rad", true) => format!("{:.1} °/s²", x * 180.0 / PI),
            (_, false) => format!("{:.1} mm", x * 1e3),
            (_, true) => format!("{:.2} m/s²", x),
        }
    }

    fn index(self) -> usize {
        self.q.index()
    }

    /// Its peak over one run.
    fn peak(self, run: &Trajectory) -> f64 {
        let i = self.index();
        (0..run.len())
            .map(|k| {
                if self.acceleration {
                    run.accelerations[k][i]
                } else {
                    run.states[k][i]
                }
            })
            .fold(0.0, |m: f64, y| m.max(y.abs()))
    }
}

/// Which way a trend goes.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Direction {
    Falls,
    Rises,
}

/// A stretch of a curve against its trend: from the running extreme at `from` to the largest
/// counter-move at `to`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Stretch {
    from: (f64, f64),
    to: (f64, f64),
    share: f64,
}

/// A curve held against a trend.
#[derive(Clone, Debug, PartialEq)]
struct Trend {
    stretches: Vec<Stretch>,
    worst: f64,
    verdict: Verdict,
}

/// Checks `ys` over `xs` against a trend in `direction` (see the module's rules).
fn trend(xs: &[f64], ys: &[f64], direction: Direction) -> Trend {
    let mut stretches: Vec<Stretch> = Vec::new();
    let mut worst: f64 = 0.0;
    let Some((&x0, &y0)) = xs.first().zip(ys.first()) else {
        return Trend {
            stretches,
            worst: f64::NAN,
            verdict: Verdict::Fails,
        };
    };
    let mut extreme = (x0, y0);
    let mut open: Option<Stretch> = None;
    for (&x, &y) in xs.iter().zip(ys).skip(1) {
        let beyond = match direction {
            Direction::Falls => y < extreme.1,
            Direction::Rises => y > extreme.1,
        };
        if beyond {
            stretches.extend(open.take());
            extreme = (x, y);
            continue;
        }
        let share = match direction {
            _ if y == extreme.1 => 0.0,
            Direction::Falls if extreme.1 > 0.0 => y / extreme.1 - 1.0,
            Direction::Rises if extreme.1.is_infinite() => 1.0,
            Direction::Rises if extreme.1 > 0.0 => 1.0 - y / extreme.1,
            _ => f64::INFINITY,
        };
        worst = worst.max(share);
        if share > TREND_TOLERANCE {
            match &mut open {
                Some(stretch) if share > stretch.share => {
                    stretch.to = (x, y);
                    stretch.share = share;
                }
                Some(_) => {}
                None => {
                    open = Some(Stretch {
                        from: extreme,
                        to: (x, y),
                        share,
                    })
                }
            }
        } else {
            stretches.extend(open.take());
        }
    }
    stretches.extend(open);
    let (first, last) = (y0, ys[ys.len() - 1]);
    let ends_right = match direction {
        Direction::Falls => last < first,
        Direction::Rises => last > first,
    };
    let verdict = if stretches.is_empty() && ends_right {
        Verdict::Holds
    } else if ends_right {
        Verdict::Partly
    } else {
        Verdict::Fails
    };
    Trend {
        stretches,
        worst,
        verdict,
    }
}

/// The part of a curve from `from` to `to` (inclusive).
fn within(xs: &[f64], ys: &[f64], from: f64, to: f64) -> (Vec<f64>, Vec<f64>) {
    xs.iter()
        .zip(ys)
        .filter(|(x, _)| **x >= from - 1e-9 && **x <= to + 1e-9)
        .map(|(x, y)| (*x, *y))
        .unzip()
}

/// The position and value of a curve's largest value.
fn largest(xs: &[f64], ys: &[f64]) -> (f64, f64) {
    xs.iter()
        .zip(ys)
        .fold((f64::NAN, f64::NEG_INFINITY), |best, (&x, &y)| {
            if y > best.1 { (x, y) } else { best }
        })
}

/// Words for a number with a few significant digits.
fn num(x: f64) -> String {
    if x.is_infinite() {
        return "never (not by the run's end)".into();
    }
    format!("{}", crate::significant(x, 3))
}

fn percent(share: f64) -> String {
    format!("{} %", num(share * 100.0))
}

/// What the ledger needs of the studies, read once.
struct Data<'a> {
    settings: &'a StudySettings,
    mass: &'a MassStudy,
    speed: &'a SpeedStudy,
    lambda: f64,
    /// The lightly damped oscillatory modes of the sweep's car (ζ < 0.5).
    modes: Vec<DampedMode>,
}

impl Data<'_> {
    fn by_mass(&self, s: Signal) -> Vec<f64> {
        self.mass.runs.iter().map(|run| s.peak(run)).collect()
    }

    fn by_speed(&self, s: Signal) -> Vec<f64> {
        self.speed
            .peaks()
            .iter()
            .map(|p| {
                if s.acceleration {
                    p.acceleration[s.index()]
                } else {
                    p.displacement[s.index()]
                }
            })
            .collect()
    }

    fn masses_text(&self) -> String {
        let m: Vec<String> = self.mass.masses.iter().map(|m| format!("{m}")).collect();
        format!("m_c = {} kg", m.join(", "))
    }

    /// The modes the road meets head on (`v = 2λf_d`) between two speeds, widened by the
    /// location tolerance, in words; `None` if there are none.
    fn modes_between(&self, from: f64, to: f64) -> Option<String> {
        let (lo, hi) = (
            from.min(to) - LOCATION_TOLERANCE,
            from.max(to) + LOCATION_TOLERANCE,
        );
        let found: Vec<String> = self
            .modes
            .iter()
            .filter(|m| {
                let v = resonant_speed(m.frequency_hz, self.lambda);
                v >= lo && v <= hi
            })
            .map(|m| self.mode_text(m))
            .collect();
        (!found.is_empty()).then(|| found.join("; "))
    }

    fn mode_text(&self, m: &DampedMode) -> String {
        format!(
            "{} ({} Hz, ζ = {}, met at {} m/s)",
            mode_label(&m.shares),
            num(m.frequency_hz),
            num(m.damping_ratio),
            num(resonant_speed(m.frequency_hz, self.lambda))
        )
    }

    /// The mode nearest a speed.
    fn nearest_mode(&self, v: f64) -> Option<String> {
        self.modes
            .iter()
            .min_by(|a, b| {
                let da = (resonant_speed(a.frequency_hz, self.lambda) - v).abs();
                let db = (resonant_speed(b.frequency_hz, self.lambda) - v).abs();
                da.total_cmp(&db)
            })
            .map(|m| self.mode_text(m))
    }
}

/// Builds one claim; the parts filled in by the rule helpers.
struct Draft {
    id: &'static str,
    section: &'static str,
    figure: &'static str,
    quote: &'static str,
    study: Study,
}

impl Draft {
    #[allow(clippy::too_many_arguments)]
    fn done(
        self,
        compared: String,
        rule: String,
        tolerance: &str,
        values: Vec<Quantity>,
        margin: Option<Margin>,
        verdict: Verdict,
        reason: String,
    ) -> ClaimCheck {
        ClaimCheck {
            id: self.id,
            section: self.section,
            figure: self.figure,
            quote: self.quote,
            study: self.study,
            compared,
            rule,
            tolerance: tolerance.to_string(),
            values,
            margin,
            verdict,
            reason,
        }
    }
}

const TREND_WHY: &str = "a move against the trend counts above 5 % of the running extreme: \
    smaller wiggles are within the line width of the paper's figures";
const READING_WHY: &str = "±20 %: a value read by eye off the paper's figure";
const RATIO_WHY: &str = "±20 %: a ratio of two values read off the paper's figure";
const LOCATION_WHY: &str = "±2 m/s: the speed of a broad peak read off the paper's figure";
const SIMILAR_WHY: &str = "at most 0.2 at every point: curves that differ by less than a fifth \
    of their height look alike in a printed figure";

fn quantity(name: impl Into<String>, value: f64, unit: &'static str) -> Quantity {
    Quantity {
        name: name.into(),
        value,
        unit,
    }
}

/// A trend claim over the mass study's four cars.
fn mass_trend(
    d: &Data,
    draft: Draft,
    s: Signal,
    direction: Direction,
    extra: &dyn Fn(&Trend) -> Option<String>,
) -> ClaimCheck {
    let ys = d.by_mass(s);
    trend_claim(d, draft, s, &d.mass.masses, &ys, direction, "kg", extra)
}

/// A trend claim over the sweep's speeds from `from` to `to`, m/s.
fn speed_trend(
    d: &Data,
    draft: Draft,
    s: Signal,
    (from, to): (f64, f64),
    direction: Direction,
) -> ClaimCheck {
    let (xs, ys) = within(&d.speed.speeds, &d.by_speed(s), from, to);
    trend_claim(d, draft, s, &xs, &ys, direction, "m/s", &|t| {
        speed_reason(d, t)
    })
}

/// A claim that a peak falls with mass, every step of it.
fn mass_falls(d: &Data, draft: Draft, s: Signal) -> ClaimCheck {
    mass_trend(d, draft, s, Direction::Falls, &|t| mass_reason(d, t))
}

#[allow(clippy::too_many_arguments)]
fn trend_claim(
    d: &Data,
    draft: Draft,
    s: Signal,
    xs: &[f64],
    ys: &[f64],
    direction: Direction,
    x_unit: &'static str,
    extra: &dyn Fn(&Trend) -> Option<String>,
) -> ClaimCheck {
    let t = trend(xs, ys, direction);
    let word = match direction {
        Direction::Falls => "falls",
        Direction::Rises => "rises",
    };
    let against = match direction {
        Direction::Falls => "rises",
        Direction::Rises => "falls",
    };
    let (x_name, range) = if x_unit == "kg" {
        ("m_c", d.masses_text())
    } else {
        (
            "v",
            format!(
                "v = {} to {} m/s",
                num(xs.first().copied().unwrap_or(f64::NAN)),
                num(xs.last().copied().unwrap_or(f64::NAN))
            ),
        )
    };
    let compared = format!("{} over {range}", s.name());
    let rule = format!(
        "{} {word} with {x_name} over the whole range, every point (not the end points only)",
        s.name()
    );
    let mut values: Vec<Quantity> = if x_unit == "kg" {
        xs.iter()
            .zip(ys)
            .map(|(m, y)| quantity(format!("{} at {m} kg", s.name()), *y, s.unit()))
            .collect()
    } else {
        Vec::new()
    };
    for (i, st) in t.stretches.iter().enumerate() {
        values.push(quantity(
            format!("stretch {} against the trend: from {x_name}", i + 1),
            st.from.0,
            x_unit_si(x_unit),
        ));
        values.push(quantity(
            format!("stretch {} against the trend: to {x_name}", i + 1),
            st.to.0,
            x_unit_si(x_unit),
        ));
        values.push(quantity(
            format!("stretch {} against the trend: share", i + 1),
            st.share,
            "",
        ));
    }
    let first = ys.first().copied().unwrap_or(f64::NAN);
    let last = ys.last().copied().unwrap_or(f64::NAN);
    let ends = format!(
        "{} at {} {x_unit}, {} at {} {x_unit}",
        s.show(first),
        num(xs.first().copied().unwrap_or(f64::NAN)),
        s.show(last),
        num(xs.last().copied().unwrap_or(f64::NAN))
    );
    let stretches: Vec<String> = t
        .stretches
        .iter()
        .map(|st| {
            format!(
                "{against} {} from {} {x_unit} ({}) to {} {x_unit} ({})",
                percent(st.share),
                num(st.from.0),
                s.show(st.from.1),
                num(st.to.0),
                s.show(st.to.1)
            )
        })
        .collect();
    let mut reason = match t.verdict {
        Verdict::Holds => format!("it {word} at every point: {ends}"),
        Verdict::Partly => format!(
            "{ends}, but it {}: the trend holds elsewhere",
            stretches.join("; ")
        ),
        Verdict::Fails => {
            if stretches.is_empty() {
                format!("it does not {word} overall: {ends}")
            } else {
                format!(
                    "it does not {word} overall: {ends}; it {}",
                    stretches.join("; ")
                )
            }
        }
    };
    if t.verdict != Verdict::Holds
        && let Some(why) = extra(&t)
    {
        reason.push_str(". ");
        reason.push_str(&why);
    }
    draft.done(
        compared,
        rule,
        TREND_WHY,
        values,
        Some(Margin {
            measure: "largest move against the trend",
            amount: t.worst * 100.0,
            unit: "%",
            limit: format!("at most {} %", TREND_TOLERANCE * 100.0),
        }),
        t.verdict,
        reason,
    )
}

fn x_unit_si(x_unit: &'static str) -> &'static str {
    if x_unit == "kg" { "kg" } else { "m/s" }
}

/// A value read off a figure against the paper's, relative tolerance.
#[allow(clippy::too_many_arguments)]
fn reading(
    draft: Draft,
    compared: String,
    value: f64,
    unit: &'static str,
    paper: f64,
    why: &str,
    shown: String,
    extra: Option<String>,
) -> ClaimCheck {
    let difference = (value / paper - 1.0).abs();
    let verdict = if difference <= READING_TOLERANCE {
        Verdict::Holds
    } else {
        Verdict::Fails
    };
    let mut reason = format!(
        "computed {shown} against the paper's {}{}: {} off",
        num(paper),
        if unit.is_empty() {
            "×".to_string()
        } else {
            format!(" {unit}")
        },
        percent(difference)
    );
    if verdict == Verdict::Fails
        && let Some(extra) = extra
    {
        reason.push_str(". ");
        reason.push_str(&extra);
    }
    draft.done(
        compared,
        format!("within ±20 % of {}", num(paper)),
        why,
        vec![
            quantity("computed", value, unit),
            quantity("paper", paper, unit),
        ],
        Some(Margin {
            measure: "differs by",
            amount: difference * 100.0,
            unit: "%",
            limit: "±20 %".into(),
        }),
        verdict,
        reason,
    )
}

/// The speed of a sweep curve's largest value against the paper's.
fn location(d: &Data, draft: Draft, s: Signal, paper: f64) -> ClaimCheck {
    let ys = d.by_speed(s);
    let (v, y) = largest(&d.speed.speeds, &ys);
    let off = (v - paper).abs();
    let verdict = if off <= LOCATION_TOLERANCE {
        Verdict::Holds
    } else {
        Verdict::Fails
    };
    let mut reason = format!(
        "the largest {} is {} at {} m/s, {} m/s from the paper's {}",
        s.name(),
        s.show(y),
        num(v),
        num(off),
        num(paper)
    );
    if let Some(mode) = d.nearest_mode(v) {
        reason.push_str(&format!("; the mode the road meets nearest it: {mode}"));
    }
    draft.done(
        format!("{} over the sweep's speeds", s.name()),
        format!("its largest value within ±2 m/s of {} m/s", num(paper)),
        LOCATION_WHY,
        vec![
            quantity("speed of the largest value", v, "m/s"),
            quantity("largest value", y, s.unit()),
            quantity("paper", paper, "m/s"),
        ],
        Some(Margin {
            measure: "off by",
            amount: off,
            unit: "m/s",
            limit: "±2 m/s".into(),
        }),
        verdict,
        reason,
    )
}

/// Two curves alike: each over its own largest value, their largest difference.
fn similar(
    draft: Draft,
    compared: String,
    xs: &[f64],
    a: &[f64],
    b: &[f64],
    x_unit: &'static str,
    extra: &dyn Fn(f64) -> Option<String>,
) -> (f64, f64, ClaimCheck) {
    let (_, amax) = largest(xs, a);
    let (_, bmax) = largest(xs, b);
    let (at, worst) = xs
        .iter()
        .zip(a.iter().zip(b))
        .map(|(x, (p, q))| (*x, (p / amax - q / bmax).abs()))
        .fold((f64::NAN, 0.0), |m, c| if c.1 > m.1 { c } else { m });
    let verdict = if worst <= SIMILARITY_TOLERANCE {
        Verdict::Holds
    } else {
        Verdict::Fails
    };
    let mut reason = format!(
        "each over its own largest value, the two differ by at most {} (at {} {x_unit})",
        num(worst),
        num(at)
    );
    if verdict == Verdict::Fails
        && let Some(why) = extra(at)
    {
        reason.push_str(". ");
        reason.push_str(&why);
    }
    let claim = draft.done(
        compared,
        "the two curves, each divided by its largest value, within 0.2 of each other at every \
         point"
            .into(),
        SIMILAR_WHY,
        vec![
            quantity("largest difference", worst, ""),
            quantity("where", at, x_unit_si(x_unit)),
        ],
        Some(Margin {
            measure: "largest difference",
            amount: worst * 100.0,
            unit: "% of the height",
            limit: "at most 20 %".into(),
        }),
        verdict,
        reason,
    );
    (worst, at, claim)
}

/// Every claim of §3 and §4, checked on the studies. `settings` are those the studies ran
/// with (the sweep's car, the road).
pub fn ledger(settings: &StudySettings, mass: &MassStudy, speed: &SpeedStudy) -> Vec<ClaimCheck> {
    use Coordinate::*;
    let modes = FullCar::with_variant(&settings.params, settings.variant)
        .ok()
        .and_then(|car| damped_modes(&car))
        .unwrap_or_default()
        .into_iter()
        .filter(|m| m.kind == DampedKind::Oscillatory && m.damping_ratio < 0.5)
        .collect();
    let d = Data {
        settings,
        mass,
        speed,
        lambda: settings.road.lambda,
        modes,
    };
    let mut out = Vec::new();
    if mass.runs.is_empty() || speed.speeds.is_empty() {
        return out;
    }
    let draft = |id, section, figure, quote, study| Draft {
        id,
        section,
        figure,
        quote,
        study,
    };
    let index_of = |m: f64| mass.masses.iter().position(|&x| x == m);
    let (light, heavy) = (
        index_of(500.0).unwrap_or(0),
        index_of(3000.0).unwrap_or(mass.masses.len() - 1),
    );

    // §3.1
    out.push(mass_falls(
        &d,
        draft(
            "3.1-seat-z-falls-with-mass",
            "3.1",
            "3a",
            Q_MASS_DISPLACEMENT,
            Study::Mass,
        ),
        disp(r_dz),
    ));
    out.push(unchanged(
        &d,
        draft(
            "3.1-seat-y-unchanged",
            "3.1",
            "3b",
            Q_MASS_DISPLACEMENT,
            Study::Mass,
        ),
    ));
    out.push(settling_trend(
        &d,
        draft(
            "3.1-seat-z-settles-later",
            "3.1",
            "3a",
            Q_MASS_DAMPING,
            Study::Mass,
        ),
        r_dz,
    ));
    let settled = |i: usize, q| settling_distance(&mass.runs[i], q).unwrap_or(f64::INFINITY);
    let length = |i: usize| mass.runs[i].distance(mass.runs[i].len().saturating_sub(1));
    {
        let value = settled(light, r_dz);
        let off = (value - 60.0).abs();
        let verdict = if off <= 20.0 {
            Verdict::Holds
        } else {
            Verdict::Fails
        };
        out.push(
            draft(
                "3.1-seat-z-settles-60m",
                "3.1",
                "3a",
                Q_MASS_SETTLING,
                Study::Mass,
            )
            .done(
                format!("r_dz at m_c = {} kg", mass.masses[light]),
                "the distance after which |r_dz| stays below 2 % of its peak, within ±20 m of \
                 60 m"
                    .into(),
                "±20 m: 'damped' read by eye off the paper's figure",
                vec![
                    quantity("distance", value, "m"),
                    quantity("paper", 60.0, "m"),
                ],
                Some(Margin {
                    measure: "off by",
                    amount: off,
                    unit: "m",
                    limit: "±20 m".into(),
                }),
                verdict,
                format!("|r_dz| stays below 2 % of its peak after {} m", num(value)),
            ),
        );
        let value = settled(heavy, r_dz);
        let verdict = if value > 120.0 {
            Verdict::Holds
        } else {
            Verdict::Fails
        };
        out.push(
            draft(
                "3.1-seat-z-settles-after-120m",
                "3.1",
                "3a",
                Q_MASS_SETTLING,
                Study::Mass,
            )
            .done(
                format!("r_dz at m_c = {} kg", mass.masses[heavy]),
                "the distance after which |r_dz| stays below 2 % of its peak, more than 120 m"
                    .into(),
                "none: a threshold (the same 2 % band as at 500 kg)",
                vec![
                    quantity("distance", value, "m"),
                    quantity("run length", length(heavy), "m"),
                ],
                None,
                verdict,
                if value.is_infinite() {
                    format!(
                        "not settled by the end of the run, {} m: more than 120 m",
                        num(length(heavy))
                    )
                } else {
                    format!("settled after {} m", num(value))
                },
            ),
        );
    }
    let seat_a = d.by_mass(acc(r_dz));
    out.push(reading(
        draft(
            "3.1-seat-az-18-at-500kg",
            "3.1",
            "3c",
            Q_MASS_SEAT_ACCELERATION,
            Study::Mass,
        ),
        format!("peak |d²r_dz/dt²| at m_c = {} kg", mass.masses[light]),
        seat_a[light],
        "m/s²",
        18.0,
        READING_WHY,
        format!("{:.2} m/s²", seat_a[light]),
        None,
    ));
    out.push(reading(
        draft(
            "3.1-seat-az-6-at-3000kg",
            "3.1",
            "3c",
            Q_MASS_SEAT_ACCELERATION,
            Study::Mass,
        ),
        format!("peak |d²r_dz/dt²| at m_c = {} kg", mass.masses[heavy]),
        seat_a[heavy],
        "m/s²",
        6.0,
        READING_WHY,
        format!("{:.2} m/s²", seat_a[heavy]),
        None,
    ));
    out.push(reading(
        draft(
            "3.1-seat-az-3-times",
            "3.1",
            "3c",
            Q_MASS_THREE_TIMES,
            Study::Mass,
        ),
        "peak |d²r_dz/dt²| at 500 kg over that at 3000 kg".into(),
        seat_a[light] / seat_a[heavy],
        "",
        3.0,
        RATIO_WHY,
        format!(
            "{:.2}× ({:.2} → {:.2} m/s²)",
            seat_a[light] / seat_a[heavy],
            seat_a[light],
            seat_a[heavy]
        ),
        None,
    ));
    out.push(mass_falls(
        &d,
        draft(
            "3.1-seat-az-falls-with-mass",
            "3.1",
            "3c",
            Q_MASS_THREE_TIMES,
            Study::Mass,
        ),
        acc(r_dz),
    ));
    for (id, figure, s) in [
        ("3.1-body-z-falls-with-mass", "4a", disp(r_cz)),
        ("3.1-body-y-falls-with-mass", "4b", disp(r_cy)),
        ("3.1-body-az-falls-with-mass", "4c", acc(r_cz)),
        ("3.1-body-ay-falls-with-mass", "4d", acc(r_cy)),
    ] {
        out.push(mass_falls(
            &d,
            draft(id, "3.1", figure, Q_MASS_BODY, Study::Mass),
            s,
        ));
    }
    {
        let mut worst = (0.0, f64::NAN);
        let mut cases = Vec::new();
        for (i, run) in mass.runs.iter().enumerate() {
            let a: Vec<f64> = run.states.iter().map(|x| x[r_cz.index()]).collect();
            let b: Vec<f64> = run.states.iter().map(|x| x[r_dz.index()]).collect();
            let amax = a.iter().fold(0.0, |m: f64, y| m.max(y.abs()));
            let bmax = b.iter().fold(0.0, |m: f64, y| m.max(y.abs()));
            let difference = a
                .iter()
                .zip(&b)
                .map(|(p, q)| (p / amax - q / bmax).abs())
                .fold(0.0, f64::max);
            cases.push((mass.masses[i], difference));
            if difference > worst.0 {
                worst = (difference, mass.masses[i]);
            }
        }
        let alike: Vec<String> = cases
            .iter()
            .filter(|c| c.1 <= SIMILARITY_TOLERANCE)
            .map(|c| format!("{} kg", c.0))
            .collect();
        let verdict = match alike.len() {
            n if n == cases.len() => Verdict::Holds,
            0 => Verdict::Fails,
            _ => Verdict::Partly,
        };
        let listed: Vec<String> = cases
            .iter()
            .map(|(m, x)| format!("{} at {m} kg", num(*x)))
            .collect();
        out.push(
            draft(
                "3.1-body-z-like-seat-z",
                "3.1",
                "4a vs 3a",
                Q_MASS_BODY_LIKE_SEAT,
                Study::Mass,
            )
            .done(
                format!("r_cz(t) against r_dz(t) at {}", d.masses_text()),
                "at every mass, the two time histories, each divided by its largest |value|, \
                 within 0.2 of each other at every sample"
                    .into(),
                SIMILAR_WHY,
                cases
                    .iter()
                    .map(|(m, x)| quantity(format!("largest difference at {m} kg"), *x, ""))
                    .collect(),
                Some(Margin {
                    measure: "largest difference",
                    amount: worst.0 * 100.0,
                    unit: "% of the height",
                    limit: "at most 20 %".into(),
                }),
                verdict,
                format!(
                    "largest differences {}; alike at {}",
                    listed.join(", "),
                    if alike.is_empty() {
                        "no mass".to_string()
                    } else {
                        alike.join(", ")
                    }
                ),
            ),
        );
    }
    {
        let body_a = d.by_mass(acc(r_cz));
        let (e, f) = (mass.params.e, mass.params.f);
        let under_seat: Vec<f64> = mass
            .runs
            .iter()
            .map(|run| {
                (0..run.len())
                    .map(|k| {
                        let a = &run.accelerations[k];
                        a[r_cz.index()] - e * a[theta_cy.index()] + f * a[theta_cx.index()]
                    })
                    .fold(0.0, |m: f64, y| m.max(y.abs()))
            })
            .collect();
        let ratio_seat = under_seat[light] / under_seat[heavy];
        let extra = format!(
            "At the body's centre of mass (r_cz) the peak falls {:.2} → {:.2} m/s². Where the \
             seat stands on the body, r_cz − e θ_cy + f θ_cx (e = {e} m, f = {f} m), it falls \
             {:.2} → {:.2} m/s², {:.2}×: the body's pitch and roll at the seat keep it from \
             falling as fast as the bounce; the paper's Figure 4(c) may show the body under the \
             passenger (the text does not say; r_cz keeps its meaning here)",
            body_a[light], body_a[heavy], under_seat[light], under_seat[heavy], ratio_seat
        );
        let mut claim = reading(
            draft(
                "3.1-body-az-3-times",
                "3.1",
                "4c",
                Q_MASS_BODY_THREE_TIMES,
                Study::Mass,
            ),
            "peak |d²r_cz/dt²| at 500 kg over that at 3000 kg".into(),
            body_a[light] / body_a[heavy],
            "",
            3.0,
            RATIO_WHY,
            format!(
                "{:.2}× ({:.2} → {:.2} m/s²)",
                body_a[light] / body_a[heavy],
                body_a[light],
                body_a[heavy]
            ),
            Some(extra),
        );
        claim.values.push(quantity(
            "under the seat: ratio 500/3000 kg",
            ratio_seat,
            "",
        ));
        out.push(claim);
    }
    for (id, figure, s) in [
        ("3.1-body-y-highly-affected", "4b", disp(r_cy)),
        ("3.1-body-ay-highly-affected", "4d", acc(r_cy)),
    ] {
        let ys = d.by_mass(s);
        let hi = ys.iter().fold(f64::MIN, |m, &y| m.max(y));
        let lo = ys.iter().fold(f64::MAX, |m, &y| m.min(y));
        let factor = hi / lo;
        let verdict = if factor >= 2.0 {
            Verdict::Holds
        } else {
            Verdict::Fails
        };
        out.push(
            draft(id, "3.1", figure, Q_MASS_BODY_LATERAL, Study::Mass).done(
                format!("{} over {}", s.name(), d.masses_text()),
                "the largest peak at least twice the smallest".into(),
                "'highly affected' read as a factor of two or more over the masses (against the \
                 seat's 'almost no change', a spread of 15 %)",
                vec![
                    quantity("largest", hi, s.unit()),
                    quantity("smallest", lo, s.unit()),
                ],
                Some(Margin {
                    measure: "changes by a factor",
                    amount: factor,
                    unit: "×",
                    limit: "at least ×2".into(),
                }),
                verdict,
                format!(
                    "from {} to {} over the masses, ×{}",
                    s.show(lo),
                    s.show(hi),
                    num(factor)
                ),
            ),
        );
    }

    // §3.2
    for (id, figure, s, paper) in [
        ("3.2-seat-z-peaks-at-10", "5a", disp(r_dz), 10.0),
        ("3.2-seat-az-peaks-at-10", "5c", acc(r_dz), 10.0),
        ("3.2-seat-y-peaks-at-9", "5b", disp(r_dy), 9.0),
        ("3.2-seat-ay-peaks-at-9", "5d", acc(r_dy), 9.0),
    ] {
        out.push(location(
            &d,
            draft(id, "3.2", figure, Q_SPEED_PEAKS, Study::Speed),
            s,
            paper,
        ));
    }
    let (_, to, _) = super::studies::STUDY_SPEEDS;
    for (id, figure, s) in [
        ("3.2-seat-z-falls-above-10", "5a", disp(r_dz)),
        ("3.2-seat-y-falls-above-10", "5b", disp(r_dy)),
        ("3.2-seat-az-falls-above-10", "5c", acc(r_dz)),
        ("3.2-seat-ay-falls-above-10", "5d", acc(r_dy)),
    ] {
        // "As the speed exceeds 10 m/s": from the peak when it lies about 10 m/s (its own
        // claim judges where), else from 10 m/s.
        let ys = d.by_speed(s);
        let (v_peak, _) = largest(&speed.speeds, &ys);
        let from = if (v_peak - 10.0).abs() <= LOCATION_TOLERANCE {
            v_peak.max(10.0)
        } else {
            10.0
        };
        out.push(speed_trend(
            &d,
            draft(id, "3.2", figure, Q_SPEED_FALLS, Study::Speed),
            s,
            (from, to),
            Direction::Falls,
        ));
    }
    for (id, figure, body, seat) in [
        ("3.2-body-z-like-seat", "6a vs 5a", disp(r_cz), disp(r_dz)),
        ("3.2-body-y-like-seat", "6b vs 5b", disp(r_cy), disp(r_dy)),
        ("3.2-body-az-like-seat", "6c vs 5c", acc(r_cz), acc(r_dz)),
        ("3.2-body-ay-like-seat", "6d vs 5d", acc(r_cy), acc(r_dy)),
    ] {
        let (a, b) = (d.by_speed(body), d.by_speed(seat));
        let (_, _, claim) = similar(
            draft(id, "3.2", figure, Q_SPEED_SIMILAR, Study::Speed),
            format!("{} against {} over the sweep", body.name(), seat.name()),
            &speed.speeds,
            &a,
            &b,
            "m/s",
            &|v| seat_filter_reason(&d, body, seat, v),
        );
        out.push(claim);
    }
    {
        // Where, above the resonance, the body's vertical acceleration stops falling.
        let s = acc(r_cz);
        let ys = d.by_speed(s);
        let (v_peak, _) = largest(&speed.speeds, &ys);
        let (after_x, after_y) = within(&speed.speeds, &ys, v_peak, to);
        let (v_min, y_min) =
            after_x
                .iter()
                .zip(&after_y)
                .fold(
                    (f64::NAN, f64::INFINITY),
                    |m, (&x, &y)| if y < m.1 { (x, y) } else { m },
                );
        let off = (v_min - 27.0).abs();
        let verdict = if off <= 5.0 {
            Verdict::Holds
        } else {
            Verdict::Fails
        };
        out.push(
            draft(
                "3.2-body-az-turns-at-27",
                "3.2",
                "6c",
                Q_SPEED_RISES,
                Study::Speed,
            )
            .done(
                "peak |d²r_cz/dt²| above its resonance".into(),
                "the lowest value above the resonance within ±5 m/s of 27 m/s".into(),
                "±5 m/s: the turning point of a shallow curve read off the paper's figure",
                vec![
                    quantity("speed of the lowest value", v_min, "m/s"),
                    quantity("lowest value", y_min, "m/s²"),
                ],
                Some(Margin {
                    measure: "off by",
                    amount: off,
                    unit: "m/s",
                    limit: "±5 m/s".into(),
                }),
                verdict,
                format!(
                    "above its resonance ({} m/s) the curve is lowest at {} m/s ({})",
                    num(v_peak),
                    num(v_min),
                    s.show(y_min)
                ),
            ),
        );
        out.push(speed_trend(
            &d,
            draft(
                "3.2-body-az-rises-above-27",
                "3.2",
                "6c",
                Q_SPEED_RISES,
                Study::Speed,
            ),
            s,
            (27.0, to),
            Direction::Rises,
        ));
    }
    for (id, figure, s) in [
        ("3.2-seat-az-above-0.49", "5c", acc(r_dz)),
        ("3.2-body-az-above-0.49", "6c", acc(r_cz)),
    ] {
        let ys = d.by_speed(s);
        out.push(above_level(
            draft(id, "3.2", figure, Q_SPEED_UNCOMFORTABLE, Study::Speed),
            format!("{} at every speed of the sweep", s.name()),
            &speed.speeds,
            &ys,
            "the peak acceleration above 0.49 m/s² at every speed",
            "none: a threshold, as the paper states it (a peak against the level)",
        ));
    }
    {
        let a_w: Vec<f64> = speed
            .summaries
            .iter()
            .map(|s| s.comfort.map_or(f64::NAN, |c| c.seat_z.rms))
            .collect();
        let mut claim = above_level(
            draft(
                "3.2-seat-weighted-above-0.49",
                "3.2",
                "8a",
                Q_SPEED_UNCOMFORTABLE,
                Study::Speed,
            ),
            "the seat's ISO 2631-1 frequency-weighted r.m.s. vertical acceleration a_wz (Wk) \
             over each run, at every speed"
                .into(),
            &speed.speeds,
            &a_w,
            "a_wz above 0.49 m/s² at every speed: the standard's measure, not a peak",
            "none: a threshold; ISO 2631-1 judges comfort by the weighted r.m.s., so this is \
             the claim read as the standard would",
        );
        claim.reason.push_str(&format!(
            ". Each a_wz is over the run's fixed {} s, so a fast run's short transient is \
             averaged over more quiet time and a_wz shrinks with speed",
            super::studies::STUDY_DURATION
        ));
        out.push(claim);
    }
    {
        let (lo, hi, name) = COMFORT_BANDS
            .iter()
            .copied()
            .min_by(|a, b| {
                (a.0 - ISO_2631_LEVEL)
                    .abs()
                    .min((a.1 - ISO_2631_LEVEL).abs())
                    .total_cmp(
                        &(b.0 - ISO_2631_LEVEL)
                            .abs()
                            .min((b.1 - ISO_2631_LEVEL).abs()),
                    )
            })
            .unwrap_or((0.5, 1.0, "fairly uncomfortable"));
        let boundary = if (lo - ISO_2631_LEVEL).abs() < (hi - ISO_2631_LEVEL).abs() {
            lo
        } else {
            hi
        };
        let difference = (ISO_2631_LEVEL / boundary - 1.0).abs();
        out.push(
            draft(
                "3.2-iso-2631-level",
                "3.2",
                "5c, 6c",
                Q_SPEED_ISO,
                Study::Speed,
            )
            .done(
                "0.49 m/s² against the comfort bands of ISO 2631-1:1997 Annex C".into(),
                "0.49 m/s² a boundary of Annex C, for the quantity the paper holds against it \
                 (peaks)"
                    .into(),
                "±20 % on the value; the quantity must be the standard's",
                vec![
                    quantity("paper's level", ISO_2631_LEVEL, "m/s²"),
                    quantity("nearest Annex C boundary", boundary, "m/s²"),
                ],
                Some(Margin {
                    measure: "differs by",
                    amount: difference * 100.0,
                    unit: "%",
                    limit: "±20 %".into(),
                }),
                Verdict::Partly,
                format!(
                    "Annex C has no 0.49 m/s²; its nearest boundary is {boundary} m/s² \
                     ('{name}' spans {lo} to {hi} m/s², overlapping its neighbours), {} away. \
                     But the bands are for the frequency-weighted r.m.s. total value a_v, not \
                     for the peak accelerations the paper holds against it: the value holds \
                     roughly, its use does not",
                    percent(difference)
                ),
            ),
        );
    }
    {
        let s = disp(theta_cx);
        let ys = d.by_speed(s);
        let (v_peak, _) = largest(&speed.speeds, &ys);
        out.push(speed_trend(
            &d,
            draft(
                "3.2-roll-rises-to-10",
                "3.2",
                "7a",
                Q_SPEED_ROLL,
                Study::Speed,
            ),
            s,
            (speed.speeds[0], v_peak),
            Direction::Rises,
        ));
        for (id, figure, s) in [
            ("3.2-roll-peaks-at-10", "7a", disp(theta_cx)),
            ("3.2-roll-acceleration-peaks-at-10", "7c", acc(theta_cx)),
        ] {
            out.push(location(
                &d,
                draft(id, "3.2", figure, Q_SPEED_ROLL, Study::Speed),
                s,
                10.0,
            ));
        }
        for (id, figure, s) in [
            ("3.2-roll-falls-after-peak", "7a", disp(theta_cx)),
            (
                "3.2-roll-acceleration-falls-after-peak",
                "7c",
                acc(theta_cx),
            ),
        ] {
            let ys = d.by_speed(s);
            let (v_peak, _) = largest(&speed.speeds, &ys);
            out.push(speed_trend(
                &d,
                draft(id, "3.2", figure, Q_SPEED_ROLL, Study::Speed),
                s,
                (v_peak, to),
                Direction::Falls,
            ));
        }
    }
    for (id, figure, s) in [
        ("3.2-pitch-peaks-at-20", "7b", disp(theta_cy)),
        ("3.2-pitch-acceleration-peaks-at-20", "7d", acc(theta_cy)),
    ] {
        out.push(location(
            &d,
            draft(id, "3.2", figure, Q_SPEED_PITCH, Study::Speed),
            s,
            20.0,
        ));
    }

    // §4
    for (id, figure, s) in [
        ("4-body-z-falls-considerably", "4a", disp(r_cz)),
        ("4-seat-z-falls-considerably", "3a", disp(r_dz)),
    ] {
        let mut claim = mass_falls(&d, draft(id, "4", figure, Q_END_MASS, Study::Mass), s);
        let ys = d.by_mass(s);
        let drop = 1.0 - ys[heavy] / ys[light];
        claim
            .rule
            .push_str(", and by at least a third from 500 to 3000 kg");
        claim
            .tolerance
            .push_str("; 'considerably' read as a third or more");
        claim
            .values
            .push(quantity("drop from 500 to 3000 kg", drop, ""));
        let considerable = drop >= 1.0 / 3.0;
        claim.reason.push_str(&format!(
            "; from 500 to 3000 kg it drops {}{}",
            percent(drop),
            if considerable {
                ", considerably"
            } else {
                ", less than a third"
            }
        ));
        claim.verdict = match (claim.verdict, considerable) {
            (Verdict::Holds, true) => Verdict::Holds,
            (Verdict::Fails, false) => Verdict::Fails,
            _ => Verdict::Partly,
        };
        out.push(claim);
    }
    {
        let mut claim = unchanged(
            &d,
            draft("4-seat-y-unchanged", "4", "3b", Q_END_MASS, Study::Mass),
        );
        claim.id = "4-seat-y-unchanged";
        out.push(claim);
    }
    out.push(mass_falls(
        &d,
        draft(
            "4-body-y-falls-with-mass",
            "4",
            "4b",
            Q_END_LATERAL,
            Study::Mass,
        ),
        disp(r_cy),
    ));
    for (id, figure, s) in [
        ("4-body-z-peaks-at-10", "6a", disp(r_cz)),
        ("4-body-y-peaks-at-10", "6b", disp(r_cy)),
        ("4-body-az-peaks-at-10", "6c", acc(r_cz)),
        ("4-body-ay-peaks-at-10", "6d", acc(r_cy)),
    ] {
        out.push(location(
            &d,
            draft(id, "4", figure, Q_END_TEN, Study::Speed),
            s,
            10.0,
        ));
    }
    for (id, figure, s) in [
        ("4-body-z-falls-with-mass", "4a", disp(r_cz)),
        ("4-body-az-falls-with-mass", "4c", acc(r_cz)),
    ] {
        out.push(mass_falls(
            &d,
            draft(id, "4", figure, Q_END_SUMMARY, Study::Mass),
            s,
        ));
    }
    out.push(settling_trend(
        &d,
        draft(
            "4-body-z-settles-later",
            "4",
            "4a",
            Q_END_SUMMARY,
            Study::Mass,
        ),
        r_cz,
    ));
    {
        let curves = [
            disp(r_cz),
            disp(r_cy),
            acc(r_cz),
            acc(r_cy),
            disp(theta_cx),
            disp(theta_cy),
            acc(theta_cx),
            acc(theta_cy),
        ];
        let (first, last) = (speed.speeds[0], speed.speeds[speed.speeds.len() - 1]);
        let mut inside = Vec::new();
        let mut at_end = Vec::new();
        let mut values = Vec::new();
        for s in curves {
            let (v, _) = largest(&speed.speeds, &d.by_speed(s));
            values.push(quantity(
                format!("speed of the largest {}", s.name()),
                v,
                "m/s",
            ));
            if v > first && v < last {
                inside.push(format!("{} at {} m/s", s.name(), num(v)));
            } else {
                at_end.push(format!("{} at {} m/s", s.name(), num(v)));
            }
        }
        let verdict = match at_end.len() {
            0 => Verdict::Holds,
            n if n == curves.len() => Verdict::Fails,
            _ => Verdict::Partly,
        };
        out.push(
            draft(
                "4-responses-peak-at-certain-speeds",
                "4",
                "6a-d, 7a-d",
                Q_END_CERTAIN,
                Study::Speed,
            )
            .done(
                "the eight curves of Figures 6 and 7 over the sweep".into(),
                "each curve's largest value inside the speed range, not at its ends (a \
                 resonance, not a limit)"
                    .into(),
                "none: where the largest value lies",
                values,
                None,
                verdict,
                if at_end.is_empty() {
                    format!("every curve peaks inside the range: {}", inside.join(", "))
                } else {
                    format!(
                        "largest at an end of the range: {}; inside: {}",
                        at_end.join(", "),
                        inside.join(", ")
                    )
                },
            ),
        );
    }
    out
}

/// The seat's lateral displacement hardly changes with mass: spread below 15 %.
fn unchanged(d: &Data, draft: Draft) -> ClaimCheck {
    let s = disp(Coordinate::r_dy);
    let ys = d.by_mass(s);
    let hi = ys.iter().fold(f64::MIN, |m, &y| m.max(y));
    let lo = ys.iter().fold(f64::MAX, |m, &y| m.min(y));
    let spread = (hi - lo) / hi;
    let verdict = if spread < 0.15 {
        Verdict::Holds
    } else {
        Verdict::Fails
    };
    let mut values: Vec<Quantity> = d
        .mass
        .masses
        .iter()
        .zip(&ys)
        .map(|(m, y)| quantity(format!("{} at {m} kg", s.name()), *y, s.unit()))
        .collect();
    values.push(quantity("spread", spread, ""));
    draft.done(
        format!("{} over {}", s.name(), d.masses_text()),
        "the spread of the four peaks, (largest − smallest)/largest, below 15 %".into(),
        "below 15 %: 'almost do not change' read as a change a reader of the figure would \
         barely see",
        values,
        Some(Margin {
            measure: "spread",
            amount: spread * 100.0,
            unit: "%",
            limit: "below 15 %".into(),
        }),
        verdict,
        format!(
            "peaks {} to {}, a spread of {}",
            s.show(lo),
            s.show(hi),
            percent(spread)
        ),
    )
}

/// The damping is delayed: the settling distance rises with mass.
fn settling_trend(d: &Data, draft: Draft, q: Coordinate) -> ClaimCheck {
    let ys: Vec<f64> = d
        .mass
        .runs
        .iter()
        .map(|run| settling_distance(run, q).unwrap_or(f64::INFINITY))
        .collect();
    let t = trend(&d.mass.masses, &ys, Direction::Rises);
    let listed: Vec<String> = d
        .mass
        .masses
        .iter()
        .zip(&ys)
        .map(|(m, y)| {
            if y.is_finite() {
                format!("{} m at {m} kg", num(*y))
            } else {
                format!("not by the run's end at {m} kg")
            }
        })
        .collect();
    draft.done(
        format!(
            "the distance after which |{}| stays below 2 % of its peak, over {}",
            q.name(),
            d.masses_text()
        ),
        "the distance rises with m_c at every step".into(),
        TREND_WHY,
        d.mass
            .masses
            .iter()
            .zip(&ys)
            .map(|(m, y)| quantity(format!("settling distance at {m} kg"), *y, "m"))
            .collect(),
        Some(Margin {
            measure: "largest move against the trend",
            amount: t.worst * 100.0,
            unit: "%",
            limit: format!("at most {} %", TREND_TOLERANCE * 100.0),
        }),
        t.verdict,
        format!("settled after {}", listed.join(", ")),
    )
}

/// A level crossed at every speed.
fn above_level(
    draft: Draft,
    compared: String,
    xs: &[f64],
    ys: &[f64],
    rule: &str,
    tolerance: &str,
) -> ClaimCheck {
    let above = ys.iter().filter(|&&y| y > ISO_2631_LEVEL).count();
    let (v_min, lowest) =
        xs.iter().zip(ys).fold(
            (f64::NAN, f64::INFINITY),
            |m, (&x, &y)| {
                if y < m.1 { (x, y) } else { m }
            },
        );
    let below: Vec<f64> = xs
        .iter()
        .zip(ys)
        .filter(|(_, y)| **y <= ISO_2631_LEVEL)
        .map(|(x, _)| *x)
        .collect();
    let verdict = match above {
        n if n == ys.len() => Verdict::Holds,
        0 => Verdict::Fails,
        _ => Verdict::Partly,
    };
    let reason = match verdict {
        Verdict::Holds => format!(
            "above at all {} speeds; lowest {} m/s² at {} m/s",
            ys.len(),
            num(lowest),
            num(v_min)
        ),
        _ => format!(
            "above at {above} of {} speeds; at or below 0.49 m/s² at {} speeds between {} and {} \
             m/s (lowest {} m/s² at {} m/s)",
            ys.len(),
            below.len(),
            num(below.first().copied().unwrap_or(f64::NAN)),
            num(below.last().copied().unwrap_or(f64::NAN)),
            num(lowest),
            num(v_min)
        ),
    };
    draft.done(
        compared,
        rule.into(),
        tolerance,
        vec![
            quantity("speeds above", above as f64, ""),
            quantity("speeds", ys.len() as f64, ""),
            quantity("lowest value", lowest, "m/s²"),
            quantity("at", v_min, "m/s"),
        ],
        Some(Margin {
            measure: "lowest value minus the level",
            amount: lowest - ISO_2631_LEVEL,
            unit: "m/s²",
            limit: "above 0".into(),
        }),
        verdict,
        reason,
    )
}

/// Why the body's curve parts from the seat's: where, and the seat's own mode, above which
/// its suspension filters the body's motion.
fn seat_filter_reason(d: &Data, body: Signal, seat: Signal, v: f64) -> Option<String> {
    let (a, b) = (d.by_speed(body), d.by_speed(seat));
    let k = d.speed.speeds.iter().position(|&x| x == v)?;
    let (_, amax) = largest(&d.speed.speeds, &a);
    let (_, bmax) = largest(&d.speed.speeds, &b);
    let seat_mode = d
        .modes
        .iter()
        .max_by(|x, y| x.shares[seat.index()].total_cmp(&y.shares[seat.index()]))?;
    Some(format!(
        "At {} m/s the body's curve is at {} of its largest value, the seat's at {}: the seat \
         rides on its own spring and damper, whose mode is {}; above the speed that meets it, \
         the seat is isolated from the body's faster motion and the two curves part",
        num(v),
        percent(a[k] / amax),
        percent(b[k] / bmax),
        d.mode_text(seat_mode)
    ))
}

/// Why a mass-study trend breaks, in the modes of the mass study's cars.
fn mass_reason(d: &Data, t: &Trend) -> Option<String> {
    use Coordinate::*;
    let stretch = t.stretches.first()?;
    let (from, to) = (stretch.from.0, stretch.to.0);
    let i = d.mass.masses.iter().position(|&m| m == from)?;
    let j = d.mass.masses.iter().position(|&m| m == to)?;
    let pitch = disp(theta_cy);
    let (p_from, p_to) = (pitch.peak(&d.mass.runs[i]), pitch.peak(&d.mass.runs[j]));
    let pitch_mode = |k: usize| {
        let car = FullCar::with_variant(&d.mass.cars[k], d.settings.variant).ok()?;
        damped_modes(&car)?
            .into_iter()
            .filter(|m| m.kind == DampedKind::Oscillatory)
            .max_by(|a, b| a.shares[theta_cy.index()].total_cmp(&b.shares[theta_cy.index()]))
    };
    let (mi, mj) = (pitch_mode(i)?, pitch_mode(j)?);
    let (from_car, to_car) = (&d.mass.cars[i], &d.mass.cars[j]);
    let e = to_car.e;
    let inertia = if (from_car.I_cy - to_car.I_cy).abs() < 1e-9 {
        format!(
            "Only m_c changes: I_cy = {} kg·m² and I_cx = {} kg·m² stay at Table 1, so the pitch \
             mode stays at {} Hz",
            num(to_car.I_cy),
            num(to_car.I_cx),
            num(mj.frequency_hz)
        )
    } else {
        format!(
            "The inertias scale with m_c (I_cy {} → {} kg·m²), and the pitch mode moves from {} \
             to {} Hz",
            num(from_car.I_cy),
            num(to_car.I_cy),
            num(mi.frequency_hz),
            num(mj.frequency_hz)
        )
    };
    Some(format!(
        "{inertia} (met head on at {} m/s; the study runs at {} m/s, a road frequency of {} Hz), \
         while the body's bounce moves down with mass. Pitch reaches the seat through e = {} m: \
         peak θ_cy is {} at {from} kg and {} at {to} kg (e·θ_cy = {} and {} mm), so the heavier \
         car's seat is shaken by a pitch that did not shrink with its mass",
        num(resonant_speed(mj.frequency_hz, d.lambda)),
        num(super::studies::STUDY_SPEED),
        num(super::studies::STUDY_SPEED / (2.0 * d.lambda)),
        num(e),
        pitch.show(p_from),
        pitch.show(p_to),
        num(e * p_from * 1e3),
        num(e * p_to * 1e3),
    ))
}

/// Why a speed-sweep trend breaks: the modes the road meets in the stretches.
fn speed_reason(d: &Data, t: &Trend) -> Option<String> {
    let parts: Vec<String> = t
        .stretches
        .iter()
        .map(|st| match d.modes_between(st.from.0, st.to.0) {
            Some(modes) => format!(
                "from {} to {} m/s the road meets {modes}",
                num(st.from.0),
                num(st.to.0)
            ),
            None => format!(
                "no lightly damped mode is met head on from {} to {} m/s: the 25 m road is a \
                 burst of {} s at v/2λ Hz, whose side lobes sweep over the modes as the speed \
                 changes",
                num(st.from.0),
                num(st.to.0),
                num(d.settings.road.length / st.to.0)
            ),
        })
        .collect();
    (!parts.is_empty()).then(|| {
        let mut text = parts.join("; ");
        if let Some(first) = text.get(..1) {
            text = first.to_uppercase() + &text[1..];
        }
        text
    })
}

/// How many claims have each verdict, in [`Verdict::ALL`]'s order.
pub fn verdict_counts(claims: &[ClaimCheck]) -> [usize; 3] {
    Verdict::ALL.map(|v| claims.iter().filter(|c| c.verdict == v).count())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_trend_is_held_at_every_point_not_at_its_ends() {
        let xs = [500.0, 1000.0, 2000.0, 3000.0];
        // The passenger peaks: the end points fall, the last step rises 14 %.
        let t = trend(&xs, &[135.8, 102.5, 71.2, 81.5], Direction::Falls);
        assert_eq!(t.verdict, Verdict::Partly);
        assert_eq!(t.stretches.len(), 1);
        assert_eq!(t.stretches[0].from, (2000.0, 71.2));
        assert_eq!(t.stretches[0].to, (3000.0, 81.5));
        assert!((t.worst - (81.5 / 71.2 - 1.0)).abs() < 1e-12);
        let t = trend(&xs, &[4.0, 3.0, 2.0, 1.0], Direction::Falls);
        assert_eq!((t.verdict, t.stretches.len()), (Verdict::Holds, 0));
        // A wiggle within 5 % is level, not a rise.
        let t = trend(&xs, &[4.0, 3.0, 3.1, 1.0], Direction::Falls);
        assert_eq!(t.verdict, Verdict::Holds);
        let t = trend(&xs, &[1.0, 2.0, 3.0, 4.0], Direction::Falls);
        assert_eq!(t.verdict, Verdict::Fails);
        // Rising, with a hump and a dip (Figure 6(c) above 27 m/s).
        let speeds = [27.0, 31.0, 36.0, 42.0, 50.0];
        let t = trend(&speeds, &[4.3, 4.47, 4.3, 4.05, 4.4], Direction::Rises);
        assert_eq!(t.verdict, Verdict::Partly);
        assert_eq!(t.stretches[0].from.0, 31.0);
        assert_eq!(t.stretches[0].to.0, 42.0);
        // Never settled counts as larger than any distance.
        let t = trend(&xs, &[60.0, 80.0, 100.0, f64::INFINITY], Direction::Rises);
        assert_eq!(t.verdict, Verdict::Holds);
    }

    #[test]
    fn two_stretches_against_a_trend_are_both_named() {
        let xs = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let t = trend(&xs, &[10.0, 5.0, 6.0, 3.0, 4.0, 1.0], Direction::Falls);
        assert_eq!(t.verdict, Verdict::Partly);
        let from: Vec<f64> = t.stretches.iter().map(|s| s.from.0).collect();
        assert_eq!(from, [2.0, 4.0]);
    }
}
