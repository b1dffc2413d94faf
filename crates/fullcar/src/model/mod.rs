//! Physics: the parameters, the force elements and the assembled 14-DOF model.

mod coordinates;
mod elements;
mod equations;
mod full_car;
mod nonlinear;
mod params;
pub mod settings;

pub use coordinates::{Coordinate, N_DOF, N_WHEELS};
pub use elements::{ForceElement, Lever, Term, paper_elements};
pub use equations::{
    Equation, EquationTerm, ModelVariant, equations, inertia_symbol, missing_terms,
};
pub use full_car::{Feedback, FullCar, GRAVITY};
pub use nonlinear::{
    BumpStop, Contact, Control, DamperLaw, ElementKind, Gate, LawVariable, Lqr, LqrSettings,
    Nonlinear, NonlinearElement, PassiveDamper, PiecewiseLinear, SemiActive, SemiActiveSettings,
};
pub use params::{
    GROUPS, Origin, PARAMETERS, ParamError, ParamInfo, ParamKind, Params, Vehicle, param_info,
};
pub use settings::Value;
