//! Single obstacles: a speed bump, a rounded step, a pothole.

use std::f64::consts::PI;

use super::Road;

/// The shape of a bump.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BumpShape {
    /// `H sin(π s / ℓ)`: steep at its edges.
    HalfSine,
    /// `H (1 − cos(2π s / ℓ)) / 2`: smooth at its edges.
    Cosine,
}

/// Which wheels meet an obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// Both tracks.
    Both,
    /// The left track only (wheels 2 and 4).
    Left,
    /// The right track only (wheels 1 and 3).
    Right,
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
/// wheelbase later. All lengths in m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Obstacle {
    /// Its kind.
    pub kind: ObstacleKind,
    /// Height of a bump or step, depth of a pothole, m (a step may be negative).
    pub height: f64,
    /// Length along the road, m.
    pub length: f64,
    /// Distance from the start of the run to its beginning, m.
    pub start: f64,
    /// The tracks it lies across.
    pub side: Side,
    /// Wheelbase `a + b`, m: the rear wheels' delay.
    pub wheelbase: f64,
}

impl Obstacle {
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
}
