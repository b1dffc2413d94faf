//! The library's errors in the command line's words: settings named by their flags.

use fullcar::model::ParamError;
use fullcar::{Setting, Vocabulary};

/// Settings named as the flags that set them: `--dt`, `--dt -1`.
pub struct Flags;

impl Vocabulary for Flags {
    fn name(&self, setting: Setting) -> String {
        let flag = match setting {
            Setting::Speed => "speed",
            Setting::Duration => "duration",
            Setting::Dt => "dt",
            Setting::Method => "method",
            Setting::Distance => "distance",
            Setting::Window => "window",
            Setting::KZ => "k-z",
            Setting::KY => "k-y",
            Setting::Param => "param",
            Setting::From => "from",
            Setting::To => "to",
            Setting::Step => "step",
            Setting::Values => "values",
            Setting::Seeds => "seeds",
            Setting::Seed => "seed",
            Setting::Road => "road",
            Setting::Points => "points",
            Setting::Outputs => "outputs",
        };
        format!("--{flag}")
    }

    fn assignment(&self, setting: Setting, value: &dyn std::fmt::Display) -> String {
        format!("{} {value}", self.name(setting))
    }
}

/// One line for a library error, with the command that lists the parameter names when an
/// unknown one has no near match.
pub fn describe(error: &fullcar::Error) -> String {
    use fullcar::Error;
    use fullcar::analysis::SweepError;
    use fullcar::config::ConfigError;
    let unknown_without_suggestion = matches!(
        error,
        Error::Param(ParamError::Unknown {
            suggestion: None,
            ..
        }) | Error::Config(ConfigError::Param {
            source: ParamError::Unknown {
                suggestion: None,
                ..
            },
            ..
        }) | Error::Sweep(SweepError::UnknownParam(ParamError::Unknown {
            suggestion: None,
            ..
        }))
    );
    let text = error.describe(&Flags);
    if unknown_without_suggestion {
        format!("{text} (run `fullcar params --list` for the names)")
    } else {
        text
    }
}
