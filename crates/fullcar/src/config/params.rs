//! Parameter files (TOML) and `NAME=VALUE` overrides.

use std::fmt::Write as _;
use std::path::Path;

use super::{ConfigError, parse_toml, read_text};

use crate::model::{GROUPS, PARAMETERS, Params};

/// Applies the keys of a TOML text to `params`. Every key is a parameter or a group name
/// (`k_wz`), every value a number; `origin` names the source in errors. Groups apply first,
/// then single parameters, so that `k_wz = 1000` and `k_w1z = 2000` leave `k_w1z = 2000`
/// whatever their order in the file.
pub fn params_from_toml(text: &str, origin: &str, params: &mut Params) -> Result<(), ConfigError> {
    let table = parse_toml(text, origin)?;
    let (groups, singles): (Vec<_>, Vec<_>) = table
        .iter()
        .partition(|(key, _)| GROUPS.contains(&key.as_str()));
    for (key, value) in groups.into_iter().chain(singles) {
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
    let text = read_text(path)?;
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

/// Splits `NAME=VALUE` into its name and number; `origin` says where it came from in errors.
pub fn parse_assignment(text: &str, origin: &str) -> Result<(String, f64), ConfigError> {
    let bad = || ConfigError::BadAssignment {
        origin: origin.to_string(),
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
    fn groups_apply_before_single_parameters_whatever_the_order() {
        let mut p = Params::default();
        params_from_toml("k_w1z = 2000\nk_wz = 1000\n", "car.toml", &mut p).unwrap();
        assert_eq!(p.k_wz(), [2000.0, 1000.0, 1000.0, 1000.0]);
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
