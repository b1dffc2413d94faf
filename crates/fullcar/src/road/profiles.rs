//! Single obstacles: a speed bump, a rounded step, a pothole.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::{Road, RoadError};

/// The shape of a bump.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BumpShape {
    /// `H sin(π s / ℓ)`: steep at its edges.
    HalfSine,
    /// `H (1 − cos(2π s / ℓ)) / 2`: smooth at its edges.
    Cosine,
}

/// Which wheels meet an obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Side {
    /// Both tracks.
    Both,
    /// The left track only (wheels 2 and 4).
    Left,
    /// The right track only (wheels 1 and 3).
    Right,
}

/// A speed bump across the road.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BumpSettings {
    /// Height, m (positive). Default 0.1 m.
    pub height: f64,
    /// Length along the road, m (positive). Default 0.5 m.
    pub length: f64,
    /// Distance from the start of the run to its beginning, m. Default 5 m.
    pub start: f64,
    /// Its shape. Default half-sine.
    pub shape: BumpShape,
    /// The tracks it lies across. Default both.
    pub side: Side,
}

impl Default for BumpSettings {
    fn default() -> Self {
        Self {
            height: 0.1,
            length: 0.5,
            start: 5.0,
            shape: BumpShape::HalfSine,
            side: Side::Both,
        }
    }
}

/// A rounded step up or down (half a cosine).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StepSettings {
    /// Height, m; negative for a step down. Default 0.05 m.
    pub height: f64,
    /// Length of the rise, m (positive). Default 0.2 m.
    pub length: f64,
    /// Distance from the start of the run to its beginning, m. Default 5 m.
    pub start: f64,
    /// The tracks it lies across. Default both.
    pub side: Side,
}

impl Default for StepSettings {
    fn default() -> Self {
        Self {
            height: 0.05,
            length: 0.2,
            start: 5.0,
            side: Side::Both,
        }
    }
}

/// A pothole: a cosine dip.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PotholeSettings {
    /// Depth, m (positive). Default 0.05 m.
    pub depth: f64,
    /// Length along the road, m (positive). Default 0.5 m.
    pub length: f64,
    /// Distance from the start of the run to its beginning, m. Default 5 m.
    pub start: f64,
    /// The tracks it lies across. Default both.
    pub side: Side,
}

impl Default for PotholeSettings {
    fn default() -> Self {
        Self {
            depth: 0.05,
            length: 0.5,
            start: 5.0,
            side: Side::Both,
        }
    }
}

/// What kind of obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ObstacleKind {
    /// A bump of height `height` over `length`.
    Bump(BumpShape),
    /// A rounded step of `height` (negative: down) reached over `length` (half a cosine).
    Step,
    /// A dip of depth `height` over `length` (a cosine dip).
    Pothole,
}

/// One obstacle across the road, met by the front wheels at `start` and by the rear wheels one
/// wheelbase later.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Obstacle {
    kind: ObstacleKind,
    height: f64,
    length: f64,
    start: f64,
    side: Side,
    wheelbase: f64,
}

fn check(name: &str, value: f64, ok: bool, rule: &'static str) -> Result<f64, RoadError> {
    if ok {
        Ok(value)
    } else {
        Err(RoadError::Invalid {
            name: name.to_string(),
            value,
            rule,
        })
    }
}

const POSITIVE: &str = "must be greater than zero and at most 10 m";
const LENGTH: &str = "must be from 0.001 m to 1e6 m";
const START: &str = "must be from 0 to 1e6 m";

impl Obstacle {
    /// An obstacle of `kind` for a car of wheelbase `a + b`, m; `height` is a bump's or a
    /// step's height or a pothole's depth (`name` says which, for errors). Checks that the
    /// height is finite (positive but for a step), the length positive, the start zero or more.
    fn new(
        kind: ObstacleKind,
        (name, height): (&str, f64),
        length: f64,
        start: f64,
        side: Side,
        wheelbase: f64,
    ) -> Result<Self, RoadError> {
        let height = if kind == ObstacleKind::Step {
            let ok = height.abs() <= super::MAX_HEIGHT;
            check(name, height, ok, "must be from -10 m to 10 m")?
        } else {
            let ok = height > 0.0 && height <= super::MAX_HEIGHT;
            check(name, height, ok, POSITIVE)?
        };
        Ok(Self {
            kind,
            height,
            length: check(
                "length",
                length,
                (1e-3..=super::MAX_LENGTH).contains(&length),
                LENGTH,
            )?,
            start: check(
                "start",
                start,
                (0.0..=super::MAX_LENGTH).contains(&start),
                START,
            )?,
            side,
            wheelbase: check(
                "wheelbase",
                wheelbase,
                (0.0..=super::MAX_LENGTH).contains(&wheelbase),
                START,
            )?,
        })
    }

    /// A speed bump.
    pub fn bump(settings: &BumpSettings, wheelbase: f64) -> Result<Self, RoadError> {
        let s = settings;
        let kind = ObstacleKind::Bump(s.shape);
        Self::new(
            kind,
            ("height", s.height),
            s.length,
            s.start,
            s.side,
            wheelbase,
        )
    }

    /// A rounded step.
    pub fn step(settings: &StepSettings, wheelbase: f64) -> Result<Self, RoadError> {
        let s = settings;
        let kind = ObstacleKind::Step;
        Self::new(
            kind,
            ("height", s.height),
            s.length,
            s.start,
            s.side,
            wheelbase,
        )
    }

    /// A pothole.
    pub fn pothole(settings: &PotholeSettings, wheelbase: f64) -> Result<Self, RoadError> {
        let s = settings;
        let kind = ObstacleKind::Pothole;
        Self::new(
            kind,
            ("depth", s.depth),
            s.length,
            s.start,
            s.side,
            wheelbase,
        )
    }

    /// Its kind.
    pub fn kind(&self) -> ObstacleKind {
        self.kind
    }

    /// The obstacle's height at `s` metres past its beginning, m.
    pub fn profile(&self, s: f64) -> f64 {
        let (h, l) = (self.height, self.length);
        let inside = (0.0..=l).contains(&s);
        match self.kind {
            ObstacleKind::Bump(BumpShape::HalfSine) if inside => h * (PI * s / l).sin(),
            ObstacleKind::Bump(BumpShape::Cosine) if inside => {
                h * 0.5 * (1.0 - (2.0 * PI * s / l).cos())
            }
            ObstacleKind::Pothole if inside => -h * 0.5 * (1.0 - (2.0 * PI * s / l).cos()),
            ObstacleKind::Step if inside => h * 0.5 * (1.0 - (PI * s / l).cos()),
            ObstacleKind::Step if s > l => h,
            _ => 0.0,
        }
    }
}

impl Road for Obstacle {
    fn heights(&self, x: f64) -> [f64; 4] {
        std::array::from_fn(|wheel| {
            let right = wheel % 2 == 0;
            let on_track = match self.side {
                Side::Both => true,
                Side::Right => right,
                Side::Left => !right,
            };
            let delay = if wheel < 2 { 0.0 } else { self.wheelbase };
            if on_track {
                self.profile(x - self.start - delay)
            } else {
                0.0
            }
        })
    }

    fn max_wavenumber(&self) -> Option<f64> {
        // A bump of length ℓ holds most of its content below about 2/ℓ cycles per metre.
        Some(2.0 / self.length)
    }

    fn zero_beyond(&self) -> Option<f64> {
        // A step keeps its height; a bump or a pothole is behind the rear wheels past
        // start + wheelbase + length.
        match self.kind {
            ObstacleKind::Step => None,
            _ => Some(self.start + self.wheelbase + self.length),
        }
    }
}
