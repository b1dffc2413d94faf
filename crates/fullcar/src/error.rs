//! Errors as values: the one error that gathers every module's, and what kind of failure each is.
//!
//! A library error names what was wrong by a [`crate::Setting`] and its value, never by a command-line
//! flag: the command line says `--dt -1`, a Python call says `dt=-1`, the library itself says
//! `dt = -1`. Each face passes its own [`Vocabulary`] to [`Error::describe`]; `Display` uses
//! [`crate::Plain`], the library's own names.

use std::fmt;

pub use crate::words::ErrorKind;
use crate::words::{Plain, Vocabulary};

/// Every error the library reports.
#[derive(Debug)]
pub enum Error {
    /// A parameter name or value.
    Param(crate::model::ParamError),
    /// A road setting.
    Road(crate::road::RoadError),
    /// The settings of a run.
    Run(crate::numerics::RunError),
    /// Comfort settings.
    Comfort(crate::analysis::ComfortError),
    /// A frequency response's settings.
    Frf(crate::analysis::FrfError),
    /// A spectral response's settings.
    Spectral(crate::analysis::SpectralError),
    /// A sweep's values or settings.
    Sweep(crate::analysis::SweepError),
    /// A parameter file, a road file, a profile or an override.
    Config(crate::config::ConfigError),
    /// An output group that does not exist.
    Outputs(crate::analysis::OutputsError),
}

impl Error {
    /// Bad input, or a file that could not be read.
    pub fn kind(&self) -> ErrorKind {
        match self {
            Error::Config(e) => e.kind(),
            _ => ErrorKind::BadInput,
        }
    }

    /// The error in one line, the settings named in `vocabulary`.
    pub fn describe(&self, vocabulary: &dyn Vocabulary) -> String {
        match self {
            Error::Param(e) => e.to_string(),
            Error::Road(e) => e.to_string(),
            Error::Run(e) => e.describe(vocabulary),
            Error::Comfort(e) => e.describe(vocabulary),
            Error::Frf(e) => e.describe(vocabulary),
            Error::Spectral(e) => e.describe(vocabulary),
            Error::Sweep(e) => e.describe(vocabulary),
            Error::Config(e) => e.to_string(),
            Error::Outputs(e) => e.to_string(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.describe(&Plain))
    }
}

impl std::error::Error for Error {}

macro_rules! from_errors {
    ($($variant:ident($error:ty)),* $(,)?) => {
        $(
            impl From<$error> for Error {
                fn from(error: $error) -> Self {
                    Error::$variant(error)
                }
            }
        )*
    };
}

from_errors!(
    Param(crate::model::ParamError),
    Road(crate::road::RoadError),
    Run(crate::numerics::RunError),
    Comfort(crate::analysis::ComfortError),
    Frf(crate::analysis::FrfError),
    Spectral(crate::analysis::SpectralError),
    Sweep(crate::analysis::SweepError),
    Config(crate::config::ConfigError),
    Outputs(crate::analysis::OutputsError),
);

impl From<crate::analysis::AnalysisError> for Error {
    fn from(error: crate::analysis::AnalysisError) -> Self {
        use crate::analysis::AnalysisError as A;
        match error {
            A::Param(e) => Error::Param(e),
            A::Road(e) => Error::Road(e),
            A::Run(e) => Error::Run(e),
            A::Comfort(e) => Error::Comfort(e),
        }
    }
}

impl From<crate::analysis::PlanError> for Error {
    fn from(error: crate::analysis::PlanError) -> Self {
        match error {
            crate::analysis::PlanError::Comfort(e) => Error::Comfort(e),
            crate::analysis::PlanError::Nonlinear(e) => Error::Param(e),
        }
    }
}

impl From<crate::numerics::DiscretiseError> for Error {
    fn from(error: crate::numerics::DiscretiseError) -> Self {
        Error::Run(error.into())
    }
}
