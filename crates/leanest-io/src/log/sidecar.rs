//! A CSV log's metadata, in a sidecar file beside it: `EST.csv` gets
//! `EST.csv.json`, one flat JSON object of the same keys and values a
//! Parquet log carries in its footer ([`Metadata`]), in the same order.
//!
//! CSV has no place for metadata of its own, and a comment row would break
//! every other reader of the file; a sidecar leaves the CSV as it was.
//! [`read_metadata`] gives the metadata of either format.

use std::fs::File;
use std::path::{Path, PathBuf};

use parquet::file::reader::{FileReader, SerializedFileReader};
use serde::de::{Deserializer, MapAccess, Visitor};

use super::error::LogError;
use super::metadata::Metadata;
use super::parquet_write::parquet_error;
use super::write::LogFormat;

/// The sidecar of the CSV log `path`: the same path with `.json` appended.
pub fn sidecar_path(path: impl AsRef<Path>) -> PathBuf {
    let mut s = path.as_ref().as_os_str().to_owned();
    s.push(".json");
    PathBuf::from(s)
}

/// `metadata` as a JSON object, one key per line, in insertion order.
pub(crate) fn to_json(metadata: &Metadata) -> String {
    let mut out = String::from("{");
    for (i, (k, v)) in metadata.iter().enumerate() {
        // serde_json escapes a string the way JSON wants; a &str always serialises.
        let key = serde_json::to_string(k).unwrap_or_default();
        let value = serde_json::to_string(v).unwrap_or_default();
        out.push_str(if i == 0 { "\n  " } else { ",\n  " });
        out.push_str(&key);
        out.push_str(": ");
        out.push_str(&value);
    }
    out.push_str("\n}\n");
    out
}

/// Write `metadata` to the sidecar of the CSV log `csv`.
pub(crate) fn write_sidecar(csv: &Path, metadata: &Metadata) -> Result<(), LogError> {
    let path = sidecar_path(csv);
    std::fs::write(&path, to_json(metadata)).map_err(|error| LogError::Io {
        file: path.display().to_string(),
        action: "write",
        error,
    })
}

/// Visits a JSON object of strings into [`Metadata`], keeping the order
/// (serde_json's own map would sort the keys).
struct Entries;

impl<'de> Visitor<'de> for Entries {
    type Value = Metadata;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a JSON object whose values are all strings")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Metadata, A::Error> {
        let mut m = Metadata::new();
        while let Some((k, v)) = map.next_entry::<String, String>()? {
            m.insert(k, v);
        }
        Ok(m)
    }
}

/// Parse the text of a sidecar named `file` (in errors).
pub(crate) fn from_json(file: &str, text: &str) -> Result<Metadata, LogError> {
    let mut de = serde_json::Deserializer::from_str(text);
    de.deserialize_map(Entries)
        .and_then(|m| de.end().map(|()| m))
        .map_err(|e| LogError::Sidecar {
            file: file.to_string(),
            line: e.line() as u64,
            message: e.to_string(),
        })
}

/// The metadata of the log `path`: a Parquet file's footer, or a CSV's
/// sidecar (`None` when it has none).
pub fn read_metadata(path: impl AsRef<Path>) -> Result<Option<Metadata>, LogError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    match LogFormat::of_path(path) {
        LogFormat::Parquet => {
            let f = File::open(path).map_err(|error| LogError::Io {
                file: file.clone(),
                action: "open",
                error,
            })?;
            let reader = SerializedFileReader::new(f).map_err(|e| parquet_error(&file, &e))?;
            let mut m = Metadata::new();
            for kv in reader
                .metadata()
                .file_metadata()
                .key_value_metadata()
                .into_iter()
                .flatten()
            {
                m.insert(kv.key.clone(), kv.value.clone().unwrap_or_default());
            }
            Ok(Some(m))
        }
        LogFormat::Csv => {
            let side = sidecar_path(path);
            match std::fs::read_to_string(&side) {
                Ok(text) => from_json(&side.display().to_string(), &text).map(Some),
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
                Err(error) => Err(LogError::Io {
                    file: side.display().to_string(),
                    action: "read",
                    error,
                }),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_round_trips_in_order_with_escapes() {
        let m = Metadata::new()
            .with("leanest.version", "0.1.0")
            .with("b", "quote \" and\nnewline")
            .with("a", "");
        let back = from_json("x.json", &to_json(&m)).unwrap();
        assert_eq!(back, m);
    }

    #[test]
    fn a_non_string_value_is_an_error_naming_the_file_and_line() {
        let e = from_json("est.csv.json", "{\n  \"a\": \"1\",\n  \"b\": 2\n}").unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("est.csv.json") && text.contains('3'),
            "{text}"
        );
        assert!(from_json("x", "{} trailing").is_err());
    }

    #[test]
    fn the_sidecar_path_appends_json() {
        assert_eq!(
            sidecar_path("out/est.csv"),
            PathBuf::from("out/est.csv.json")
        );
    }
}
