//! Force elements beyond the linear model, all piecewise linear: tyres that only push, bump and
//! rebound stops, and dampers with a force–velocity curve.
//!
//! Each is a law `f(s)` of one scalar `s`: a deflection `δ = gᵀq − r` of one of the paper's
//! elements, or its rate `δ̇`. The model writes it as the linear law the paper's element already
//! has plus a correction `ψ(s) = f(s) − f_linear(s)`, a continuous piecewise-linear function
//! that is zero where the element behaves as in the paper. Between the breakpoints of `ψ` the
//! car is a linear system with a constant force; the numerics step each such system exactly.

use nalgebra::SVector;

use super::coordinates::{N_DOF, N_WHEELS};
use super::full_car::FullCar;
use super::params::ParamError;

/// How the tyres meet the road.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Contact {
    /// The paper's model: a tyre is a linear spring that can pull on the road.
    #[default]
    Linear,
    /// A tyre only pushes: its total force is `max(0, W_i + k_ri (r_i − r_wiz))`, so a wheel
    /// in the air feels gravity and its suspension only.
    Unilateral,
}

impl Contact {
    /// The name of the contact model, as `--contact` and parameter files give it.
    pub fn name(self) -> &'static str {
        match self {
            Contact::Linear => "linear",
            Contact::Unilateral => "unilateral",
        }
    }
}

impl std::str::FromStr for Contact {
    type Err = ParamError;
    fn from_str(text: &str) -> Result<Self, ParamError> {
        match text {
            "linear" => Ok(Contact::Linear),
            "unilateral" => Ok(Contact::Unilateral),
            other => Err(ParamError::BadWord {
                name: "contact",
                value: other.to_string(),
                allowed: "linear or unilateral",
            }),
        }
    }
}

/// A corner's bump (jounce) and rebound stops: springs that engage when the suspension's
/// deflection passes a clearance, measured from static equilibrium.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BumpStop {
    /// Clearance in compression before the bump stop engages, m (zero or more).
    pub jounce: f64,
    /// Clearance in extension before the rebound stop engages, m (zero or more).
    pub rebound: f64,
    /// Stiffness of both stops, N/m; 0 means no stops (the paper's car).
    pub stiffness: f64,
}

impl Default for BumpStop {
    fn default() -> Self {
        Self {
            jounce: 0.08,
            rebound: 0.1,
            stiffness: 0.0,
        }
    }
}

/// A corner's damper: the force against the suspension's deflection rate `v` (m/s, positive in
/// extension, that is rebound).
#[derive(Clone, Debug, PartialEq, Default)]
pub enum DamperLaw {
    /// The paper's linear damper, `c_wiz v` both ways.
    #[default]
    Linear,
    /// `c_wiz v` in compression (`v < 0`) and `c_rebound v` in rebound.
    Asymmetric {
        /// The rebound coefficient, N·s/m.
        rebound: f64,
    },
    /// Linear between the points `(v, f)` (m/s, N), sorted by velocity, through `(0, 0)`, and
    /// extended beyond the first and the last with their end slopes: a digressive damper.
    Table(Vec<(f64, f64)>),
    /// A semi-active damper that switches between two coefficients by a control law.
    SemiActive(SemiActive),
}

/// A semi-active damper: a valve that sets the damping between `c_min` and `c_max`, driven by
/// the hybrid of skyhook and groundhook. The force it asks for is `F* = G (α v_b − (1 − α) v_w)`
/// in the damper's sense, `v_b` and `v_w` the body's and the wheel's vertical velocities at the
/// corner (a damper against the sky on the body, and against the ground on the wheel), and the
/// valve gives the force nearest to it that a damper of `c_min` to `c_max` can: `F =
/// median(c_min v, c_max v, F*)`, `v` the deflection rate (clipped skyhook: when `F*` opposes
/// the motion the damper gives its least, `c_min v`). `α = 1` is skyhook, `α = 0` groundhook.
/// The law is continuous and piecewise linear in the state, on regions bounded by the planes
/// `v = 0`, `F* = c_min v` and `F* = c_max v`: the event-driven solver steps it exactly, and
/// with `c_min = c_max` it is that passive damper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SemiActive {
    /// The least damping the valve gives, N·s/m.
    pub c_min: f64,
    /// The most, N·s/m.
    pub c_max: f64,
    /// The gain `G` of the force asked for, N·s/m.
    pub gain: f64,
    /// The skyhook weight `α`, 0 (groundhook) to 1 (skyhook).
    pub alpha: f64,
}

impl SemiActive {
    /// The law's name by its skyhook weight: `skyhook` (α = 1), `groundhook` (α = 0), `hybrid`.
    pub fn name(&self) -> &'static str {
        match self.alpha {
            1.0 => "skyhook",
            0.0 => "groundhook",
            _ => "hybrid",
        }
    }

    /// The settings a corner gets when a law is chosen without them: 300 to 3000 N·s/m, gain
    /// 3000 N·s/m, skyhook.
    pub const DEFAULT: SemiActive = SemiActive {
        c_min: 300.0,
        c_max: 3000.0,
        gain: 3000.0,
        alpha: 1.0,
    };
}

/// The weights of an active suspension's linear-quadratic regulator: it minimises
/// `∫ q_a (r̈_cz² + θ̈_cy² + θ̈_cx²) + q_s Σ δ_i² + q_t Σ r_wiz² + ρ Σ u_i² dt` (body heave,
/// pitch and roll accelerations, suspension travels, the wheels' displacements over the road,
/// which are the tyres' deflections, and the actuator forces). Zero weights on everything but
/// the forces give the passive car.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lqr {
    /// `q_a`, on the body's accelerations, (s²/m)².
    pub acceleration: f64,
    /// `q_s`, on the suspension travels, 1/m².
    pub travel: f64,
    /// `q_t`, on the tyre deflections, 1/m².
    pub tyre: f64,
    /// `ρ`, on the actuator forces, 1/N²; must be positive.
    pub force: f64,
}

impl Lqr {
    /// Bryson's rule on what a road car tolerates: 1 m/s² of body acceleration, 5 cm of travel,
    /// 5 mm of tyre deflection and 2 kN of force each cost 1.
    pub const DEFAULT: Lqr = Lqr {
        acceleration: 1.0,
        travel: 400.0,
        tyre: 4e4,
        force: 2.5e-7,
    };
}

/// The control of the suspension, as `--control` chooses it for all four corners.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    /// The paper's passive dampers.
    Passive,
    /// Skyhook: `α = 1`.
    Skyhook,
    /// Groundhook: `α = 0`.
    Groundhook,
    /// The hybrid, `α` as set (0.5 unless set).
    Hybrid,
    /// An active suspension: a full-state LQR through actuators at the four corners, the
    /// dampers passive.
    Lqr,
}

impl Control {
    /// Applies the control to every corner, keeping coefficients and weights already set.
    pub fn apply(self, nonlinear: &mut Nonlinear) {
        nonlinear.active = match self {
            Control::Lqr => Some(nonlinear.active.unwrap_or(Lqr::DEFAULT)),
            _ => None,
        };
        for damper in &mut nonlinear.dampers {
            let current = match damper {
                DamperLaw::SemiActive(law) => Some(*law),
                _ => None,
            };
            let law = current.unwrap_or(SemiActive::DEFAULT);
            *damper = match self {
                Control::Passive | Control::Lqr => DamperLaw::Linear,
                Control::Skyhook => DamperLaw::SemiActive(SemiActive { alpha: 1.0, ..law }),
                Control::Groundhook => DamperLaw::SemiActive(SemiActive { alpha: 0.0, ..law }),
                Control::Hybrid => DamperLaw::SemiActive(SemiActive {
                    alpha: current.map_or(0.5, |l| l.alpha),
                    ..law
                }),
            };
        }
    }
}

/// Everything beyond the linear model: the contact, the stops and the dampers of the four
/// corners. [`Default`] is the paper's linear car.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Nonlinear {
    /// How the tyres meet the road.
    pub contact: Contact,
    /// The stops of corners 1 to 4.
    pub stops: [BumpStop; N_WHEELS],
    /// The dampers of corners 1 to 4.
    pub dampers: [DamperLaw; N_WHEELS],
    /// An active suspension's regulator, if the car has one (it is linear: the exact linear
    /// path runs it).
    pub active: Option<Lqr>,
}

/// What a nonlinear element is, for its outputs and its events.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ElementKind {
    /// The unilateral tyre of a wheel (0-based): segment 1 is in the air.
    Tyre(usize),
    /// The stops of a corner: segment 0 on the bump stop, 1 free, 2 on the rebound stop.
    Stop(usize),
    /// The damper of a corner, by its velocity segments.
    Damper(usize),
    /// A switching plane of a corner's semi-active damper (the deflection rate, or the force
    /// asked for against the least or the most the valve gives): it exerts no force, its
    /// segment chooses the damper's law.
    Switch(usize),
}

/// Whether a law reads its element's deflection or the deflection's rate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variable {
    /// `δ = gᵀq − r`, m.
    Deflection,
    /// `δ̇ = gᵀq̇ − ṙ`, m/s.
    Rate,
}

/// A continuous piecewise-linear function: linear between `breakpoints` (increasing), with
/// `slopes[k]` on segment `k` (below breakpoint `k`; the last slope beyond the last breakpoint)
/// and `values[k]` at breakpoint `k`.
#[derive(Clone, Debug, PartialEq)]
pub struct PiecewiseLinear {
    breakpoints: Vec<f64>,
    slopes: Vec<f64>,
    values: Vec<f64>,
}

impl PiecewiseLinear {
    /// From breakpoints (strictly increasing, finite), the slopes of the segments (one more
    /// than the breakpoints) and the value at the first breakpoint (the rest follow by
    /// continuity). Returns `None` if they do not fit together.
    pub fn new(breakpoints: Vec<f64>, slopes: Vec<f64>, first_value: f64) -> Option<Self> {
        if slopes.len() != breakpoints.len() + 1
            || breakpoints
                .windows(2)
                .any(|w| w[0].partial_cmp(&w[1]) != Some(std::cmp::Ordering::Less))
            || !breakpoints.iter().chain(&slopes).all(|x| x.is_finite())
            || !first_value.is_finite()
        {
            return None;
        }
        let mut values = Vec::with_capacity(breakpoints.len());
        let mut value = first_value;
        for (k, b) in breakpoints.iter().enumerate() {
            if k > 0 {
                value += slopes[k] * (b - breakpoints[k - 1]);
            }
            values.push(value);
        }
        Some(Self {
            breakpoints,
            slopes,
            values,
        })
    }

    /// The breakpoints.
    pub fn breakpoints(&self) -> &[f64] {
        &self.breakpoints
    }

    /// Number of segments.
    pub fn segments(&self) -> usize {
        self.slopes.len()
    }

    /// The segment holding `s`: `k` with `b_{k−1} ≤ s < b_k` (a breakpoint belongs to the
    /// segment above it).
    pub fn segment(&self, s: f64) -> usize {
        self.breakpoints.partition_point(|&b| b <= s)
    }

    /// The law on segment `k` as `(slope, intercept)`: `ψ = slope·s + intercept`.
    pub fn affine(&self, k: usize) -> (f64, f64) {
        let k = k.min(self.slopes.len() - 1);
        let slope = self.slopes[k];
        // Anchored at the segment's upper breakpoint, or its lower one for the last segment.
        let (b, v) = if k < self.breakpoints.len() {
            (self.breakpoints[k], self.values[k])
        } else {
            let last = self.breakpoints.len() - 1;
            (self.breakpoints[last], self.values[last])
        };
        (slope, v - slope * b)
    }

    /// `ψ(s)`.
    pub fn value(&self, s: f64) -> f64 {
        let (slope, intercept) = self.affine(self.segment(s));
        slope * s + intercept
    }
}

/// One nonlinear element of the car: its law `ψ(s)` on a variable of one of the paper's force
/// elements, whose generalised force is `−g ψ`.
#[derive(Clone, Debug, PartialEq)]
pub struct NonlinearElement {
    /// What it is.
    pub kind: ElementKind,
    /// The paper's element whose deflection it reads (index into [`FullCar::elements`]).
    pub element: usize,
    /// Whether `s` is the deflection or its rate.
    pub variable: Variable,
    /// `ψ(s)`, N.
    pub law: PiecewiseLinear,
    /// The segment of the paper's behaviour (`ψ = 0` there).
    pub linear_segment: usize,
    /// The direction `g` of its generalised force over the coordinates.
    pub g: SVector<f64, N_DOF>,
    /// The wheel whose road height enters the deflection, for tyres.
    pub road: Option<usize>,
    /// The direction of the velocities its variable reads, when not `g` (a semi-active
    /// damper's force asked for, read from the body's or the wheel's velocity).
    pub reads: Option<SVector<f64, N_DOF>>,
    /// For a semi-active damper: the switches whose segments choose its law.
    pub gate: Option<Gate>,
}

/// What makes a law switch with other elements' segments: a semi-active damper's.
#[derive(Clone, Debug, PartialEq)]
pub struct Gate {
    /// The switching elements, indices into the car's nonlinear elements; each has two
    /// segments.
    pub switches: Vec<usize>,
    /// The law for each combination of the switches' segments, `Σ segment_j 2^j`; they share
    /// their breakpoints.
    pub laws: Vec<PiecewiseLinear>,
}

impl Gate {
    /// The law when the switches are on `segments` (one per switch, in order).
    pub fn law(&self, segments: impl Iterator<Item = usize>) -> Option<&PiecewiseLinear> {
        let code = segments
            .enumerate()
            .map(|(j, k)| k.min(1) << j)
            .sum::<usize>();
        self.laws.get(code)
    }
}

impl Nonlinear {
    /// Whether this is the paper's linear car (then the linear path runs, bit for bit).
    pub fn is_linear(&self) -> bool {
        self.contact == Contact::Linear
            && self.stops.iter().all(|s| s.stiffness == 0.0)
            && self.dampers.iter().all(|d| *d == DamperLaw::Linear)
    }

    /// Sets one scalar setting by name: `c_w1z_rebound` (N·s/m), `k_w1z_stop` (N/m),
    /// `gap_w1z_jounce` and `gap_w1z_rebound` (m), or a group of four (`c_wz_rebound`, …).
    /// Returns `Ok(false)` when the name is none of them.
    pub fn set(&mut self, name: &str, value: f64) -> Result<bool, ParamError> {
        if let Some(weight) = name.strip_prefix("lqr_") {
            let mut lqr = self.active.unwrap_or(Lqr::DEFAULT);
            match weight {
                "acceleration" => lqr.acceleration = value,
                "travel" => lqr.travel = value,
                "tyre" => lqr.tyre = value,
                "force" => lqr.force = value,
                _ => return Ok(false),
            }
            self.active = Some(lqr);
            return Ok(true);
        }
        let Some((corners, setting)) = corners_of(name) else {
            return Ok(false);
        };
        for corner in corners {
            match setting {
                "rebound" => self.dampers[corner] = DamperLaw::Asymmetric { rebound: value },
                "stop" => self.stops[corner].stiffness = value,
                "jounce" => self.stops[corner].jounce = value,
                "gap_rebound" => self.stops[corner].rebound = value,
                "min" | "max" | "gain" | "alpha" => {
                    let mut law = match self.dampers[corner] {
                        DamperLaw::SemiActive(law) => law,
                        _ => SemiActive::DEFAULT,
                    };
                    match setting {
                        "min" => law.c_min = value,
                        "max" => law.c_max = value,
                        "gain" => law.gain = value,
                        _ => law.alpha = value,
                    }
                    self.dampers[corner] = DamperLaw::SemiActive(law);
                }
                _ => return Ok(false),
            }
        }
        Ok(true)
    }

    /// The scalar settings per corner, `n` standing for the corner's digit: `(name, unit,
    /// meaning)`.
    pub const SETTINGS: [(&'static str, &'static str, &'static str); 8] = [
        (
            "c_wnz_rebound",
            "N·s/m",
            "damping in rebound (extension); compression keeps c_wnz",
        ),
        (
            "k_wnz_stop",
            "N/m",
            "stiffness of the bump and rebound stops; 0 = no stops (the default)",
        ),
        (
            "gap_wnz_jounce",
            "m",
            "clearance to the bump stop in compression, from static equilibrium (0.08)",
        ),
        (
            "gap_wnz_rebound",
            "m",
            "clearance to the rebound stop in extension, from static equilibrium (0.1)",
        ),
        (
            "c_wnz_min",
            "N·s/m",
            "semi-active damper: least damping (300 unless set); setting it makes the corner semi-active",
        ),
        (
            "c_wnz_max",
            "N·s/m",
            "semi-active damper: most damping (3000 unless set)",
        ),
        (
            "c_wnz_hook",
            "N·s/m",
            "semi-active damper: gain G of the skyhook/groundhook force asked for (3000 unless set)",
        ),
        (
            "alpha_wnz",
            "–",
            "semi-active damper: skyhook weight, 1 skyhook (default), 0 groundhook, between: hybrid",
        ),
    ];

    /// Every name [`Nonlinear::set`] takes: per corner, and the groups of four.
    pub const NAMES: [&'static str; 44] = [
        "lqr_acceleration",
        "lqr_travel",
        "lqr_tyre",
        "lqr_force",
        "c_wz_rebound",
        "c_w1z_rebound",
        "c_w2z_rebound",
        "c_w3z_rebound",
        "c_w4z_rebound",
        "k_wz_stop",
        "k_w1z_stop",
        "k_w2z_stop",
        "k_w3z_stop",
        "k_w4z_stop",
        "gap_wz_jounce",
        "gap_w1z_jounce",
        "gap_w2z_jounce",
        "gap_w3z_jounce",
        "gap_w4z_jounce",
        "gap_wz_rebound",
        "gap_w1z_rebound",
        "gap_w2z_rebound",
        "gap_w3z_rebound",
        "gap_w4z_rebound",
        "c_wz_min",
        "c_w1z_min",
        "c_w2z_min",
        "c_w3z_min",
        "c_w4z_min",
        "c_wz_max",
        "c_w1z_max",
        "c_w2z_max",
        "c_w3z_max",
        "c_w4z_max",
        "c_wz_hook",
        "c_w1z_hook",
        "c_w2z_hook",
        "c_w3z_hook",
        "c_w4z_hook",
        "alpha_wz",
        "alpha_w1z",
        "alpha_w2z",
        "alpha_w3z",
        "alpha_w4z",
    ];

    /// Checks the settings and that they fit `car`: with unilateral contact, every wheel must
    /// carry a positive static load (the equilibrium the displacements are measured from).
    pub fn check(&self, car: &FullCar) -> Result<(), ParamError> {
        self.validate()?;
        if self.contact == Contact::Unilateral {
            let loads = car.static_tyre_loads();
            if let Some((wheel, &load)) = loads
                .iter()
                .enumerate()
                .find(|(_, w)| w.is_nan() || **w <= 0.0)
            {
                return Err(ParamError::NotStanding { wheel, load });
            }
        }
        Ok(())
    }

    /// The weights of the active suspension's regulator: `(name, unit, meaning)`.
    pub const LQR_SETTINGS: [(&'static str, &'static str, &'static str); 4] = [
        (
            "lqr_acceleration",
            "s⁴/m²",
            "active suspension (LQR): weight on the body's heave, pitch and roll accelerations (1)",
        ),
        (
            "lqr_travel",
            "1/m²",
            "active suspension (LQR): weight on the suspension travels (400)",
        ),
        (
            "lqr_tyre",
            "1/m²",
            "active suspension (LQR): weight on the tyre deflections (4e4)",
        ),
        (
            "lqr_force",
            "1/N²",
            "active suspension (LQR): weight on the actuator forces, positive (2.5e-7)",
        ),
    ];

    /// Checks every setting: clearances and stiffnesses from 0 (stiffness to 1e10 N/m), rebound
    /// coefficients from 0 to 1e9 N·s/m, damper tables of two or more points sorted by
    /// velocity, through zero force at zero velocity and dissipative (force and velocity of the
    /// same sign).
    pub fn validate(&self) -> Result<(), ParamError> {
        let invalid = |name: String, value: f64, rule: &'static str, unit: &'static str| {
            Err(ParamError::InvalidSetting {
                name,
                value,
                rule,
                unit,
            })
        };
        if let Some(lqr) = &self.active {
            for (name, value) in [
                ("lqr_acceleration", lqr.acceleration),
                ("lqr_travel", lqr.travel),
                ("lqr_tyre", lqr.tyre),
            ] {
                if !(0.0..=1e12).contains(&value) {
                    let rule = "a weight must be from 0 to 1e12";
                    return invalid(name.to_string(), value, rule, "");
                }
            }
            if !(lqr.force > 0.0 && lqr.force <= 1e12) {
                let rule = "the weight on the forces must be above 0 and at most 1e12";
                return invalid("lqr_force".to_string(), lqr.force, rule, "1/N²");
            }
        }
        for (corner, stop) in self.stops.iter().enumerate() {
            let n = corner + 1;
            for (name, value) in [
                (format!("gap_w{n}z_jounce"), stop.jounce),
                (format!("gap_w{n}z_rebound"), stop.rebound),
            ] {
                if !(0.0..=1e3).contains(&value) {
                    return invalid(name, value, "a clearance must be from 0 to 1000", "m");
                }
            }
            if !(0.0..=1e10).contains(&stop.stiffness) {
                let name = format!("k_w{n}z_stop");
                return invalid(
                    name,
                    stop.stiffness,
                    "a stiffness must be from 0 to 1e10",
                    "N/m",
                );
            }
        }
        for (corner, damper) in self.dampers.iter().enumerate() {
            let n = corner + 1;
            match damper {
                DamperLaw::Linear => {}
                DamperLaw::Asymmetric { rebound } => {
                    if !(0.0..=1e9).contains(rebound) {
                        let name = format!("c_w{n}z_rebound");
                        let rule = "a damping coefficient must be from 0 to 1e9";
                        return invalid(name, *rebound, rule, "N·s/m");
                    }
                }
                DamperLaw::Table(points) => check_table(&format!("damper_w{n}z"), points)?,
                DamperLaw::SemiActive(law) => {
                    let rule = "a damping coefficient must be from 0 to 1e9";
                    for (name, value) in [
                        (format!("c_w{n}z_min"), law.c_min),
                        (format!("c_w{n}z_max"), law.c_max),
                        (format!("c_w{n}z_hook"), law.gain),
                    ] {
                        if !(0.0..=1e9).contains(&value) {
                            return invalid(name, value, rule, "N·s/m");
                        }
                    }
                    if law.c_min > law.c_max {
                        let rule = "the least damping must not exceed the most (c_wnz_max)";
                        return invalid(format!("c_w{n}z_min"), law.c_min, rule, "N·s/m");
                    }
                    if !(0.0..=1.0).contains(&law.alpha) {
                        let rule = "the skyhook weight must be from 0 (groundhook) to 1 (skyhook)";
                        return invalid(format!("alpha_w{n}z"), law.alpha, rule, "");
                    }
                }
            }
        }
        Ok(())
    }

    /// The car's nonlinear elements, for a car assembled from the paper's elements and its
    /// static tyre loads `W` (N). Stops of zero stiffness and linear dampers have none; a
    /// linear contact has none.
    pub fn elements(&self, car: &FullCar, static_loads: &[f64; N_WHEELS]) -> Vec<NonlinearElement> {
        let index = |name: &str| {
            car.elements()
                .iter()
                .position(|e| e.stiffness_name() == name)
        };
        let mut out = Vec::new();
        for (wheel, &load) in static_loads.iter().enumerate() {
            let n = wheel + 1;
            let Some(tyre) = index(&format!("k_r{n}")) else {
                continue;
            };
            if self.contact == Contact::Unilateral {
                // f(δ) = min(k δ, W): the linear spring until the wheel lifts at δ = W / k.
                // ψ = f − k δ = 0, then −k (δ − W/k).
                let k = car.elements()[tyre].stiffness();
                let lift = load / k;
                if let Some(law) = PiecewiseLinear::new(vec![lift], vec![0.0, -k], 0.0)
                    && lift.is_finite()
                {
                    out.push(self.element(
                        car,
                        ElementKind::Tyre(wheel),
                        tyre,
                        Variable::Deflection,
                        law,
                        0,
                    ));
                }
            }
        }
        for corner in 0..N_WHEELS {
            let n = corner + 1;
            let Some(suspension) = index(&format!("k_w{n}z")) else {
                continue;
            };
            let stop = self.stops[corner];
            if stop.stiffness > 0.0 {
                // Engaged below −jounce (compression) and above +rebound (extension).
                let k = stop.stiffness;
                let breakpoints = vec![-stop.jounce, stop.rebound];
                if let Some(law) = PiecewiseLinear::new(breakpoints, vec![k, 0.0, k], 0.0) {
                    out.push(self.element(
                        car,
                        ElementKind::Stop(corner),
                        suspension,
                        Variable::Deflection,
                        law,
                        1,
                    ));
                }
            }
            let c = car.elements()[suspension].damping();
            if let DamperLaw::SemiActive(law) = self.dampers[corner] {
                self.semi_active(car, corner, suspension, c, law, &mut out);
                continue;
            }
            let law = match &self.dampers[corner] {
                DamperLaw::Linear | DamperLaw::SemiActive(_) => None,
                DamperLaw::Asymmetric { rebound } => {
                    PiecewiseLinear::new(vec![0.0], vec![0.0, rebound - c], 0.0).map(|l| (l, 0))
                }
                DamperLaw::Table(points) => table_law(points, c),
            };
            if let Some((law, linear)) = law {
                out.push(self.element(
                    car,
                    ElementKind::Damper(corner),
                    suspension,
                    Variable::Rate,
                    law,
                    linear,
                ));
            }
        }
        out
    }

    fn element(
        &self,
        car: &FullCar,
        kind: ElementKind,
        element: usize,
        variable: Variable,
        law: PiecewiseLinear,
        linear_segment: usize,
    ) -> NonlinearElement {
        let paper = &car.elements()[element];
        NonlinearElement {
            kind,
            element,
            variable,
            law,
            linear_segment,
            g: *paper.g(),
            road: paper.road(),
            reads: None,
            gate: None,
        }
    }

    /// A corner's semi-active damper (see [`SemiActive`]): three switches — the deflection
    /// rate `v`, `F* − c_min v` and `F* − c_max v` — and two force elements along the
    /// suspension's `g`, one reading `v` and one reading `F*`, whose laws the switches choose:
    /// `ψ = (c_min − c) v` or `(c_max − c) v` where the valve is at an end, `F* − c v` between
    /// (`c` the paper's `c_wiz`, which the linear model already applies).
    fn semi_active(
        &self,
        car: &FullCar,
        corner: usize,
        suspension: usize,
        c: f64,
        law: SemiActive,
        out: &mut Vec<NonlinearElement>,
    ) {
        let wheel = super::Coordinate::WHEEL_Z[corner].index();
        let g = *car.elements()[suspension].g();
        // The deflection is ±(z_b − z_w): its body part read on the velocities is ±v_b, its
        // wheel part ∓v_w, so the force asked for, G (α v_b − (1 − α) v_w) in the damper's
        // sense, reads G (α body part + (1 − α) wheel part).
        let asked = SVector::<f64, N_DOF>::from_fn(|i, _| {
            law.gain
                * g[i]
                * if i == wheel {
                    1.0 - law.alpha
                } else {
                    law.alpha
                }
        });
        let constant = |slope: f64| PiecewiseLinear::new(vec![0.0], vec![slope, slope], 0.0);
        let (Some(none), Some(unit)) = (constant(0.0), constant(1.0)) else {
            return;
        };
        let mut switches = Vec::new();
        for reads in [g, asked - g * law.c_min, asked - g * law.c_max] {
            let mut switch = self.element(
                car,
                ElementKind::Switch(corner),
                suspension,
                Variable::Rate,
                none.clone(),
                0,
            );
            switch.reads = Some(reads);
            switches.push(out.len());
            out.push(switch);
        }
        // Which region each combination of the switches' segments is: segment 1 is `≥ 0`.
        // Moving up (v > 0) the valve gives c_min v below F* = c_min v, c_max v above F* =
        // c_max v, F* between; moving down the order of the two ends turns over.
        enum Region {
            Least,
            Most,
            Asked,
        }
        let region = |code: usize| {
            let (up, above_least, above_most) = (code & 1 == 1, code & 2 == 2, code & 4 == 4);
            match (up, above_least, above_most) {
                (true, false, _) | (false, true, _) => Region::Least,
                (true, true, true) | (false, false, false) => Region::Most,
                _ => Region::Asked,
            }
        };
        let rate_law = |code: usize| match region(code) {
            Region::Least => constant(law.c_min - c),
            Region::Most => constant(law.c_max - c),
            Region::Asked => constant(-c),
        };
        let asked_law = |code: usize| match region(code) {
            Region::Asked => Some(unit.clone()),
            _ => Some(none.clone()),
        };
        for (reads, laws) in [
            (None, (0..8).map(rate_law).collect::<Option<Vec<_>>>()),
            (
                Some(asked),
                (0..8).map(asked_law).collect::<Option<Vec<_>>>(),
            ),
        ] {
            let Some(laws) = laws else {
                return;
            };
            let mut damper = self.element(
                car,
                ElementKind::Damper(corner),
                suspension,
                Variable::Rate,
                laws[0].clone(),
                0,
            );
            damper.reads = reads;
            damper.gate = Some(Gate {
                switches: switches.clone(),
                laws,
            });
            out.push(damper);
        }
    }
}

/// The corners a name sets and which setting: `c_w3z_rebound` → `([2], "rebound")`,
/// `k_wz_stop` → `([0, 1, 2, 3], "stop")`.
fn corners_of(name: &str) -> Option<(Vec<usize>, &'static str)> {
    let setting = if name.starts_with("c_w") && name.ends_with("z_rebound") {
        "rebound"
    } else if name.starts_with("k_w") && name.ends_with("z_stop") {
        "stop"
    } else if name.starts_with("gap_w") && name.ends_with("z_jounce") {
        "jounce"
    } else if name.starts_with("gap_w") && name.ends_with("z_rebound") {
        "gap_rebound"
    } else if name.starts_with("c_w") && name.ends_with("z_min") {
        "min"
    } else if name.starts_with("c_w") && name.ends_with("z_max") {
        "max"
    } else if name.starts_with("c_w") && name.ends_with("z_hook") {
        "gain"
    } else if name.starts_with("alpha_w") && name.ends_with('z') {
        "alpha"
    } else {
        return None;
    };
    let digits: String = name
        .split('_')
        .find(|part| part.starts_with('w'))?
        .chars()
        .filter(|c| c.is_ascii_digit())
        .collect();
    match digits.as_str() {
        "" => Some(((0..N_WHEELS).collect(), setting)),
        "1" | "2" | "3" | "4" => Some((vec![digits.parse::<usize>().ok()? - 1], setting)),
        _ => None,
    }
}

/// Checks a damper table (see [`Nonlinear::validate`]).
fn check_table(name: &str, points: &[(f64, f64)]) -> Result<(), ParamError> {
    let bad = |problem: String| {
        Err(ParamError::BadTable {
            name: name.to_string(),
            problem,
        })
    };
    if points.len() < 2 {
        return bad(format!(
            "it has {} point(s); a table needs at least two",
            points.len()
        ));
    }
    for (i, &(v, f)) in points.iter().enumerate() {
        if !(v.abs() <= 1e3 && f.abs() <= 1e9) {
            return bad(format!(
                "point {} ({v}, {f}) is out of range: velocities within ±1000 m/s, forces within ±1e9 N",
                i + 1
            ));
        }
        if i > 0 && v.partial_cmp(&points[i - 1].0) != Some(std::cmp::Ordering::Greater) {
            return bad(format!(
                "point {} has velocity {v} m/s, not above the previous {} m/s: sort the points by velocity",
                i + 1,
                points[i - 1].0
            ));
        }
        if v * f < 0.0 {
            return bad(format!(
                "point {} ({v} m/s, {f} N) pushes with the motion: a damper's force has the sign of its velocity",
                i + 1
            ));
        }
    }
    let at_zero = interpolate(points, 0.0);
    let scale = points
        .iter()
        .map(|p| p.1.abs())
        .fold(0.0, f64::max)
        .max(1.0);
    if at_zero.abs() > 1e-9 * scale {
        return bad(format!(
            "it gives {at_zero} N at zero velocity: a damper's force is zero at rest"
        ));
    }
    Ok(())
}

/// The table's force at velocity `v`: linear between the points, the end slopes beyond them.
fn interpolate(points: &[(f64, f64)], v: f64) -> f64 {
    let last = points.len() - 1;
    let j = points
        .partition_point(|p| p.0 <= v)
        .saturating_sub(1)
        .min(last - 1);
    let ((v0, f0), (v1, f1)) = (points[j], points[j + 1]);
    f0 + (f1 - f0) * (v - v0) / (v1 - v0)
}

/// `ψ = f_table(v) − c v` as a piecewise-linear law, and the segment holding `v = 0`.
fn table_law(points: &[(f64, f64)], c: f64) -> Option<(PiecewiseLinear, usize)> {
    if points.len() < 2 {
        return None;
    }
    let slope = |j: usize| (points[j + 1].1 - points[j].1) / (points[j + 1].0 - points[j].0);
    let inner: Vec<f64> = points[1..points.len() - 1].iter().map(|p| p.0).collect();
    let mut slopes = Vec::with_capacity(inner.len() + 1);
    for j in 0..points.len() - 1 {
        slopes.push(slope(j) - c);
    }
    let breakpoints = if inner.is_empty() {
        // One segment: a line through the origin; keep a breakpoint at 0 so the law has one.
        slopes.push(slopes[0]);
        vec![0.0]
    } else {
        inner
    };
    let first = breakpoints[0];
    let law = PiecewiseLinear::new(breakpoints, slopes, interpolate(points, first) - c * first)?;
    let linear = law.segment(0.0);
    Some((law, linear))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_piecewise_linear_law_is_continuous_and_affine_on_each_segment() {
        let law = PiecewiseLinear::new(vec![-0.1, 0.2], vec![3.0, 0.0, 5.0], 0.0).unwrap();
        for s in [-1.0, -0.1, 0.0, 0.15, 0.2, 0.9] {
            let (slope, intercept) = law.affine(law.segment(s));
            assert!((law.value(s) - (slope * s + intercept)).abs() < 1e-15);
        }
        assert_eq!(law.value(0.05), 0.0);
        assert!((law.value(-0.3) - 3.0 * -0.2).abs() < 1e-15);
        assert!((law.value(0.5) - 5.0 * 0.3).abs() < 1e-15);
        let eps = 1e-12;
        for b in [-0.1, 0.2] {
            assert!((law.value(b - eps) - law.value(b + eps)).abs() < 1e-10);
        }
    }

    #[test]
    fn bad_damper_tables_are_refused_with_what_is_wrong() {
        let table = |points: Vec<(f64, f64)>| {
            let mut n = Nonlinear::default();
            n.dampers[0] = DamperLaw::Table(points);
            n.validate().unwrap_err().to_string()
        };
        assert!(table(vec![(0.0, 0.0)]).contains("at least two"));
        assert!(table(vec![(0.5, 100.0), (-0.5, -100.0)]).contains("sort the points"));
        assert!(table(vec![(-1.0, -900.0), (1.0, 1100.0)]).contains("zero at rest"));
        assert!(
            table(vec![(-1.0, 100.0), (0.0, 0.0), (1.0, 100.0)]).contains("sign of its velocity")
        );
        let mut ok = Nonlinear::default();
        ok.dampers[1] =
            DamperLaw::Table(vec![(-1.0, -500.0), (0.0, 0.0), (0.2, 400.0), (1.0, 800.0)]);
        ok.validate().unwrap();
        let mut gap = Nonlinear::default();
        gap.set("gap_w2z_jounce", -0.01).unwrap();
        assert!(
            gap.validate()
                .unwrap_err()
                .to_string()
                .contains("gap_w2z_jounce = -0.01")
        );
    }

    #[test]
    fn names_set_one_corner_or_all_four() {
        let mut n = Nonlinear::default();
        assert!(n.set("k_wz_stop", 2e5).unwrap());
        assert!(n.stops.iter().all(|s| s.stiffness == 2e5));
        assert!(n.set("c_w3z_rebound", 2500.0).unwrap());
        assert_eq!(n.dampers[2], DamperLaw::Asymmetric { rebound: 2500.0 });
        assert_eq!(n.dampers[0], DamperLaw::Linear);
        assert!(
            !n.set("k_w1z", 1.0).unwrap(),
            "a linear parameter is not a nonlinear setting"
        );
        assert!(!n.set("gap_w5z_jounce", 1.0).unwrap());
    }
}
