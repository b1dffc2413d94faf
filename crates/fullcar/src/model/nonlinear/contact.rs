//! How the tyres meet the road, and the stops that end a suspension's travel.

use crate::model::ParamError;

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
    /// The words `contact` takes, in order.
    pub const NAMES: [&'static str; 2] = ["linear", "unilateral"];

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
