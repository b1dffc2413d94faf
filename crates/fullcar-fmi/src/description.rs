//! The FMU's variables, one table for the model description and for the binary's value
//! references, and the model description written from it.

use std::fmt::Write as _;

use fullcar::model::settings::{self, Entry, Kind as SettingKind, Section};
use fullcar::model::{Coordinate, N_WHEELS, Value, Vehicle};

/// The model identifier: the binary's file name in the archive and the functions' prefix.
pub const MODEL_IDENTIFIER: &str = "fullcar_fmi";

/// What a variable is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Road height under wheel `i`, m: an input.
    Road(usize),
    /// A coordinate, m or rad.
    Displacement(Coordinate),
    /// Its rate.
    Velocity(Coordinate),
    /// Its second rate.
    Acceleration(Coordinate),
    /// The seat's ISO 2631-1 weighted acceleration, vertical (`W_k`, 0) or lateral (`W_d`, 1).
    Weighted(usize),
    /// A tyre's dynamic load, its change from the static load, N.
    TyreLoad(usize),
    /// A tyre's whole force on the road, N.
    TyreForce(usize),
    /// A setting of the car (index into [`settings::entries`]): Table 1's, and each number
    /// beyond it that acts on this car.
    Parameter(usize),
}

/// One variable of the FMU.
#[derive(Clone, Debug, PartialEq)]
pub struct Var {
    /// Its name, as the command line's CSV columns and parameters are named.
    pub name: String,
    /// What it is.
    pub kind: Kind,
    /// Its SI unit.
    pub unit: &'static str,
    /// One line saying what it is.
    pub description: String,
}

fn derivative_unit(unit: &'static str, order: usize) -> &'static str {
    match (unit, order) {
        ("m", 0) => "m",
        ("m", 1) => "m/s",
        ("m", _) => "m/s2",
        (_, 0) => "rad",
        (_, 1) => "rad/s",
        _ => "rad/s2",
    }
}

/// The settings of `vehicle` an FMU offers as parameters, from the settings table: every Table 1
/// parameter, and each number beyond it that acts on this car and has a value (a stop's
/// stiffness and clearances, a rebound coefficient given, a control's gains and weights).
pub fn parameters(vehicle: &Vehicle) -> Vec<(usize, &'static Entry)> {
    settings::entries()
        .iter()
        .enumerate()
        .filter(|(_, e)| matches!(e.setting.kind, SettingKind::Number(_)))
        .filter(|(_, e)| matches!(e.in_force(vehicle), Some(Value::Number(_))))
        .filter(|(_, e)| e.setting.section == Section::Paper || e.needs(vehicle).is_none())
        .collect()
}

/// A unit as ASCII, as Modelica importers expect (`N.s/m`, `kg.m2`); empty for a pure number.
pub fn ascii_unit(unit: &str) -> &'static str {
    match unit {
        "kg·m²" => "kg.m2",
        "N·s/m" => "N.s/m",
        "s⁴/m²" => "s4/m2",
        "1/m²" => "1/m2",
        "1/N²" => "1/N2",
        "kg" => "kg",
        "m" => "m",
        "N/m" => "N/m",
        _ => "",
    }
}

/// Every variable of an FMU of `vehicle`, in value-reference order: the four road heights, the
/// 14 coordinates, their rates and second rates, the two weighted seat accelerations, the tyre
/// loads and forces, and the car's [`parameters`].
pub fn variables(vehicle: &Vehicle) -> Vec<Var> {
    let mut out = Vec::new();
    for w in 0..N_WHEELS {
        out.push(Var {
            name: format!("r_{}", w + 1),
            kind: Kind::Road(w),
            unit: "m",
            description: format!("road height under wheel {}, upwards", w + 1),
        });
    }
    type Group = (fn(Coordinate) -> Kind, &'static str, usize, &'static str);
    let groups: [Group; 3] = [
        (Kind::Displacement, "", 0, "from static equilibrium"),
        (Kind::Velocity, "_dot", 1, "rate"),
        (Kind::Acceleration, "_ddot", 2, "second rate"),
    ];
    for (kind, suffix, order, what) in groups {
        for q in Coordinate::ALL {
            let base = if q.name().starts_with("theta") {
                "rad"
            } else {
                "m"
            };
            out.push(Var {
                name: format!("{}{suffix}", q.name()),
                kind: kind(q),
                unit: derivative_unit(base, order),
                description: format!("{} ({what})", q.name()),
            });
        }
    }
    for (axis, (name, weighting)) in [("a_wz", "W_k"), ("a_wy", "W_d")].iter().enumerate() {
        out.push(Var {
            name: name.to_string(),
            kind: Kind::Weighted(axis),
            unit: "m/s2",
            description: format!("seat acceleration weighted by ISO 2631-1 {weighting}"),
        });
    }
    for w in 0..N_WHEELS {
        out.push(Var {
            name: format!("tyre_load_w{}", w + 1),
            kind: Kind::TyreLoad(w),
            unit: "N",
            description: format!(
                "dynamic load of tyre {}: its change from the static load",
                w + 1
            ),
        });
    }
    for w in 0..N_WHEELS {
        out.push(Var {
            name: format!("tyre_force_w{}", w + 1),
            kind: Kind::TyreForce(w),
            unit: "N",
            description: format!("whole force of tyre {} on the road", w + 1),
        });
    }
    for (i, entry) in parameters(vehicle) {
        out.push(Var {
            name: entry.name.clone(),
            kind: Kind::Parameter(i),
            unit: ascii_unit(entry.setting.unit),
            description: entry.setting.doc.to_string(),
        });
    }
    out
}

/// The start value of a parameter: the setting in force on `vehicle`.
pub fn start_value(vehicle: &Vehicle, entry: usize) -> f64 {
    match settings::entries()[entry].in_force(vehicle) {
        Some(Value::Number(x)) => x,
        _ => f64::NAN,
    }
}

/// The FNV-1a hash of a text.
fn fnv1a(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The FMU's GUID (FMI 3.0's instantiation token), from the car it carries, the FMI version
/// (1 for 2.0, 3 for 3.0: their value references differ) and fullcar's version: the same car
/// from the same tool in the same version, the same GUID.
pub fn guid(car_toml: &str, fmi_version: u8) -> String {
    let tagged = format!(
        "fullcar {} fmi {fmi_version}\n{car_toml}",
        env!("CARGO_PKG_VERSION")
    );
    let (a, b) = (fnv1a(&tagged), fnv1a(&format!("fullcar {tagged}")));
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

/// XML's escapes for an attribute's value.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

/// The SI base-unit exponents of a unit name, for the unit definitions: (kg, m, s, rad).
fn base_unit(unit: &str) -> (i32, i32, i32, i32) {
    match unit {
        "m" => (0, 1, 0, 0),
        "m/s" => (0, 1, -1, 0),
        "m/s2" => (0, 1, -2, 0),
        "rad" => (0, 0, 0, 1),
        "rad/s" => (0, 0, -1, 1),
        "rad/s2" => (0, 0, -2, 1),
        "N" => (1, 1, -2, 0),
        "kg" => (1, 0, 0, 0),
        "kg.m2" => (1, 2, 0, 0),
        "N/m" => (1, 0, -2, 0),
        "N.s/m" => (1, 0, -1, 0),
        "s4/m2" => (0, -2, 4, 0),
        "1/m2" => (0, -2, 0, 0),
        "1/N2" => (-2, -2, 4, 0),
        "s" => (0, 0, 1, 0),
        _ => (0, 0, 0, 0),
    }
}

/// The `<UnitDefinitions>` of `units`, each with its SI base-unit exponents.
fn unit_definitions(x: &mut String, units: &[&str]) {
    let _ = writeln!(x, "  <UnitDefinitions>");
    for unit in units {
        let (kg, m, s, rad) = base_unit(unit);
        let mut base = String::new();
        for (name, e) in [("kg", kg), ("m", m), ("s", s), ("rad", rad)] {
            if e != 0 {
                let _ = write!(base, r#" {name}="{e}""#);
            }
        }
        let _ = writeln!(
            x,
            r#"    <Unit name="{}"><BaseUnit{base}/></Unit>"#,
            escape(unit)
        );
    }
    let _ = writeln!(x, "  </UnitDefinitions>");
}

/// The indices of the outputs among `variables`.
fn output_indices(variables: &[Var]) -> impl Iterator<Item = usize> + '_ {
    variables
        .iter()
        .enumerate()
        .filter(|(_, v)| !matches!(v.kind, Kind::Road(_) | Kind::Parameter(_)))
        .map(|(k, _)| k)
}

/// The model description of an FMU carrying `vehicle` (whose TOML is `car_toml`, in the
/// archive's resources): FMI 2.0 co-simulation, the parameters' start values the car's.
/// It holds no date: the same car gives the same file.
pub fn model_description(vehicle: &Vehicle, car_toml: &str) -> String {
    let variables = variables(vehicle);
    let mut units: Vec<&str> = variables
        .iter()
        .map(|v| v.unit)
        .filter(|u| !u.is_empty())
        .collect();
    units.sort_unstable();
    units.dedup();
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="fullcar" guid="{}" description="{}" author="the fullcar developers" version="{}" generationTool="fullcar {}" variableNamingConvention="flat" numberOfEventIndicators="0">"#,
        guid(car_toml, 2),
        escape(&format!(
            "14-DOF full car with a passenger seat ({}): exact first-order-hold steps for a road linear over each communication step",
            describe(vehicle)
        )),
        env!("CARGO_PKG_VERSION"),
        env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="false" canSerializeFMUstate="false" providesDirectionalDerivative="false"/>"#
    );
    unit_definitions(&mut x, &units);
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="0" stopTime="6.25" stepSize="0.001"/>"#
    );
    let _ = writeln!(x, "  <ModelVariables>");
    for (k, v) in variables.iter().enumerate() {
        let (causality, variability, initial, start) = match v.kind {
            Kind::Road(_) => ("input", "continuous", None, Some(0.0)),
            Kind::Parameter(i) => (
                "parameter",
                "fixed",
                Some("exact"),
                Some(start_value(vehicle, i)),
            ),
            _ => ("output", "continuous", Some("calculated"), None),
        };
        let _ = write!(
            x,
            r#"    <ScalarVariable name="{}" valueReference="{k}" description="{}" causality="{causality}" variability="{variability}""#,
            escape(&v.name),
            escape(&v.description)
        );
        if let Some(initial) = initial {
            let _ = write!(x, r#" initial="{initial}""#);
        }
        let _ = write!(x, "><Real");
        if !v.unit.is_empty() {
            let _ = write!(x, r#" unit="{}""#, escape(v.unit));
        }
        if let Some(start) = start {
            let _ = write!(x, r#" start="{start:?}""#);
        }
        let _ = writeln!(x, "/></ScalarVariable>");
    }
    let _ = writeln!(x, "  </ModelVariables>");
    let _ = writeln!(x, "  <ModelStructure>");
    let outputs: Vec<usize> = output_indices(&variables).map(|k| k + 1).collect();
    let _ = writeln!(x, "    <Outputs>");
    for index in &outputs {
        let _ = writeln!(
            x,
            r#"      <Unknown index="{index}"{}/>"#,
            dependencies(variables[index - 1].kind)
        );
    }
    let _ = writeln!(x, "    </Outputs>");
    let _ = writeln!(x, "    <InitialUnknowns>");
    for index in &outputs {
        let _ = writeln!(x, r#"      <Unknown index="{index}"/>"#);
    }
    let _ = writeln!(x, "    </InitialUnknowns>");
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}

/// FMI 3.0's value reference of the independent variable, time.
pub const TIME_REFERENCE: u32 = 0;

/// FMI 3.0's value reference of the rate of road height `w` (an input whose `derivative` is
/// `r_w`).
pub fn rate_reference(wheel: usize) -> u32 {
    1000 + wheel as u32
}

/// FMI 3.0's value reference of the variable at `index` of [`variables`].
pub fn reference3(index: usize) -> u32 {
    index as u32 + 1
}

/// The model description for FMI 3.0 co-simulation: the same variables (value references
/// shifted by one, time at 0), and the road's rates as inputs whose `derivative` is their
/// height, held until set again.
pub fn model_description_3(vehicle: &Vehicle, car_toml: &str) -> String {
    let variables = variables(vehicle);
    let mut units: Vec<&str> = variables
        .iter()
        .map(|v| v.unit)
        .filter(|u| !u.is_empty())
        .collect();
    units.push("s");
    units.sort_unstable();
    units.dedup();
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="fullcar" instantiationToken="{}" description="{}" author="the fullcar developers" version="{}" generationTool="fullcar {}" variableNamingConvention="structured">"#,
        guid(car_toml, 3),
        escape(&format!(
            "14-DOF full car with a passenger seat ({}): exact first-order-hold steps for a road linear over each communication step",
            describe(vehicle)
        )),
        env!("CARGO_PKG_VERSION"),
        env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="false" canSerializeFMUState="false" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" hasEventMode="false" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false"/>"#
    );
    unit_definitions(&mut x, &units);
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="0" stopTime="6.25" stepSize="0.001"/>"#
    );
    let _ = writeln!(x, "  <ModelVariables>");
    let _ = writeln!(
        x,
        r#"    <Float64 name="time" valueReference="{TIME_REFERENCE}" causality="independent" variability="continuous" description="time" unit="s"/>"#
    );
    for (k, v) in variables.iter().enumerate() {
        let vr = reference3(k);
        let name = escape(&v.name);
        let description = escape(&v.description);
        let unit = if v.unit.is_empty() {
            String::new()
        } else {
            format!(r#" unit="{}""#, escape(v.unit))
        };
        match v.kind {
            Kind::Road(w) => {
                let _ = writeln!(
                    x,
                    r#"    <Float64 name="{name}" valueReference="{vr}" description="{description}" causality="input" variability="continuous"{unit} start="0"/>"#
                );
                let _ = writeln!(
                    x,
                    r#"    <Float64 name="der({name})" valueReference="{}" description="rate of the road height under wheel {}: the road is linear over each step at this rate" causality="input" variability="continuous" unit="m/s" derivative="{vr}" start="0"/>"#,
                    rate_reference(w),
                    w + 1
                );
            }
            Kind::Parameter(i) => {
                let start = start_value(vehicle, i);
                let _ = writeln!(
                    x,
                    r#"    <Float64 name="{name}" valueReference="{vr}" description="{description}" causality="parameter" variability="fixed"{unit} start="{start:?}"/>"#
                );
            }
            _ => {
                let _ = writeln!(
                    x,
                    r#"    <Float64 name="{name}" valueReference="{vr}" description="{description}" causality="output" variability="continuous"{unit}/>"#
                );
            }
        }
    }
    let _ = writeln!(x, "  </ModelVariables>");
    let _ = writeln!(x, "  <ModelStructure>");
    let outputs: Vec<u32> = output_indices(&variables).map(reference3).collect();
    for (index, vr) in output_indices(&variables).zip(&outputs) {
        let _ = writeln!(
            x,
            r#"    <Output valueReference="{vr}"{}/>"#,
            dependencies(variables[index].kind)
        );
    }
    for vr in &outputs {
        let _ = writeln!(x, r#"    <InitialUnknown valueReference="{vr}"/>"#);
    }
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}

/// An output's direct dependence on the inputs, as the model structure declares it: the
/// coordinates and their rates are states, so they depend on no input directly (`""`); the
/// others (accelerations, tyre loads and forces, the weighted accelerations) may depend on the
/// road heights through the tyres or an active suspension's feedback, so the attribute is left
/// out, which the standard reads as "on every input".
fn dependencies(kind: Kind) -> &'static str {
    match kind {
        Kind::Displacement(_) | Kind::Velocity(_) => r#" dependencies="""#,
        _ => "",
    }
}

/// The car's model in a few words, for the description.
fn describe(vehicle: &Vehicle) -> String {
    vehicle.nonlinear.describe()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_has_every_variable_once() {
        let v = variables(&Vehicle::default());
        assert_eq!(
            v.len(),
            4 + 3 * 14 + 2 + 8 + fullcar::model::PARAMETERS.len() + 4,
            "Table 1 and the stops' stiffnesses (their clearances need a stop)"
        );
        let mut names: Vec<&str> = v.iter().map(|v| v.name.as_str()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), v.len());
    }

    #[test]
    fn the_guid_follows_the_car() {
        assert_eq!(guid("a = 1", 2), guid("a = 1", 2));
        assert_ne!(guid("a = 1", 2), guid("a = 2", 2));
        assert_ne!(
            guid("a = 1", 2),
            guid("a = 1", 3),
            "the versions' references differ"
        );
        assert_eq!(guid("x", 2).len(), 38);
    }
}
