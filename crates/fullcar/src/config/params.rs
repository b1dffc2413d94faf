//! Parameter files (TOML) and `NAME=VALUE` overrides.

use std::fmt::Write as _;
use std::path::Path;

use super::{ConfigError, parse_toml, read_text};

use crate::model::{Contact, DamperLaw, GROUPS, N_WHEELS, PARAMETERS, ParamError, Params, Vehicle};

/// Applies the keys of a TOML text to `vehicle`. Every key is a parameter or a group name
/// (`k_wz`), or a setting of the nonlinear elements: `contact = "unilateral"`, the stops and
/// rebound dampers (`k_wz_stop`, `gap_w1z_jounce`, `c_w3z_rebound`, …) and damper tables
/// (`damper_w1z = [[v, f], …]`, or `damper_wz` for all four); `origin` names the source in
/// errors. Groups apply first, then single corners, so that `k_wz = 1000` and `k_w1z = 2000`
/// leave `k_w1z = 2000` whatever their order in the file.
pub fn vehicle_from_toml(
    text: &str,
    origin: &str,
    vehicle: &mut Vehicle,
) -> Result<(), ConfigError> {
    let table = parse_toml(text, origin)?;
    let is_group = |key: &str| {
        GROUPS.contains(&key) || key.contains("_wz_") || key.ends_with("_wz") || key == "damper_wz"
    };
    let (groups, singles): (Vec<_>, Vec<_>) = table.iter().partition(|(key, _)| is_group(key));
    let param_error = |source: ParamError| ConfigError::Param {
        origin: origin.to_string(),
        source,
    };
    for (key, value) in groups.into_iter().chain(singles) {
        if key == "contact" {
            let Some(word) = value.as_str() else {
                return Err(ConfigError::NotANumber {
                    origin: origin.to_string(),
                    key: key.clone(),
                    found: format!(
                        "{} {} (use \"linear\" or \"unilateral\")",
                        value.type_str(),
                        value
                    ),
                });
            };
            vehicle.nonlinear.contact = word.parse::<Contact>().map_err(param_error)?;
            continue;
        }
        if let Some(corners) = damper_corners(key) {
            let points = damper_table(value).ok_or_else(|| ConfigError::NotANumber {
                origin: origin.to_string(),
                key: key.clone(),
                found: format!(
                    "{} (a damper table is a list of [velocity, force] pairs: [[-1.0, -900.0], [0.0, 0.0], [1.0, 1500.0]])",
                    value.type_str()
                ),
            })?;
            for corner in corners {
                vehicle.nonlinear.dampers[corner] = DamperLaw::Table(points.clone());
            }
            continue;
        }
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
        vehicle.set(key, number).map_err(param_error)?;
    }
    Ok(())
}

/// The corners a damper table's key names: `damper_w2z` → corner 1, `damper_wz` → all four.
fn damper_corners(key: &str) -> Option<Vec<usize>> {
    let rest = key.strip_prefix("damper_w")?.strip_suffix('z')?;
    match rest {
        "" => Some((0..N_WHEELS).collect()),
        "1" | "2" | "3" | "4" => rest.parse::<usize>().ok().map(|n| vec![n - 1]),
        _ => None,
    }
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

/// The car as TOML that [`vehicle_from_toml`] reads back to the same values, bit for bit
/// (floats are written in Rust's shortest round-trip form), each with its unit and meaning.
pub fn vehicle_to_toml(vehicle: &Vehicle) -> String {
    let mut text = params_to_toml(&vehicle.params);
    let n = &vehicle.nonlinear;
    let _ = writeln!(
        text,
        "\n# Beyond the paper's linear model (docs/model.md): contact, stops per corner (k_w?z_stop\n\
         # 0 = none), rebound damping (c_w?z_rebound) or a damper table (damper_w?z = [[v, f], ...])."
    );
    let _ = writeln!(
        text,
        "contact = \"{}\"  # linear (the paper's, tyres can pull) or unilateral (tyres only push)",
        n.contact.name()
    );
    for (corner, stop) in n.stops.iter().enumerate() {
        let c = corner + 1;
        let _ = writeln!(
            text,
            "k_w{c}z_stop = {:?}  # bump and rebound stop stiffness, corner {c}, N/m",
            stop.stiffness
        );
        let _ = writeln!(
            text,
            "gap_w{c}z_jounce = {:?}  # clearance to the bump stop, m from static equilibrium",
            stop.jounce
        );
        let _ = writeln!(
            text,
            "gap_w{c}z_rebound = {:?}  # clearance to the rebound stop, m",
            stop.rebound
        );
    }
    if let Some(lqr) = &n.active {
        let _ = writeln!(
            text,
            "# An active suspension: a full-state LQR through actuators at the four corners."
        );
        for (name, value) in [
            ("lqr_acceleration", lqr.acceleration),
            ("lqr_travel", lqr.travel),
            ("lqr_tyre", lqr.tyre),
            ("lqr_force", lqr.force),
        ] {
            let _ = writeln!(text, "{name} = {value:?}");
        }
    }
    for (corner, damper) in n.dampers.iter().enumerate() {
        let c = corner + 1;
        match damper {
            DamperLaw::Linear => {}
            DamperLaw::Asymmetric { rebound } => {
                let _ = writeln!(
                    text,
                    "c_w{c}z_rebound = {rebound:?}  # rebound damping, corner {c}, N·s/m (c_w{c}z in compression)"
                );
            }
            DamperLaw::Table(points) => {
                let pairs: Vec<String> = points
                    .iter()
                    .map(|(v, f)| format!("[{v:?}, {f:?}]"))
                    .collect();
                let _ = writeln!(
                    text,
                    "damper_w{c}z = [{}]  # damper force against velocity, corner {c}, (m/s, N)",
                    pairs.join(", ")
                );
            }
            DamperLaw::SemiActive(law) => {
                let name = law.name();
                let _ = writeln!(
                    text,
                    "c_w{c}z_min = {:?}  # semi-active damper ({name}), corner {c}: least damping, N·s/m",
                    law.c_min
                );
                let _ = writeln!(text, "c_w{c}z_max = {:?}  # most damping, N·s/m", law.c_max);
                let _ = writeln!(
                    text,
                    "alpha_w{c}z = {:?}  # skyhook weight: 1 skyhook, 0 groundhook",
                    law.alpha
                );
            }
        }
    }
    text
}

/// The paper's parameters as TOML that [`params_from_toml`] reads back to the same values, bit
/// for bit, each with its unit and meaning.
pub fn params_to_toml(params: &Params) -> String {
    let mut text = String::from(
        "# fullcar parameters, SI units. Load with `fullcar simulate --config FILE`.\n",
    );
    for info in PARAMETERS {
        let value = params.get(info.name).unwrap_or(f64::NAN);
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
    fn a_nonlinear_car_prints_as_a_file_that_loads_back_the_same() {
        let mut vehicle = Vehicle::default();
        vehicle.nonlinear.contact = Contact::Unilateral;
        vehicle.set("k_wz_stop", 2e5).unwrap();
        vehicle.set("gap_w2z_jounce", 0.06).unwrap();
        vehicle.set("c_w3z_rebound", 2500.0).unwrap();
        vehicle.nonlinear.dampers[0] = DamperLaw::Table(vec![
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
            ("damper_w1z = 3\n", "damper table"),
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
            ("k_wz".into(), 3e4)
        );
        for bad in ["k_wz", "=3", "k_wz=heavy", "k_wz="] {
            assert!(parse_assignment(bad, "--set").is_err(), "{bad}");
        }
    }
}
