//! Input: parameter files (TOML), `NAME=VALUE` overrides, road files and measured profiles.
//!
//! This is the layer that reads what a user wrote; nothing below it opens a file.

mod crg;
mod params;
mod roads;

use std::path::{Path, PathBuf};

pub use crg::{parse_crg, read_crg};
pub use params::{
    params_from_toml, params_to_toml, parse_assignment, read_params_file, read_vehicle_file,
    vehicle_from_table, vehicle_from_toml, vehicle_to_toml,
};
pub use roads::{
    Loaded, RoadRequest, parse_profile_csv, read_profile_csv, read_road_file, road, road_inputs,
    road_to_toml, setting_value, sine_settings,
};

use crate::model::ParamError;
use crate::road::RoadError;

/// A parameter file, a road file, a profile or an override could not be used.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// The file is larger than [`MAX_INPUT_BYTES`].
    #[error("{} is larger than the {} MiB an input file may be", path.display(), limit >> 20)]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The limit, bytes.
        limit: u64,
    },
    /// The file is not UTF-8 text.
    #[error("{} is not UTF-8 text (byte {at} is not)", path.display())]
    NotText {
        /// The file.
        path: PathBuf,
        /// The offset of the first byte that is not.
        at: usize,
    },
    /// The file is not valid TOML.
    #[error("{origin} is not valid TOML (line {line}): {message}")]
    Malformed {
        /// Where the text came from.
        origin: String,
        /// The 1-based line of the fault.
        line: usize,
        /// The parser's message.
        message: String,
    },
    /// A key's value is not a number.
    #[error("{origin}: `{}` must be a number, found {}", crate::names::excerpt(.key), crate::names::excerpt(.found))]
    NotANumber {
        /// Where the text came from.
        origin: String,
        /// The key.
        key: String,
        /// What was there instead.
        found: String,
    },
    /// A name or value the model does not accept.
    #[error("{origin}: {source}")]
    Param {
        /// Where it came from (an override, or the file name).
        origin: String,
        /// The parameter error.
        source: ParamError,
    },
    /// A road named beside a road file, which names its own.
    #[error("the road `{}` and the road file {}: a road file names its own road, so give one of them (only the road `crg` goes with its OpenCRG file, FILE.crg)", crate::names::excerpt(.kind), .file.display())]
    RoadAndFile {
        /// The road named.
        kind: String,
        /// The road file.
        file: PathBuf,
    },
    /// A road's kind is missing or unknown.
    #[error("{origin}: {}: the roads are {}", crate::names::excerpt(.found), crate::road::RoadSpec::NAMES.join(", "))]
    RoadKind {
        /// Where it came from.
        origin: String,
        /// What was found instead of a known kind, in words.
        found: String,
    },
    /// A road setting that the road does not have, or of the wrong type.
    #[error("{origin}: road `{road}`: {message}")]
    RoadSetting {
        /// Where it came from.
        origin: String,
        /// The road's kind.
        road: String,
        /// What is wrong, naming the setting.
        message: String,
    },
    /// A road setting's value is not allowed.
    #[error("{origin}: {source}")]
    Road {
        /// Where it came from.
        origin: String,
        /// What is wrong.
        source: RoadError,
    },
    /// A line of a measured profile cannot be used.
    #[error("{origin}: line {line}: {message}")]
    ProfileLine {
        /// The profile's file.
        origin: String,
        /// The 1-based line of the file.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// An OpenCRG file that cannot be read as the standard writes one.
    #[error("{origin}: {}{message}", line.map(|l| format!("line {l}: ")).unwrap_or_default())]
    Crg {
        /// The file.
        origin: String,
        /// The 1-based line of the header or text data, where one is to blame.
        line: Option<usize>,
        /// What is wrong.
        message: String,
    },
    /// An override is not of the form `NAME=VALUE` with a number for `VALUE`.
    #[error("{origin} `{}` is not NAME=VALUE with a number for VALUE", crate::names::excerpt(.text))]
    BadAssignment {
        /// Where it came from (`--set`).
        origin: String,
        /// The text given.
        text: String,
    },
}

impl ConfigError {
    /// A file that could not be read is a failure to read; everything else is bad input.
    pub fn kind(&self) -> crate::ErrorKind {
        match self {
            ConfigError::Read { .. } => crate::ErrorKind::Io,
            _ => crate::ErrorKind::BadInput,
        }
    }
}

/// The largest input file read: 64 MiB, room for a measured profile of two million rows;
/// `/dev/zero` or a runaway file is refused instead of filling memory.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// The text of a file, or the error that names it.
fn read_text(path: &Path) -> Result<String, ConfigError> {
    String::from_utf8(read_bytes(path)?).map_err(|e| ConfigError::NotText {
        path: path.to_path_buf(),
        at: e.utf8_error().valid_up_to(),
    })
}

/// The bytes of a file (at most [`MAX_INPUT_BYTES`]), or the error that names it.
fn read_bytes(path: &Path) -> Result<Vec<u8>, ConfigError> {
    use std::io::Read;
    let read_error = |source| ConfigError::Read {
        path: path.to_path_buf(),
        source,
    };
    let file = std::fs::File::open(path).map_err(read_error)?;
    let mut bytes = Vec::new();
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(read_error)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(ConfigError::TooLarge {
            path: path.to_path_buf(),
            limit: MAX_INPUT_BYTES,
        });
    }
    Ok(bytes)
}

/// A TOML document as a table, or the error that names its origin and line.
fn parse_toml(text: &str, origin: &str) -> Result<toml::Table, ConfigError> {
    text.parse().map_err(|e: toml::de::Error| {
        let line = e
            .span()
            .map_or(1, |span| text[..span.start].matches('\n').count() + 1);
        ConfigError::Malformed {
            origin: origin.to_string(),
            line,
            message: e.message().trim().replace('\n', " "),
        }
    })
}
