//! fullcar as a Functional Mock-up Unit (FMI 2.0 and 3.0 for co-simulation).
//!
//! The cdylib this crate builds is the FMU's binary: it exports the standard's `fmi2…`
//! functions ([`ffi`]) over an instance ([`Slave`]) of the core library's car, read from the
//! archive's `resources/car.toml`. Each `fmi2DoStep(h)` is the exact first-order-hold step of
//! the linear car over `h` (any `h`), or the event-driven exact step of the piecewise-linear
//! car, for a road linear over the step: its heights at the step's start and the rates given by
//! `fmi2SetRealInputDerivatives` (held, if none). The command line's `fullcar fmu` writes the
//! archive with [`model_description`] from the same table of [`variables`].

pub mod description;
pub mod ffi;
pub mod ffi3;
mod slave;

pub use description::{
    Kind, MODEL_IDENTIFIER, Var, guid, model_description, model_description_3, variables,
};
pub use slave::{Phase, Slave};
