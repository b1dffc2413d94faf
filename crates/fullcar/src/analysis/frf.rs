//! Steady-state frequency responses from the road to any response:
//! `H(ω) = (iω)ⁿ e_qᵀ (K − ω² M + iω C)⁻¹ F u(ω)`, `n` = 0, 1, 2 for displacement, velocity,
//! acceleration; and to the outputs built from those: a tyre's dynamic load
//! `k_ri (u_i − H_r_wiz)`, a suspension corner's deflection `gᵀH_q`, and the seat's ISO 2631-1
//! weighted accelerations `W(iω) H_q̈`.

use nalgebra::{Complex, DMatrix, DVector};

use crate::model::{Coordinate, FullCar, N_DOF, N_WHEELS};
use crate::road::PaperSine;
use crate::{Num, Setting, Vocabulary};

/// Which derivative of a coordinate a response is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Derivative {
    /// `q`, m or rad.
    Displacement,
    /// `q̇`, m/s or rad/s.
    Velocity,
    /// `q̈`, m/s² or rad/s².
    Acceleration,
}

/// A response, named as in the `simulate` CSV (`r_dz`, `r_dz_dot`, `r_dz_ddot`, `a_wz`,
/// `tyre_load_w1`) or the sweep's deflection columns (`deflection_w1`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Response {
    /// A coordinate or one of its derivatives.
    Coordinate {
        /// The coordinate.
        coordinate: Coordinate,
        /// The derivative.
        derivative: Derivative,
    },
    /// The dynamic load of a tyre (0-based wheel), `k_ri (r_i − r_wiz)` (plus
    /// `c_ri (ṙ_i − ṙ_wiz)` for a damped tyre), N.
    TyreLoad(usize),
    /// The deflection of a suspension corner (0-based), `δ` of its vertical element, m.
    Deflection(usize),
    /// The seat's weighted acceleration: `a_wz` (Wk of `r̈_dz`) or `a_wy` (Wd of `r̈_dy`), m/s².
    Weighted(Coordinate),
}

/// Why a frequency response cannot be computed.
#[derive(Debug, Clone, PartialEq)]
pub enum FrfError {
    /// The response name is not a column of the simulate CSV.
    UnknownResponse {
        /// The name given.
        name: String,
        /// The nearest valid name.
        suggestion: Option<String>,
    },
    /// The frequency range is empty or not positive.
    BadRange {
        /// Lowest frequency, Hz.
        from: f64,
        /// Highest frequency, Hz.
        to: f64,
    },
    /// A frequency of a list outside [`FREQUENCIES`], Hz.
    BadFrequency(f64),
    /// Too few points, or more than [`MAX_FREQUENCIES`].
    TooFewPoints(usize),
    /// A wheel number outside 1-4.
    BadWheel(usize),
    /// A speed that is not positive.
    BadSpeed(f64),
    /// A road input name not among [`RoadInput::NAMES`].
    UnknownInput(String),
}

impl FrfError {
    /// The error in one line, the settings named in `words`.
    pub fn describe(&self, words: &dyn Vocabulary) -> String {
        match self {
            FrfError::UnknownResponse { name, suggestion } => format!(
                "unknown response `{}`{}: use a coordinate name, optionally with _dot or _ddot (r_dz, r_dz_dot, r_dz_ddot, …)",
                crate::names::excerpt(name),
                suggestion
                    .as_ref()
                    .map(|s| format!(" (did you mean `{s}`?)"))
                    .unwrap_or_default()
            ),
            FrfError::BadFrequency(f) => format!(
                "a frequency of {} Hz is not allowed: frequencies must be from {:e} to {:e} Hz",
                Num(*f),
                FREQUENCIES.start(),
                FREQUENCIES.end()
            ),
            FrfError::BadRange { from, to } => format!(
                "frequency range {} {} Hz is not allowed: both must be from {:e} to {:e} Hz, with {} below {}",
                words.assignment(Setting::From, &Num(*from)),
                words.assignment(Setting::To, &Num(*to)),
                FREQUENCIES.start(),
                FREQUENCIES.end(),
                words.name(Setting::From),
                words.name(Setting::To)
            ),
            FrfError::TooFewPoints(points) => format!(
                "{} is not allowed: from 2 to {MAX_FREQUENCIES}",
                words.assignment(Setting::Points, points)
            ),
            FrfError::BadWheel(wheel) => format!(
                "wheel {wheel} does not exist: wheels are 1 (right front), 2 (left front), 3 (right rear), 4 (left rear)"
            ),
            FrfError::UnknownInput(name) => format!(
                "road input `{}` is not allowed: use {}",
                crate::names::excerpt(name),
                RoadInput::NAMES
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            FrfError::BadSpeed(speed) => format!(
                "{} is not allowed: the paper's road needs a finite speed greater than zero (m/s)",
                words.assignment(Setting::Speed, &Num(*speed))
            ),
        }
    }
}

crate::words::display_with_plain_names!(FrfError);

impl Response {
    /// Every response name: the coordinates and their derivatives in the order of the simulate
    /// CSV, then `a_wz`, `a_wy`, `tyre_load_w1..4`, `deflection_w1..4`.
    pub fn names() -> Vec<String> {
        Coordinate::ALL
            .iter()
            .flat_map(|q| {
                [
                    q.name().to_string(),
                    format!("{}_dot", q.name()),
                    format!("{}_ddot", q.name()),
                ]
            })
            .chain(["a_wz".to_string(), "a_wy".to_string()])
            .chain((1..=N_WHEELS).map(|w| format!("tyre_load_w{w}")))
            .chain((1..=N_WHEELS).map(|w| format!("deflection_w{w}")))
            .collect()
    }

    /// A coordinate's response, `q`, `q̇` or `q̈`.
    pub fn coordinate(coordinate: Coordinate, derivative: Derivative) -> Self {
        Response::Coordinate {
            coordinate,
            derivative,
        }
    }

    /// Parses a response name (see [`Response::names`]).
    pub fn parse(name: &str) -> Result<Self, FrfError> {
        let wheel = |prefix: &str| {
            name.strip_prefix(prefix)
                .and_then(|n| n.parse::<usize>().ok())
                .filter(|n| (1..=N_WHEELS).contains(n))
                .map(|n| n - 1)
        };
        if let Some(w) = wheel("tyre_load_w") {
            return Ok(Response::TyreLoad(w));
        }
        if let Some(w) = wheel("deflection_w") {
            return Ok(Response::Deflection(w));
        }
        match name {
            "a_wz" => return Ok(Response::Weighted(Coordinate::r_dz)),
            "a_wy" => return Ok(Response::Weighted(Coordinate::r_dy)),
            _ => {}
        }
        let (base, derivative) = if let Some(base) = name.strip_suffix("_ddot") {
            (base, Derivative::Acceleration)
        } else if let Some(base) = name.strip_suffix("_dot") {
            (base, Derivative::Velocity)
        } else {
            (name, Derivative::Displacement)
        };
        match Coordinate::ALL.iter().find(|q| q.name() == base) {
            Some(&coordinate) => Ok(Response::coordinate(coordinate, derivative)),
            None => {
                let names = Self::names();
                let suggestion =
                    crate::names::nearest(name, names.iter().map(String::as_str)).map(String::from);
                Err(FrfError::UnknownResponse {
                    name: name.to_string(),
                    suggestion,
                })
            }
        }
    }

    /// The name, as in the simulate CSV.
    pub fn name(&self) -> String {
        match *self {
            Response::Coordinate {
                coordinate,
                derivative,
            } => match derivative {
                Derivative::Displacement => coordinate.name().to_string(),
                Derivative::Velocity => format!("{}_dot", coordinate.name()),
                Derivative::Acceleration => format!("{}_ddot", coordinate.name()),
            },
            Response::TyreLoad(w) => format!("tyre_load_w{}", w + 1),
            Response::Deflection(w) => format!("deflection_w{}", w + 1),
            Response::Weighted(Coordinate::r_dy) => "a_wy".into(),
            Response::Weighted(_) => "a_wz".into(),
        }
    }

    /// The response's SI unit.
    pub fn unit(&self) -> String {
        match *self {
            Response::Coordinate {
                coordinate,
                derivative,
            } => {
                let unit = coordinate.unit();
                match derivative {
                    Derivative::Displacement => unit.to_string(),
                    Derivative::Velocity => format!("{unit}/s"),
                    Derivative::Acceleration => format!("{unit}/s²"),
                }
            }
            Response::TyreLoad(_) => "N".into(),
            Response::Deflection(_) => "m".into(),
            Response::Weighted(_) => "m/s²".into(),
        }
    }
}

/// Where the road input acts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RoadInput {
    /// One wheel (0-based), the others on a level road.
    Wheel(usize),
    /// All four wheels together, in phase.
    InPhase,
    /// All four wheels with the delays of the paper's road at a speed: wheel `i` meets the road
    /// `s_i / v` later (s).
    Delayed([f64; N_WHEELS]),
}

impl RoadInput {
    /// Every input's name with what it means: the road height under one wheel (the paper's
    /// `r_1` … `r_4`, as the state space's inputs are named), all four in phase, or the
    /// paper's road pattern.
    pub const NAMES: [(&'static str, &'static str); N_WHEELS + 2] = [
        ("r_1", "the road under wheel 1 (right front) alone"),
        ("r_2", "the road under wheel 2 (left front) alone"),
        ("r_3", "the road under wheel 3 (right rear) alone"),
        ("r_4", "the road under wheel 4 (left rear) alone"),
        ("in-phase", "all four wheels in phase"),
        (
            "paper-road",
            "the paper's road pattern at a speed: each wheel delayed by its lag / v",
        ),
    ];

    /// The input named `name` (one of [`RoadInput::NAMES`]); `paper-road` takes its delays
    /// from `road` at `speed` (m/s), which the others ignore.
    pub fn parse(name: &str, road: &PaperSine, speed: f64) -> Result<Self, FrfError> {
        if name == "in-phase" {
            return Ok(RoadInput::InPhase);
        }
        if name == "paper-road" {
            return RoadInput::paper_road(road, speed);
        }
        RoadInput::NAMES[..N_WHEELS]
            .iter()
            .position(|(n, _)| *n == name)
            .map(RoadInput::Wheel)
            .ok_or_else(|| FrfError::UnknownInput(name.to_string()))
    }

    /// Whether the input depends on the speed (only the paper's road pattern does).
    pub fn needs_speed(name: &str) -> bool {
        name == "paper-road"
    }

    /// What the input is, in words (`"wheel 1 (right front)"`, …).
    pub fn describe(&self) -> String {
        match *self {
            RoadInput::Wheel(w) => RoadInput::NAMES[w]
                .1
                .trim_start_matches("the road under ")
                .trim_end_matches(" alone")
                .to_string(),
            RoadInput::InPhase => RoadInput::NAMES[N_WHEELS].1.to_string(),
            RoadInput::Delayed(_) => "the paper's road pattern".to_string(),
        }
    }

    /// The paper's road pattern at speed `v`: delays `s_i / v` from its lags.
    pub fn paper_road(road: &PaperSine, speed: f64) -> Result<Self, FrfError> {
        if !(speed.is_finite() && speed > 0.0) {
            return Err(FrfError::BadSpeed(speed));
        }
        Ok(RoadInput::Delayed(road.lags().map(|s| s / speed)))
    }

    /// The complex road heights per unit amplitude at angular frequency `ω`.
    fn heights(&self, omega: f64) -> [Complex<f64>; N_WHEELS] {
        match *self {
            RoadInput::Wheel(w) => {
                std::array::from_fn(|i| Complex::new(f64::from(u8::from(i == w)), 0.0))
            }
            RoadInput::InPhase => [Complex::new(1.0, 0.0); N_WHEELS],
            RoadInput::Delayed(delays) => delays.map(|tau| Complex::from_polar(1.0, -omega * tau)),
        }
    }
}

/// The steady-state complex amplitude of every coordinate's displacement for a road of unit
/// amplitude at angular frequency `ω` (rad/s): `(K − ω² M + iω C)⁻¹ (F + iω F_c) u` (`F_c`, the
/// tyres' damping, is zero in the paper's car).
fn displacements(car: &FullCar, input: &RoadInput, omega: f64) -> Option<DVector<Complex<f64>>> {
    let z = DMatrix::from_fn(N_DOF, N_DOF, |i, j| {
        let mass = if i == j { car.mass()[i] } else { 0.0 };
        Complex::new(
            car.stiffness()[(i, j)] - omega * omega * mass,
            omega * car.damping()[(i, j)],
        )
    });
    let u = input.heights(omega);
    let force = DVector::from_fn(N_DOF, |i, _| {
        (0..N_WHEELS)
            .map(|w| {
                let rate = car.road_rate_input()[(i, w)];
                let input = car.road_input()[(i, w)];
                if rate == 0.0 {
                    u[w] * input
                } else {
                    u[w] * Complex::new(input, omega * rate)
                }
            })
            .sum::<Complex<f64>>()
    });
    z.lu().solve(&force)
}

/// The frequency response `H` of `response` to `input` at frequency `f` (Hz), per metre of road.
///
/// At `f = 0` the lateral drift makes the system singular; the value is then `NaN`.
pub fn frequency_response(
    car: &FullCar,
    response: Response,
    input: &RoadInput,
    f: f64,
) -> Complex<f64> {
    let omega = std::f64::consts::TAU * f;
    let Some(q) = displacements(car, input, omega) else {
        return Complex::new(f64::NAN, f64::NAN);
    };
    let iw = Complex::new(0.0, omega);
    match response {
        Response::Coordinate {
            coordinate,
            derivative,
        } => {
            let factor = match derivative {
                Derivative::Displacement => Complex::new(1.0, 0.0),
                Derivative::Velocity => iw,
                Derivative::Acceleration => iw * iw,
            };
            q[coordinate.index()] * factor
        }
        Response::TyreLoad(w) => {
            let (k, c) = (car.params().k_r()[w], car.params().c_r()[w]);
            let wheel = Coordinate::ALL[Coordinate::r_w1z.index() + w];
            let compression = input.heights(omega)[w] - q[wheel.index()];
            if c == 0.0 {
                compression * k
            } else {
                compression * Complex::new(k, omega * c)
            }
        }
        Response::Deflection(w) => {
            let name = format!("k_w{}z", w + 1);
            car.elements()
                .iter()
                .find(|e| e.stiffness_name() == name)
                .map_or(Complex::new(f64::NAN, f64::NAN), |e| {
                    e.g().iter().zip(q.iter()).map(|(g, q)| q * *g).sum()
                })
        }
        Response::Weighted(seat) => {
            let weighting = crate::numerics::SEAT_WEIGHTINGS
                .iter()
                .find(|(q, _)| *q == seat)
                .map(|(_, w)| *w)
                .unwrap_or(crate::numerics::Weighting::Wk);
            q[seat.index()] * iw * iw * weighting.response(f)
        }
    }
}

/// The most frequencies a frequency response may have.
pub const MAX_FREQUENCIES: usize = 1_000_000;

/// The frequencies a frequency response or a response's PSD is taken at, Hz.
pub const FREQUENCIES: std::ops::RangeInclusive<f64> = 1e-6..=1e6;

/// Every frequency of a list given in [`FREQUENCIES`] (Hz), or the first that is not.
pub fn check_frequencies(frequencies: &[f64]) -> Result<(), FrfError> {
    match frequencies.iter().find(|f| !FREQUENCIES.contains(f)) {
        Some(&bad) => Err(FrfError::BadFrequency(bad)),
        None => Ok(()),
    }
}

/// `points` frequencies from `from` to `to` (Hz), equally spaced on a log scale, both ends
/// included.
pub fn log_frequencies(from: f64, to: f64, points: usize) -> Result<Vec<f64>, FrfError> {
    if !(FREQUENCIES.contains(&from) && FREQUENCIES.contains(&to) && to > from) {
        return Err(FrfError::BadRange { from, to });
    }
    if !(2..=MAX_FREQUENCIES).contains(&points) {
        return Err(FrfError::TooFewPoints(points));
    }
    let ratio = (to / from).ln();
    Ok((0..points)
        .map(|k| match k {
            0 => from,
            k if k == points - 1 => to,
            k => from * (ratio * k as f64 / (points - 1) as f64).exp(),
        })
        .collect())
}

/// The steady-state amplitude of `response` on the paper's endless sine road at each speed: the
/// road's frequency is `f = v / 2λ`, each wheel delayed by `s_i / v`, scaled by the amplitude.
/// The paper's road is only `L` long, so this is what a long enough road would settle to.
pub fn steady_state_against_speed(
    car: &FullCar,
    road: &PaperSine,
    response: Response,
    speeds: &[f64],
) -> Result<Vec<f64>, FrfError> {
    speeds
        .iter()
        .map(|&v| {
            let input = RoadInput::paper_road(road, v)?;
            let f = v / (2.0 * road.lambda());
            Ok(road.amplitude().abs() * frequency_response(car, response, &input, f).norm())
        })
        .collect()
}

/// The phases of a response along increasing frequency, in degrees, unwrapped: each step
/// chooses the multiple of 360° that keeps it within 180° of the previous one.
pub fn unwrapped_phase_deg(values: &[Complex<f64>]) -> Vec<f64> {
    let mut phases = Vec::with_capacity(values.len());
    let mut previous: Option<f64> = None;
    for h in values {
        let mut phase = h.arg().to_degrees();
        if let Some(p) = previous {
            phase += 360.0 * ((p - phase) / 360.0).round();
        }
        phases.push(phase);
        previous = Some(phase);
    }
    phases
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_list_of_frequencies_is_checked_against_the_range_of_a_frequency_response() {
        assert_eq!(check_frequencies(&[1e-6, 1.0, 1e6]), Ok(()));
        assert_eq!(check_frequencies(&[]), Ok(()));
        for bad in [0.0, -1.0, 9.9e-7, 1.000_001e6, f64::NAN, f64::INFINITY] {
            let error = check_frequencies(&[1.0, bad, 2.0]).unwrap_err();
            assert!(
                matches!(error, FrfError::BadFrequency(f) if f.to_bits() == bad.to_bits()),
                "{bad}: {error:?}"
            );
        }
        // The range's ends are those `log_frequencies` takes.
        assert!(log_frequencies(1e-6, 1e6, 2).is_ok());
        assert!(log_frequencies(9.9e-7, 1.0, 2).is_err());
        assert_eq!(
            FrfError::BadFrequency(0.0).to_string(),
            "a frequency of 0 Hz is not allowed: frequencies must be from 1e-6 to 1e6 Hz"
        );
    }
}
