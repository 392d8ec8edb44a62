//! The TOML form of a [`ColumnMapping`]:
//!
//! ```toml
//! [columns]
//! t = { from = "time", unit = "ms" }
//! acc_y = { from = "ay", unit = "g", scale = -1.0 }
//! roll_ref = "phi"            # short form: rename only, already SI
//! gyro_x = { unit = "deg/s" } # `from` defaults to the target's own name
//! ```
//!
//! Unknown sections and keys are refused so a typo (`units =`) does not
//! silently leave a column unconverted.

use std::path::Path;

use super::error::MappingError;
use super::mapping::{ColumnMapping, ColumnSource};

impl ColumnMapping {
    /// Read a mapping file (see the module docs for the format).
    pub fn from_toml_path(path: impl AsRef<Path>) -> Result<Self, MappingError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|error| MappingError::Io {
            file: file.clone(),
            error,
        })?;
        Self::from_toml_str(&text, &file)
    }

    /// Parse a mapping from TOML text; `file` names it in errors.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self, MappingError> {
        let table: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| MappingError::Toml {
                file: file.to_string(),
                message: e.message().to_string(),
            })?;
        let schema = |key: &str, message: &str| MappingError::Schema {
            file: file.to_string(),
            key: key.to_string(),
            message: message.to_string(),
        };
        if let Some(key) = table.keys().find(|k| *k != "columns") {
            return Err(schema(
                key,
                "unknown section; a mapping file has only `[columns]`",
            ));
        }
        let mut mapping = ColumnMapping::identity();
        let Some(columns) = table.get("columns") else {
            return Ok(mapping);
        };
        let columns = columns
            .as_table()
            .ok_or_else(|| schema("columns", "must be a table `[columns]`"))?;
        for (target, value) in columns {
            let key = format!("columns.{target}");
            let source = match value {
                toml::Value::String(from) => ColumnSource::new(target, from, "1", 1.0, 0.0)?,
                toml::Value::Table(t) => {
                    if let Some(k) = t
                        .keys()
                        .find(|k| !matches!(k.as_str(), "from" | "unit" | "scale" | "offset"))
                    {
                        return Err(schema(
                            &format!("{key}.{k}"),
                            "unknown key; use from, unit, scale, offset",
                        ));
                    }
                    let text = |name: &str| -> Result<Option<&str>, MappingError> {
                        match t.get(name) {
                            None => Ok(None),
                            Some(toml::Value::String(s)) => Ok(Some(s.as_str())),
                            Some(_) => Err(schema(&format!("{key}.{name}"), "must be a string")),
                        }
                    };
                    let number = |name: &str, default: f64| -> Result<f64, MappingError> {
                        match t.get(name) {
                            None => Ok(default),
                            Some(toml::Value::Float(x)) => Ok(*x),
                            Some(toml::Value::Integer(i)) => Ok(*i as f64),
                            Some(_) => Err(schema(&format!("{key}.{name}"), "must be a number")),
                        }
                    };
                    // `from` defaults to the target: convert a column in place.
                    let from = text("from")?.unwrap_or(target);
                    let unit = text("unit")?.unwrap_or("1");
                    ColumnSource::new(
                        target,
                        from,
                        unit,
                        number("scale", 1.0)?,
                        number("offset", 0.0)?,
                    )?
                }
                _ => {
                    return Err(schema(
                        &key,
                        "must be a source column name or a table { from, unit, scale, offset }",
                    ))
                }
            };
            mapping.add(target, source)?;
        }
        Ok(mapping)
    }
}
