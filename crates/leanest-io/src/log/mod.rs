//! The canonical log: a CSV with one header row and one row per sample (see
//! DESIGN.md, "The canonical log", and [`leanest_core::columns`]).
//!
//! Time `t` (seconds) comes first and strictly increases, not necessarily
//! uniformly. Columns are optional; an empty cell means "no sample at this
//! row" and is held as NaN, the only way NaN appears in a [`Log`]. Foreign
//! logs come in through a [`ColumnMapping`] with unit conversion.
//!
//! [`Log`] holds a whole file in memory, column-major; [`LogReader`] and
//! [`LogWriter`] stream row by row for constant-memory estimators.
//!
//! A path ending in `.parquet` is read and written as Apache Parquet instead
//! of CSV ([`LogFormat`]), with units, version and the method's parameters
//! in the footer's key-value metadata ([`Metadata`]); a CSV file gets the
//! same keys in a sidecar `PATH.json` ([`sidecar_path`], [`read_metadata`]).

mod error;
mod lines;
mod mapping;
mod mapping_toml;
mod metadata;
mod parquet_read;
mod parquet_write;
mod read;
mod sidecar;
mod summary;
pub mod units;
mod write;

use std::io::{Read, Write};
use std::path::Path;

pub use error::{LogError, MappingError};
pub use mapping::{ColumnMapping, ColumnSource};
pub use metadata::{Metadata, KEY_METHOD, KEY_SOURCE, KEY_VERSION, PARAM_PREFIX, UNIT_PREFIX};
pub use parquet_write::PARQUET_ROW_GROUP_ROWS;
pub use read::{LogReader, Row};
pub use sidecar::{read_metadata, sidecar_path};
pub use summary::{ColumnSummary, LogSummary};
pub use write::{format_value, LogFormat, LogWriter};

/// A whole log in memory, column-major.
///
/// Invariants (held by every constructor): `names[0] == "t"`, names unique
/// and non-blank, every column as long as `t`, `t` finite and strictly
/// increasing, other values finite or NaN (no sample).
#[derive(Debug, Clone, PartialEq)]
pub struct Log {
    source: String,
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
}

impl Log {
    /// A log with only its time column; `source` names it in errors.
    pub fn new(source: &str, t: Vec<f64>) -> Result<Self, LogError> {
        let mut prev = f64::NAN;
        for (i, &ti) in t.iter().enumerate() {
            write::check_time(source, i as u64 + 1, ti, prev)?;
            prev = ti;
        }
        Ok(Self {
            source: source.to_string(),
            names: vec![leanest_core::columns::T.to_string()],
            columns: vec![t],
        })
    }

    /// Build from names and columns (`names[0]` must be `t`), checking every
    /// invariant.
    pub fn from_columns(
        source: &str,
        names: Vec<String>,
        columns: Vec<Vec<f64>>,
    ) -> Result<Self, LogError> {
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        write::check_names(source, &refs)?;
        if names.len() != columns.len() {
            return Err(LogError::LengthMismatch {
                file: source.to_string(),
                column: "(list of columns)".to_string(),
                expected: names.len(),
                found: columns.len(),
            });
        }
        let mut cols = columns.into_iter();
        let t = cols.next().unwrap_or_default();
        let mut log = Log::new(source, t)?;
        for (name, values) in names.into_iter().skip(1).zip(cols) {
            log.push_column(&name, values)?;
        }
        Ok(log)
    }

    /// Read the file at `path` through `mapping`.
    pub fn read_path(path: impl AsRef<Path>, mapping: &ColumnMapping) -> Result<Self, LogError> {
        Self::collect(LogReader::open(path, mapping)?)
    }

    /// Read a log from `reader`; `source` names it in errors.
    pub fn from_reader(
        reader: impl Read,
        source: &str,
        mapping: &ColumnMapping,
    ) -> Result<Self, LogError> {
        Self::collect(LogReader::new(reader, source, mapping)?)
    }

    fn collect<R: Read>(mut reader: LogReader<R>) -> Result<Self, LogError> {
        let names = reader.names().to_vec();
        let mut columns = vec![Vec::new(); names.len()];
        let mut row = Row::new();
        while reader.next_row(&mut row)? {
            for (col, &v) in columns.iter_mut().zip(&row.values) {
                col.push(v);
            }
        }
        Ok(Self {
            source: reader.file().to_string(),
            names,
            columns,
        })
    }

    /// Where the log came from (file name), as used in errors.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Column names, `t` first.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// All columns, in the order of [`Log::names`].
    pub fn columns(&self) -> &[Vec<f64>] {
        &self.columns
    }

    /// Sample times, seconds.
    pub fn t(&self) -> &[f64] {
        &self.columns[0]
    }

    /// The times to line this log up with another by: the input log's own
    /// clock [`T_LOG`](leanest_core::columns::T_LOG) when the log carries
    /// it (an estimate whose `t` counts from its first fix), else `t`.
    ///
    /// `t_log` is used only when every value is finite and strictly
    /// increasing, as `t` is checked to be on reading; otherwise `t`.
    pub fn time_axis(&self) -> &[f64] {
        self.column(leanest_core::columns::T_LOG)
            .filter(|c| c.iter().all(|x| x.is_finite()) && c.windows(2).all(|w| w[1] > w[0]))
            .unwrap_or_else(|| self.t())
    }

    /// Column `name`, if present (NaN: no sample at that row).
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
    }

    /// True when the log has column `name`.
    pub fn has(&self, name: &str) -> bool {
        self.names.iter().any(|n| n == name)
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.columns[0].len()
    }

    /// True when the log has no rows (only possible for a log built in
    /// memory; a file needs at least one).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Last time minus first time, seconds (0 for fewer than two rows).
    pub fn duration(&self) -> f64 {
        match (self.t().first(), self.t().last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }

    /// Add a column; it must be as long as `t`, have a new non-blank name,
    /// and hold finite values or NaN (no sample).
    pub fn push_column(&mut self, name: &str, values: Vec<f64>) -> Result<(), LogError> {
        let file = || self.source.clone();
        if name.trim().is_empty() {
            return Err(LogError::BlankColumnName {
                file: file(),
                position: self.names.len() + 1,
            });
        }
        if let Some(j) = self.names.iter().position(|n| n == name) {
            return Err(LogError::DuplicateColumn {
                file: file(),
                name: name.to_string(),
                first: j + 1,
                second: self.names.len() + 1,
            });
        }
        if values.len() != self.len() {
            return Err(LogError::LengthMismatch {
                file: file(),
                column: name.to_string(),
                expected: self.len(),
                found: values.len(),
            });
        }
        if let Some(i) = values.iter().position(|v| v.is_infinite()) {
            return Err(LogError::NonFinite {
                file: file(),
                row: i as u64 + 1,
                line: i as u64 + 2,
                column: name.to_string(),
                text: values[i].to_string(),
            });
        }
        self.names.push(name.to_string());
        self.columns.push(values);
        Ok(())
    }

    /// Write the log as CSV to `writer`.
    pub fn write_to(&self, writer: impl Write) -> Result<(), LogError> {
        let mut w = LogWriter::with_name(writer, &self.source, &self.names)?;
        self.write_rows(&mut w)
    }

    /// Write the log to the file `path` (created or truncated): Parquet when
    /// it ends in `.parquet`, CSV with a metadata sidecar otherwise; either
    /// records [`Log::source`] as `leanest.source`.
    pub fn write_path(&self, path: impl AsRef<Path>) -> Result<(), LogError> {
        self.write_path_with(path, &Metadata::new())
    }

    /// As [`Log::write_path`], adding `metadata` (method, parameters...) to
    /// a Parquet file's footer or a CSV's sidecar; its keys win over the
    /// defaults.
    pub fn write_path_with(
        &self,
        path: impl AsRef<Path>,
        metadata: &Metadata,
    ) -> Result<(), LogError> {
        let mut w = LogWriter::create(path, &self.names)?;
        w.add_metadata(&Metadata::new().source(self.source.as_str()));
        w.add_metadata(metadata);
        self.write_rows(&mut w)
    }

    fn write_rows<W: Write>(&self, w: &mut LogWriter<W>) -> Result<(), LogError> {
        let mut row = vec![0.0; self.names.len()];
        for i in 0..self.len() {
            for (cell, col) in row.iter_mut().zip(&self.columns) {
                *cell = col[i];
            }
            w.write_row(&row)?;
        }
        w.flush()
    }

    /// Per-column sample counts, rates and ranges (for `leanest info`).
    pub fn summary(&self) -> LogSummary {
        LogSummary::of(self)
    }
}
