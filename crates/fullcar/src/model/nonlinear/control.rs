//! The suspension's controls: semi-active dampers (skyhook, groundhook, their hybrid) and an
//! active suspension by a linear-quadratic regulator. A control is chosen by one word; its
//! gains and weights are settings of their own, kept whatever control is chosen, and acting
//! only under the control they belong to.

use crate::model::ParamError;

/// The control of the suspension, chosen for all four corners.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Control {
    /// The paper's passive dampers.
    #[default]
    Passive,
    /// Skyhook: semi-active dampers on the body's absolute velocity, `α = 1`.
    Skyhook,
    /// Groundhook: semi-active dampers on the wheel's absolute velocity, `α = 0`.
    Groundhook,
    /// The hybrid of both, `α` as set (0.5 unless set).
    Hybrid,
    /// An active suspension: a full-state LQR through actuators at the four corners, the
    /// dampers passive.
    Lqr,
}

impl Control {
    /// The words `control` takes, in order.
    pub const NAMES: [&'static str; 5] = ["passive", "skyhook", "groundhook", "hybrid", "lqr"];

    /// The control's name, as `--control` and parameter files give it.
    pub fn name(self) -> &'static str {
        match self {
            Control::Passive => "passive",
            Control::Skyhook => "skyhook",
            Control::Groundhook => "groundhook",
            Control::Hybrid => "hybrid",
            Control::Lqr => "lqr",
        }
    }

    /// Whether the dampers are semi-active (skyhook, groundhook or hybrid).
    pub fn is_semi_active(self) -> bool {
        matches!(
            self,
            Control::Skyhook | Control::Groundhook | Control::Hybrid
        )
    }
}

impl std::str::FromStr for Control {
    type Err = ParamError;
    fn from_str(text: &str) -> Result<Self, ParamError> {
        Control::NAMES
            .iter()
            .position(|name| *name == text)
            .map(|k| {
                [
                    Control::Passive,
                    Control::Skyhook,
                    Control::Groundhook,
                    Control::Hybrid,
                    Control::Lqr,
                ][k]
            })
            .ok_or_else(|| ParamError::BadWord {
                name: "control",
                value: text.to_string(),
                allowed: "passive, skyhook, groundhook, hybrid or lqr",
            })
    }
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

    /// The settings a corner's semi-active damper has unless set: 300 to 3000 N·s/m, gain
    /// 3000 N·s/m, and for the hybrid the skyhook weight 0.5.
    pub const DEFAULT: SemiActive = SemiActive {
        c_min: 300.0,
        c_max: 3000.0,
        gain: 3000.0,
        alpha: 0.5,
    };
}

/// A corner's semi-active settings as given: `None` is the default of [`SemiActive::DEFAULT`].
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SemiActiveSettings {
    /// `c_wnz_min`, N·s/m.
    pub c_min: Option<f64>,
    /// `c_wnz_max`, N·s/m.
    pub c_max: Option<f64>,
    /// `c_wnz_hook`, N·s/m.
    pub gain: Option<f64>,
    /// `alpha_wnz`, acting with the hybrid only.
    pub alpha: Option<f64>,
}

impl SemiActiveSettings {
    /// The law these settings give under `control` (a semi-active one): skyhook fixes `α = 1`,
    /// groundhook `α = 0`.
    pub fn law(&self, control: Control) -> SemiActive {
        let d = SemiActive::DEFAULT;
        SemiActive {
            c_min: self.c_min.unwrap_or(d.c_min),
            c_max: self.c_max.unwrap_or(d.c_max),
            gain: self.gain.unwrap_or(d.gain),
            alpha: match control {
                Control::Skyhook => 1.0,
                Control::Groundhook => 0.0,
                _ => self.alpha.unwrap_or(d.alpha),
            },
        }
    }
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

/// The regulator's weights as given: `None` is the default of [`Lqr::DEFAULT`].
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct LqrSettings {
    /// `lqr_acceleration`.
    pub acceleration: Option<f64>,
    /// `lqr_travel`.
    pub travel: Option<f64>,
    /// `lqr_tyre`.
    pub tyre: Option<f64>,
    /// `lqr_force`.
    pub force: Option<f64>,
}

impl LqrSettings {
    /// The weights in force.
    pub fn weights(&self) -> Lqr {
        let d = Lqr::DEFAULT;
        Lqr {
            acceleration: self.acceleration.unwrap_or(d.acceleration),
            travel: self.travel.unwrap_or(d.travel),
            tyre: self.tyre.unwrap_or(d.tyre),
            force: self.force.unwrap_or(d.force),
        }
    }
}
