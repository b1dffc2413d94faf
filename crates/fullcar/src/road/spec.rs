//! Choosing a road by name and settings, as the command line and road files do.

use super::{
    BumpShape, Iso8608, Iso8608Settings, Measured, Obstacle, ObstacleKind, PaperSine, Road,
    RoadError, Side,
};
use crate::model::Params;

/// The roads there are, by name.
pub const ROAD_NAMES: [&str; 6] = [
    "paper-sine",
    "bump",
    "step",
    "pothole",
    "iso8608",
    "measured",
];

/// The samples of a measured profile: distance, right track, left track, m.
pub type ProfileSamples = (Vec<f64>, Vec<f64>, Vec<f64>);

/// A road by name, its settings as typed (`KEY=VALUE`), and for a measured road its samples.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct RoadSpec {
    /// One of [`ROAD_NAMES`].
    pub name: String,
    /// Settings over the road's defaults, in the order given.
    pub settings: Vec<(String, String)>,
    /// `(distance, right, left)` samples of a measured road, m.
    pub samples: Option<ProfileSamples>,
}

/// The settings of each road with their defaults, as text.
fn defaults(name: &str) -> &'static [(&'static str, &'static str)] {
    match name {
        "bump" => &[
            ("height", "0.1"),
            ("length", "0.5"),
            ("start", "5"),
            ("shape", "half-sine"),
            ("side", "both"),
        ],
        "step" => &[
            ("height", "0.05"),
            ("length", "0.2"),
            ("start", "5"),
            ("side", "both"),
        ],
        "pothole" => &[
            ("depth", "0.05"),
            ("length", "0.5"),
            ("start", "5"),
            ("side", "both"),
        ],
        "iso8608" => &[
            ("class", "C"),
            ("seed", "0"),
            ("n_min", "0.01"),
            ("n_max", "10"),
            ("components", "1000"),
            ("correlation", "0"),
        ],
        _ => &[],
    }
}

impl RoadSpec {
    /// A road by name, on its defaults.
    pub fn new(name: &str) -> Result<Self, RoadError> {
        if !ROAD_NAMES.contains(&name) {
            return Err(RoadError::UnknownRoad {
                name: name.to_string(),
                allowed: ROAD_NAMES.join(", "),
            });
        }
        Ok(Self {
            name: name.to_string(),
            ..Self::default()
        })
    }

    /// Every setting with the value in force, as text, in the road's order.
    pub fn resolved(&self, params: &Params) -> Result<Vec<(String, String)>, RoadError> {
        if self.name == "paper-sine" {
            let road = self.paper_sine(params)?;
            return Ok(road
                .settings()
                .iter()
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect());
        }
        let table = defaults(&self.name);
        let mut values: Vec<(String, String)> = table
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        for (key, value) in &self.settings {
            match values.iter_mut().find(|(k, _)| k == key) {
                Some(slot) => slot.1 = value.clone(),
                None => {
                    let allowed = table.iter().map(|(k, _)| *k).collect::<Vec<_>>().join(", ");
                    return Err(RoadError::Unknown {
                        name: key.clone(),
                        allowed: if allowed.is_empty() {
                            "no settings".into()
                        } else {
                            allowed
                        },
                    });
                }
            }
        }
        Ok(values)
    }

    fn paper_sine(&self, params: &Params) -> Result<PaperSine, RoadError> {
        let mut road = PaperSine::for_car(params);
        for (key, value) in &self.settings {
            let number = value
                .trim()
                .parse::<f64>()
                .map_err(|_| RoadError::BadValue {
                    name: key.clone(),
                    value: value.clone(),
                    rule: "a number of metres".into(),
                })?;
            road.set(key, number)?;
        }
        road.validate()?;
        Ok(road)
    }

    /// Builds the road for a car (its wheelbase delays the rear wheels) over `extent` metres.
    pub fn build(&self, params: &Params, extent: f64) -> Result<Box<dyn Road>, RoadError> {
        let wheelbase = params.a + params.b;
        if self.name == "paper-sine" {
            return Ok(Box::new(self.paper_sine(params)?));
        }
        if self.name == "measured" {
            let Some((distance, right, left)) = &self.samples else {
                return Err(RoadError::Measured(
                    "give the profile with --road-csv FILE".into(),
                ));
            };
            self.resolved(params)?;
            return Ok(Box::new(Measured::new(
                distance.clone(),
                right.clone(),
                left.clone(),
                wheelbase,
            )?));
        }
        let values = self.resolved(params)?;
        let text = |key: &str| {
            values
                .iter()
                .find(|(k, _)| k == key)
                .map(|(_, v)| v.as_str())
                .unwrap_or("")
        };
        let number = |key: &str, rule: &str| -> Result<f64, RoadError> {
            text(key)
                .trim()
                .parse::<f64>()
                .map_err(|_| RoadError::BadValue {
                    name: key.to_string(),
                    value: text(key).to_string(),
                    rule: rule.to_string(),
                })
        };
        let positive = |key: &str| -> Result<f64, RoadError> {
            let value = number(key, "a number of metres")?;
            if value.is_finite() && value > 0.0 {
                Ok(value)
            } else {
                Err(RoadError::Invalid {
                    name: key.to_string(),
                    value,
                    rule: "must be finite and greater than zero (m)",
                })
            }
        };
        let side = || match text("side") {
            "both" => Ok(Side::Both),
            "left" => Ok(Side::Left),
            "right" => Ok(Side::Right),
            other => Err(RoadError::BadValue {
                name: "side".into(),
                value: other.into(),
                rule: "both, left or right".into(),
            }),
        };
        let obstacle = |kind, height: f64| -> Result<Box<dyn Road>, RoadError> {
            let start = number("start", "a number of metres")?;
            if !(start.is_finite() && start >= 0.0) {
                return Err(RoadError::Invalid {
                    name: "start".into(),
                    value: start,
                    rule: "must be finite and zero or more (m)",
                });
            }
            Ok(Box::new(Obstacle {
                kind,
                height,
                length: positive("length")?,
                start,
                side: side()?,
                wheelbase,
            }))
        };
        match self.name.as_str() {
            "bump" => {
                let shape = match text("shape") {
                    "half-sine" => BumpShape::HalfSine,
                    "cosine" => BumpShape::Cosine,
                    other => {
                        return Err(RoadError::BadValue {
                            name: "shape".into(),
                            value: other.into(),
                            rule: "half-sine or cosine".into(),
                        });
                    }
                };
                obstacle(ObstacleKind::Bump(shape), positive("height")?)
            }
            "step" => {
                let height = number("height", "a number of metres (negative: a step down)")?;
                if !height.is_finite() {
                    return Err(RoadError::Invalid {
                        name: "height".into(),
                        value: height,
                        rule: "must be finite (m)",
                    });
                }
                obstacle(ObstacleKind::Step, height)
            }
            "pothole" => obstacle(ObstacleKind::Pothole, positive("depth")?),
            "iso8608" => {
                let class = text("class");
                let mut chars = class.chars();
                let (Some(letter), None) = (chars.next(), chars.next()) else {
                    return Err(RoadError::BadClass(class.to_string()));
                };
                let count = |key: &str| -> Result<f64, RoadError> {
                    let value = number(key, "a whole number")?;
                    if value >= 0.0 && value.fract() == 0.0 {
                        Ok(value)
                    } else {
                        Err(RoadError::BadValue {
                            name: key.into(),
                            value: text(key).into(),
                            rule: "a whole number, zero or more".into(),
                        })
                    }
                };
                let settings = Iso8608Settings {
                    class: letter,
                    seed: count("seed")? as u64,
                    n_min: number("n_min", "cycles per metre")?,
                    n_max: number("n_max", "cycles per metre")?,
                    components: count("components")? as usize,
                    correlation: number("correlation", "a number between 0 and 1")?,
                };
                Ok(Box::new(Iso8608::new(
                    settings,
                    wheelbase,
                    extent + wheelbase,
                )?))
            }
            _ => unreachable!("names are checked in new"),
        }
    }
}
