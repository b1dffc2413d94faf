//! Road files: a TOML file naming a road and its settings, and the CSV of a measured profile.

use std::path::Path;

use super::ConfigError;
use crate::road::{ProfileSamples, RoadSpec};

/// Reads a TOML road file: `type = "bump"` and the road's settings (`height = 0.08`).
pub fn read_road_file(path: &Path) -> Result<RoadSpec, ConfigError> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let table: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| ConfigError::Malformed {
            origin: origin.clone(),
            line: e
                .span()
                .map_or(1, |span| text[..span.start].matches('\n').count() + 1),
            message: e.message().trim().replace('\n', " "),
        })?;
    let name = match table.get("type") {
        Some(toml::Value::String(name)) => name.clone(),
        _ => {
            return Err(ConfigError::NotANumber {
                origin,
                key: "type".into(),
                found: "no road name (type = \"bump\", \"iso8608\", …)".into(),
            });
        }
    };
    let mut spec = RoadSpec::new(&name).map_err(|e| ConfigError::Road {
        origin: origin.clone(),
        message: e.to_string(),
    })?;
    for (key, value) in table.iter().filter(|(k, _)| *k != "type") {
        let text = match value {
            toml::Value::String(s) => s.clone(),
            toml::Value::Float(x) => x.to_string(),
            toml::Value::Integer(i) => i.to_string(),
            other => {
                return Err(ConfigError::NotANumber {
                    origin,
                    key: key.clone(),
                    found: format!("{} {}", other.type_str(), other),
                });
            }
        };
        spec.settings.push((key.clone(), text));
    }
    Ok(spec)
}

/// Reads a measured profile: a CSV with a header and three columns, distance (m), right track
/// height (m), left track height (m). Errors name the file and line.
pub fn read_profile_csv(path: &Path) -> Result<ProfileSamples, ConfigError> {
    let origin = path.display().to_string();
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| ConfigError::Road {
            origin: origin.clone(),
            message: e.to_string(),
        })?;
    let (mut distance, mut right, mut left) = (Vec::new(), Vec::new(), Vec::new());
    for (row, record) in reader.records().enumerate() {
        let line = row + 2;
        let record = record.map_err(|e| ConfigError::Road {
            origin: origin.clone(),
            message: format!("line {line}: {e}"),
        })?;
        if record.len() != 3 {
            return Err(ConfigError::Road {
                origin,
                message: format!(
                    "line {line}: expected 3 columns (distance, right, left), found {}",
                    record.len()
                ),
            });
        }
        let mut values = [0.0; 3];
        for (value, field) in values.iter_mut().zip(record.iter()) {
            *value = field.parse().map_err(|_| ConfigError::Road {
                origin: origin.clone(),
                message: format!("line {line}: `{field}` is not a number"),
            })?;
        }
        distance.push(values[0]);
        right.push(values[1]);
        left.push(values[2]);
    }
    Ok((distance, right, left))
}
