//! The SI unit of every column the library's results are written under: the time history,
//! the sweep's columns (with `_mean`/`_std`/`_se` over seeds), and the parameters. One table for
//! every face: the units sidecar, axis labels, console tables.

use crate::model::Coordinate;

/// The SI unit of a column, or `None` for a name the library does not write. Counts and
/// ratios are `"1"`.
///
/// ```
/// use fullcar::analysis::column_unit;
/// assert_eq!(column_unit("r_dz_ddot"), Some("m/s²"));
/// assert_eq!(column_unit("max_abs_theta_cx"), Some("rad"));
/// assert_eq!(column_unit("tyre_load_rms_w3_mean"), Some("N"));
/// assert_eq!(column_unit("k_wz"), Some("N/m"));
/// assert_eq!(column_unit("nonsense"), None);
/// ```
pub fn column_unit(name: &str) -> Option<&'static str> {
    // A sweep over seeds writes each column's statistics, in its unit.
    if let Some(base) = super::ENSEMBLE_SUFFIXES
        .iter()
        .find_map(|suffix| name.strip_suffix(suffix))
    {
        return column_unit(base);
    }
    // A response PSD is its signal's unit squared per hertz.
    if let Some(base) = name.strip_suffix("_psd") {
        return match column_unit(base)? {
            "m" => Some("m²/Hz"),
            "m/s" => Some("(m/s)²/Hz"),
            "m/s²" => Some("(m/s²)²/Hz"),
            "rad" => Some("rad²/Hz"),
            "rad/s" => Some("(rad/s)²/Hz"),
            "rad/s²" => Some("(rad/s²)²/Hz"),
            "N" => Some("N²/Hz"),
            _ => None,
        };
    }
    let fixed = match name {
        "f_hz" => Some("Hz"),
        "t" => Some("s"),
        "x" | "distance" => Some("m"),
        "speed" | "v" => Some("m/s"),
        "a_wz" | "a_wy" | "a_v" => Some("m/s²"),
        "leaves_road" => Some("1"),
        _ => None,
    };
    if fixed.is_some() {
        return fixed;
    }
    if let Some(unit) = coordinate_unit(name) {
        return Some(unit);
    }
    // A coordinate's r.m.s. (the spectral response's `r_dz_rms`, `theta_cy_ddot_rms`).
    if let Some(unit) = name.strip_suffix("_rms").and_then(coordinate_unit) {
        return Some(unit);
    }
    if let Some(rest) = name.strip_prefix("max_abs_") {
        return coordinate_unit(rest);
    }
    let prefixed = [
        ("r_", "m"),
        ("tyre_load_", "N"),
        ("tyre_force_", "N"),
        ("stop_force_", "N"),
        ("damper_force_", "N"),
        ("actuator_force_", "N"),
        ("actuator_power_", "W"),
        ("deflection_", "m"),
        ("airborne_", "s"),
        ("lift_offs_", "1"),
        ("stop_contacts_", "1"),
        ("unloading_ratio_", "1"),
        ("crest_", "1"),
        ("vdv_", "m/s^1.75"),
        ("a_w", "m/s²"),
        ("mtvv_", "m/s²"),
    ];
    if let Some((_, unit)) = prefixed.iter().find(|(p, _)| {
        name.strip_prefix(p).is_some_and(|rest| {
            !rest.is_empty() && rest.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        })
    }) {
        return Some(unit);
    }
    crate::model::settings::unit_of(name)
}

/// `r_dz` → m, `r_dz_dot` → m/s, `theta_cx_ddot` → rad/s².
fn coordinate_unit(name: &str) -> Option<&'static str> {
    let (base, order) = match name.strip_suffix("_ddot") {
        Some(base) => (base, 2),
        None => match name.strip_suffix("_dot") {
            Some(base) => (base, 1),
            None => (name, 0),
        },
    };
    let q = Coordinate::ALL.into_iter().find(|q| q.name() == base)?;
    Some(match (q.unit(), order) {
        ("rad", 0) => "rad",
        ("rad", 1) => "rad/s",
        ("rad", _) => "rad/s²",
        (_, 0) => "m",
        (_, 1) => "m/s",
        _ => "m/s²",
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::{Outputs, TimeHistory};

    #[test]
    fn every_column_the_library_writes_has_a_unit() {
        let all = Outputs::from_names(["all"]).unwrap();
        let actuators = crate::analysis::ActuatorMetrics::columns(&Default::default());
        let forces = ["damper_force_w1", "actuator_force_w4", "stop_force_w2"];
        for name in TimeHistory::header()
            .iter()
            .chain(&all.column_names())
            .chain(actuators.iter().map(|(n, _)| n))
            .chain(&forces.map(String::from))
        {
            assert!(column_unit(name).is_some(), "{name}");
        }
        for p in crate::model::PARAMETERS {
            assert_eq!(column_unit(p.name), Some(p.kind.unit()), "{}", p.name);
        }
        assert_eq!(column_unit("k_wz"), Some("N/m"));
        assert_eq!(column_unit("c_w2z_min"), Some("N·s/m"));
    }

    #[test]
    fn derivatives_and_angles_take_their_own_units() {
        // Each from the coordinate's unit and the derivative, not from the name's letters.
        assert_eq!(column_unit("theta_cy_dot"), Some("rad/s"));
        assert_eq!(column_unit("max_abs_theta_cy_ddot"), Some("rad/s²"));
        assert_eq!(column_unit("r_w3y_dot"), Some("m/s"));
        assert_eq!(column_unit("r_3"), Some("m"));
        assert_eq!(column_unit("vdv_z_std"), Some("m/s^1.75"));
        assert_eq!(column_unit("airborne_w2"), Some("s"));
        assert_eq!(column_unit("max_abs_nothing"), None);
        assert_eq!(column_unit("tyre_load_"), None);
        assert_eq!(column_unit("theta_cy_rms"), Some("rad"));
        assert_eq!(column_unit("r_dz_ddot_psd"), Some("(m/s²)²/Hz"));
        assert_eq!(column_unit("tyre_load_w3_psd"), Some("N²/Hz"));
    }
}
