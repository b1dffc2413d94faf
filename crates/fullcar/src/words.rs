//! The ground words every layer speaks: the settings a user chooses, named so that each face
//! can say which one was wrong in its own terms ([`Setting`], [`Vocabulary`]), and numbers as
//! messages print them ([`Num`]). Nothing here knows a module above it; the error types that
//! gather every module's are in `error`.

use std::fmt;

/// A value a user chooses for a run, a sweep or a study, named so that each face can say which
/// one was wrong in its own terms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Setting {
    /// Speed of a run, m/s.
    Speed,
    /// Duration of a run, s.
    Duration,
    /// Step and sample interval, s.
    Dt,
    /// Discretisation method.
    Method,
    /// Length of road each run of a sweep covers, m.
    Distance,
    /// Integration time of the running r.m.s., s.
    Window,
    /// Comfort factor of the seat's vertical axis.
    KZ,
    /// Comfort factor of the seat's lateral axis.
    KY,
    /// The swept parameter's name.
    Param,
    /// First value of a range.
    From,
    /// Last value of a range.
    To,
    /// Step of a range.
    Step,
    /// The values of a sweep, as a list.
    Values,
    /// Number of random roads a sweep is repeated on.
    Seeds,
    /// Seed of a random road.
    Seed,
    /// The road, by name.
    Road,
    /// Number of frequencies of a frequency response.
    Points,
    /// Output groups of a sweep.
    Outputs,
}

impl Setting {
    /// The library's name of the setting, as in [`crate::analysis`] and [`crate::numerics`].
    pub fn name(self) -> &'static str {
        match self {
            Setting::Speed => "speed",
            Setting::Duration => "duration",
            Setting::Dt => "dt",
            Setting::Method => "method",
            Setting::Distance => "distance",
            Setting::Window => "window",
            Setting::KZ => "k_z",
            Setting::KY => "k_y",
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
        }
    }
}

/// A number as a message shows it: shortest round-trip, in plain decimal from 1e-4 to 1e15 and
/// in scientific notation beyond (`1e308`, not 309 digits; `1e-50`, not 52 zeros).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&x.abs()) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// `x` rounded to `digits` significant digits, for a number shown to a reader (a limit, a
/// frequency in a warning); exact in the digits kept (no `999999999999.9999`).
pub fn significant(x: f64, digits: i32) -> f64 {
    if x == 0.0 || !x.is_finite() || digits < 1 {
        return x;
    }
    // Through the decimal text: the double nearest to the rounded decimal, so that a reader
    // sees 1e302, not the 1.0000000000000006e302 a multiplication by 10^k leaves.
    format!("{:.*e}", (digits - 1) as usize, x)
        .parse()
        .unwrap_or(x)
}

/// How a face names the settings in its messages.
pub trait Vocabulary {
    /// The setting's name (`dt`, `--dt`).
    fn name(&self, setting: Setting) -> String;
    /// The setting with a value (`dt = -1`, `--dt -1`).
    fn assignment(&self, setting: Setting, value: &dyn fmt::Display) -> String {
        format!("{} = {value}", self.name(setting))
    }
}

/// The library's own vocabulary: `dt`, `dt = -1`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Plain;

impl Vocabulary for Plain {
    fn name(&self, setting: Setting) -> String {
        setting.name().to_string()
    }
}

/// Implements `Display` through `describe` with the library's own names.
macro_rules! display_with_plain_names {
    ($($error:ty),* $(,)?) => {
        $(
            impl std::fmt::Display for $error {
                fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                    f.write_str(&self.describe(&$crate::words::Plain))
                }
            }
            impl std::error::Error for $error {}
        )*
    };
}
pub(crate) use display_with_plain_names;

/// What kind of failure an error is, for a face to choose its response (an exit code, an
/// exception type).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// A value, a name or a file's content that is not allowed.
    BadInput,
    /// A file that could not be read.
    Io,
}
