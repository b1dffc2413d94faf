//! Parameter files (TOML) and `NAME=VALUE` overrides.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::model::{PARAMETERS, ParamError, Params};

/// A parameter file or an override could not be used.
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
    #[error("{origin}: `{key}` must be a number, found {found}")]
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
        /// Where it came from (`--set`, or the file name).
        origin: String,
        /// The parameter error.
        source: ParamError,
    },
    /// A road file or profile cannot be used.
    #[error("{origin}: {message}")]
    Road {
        /// The file.
        origin: String,
        /// What is wrong, with the line where there is one.
        message: String,
    },
    /// An override is not of the form `NAME=VALUE` with a number for `VALUE`.
    #[error("{flag} `{text}` is not NAME=VALUE with a number for VALUE")]
    BadAssignment {
        /// The flag it came with (`--set`).
        flag: &'static str,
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

/// Applies the keys of a TOML text to `params`. Every key is a parameter or a group name
/// (`k_wz`), every value a number; `origin` names the source in errors.
pub fn params_from_toml(text: &str, origin: &str, params: &mut Params) -> Result<(), ConfigError> {
    let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
        let line = e
            .span()
            .map_or(1, |span| text[..span.start].matches('\n').count() + 1);
        ConfigError::Malformed {
            origin: origin.to_string(),
            line,
            message: e.message().trim().replace('\n', " "),
        }
    })?;
    for (key, value) in &table {
        let number = match value {
            toml::Value::Float(x) => *x,
            toml::Value::Integer(i) => *i as f64,
            other => {
                return Err(ConfigError::NotANumber {
                    origin: origin.to_string(),
                    key: key.clone(),
                    found: format!("{} {}", other.type_str(), other),
                });
            }
        };
        params
            .set(key, number)
            .map_err(|source| ConfigError::Param {
                origin: origin.to_string(),
                source,
            })?;
    }
    Ok(())
}

/// Reads a TOML parameter file over the defaults.
pub fn read_params_file(path: &Path) -> Result<Params, ConfigError> {
    let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let mut params = Params::default();
    params_from_toml(&text, &path.display().to_string(), &mut params)?;
    Ok(params)
}

/// The parameters as TOML that [`params_from_toml`] reads back to the same values, bit for bit
/// (floats are written in Rust's shortest round-trip form), each with its unit and meaning.
pub fn params_to_toml(params: &Params) -> String {
    let mut text = String::from(
        "# fullcar parameters, SI units. Load with `fullcar simulate --config FILE`.\n",
    );
    for info in PARAMETERS {
        let value = params.get(info.name).expect("listed parameters exist");
        let _ = writeln!(text, "{} = {:?}  # {}", info.name, value, info.description);
    }
    text
}

/// Splits `NAME=VALUE` into its name and number; `flag` names the option in errors.
pub fn parse_assignment(text: &str, flag: &'static str) -> Result<(String, f64), ConfigError> {
    let bad = || ConfigError::BadAssignment {
        flag,
        text: text.to_string(),
    };
    let (name, value) = text.split_once('=').ok_or_else(bad)?;
    let value: f64 = value.trim().parse().map_err(|_| bad())?;
    let name = name.trim();
    if name.is_empty() {
        return Err(bad());
    }
    Ok((name.to_string(), value))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn printed_parameters_load_back_unchanged() {
        let mut params = Params::default();
        params.set("m_c", 1234.5678901234567).unwrap();
        params.set("e", -1e-7).unwrap();
        params.set("k_w3y", 1e20).unwrap();
        let text = params_to_toml(&params);
        let mut loaded = Params::default();
        loaded.set("m_c", 1.0).unwrap();
        params_from_toml(&text, "printed", &mut loaded).unwrap();
        assert_eq!(loaded, params);
    }

    #[test]
    fn malformed_and_wrong_typed_files_are_reported_with_line_and_key() {
        let mut p = Params::default();
        let err = params_from_toml("m_c = 1000\nk_dz = = 3\n", "car.toml", &mut p).unwrap_err();
        let message = err.to_string();
        assert!(
            message.contains("car.toml") && message.contains("line 2"),
            "{message}"
        );
        assert!(!message.contains('\n'), "one line: {message}");
        let err = params_from_toml("m_c = \"heavy\"\n", "car.toml", &mut p).unwrap_err();
        assert!(err.to_string().contains("`m_c` must be a number"), "{err}");
        let err = params_from_toml("m_cc = 3\n", "car.toml", &mut p).unwrap_err();
        assert!(err.to_string().contains("did you mean `m_c`"), "{err}");
    }

    #[test]
    fn assignments_need_a_name_and_a_number() {
        assert_eq!(
            parse_assignment("k_wz=3e4", "--set").unwrap(),
            ("k_wz".into(), 3e4)
        );
        for bad in ["k_wz", "=3", "k_wz=heavy", "k_wz="] {
            assert!(parse_assignment(bad, "--set").is_err(), "{bad}");
        }
    }
}
