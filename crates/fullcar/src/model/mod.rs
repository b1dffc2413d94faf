//! Physics: the parameters, the force elements and the assembled 14-DOF model.

mod coordinates;
mod elements;
mod equations;
mod full_car;
mod params;

pub use coordinates::{Coordinate, N_DOF, N_WHEELS};
pub use elements::{ForceElement, Lever, Term, paper_elements};
pub use equations::{
    Equation, EquationTerm, ModelVariant, equations, inertia_symbol, missing_terms,
};
pub use full_car::FullCar;
pub use params::{GROUPS, PARAMETERS, ParamError, ParamInfo, ParamKind, Params, param_info};
