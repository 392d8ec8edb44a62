//! Key-value metadata written into a Parquet log's footer: what the numbers
//! mean (units), where they came from (source file, software version) and
//! how they were made (the method and its parameters).
//!
//! Keys written by every Parquet log (see [`LogWriter`](super::LogWriter)):
//!
//! | key | value |
//! | --- | --- |
//! | `leanest.version` | version of the software that wrote the file |
//! | `leanest.unit.COLUMN` | SI unit of `COLUMN` ([`leanest_core::columns::quantity_of`]); absent when unknown |
//!
//! Keys a command adds through [`Metadata`]: `leanest.source` (input file),
//! `leanest.method`, `leanest.param.NAME` (one per method parameter), or any
//! key of its own. A CSV log file gets the same keys in a JSON sidecar
//! ([`sidecar_path`](super::sidecar_path)).

/// Key of the software version.
pub const KEY_VERSION: &str = "leanest.version";
/// Key of the input file a log was computed from.
pub const KEY_SOURCE: &str = "leanest.source";
/// Key of the estimation method.
pub const KEY_METHOD: &str = "leanest.method";
/// Prefix of a column's unit key: `leanest.unit.roll` = `rad`.
pub const UNIT_PREFIX: &str = "leanest.unit.";
/// Prefix of a method parameter key: `leanest.param.fc` = `0.15`.
pub const PARAM_PREFIX: &str = "leanest.param.";

/// An ordered list of key-value pairs; inserting a key again replaces its
/// value in place, so the order stays the order of first insertion.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Metadata {
    entries: Vec<(String, String)>,
}

impl Metadata {
    /// No entries.
    pub fn new() -> Self {
        Self::default()
    }

    /// Set `key` to `value` (replacing an earlier value).
    pub fn insert(&mut self, key: impl Into<String>, value: impl Into<String>) {
        let (key, value) = (key.into(), value.into());
        match self.entries.iter_mut().find(|(k, _)| *k == key) {
            Some(entry) => entry.1 = value,
            None => self.entries.push((key, value)),
        }
    }

    /// Builder form of [`Metadata::insert`].
    pub fn with(mut self, key: impl Into<String>, value: impl Into<String>) -> Self {
        self.insert(key, value);
        self
    }

    /// Record the input file (`leanest.source`).
    pub fn source(self, file: impl Into<String>) -> Self {
        self.with(KEY_SOURCE, file)
    }

    /// Record the method (`leanest.method`).
    pub fn method(self, name: impl Into<String>) -> Self {
        self.with(KEY_METHOD, name)
    }

    /// Record one method parameter (`leanest.param.NAME`).
    pub fn param(self, name: &str, value: impl ToString) -> Self {
        self.with(format!("{PARAM_PREFIX}{name}"), value.to_string())
    }

    /// Record every field of a serialisable parameter set, nested tables
    /// flattened with dots (`leanest.param.weights.roll` = `1`), so the whole
    /// set travels with the estimate without each command listing it.
    pub fn params_of<T: serde::Serialize>(mut self, value: &T) -> Self {
        fn walk(m: &mut Metadata, prefix: &str, v: &serde_json::Value) {
            match v {
                serde_json::Value::Object(map) => {
                    for (k, v) in map {
                        let key = if prefix.is_empty() {
                            k.clone()
                        } else {
                            format!("{prefix}.{k}")
                        };
                        walk(m, &key, v);
                    }
                }
                serde_json::Value::String(text) => {
                    m.insert(format!("{PARAM_PREFIX}{prefix}"), text.clone())
                }
                other => m.insert(format!("{PARAM_PREFIX}{prefix}"), other.to_string()),
            }
        }
        // A value serde_json cannot represent (a map with non-string keys)
        // is recorded as absent rather than failing the whole write.
        if let Ok(v) = serde_json::to_value(value) {
            walk(&mut self, "", &v);
        }
        self
    }

    /// Value of `key`, if set.
    pub fn get(&self, key: &str) -> Option<&str> {
        self.entries
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// Entries in insertion order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &str)> {
        self.entries.iter().map(|(k, v)| (k.as_str(), v.as_str()))
    }

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// True when there is no entry.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Copy every entry of `other` in, its values winning.
    pub fn extend(&mut self, other: &Metadata) {
        for (k, v) in other.iter() {
            self.insert(k, v);
        }
    }

    /// The entries every Parquet log carries: version and, for each column
    /// with a known quantity, its unit.
    pub(crate) fn standard<S: AsRef<str>>(names: &[S]) -> Self {
        let mut m = Metadata::new().with(KEY_VERSION, env!("CARGO_PKG_VERSION"));
        for name in names {
            let unit = leanest_core::columns::quantity_of(name.as_ref()).unit();
            if !unit.is_empty() {
                m.insert(format!("{UNIT_PREFIX}{}", name.as_ref()), unit);
            }
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn insert_replaces_in_place() {
        let m = Metadata::new().with("a", "1").with("b", "2").with("a", "3");
        let all: Vec<_> = m.iter().collect();
        assert_eq!(all, vec![("a", "3"), ("b", "2")]);
    }

    #[test]
    fn standard_has_units_of_known_columns_only() {
        let m = Metadata::standard(&["t", "roll", "my_thing"]);
        assert_eq!(m.get("leanest.unit.t"), Some("s"));
        assert_eq!(m.get("leanest.unit.roll"), Some("rad"));
        assert_eq!(m.get("leanest.unit.my_thing"), None);
        assert_eq!(m.get(KEY_VERSION), Some(env!("CARGO_PKG_VERSION")));
    }
}
