//! Parameter files (TOML) and `NAME=VALUE` overrides.

use std::fmt::Write as _;
use std::path::Path;

use super::{ConfigError, parse_toml, read_text};

use crate::model::settings::{self, Section};
use crate::model::{PARAMETERS, ParamError, Params, Value, Vehicle};

/// Applies the keys of a TOML text to `vehicle`: every key a setting of
/// [`crate::model::settings`] (a Table 1 parameter or group, `contact`, `control`, the stops,
/// dampers, semi-active and LQR settings, damper tables as `[[v, f], …]`), applied as one
/// source by [`Vehicle::apply`] (groups before single corners whatever their order); `origin`
/// names the source in errors.
pub fn vehicle_from_toml(
    text: &str,
    origin: &str,
    vehicle: &mut Vehicle,
) -> Result<(), ConfigError> {
    vehicle_from_table(&parse_toml(text, origin)?, origin, vehicle)
}

/// Applies the keys of a table already parsed (a parameter file's, or a request's `car`
/// read from JSON) to `vehicle`, as [`vehicle_from_toml`] does.
pub fn vehicle_from_table(
    table: &toml::Table,
    origin: &str,
    vehicle: &mut Vehicle,
) -> Result<(), ConfigError> {
    let mut settings = Vec::with_capacity(table.len());
    for (key, value) in table {
        let value = match value {
            toml::Value::Float(x) => Value::Number(*x),
            toml::Value::Integer(i) => Value::Number(*i as f64),
            toml::Value::String(word) => Value::Word(word.clone()),
            toml::Value::Array(_) => {
                Value::Table(damper_table(value).ok_or_else(|| ConfigError::Param {
                    origin: origin.to_string(),
                    source: ParamError::WrongType {
                        name: key.clone(),
                        expected: "a damper table, [[v, f], ...] (m/s, N)".into(),
                        found: "a list that is not of number pairs".into(),
                    },
                })?)
            }
            other => {
                return Err(ConfigError::NotANumber {
                    origin: origin.to_string(),
                    key: key.clone(),
                    found: format!("{} {}", other.type_str(), other),
                });
            }
        };
        settings.push((key.as_str(), value));
    }
    vehicle
        .apply(settings)
        .map_err(|source| ConfigError::Param {
            origin: origin.to_string(),
            source,
        })
}

/// A TOML list of `[velocity, force]` pairs.
fn damper_table(value: &toml::Value) -> Option<Vec<(f64, f64)>> {
    let number = |v: &toml::Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
    value
        .as_array()?
        .iter()
        .map(|pair| match pair.as_array()?.as_slice() {
            [v, f] => Some((number(v)?, number(f)?)),
            _ => None,
        })
        .collect()
}

/// Applies the keys of a TOML text to `params` alone (the paper's parameters and groups).
pub fn params_from_toml(text: &str, origin: &str, params: &mut Params) -> Result<(), ConfigError> {
    let mut vehicle = Vehicle {
        params: params.clone(),
        ..Vehicle::default()
    };
    vehicle_from_toml(text, origin, &mut vehicle)?;
    *params = vehicle.params;
    Ok(())
}

/// Reads a TOML parameter file over the defaults.
pub fn read_vehicle_file(path: &Path) -> Result<Vehicle, ConfigError> {
    let text = read_text(path)?;
    let mut vehicle = Vehicle::default();
    vehicle_from_toml(&text, &path.display().to_string(), &mut vehicle)?;
    Ok(vehicle)
}

/// Reads a TOML parameter file over the defaults, the paper's parameters only.
pub fn read_params_file(path: &Path) -> Result<Params, ConfigError> {
    read_vehicle_file(path).map(|vehicle| vehicle.params)
}

/// The car as TOML that [`vehicle_from_toml`] reads back to the same car, bit for bit (floats
/// are written in Rust's shortest round-trip form): every setting of
/// [`crate::model::settings`] that is given, section by section, each with its meaning and
/// unit; a setting left at its default that acts on this car is written as a comment with the
/// default in force.
pub fn vehicle_to_toml(vehicle: &Vehicle) -> String {
    let mut text = params_to_toml(&vehicle.params);
    let mut section = Section::Paper;
    let mut lines = String::new();
    let flush = |section: Section, lines: &mut String, text: &mut String| {
        if !lines.is_empty() {
            let _ = write!(text, "\n# {} (docs/model.md)\n{lines}", section.title());
            lines.clear();
        }
    };
    for entry in settings::entries() {
        let setting = entry.setting;
        if setting.is_parameter() {
            continue;
        }
        if setting.section != section {
            flush(section, &mut lines, &mut text);
            section = setting.section;
        }
        let unit = if setting.unit.is_empty() {
            String::new()
        } else {
            format!(", {}", setting.unit)
        };
        match entry.given(vehicle) {
            Some(value) => {
                let _ = writeln!(lines, "{} = {value}  # {}{unit}", entry.name, setting.doc);
            }
            None => {
                if entry.needs(vehicle).is_none()
                    && let Some(value) = entry.in_force(vehicle)
                {
                    let _ = writeln!(lines, "# {} = {value}  # default{unit}", entry.name);
                }
            }
        }
    }
    flush(section, &mut lines, &mut text);
    text
}

/// The paper's parameters as TOML that [`params_from_toml`] reads back to the same values, bit
/// for bit, each with its unit and meaning.
pub fn params_to_toml(params: &Params) -> String {
    let mut text = String::from(
        "# fullcar parameters, SI units. Load with `fullcar simulate --config FILE`.\n",
    );
    let mut origin = crate::model::Origin::Paper;
    for info in PARAMETERS {
        if info.origin != origin {
            origin = info.origin;
            let _ = write!(text, "\n# {} (docs/model.md)\n", origin.section().title());
        }
        let value = params.get(info.name).unwrap_or(f64::NAN);
        let _ = writeln!(text, "{} = {:?}  # {}", info.name, value, info.description);
    }
    text
}

/// Splits `NAME=VALUE` into its name and value: a number when `VALUE` reads as one, else a
/// word (`control=skyhook`); `origin` says where it came from in errors.
pub fn parse_assignment(text: &str, origin: &str) -> Result<(String, Value), ConfigError> {
    let bad = || ConfigError::BadAssignment {
        origin: origin.to_string(),
        text: text.to_string(),
    };
    let (name, value) = text.split_once('=').ok_or_else(bad)?;
    let (name, value) = (name.trim(), value.trim());
    if name.is_empty() || value.is_empty() {
        return Err(bad());
    }
    let value = match value.parse::<f64>() {
        Ok(x) => Value::Number(x),
        Err(_) => Value::Word(value.to_string()),
    };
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
    fn a_nonlinear_car_prints_as_a_file_that_loads_back_the_same() {
        let mut vehicle = Vehicle::default();
        vehicle.nonlinear.contact = crate::model::Contact::Unilateral;
        vehicle.set("k_wz_stop", 2e5).unwrap();
        vehicle.set("gap_w2z_jounce", 0.06).unwrap();
        vehicle.set("c_w3z_rebound", 2500.0).unwrap();
        vehicle.nonlinear.dampers[0].table = Some(vec![
            (-1.0, -600.0),
            (0.0, 0.0),
            (0.3, 900.0),
            (1.0, 1400.0),
        ]);
        let text = vehicle_to_toml(&vehicle);
        let mut loaded = Vehicle::default();
        vehicle_from_toml(&text, "printed", &mut loaded).unwrap();
        assert_eq!(loaded, vehicle, "{text}");
        for (bad, needle) in [
            ("contact = \"sticky\"\n", "contact = `sticky`"),
            (
                "damper_w1z = 3\n",
                "`damper_w1z` must be a list of [velocity, force] pairs",
            ),
            ("damper_w1z = [1, 2]\n", "damper table"),
            (
                "damper_w1z = [[1.0, 100.0], [0.5, 50.0]]\n",
                "sort the points",
            ),
            ("gap_wz_rebound = -0.1\n", "gap_w1z_rebound = -0.1"),
        ] {
            let mut v = Vehicle::default();
            let result = vehicle_from_toml(bad, "car.toml", &mut v).and_then(|()| {
                v.validate().map_err(|source| ConfigError::Param {
                    origin: "car.toml".into(),
                    source,
                })
            });
            let message = result.unwrap_err().to_string();
            assert!(message.contains(needle), "{bad}: {message}");
        }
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
            ("k_wz".into(), Value::Number(3e4))
        );
        assert_eq!(
            parse_assignment("control = lqr", "--set").unwrap(),
            ("control".into(), Value::Word("lqr".into()))
        );
        for bad in ["k_wz", "=3", "k_wz="] {
            assert!(parse_assignment(bad, "--set").is_err(), "{bad}");
        }
    }
}
