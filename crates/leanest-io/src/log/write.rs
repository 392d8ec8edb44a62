//! Streaming writer for canonical logs.
//!
//! Floats are written with Rust's shortest round-trip formatting, so writing
//! and reading back gives the same bits; NaN ("no sample") is an empty cell.
//! The writer refuses what the reader would refuse (non-increasing time,
//! infinities), so every file it writes reads back.
//!
//! [`LogWriter::create`] writes Parquet instead when the path ends in
//! `.parquet` (see [`super::parquet_write`] for the schema), with
//! [`Metadata`] in its footer. A CSV made by [`LogWriter::create`] gets the
//! same metadata in a sidecar `PATH.json` ([`super::sidecar`]), written on
//! [`LogWriter::flush`].

use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use super::error::LogError;
use super::metadata::Metadata;
use super::parquet_write::ParquetSink;
use super::sidecar::write_sidecar;

/// The on-disk format of a log, chosen by the file's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogFormat {
    /// Comma-separated text, one header row (any extension but `.parquet`).
    Csv,
    /// Apache Parquet, one DOUBLE column per log column (`.parquet`).
    Parquet,
}

impl LogFormat {
    /// Parquet for a path ending in `.parquet` (any case), CSV otherwise.
    pub fn of_path(path: impl AsRef<Path>) -> Self {
        let parquet = path
            .as_ref()
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("parquet"));
        if parquet {
            LogFormat::Parquet
        } else {
            LogFormat::Csv
        }
    }
}

enum Sink<W: Write> {
    // Boxed: csv's writer carries its buffer state inline (~350 bytes).
    Csv(Box<csv::Writer<W>>),
    // Parquet only ever goes to a file of our own (`create`), so the sink is
    // not generic: keeps `W` free of the `Send` bound the parquet crate needs.
    Parquet(Box<ParquetSink>),
}

/// Writes a canonical log row by row: CSV to any writer, or Parquet to a file
/// made by [`LogWriter::create`] with a `.parquet` path.
///
/// A Parquet file is complete only once its footer is written, by
/// [`LogWriter::flush`] (or, errors then unseen, when the writer is
/// dropped): flush once, after the last row.
pub struct LogWriter<W: Write> {
    file: String,
    sink: Sink<W>,
    names: Vec<String>,
    rows: u64,
    prev_t: f64,
    cell: String,
    /// A CSV file's path and the metadata for its sidecar (none for a CSV
    /// written to a stream, which has no path to put a sidecar beside).
    sidecar: Option<(PathBuf, Metadata)>,
}

impl LogWriter<BufWriter<File>> {
    /// Create (truncate) `path` and write the header; Parquet when `path`
    /// ends in `.parquet` ([`LogFormat::of_path`]), CSV otherwise.
    pub fn create<S: AsRef<str>>(path: impl AsRef<Path>, names: &[S]) -> Result<Self, LogError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let format = LogFormat::of_path(path);
        if format == LogFormat::Parquet {
            let refs: Vec<&str> = names.iter().map(AsRef::as_ref).collect();
            // Check before creating, so a bad header leaves no file behind.
            check_names(&file, &refs)?;
        }
        let f = File::create(path).map_err(|error| LogError::Io {
            file: file.clone(),
            action: "create",
            error,
        })?;
        match format {
            LogFormat::Csv => {
                let mut w = Self::with_name(BufWriter::new(f), &file, names)?;
                w.sidecar = Some((path.to_path_buf(), Metadata::standard(names)));
                Ok(w)
            }
            LogFormat::Parquet => {
                let sink = ParquetSink::new(BufWriter::new(f), &file, names)?;
                Ok(Self {
                    file,
                    sink: Sink::Parquet(Box::new(sink)),
                    names: names.iter().map(|s| s.as_ref().to_string()).collect(),
                    rows: 0,
                    prev_t: f64::NAN,
                    cell: String::new(),
                    sidecar: None,
                })
            }
        }
    }
}

impl<W: Write> LogWriter<W> {
    /// Write the header `names` (first `t`, no duplicates) to `writer`.
    pub fn new<S: AsRef<str>>(writer: W, names: &[S]) -> Result<Self, LogError> {
        Self::with_name(writer, "output", names)
    }

    /// As [`LogWriter::new`], naming the destination `file` in errors.
    pub fn with_name<S: AsRef<str>>(writer: W, file: &str, names: &[S]) -> Result<Self, LogError> {
        let names: Vec<&str> = names.iter().map(AsRef::as_ref).collect();
        check_names(file, &names)?;
        let mut csv = csv::WriterBuilder::new().from_writer(writer);
        csv.write_record(&names).map_err(|e| csv_error(file, &e))?;
        Ok(Self {
            file: file.to_string(),
            sink: Sink::Csv(Box::new(csv)),
            names: names.iter().map(|s| s.to_string()).collect(),
            rows: 0,
            prev_t: f64::NAN,
            cell: String::with_capacity(32),
            sidecar: None,
        })
    }

    /// Write one row, `values[0]` being `t`. NaN cells are written empty.
    pub fn write_row(&mut self, values: &[f64]) -> Result<(), LogError> {
        let row = self.rows + 1;
        let line = row + 1;
        if values.len() != self.names.len() {
            return Err(LogError::LengthMismatch {
                file: self.file.clone(),
                column: format!("row {row}"),
                expected: self.names.len(),
                found: values.len(),
            });
        }
        check_time(&self.file, row, values[0], self.prev_t)?;
        for (&v, name) in values.iter().zip(&self.names) {
            if v.is_infinite() {
                return Err(LogError::NonFinite {
                    file: self.file.clone(),
                    row,
                    line,
                    column: name.clone(),
                    text: v.to_string(),
                });
            }
        }
        match &mut self.sink {
            Sink::Csv(csv) => {
                for &v in values {
                    self.cell.clear();
                    format_value(&mut self.cell, v);
                    csv.write_field(&self.cell)
                        .map_err(|e| csv_error(&self.file, &e))?;
                }
                csv.write_record(None::<&[u8]>)
                    .map_err(|e| csv_error(&self.file, &e))?;
            }
            Sink::Parquet(p) => p.push(values)?,
        }
        self.rows = row;
        self.prev_t = values[0];
        Ok(())
    }

    /// Column names, as in the header.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Rows written so far.
    pub fn rows_written(&self) -> u64 {
        self.rows
    }

    /// The format being written.
    pub fn format(&self) -> LogFormat {
        match self.sink {
            Sink::Csv(_) => LogFormat::Csv,
            Sink::Parquet(_) => LogFormat::Parquet,
        }
    }

    /// Add one key-value pair to the file's metadata (Parquet footer, or
    /// the sidecar of a CSV file; a CSV stream has no place for it and
    /// ignores it). See [`Metadata`] for the conventional keys.
    pub fn with_metadata(mut self, key: impl Into<String>, value: impl Into<String>) -> Self {
        self.add_metadata(&Metadata::new().with(key, value));
        self
    }

    /// Add every entry of `metadata` (later values of a key win).
    pub fn add_metadata(&mut self, metadata: &Metadata) {
        if let Sink::Parquet(p) = &mut self.sink {
            p.metadata_mut().extend(metadata);
        }
        if let Some((_, m)) = &mut self.sidecar {
            m.extend(metadata);
        }
    }

    /// Rows per Parquet row group from now on (default
    /// [`PARQUET_ROW_GROUP_ROWS`](super::PARQUET_ROW_GROUP_ROWS); no effect on
    /// CSV). Memory held is about `rows * columns * 8` bytes.
    pub fn set_row_group_rows(&mut self, rows: usize) {
        if let Sink::Parquet(p) = &mut self.sink {
            p.set_group_rows(rows);
        }
    }

    /// Flush buffered output to the destination. For Parquet this writes the
    /// last row group and the footer, which ends the file: a row written
    /// after it is an error. A CSV file's sidecar is (re)written each time.
    pub fn flush(&mut self) -> Result<(), LogError> {
        match &mut self.sink {
            Sink::Csv(csv) => {
                csv.flush().map_err(|error| LogError::Io {
                    file: self.file.clone(),
                    action: "write",
                    error,
                })?;
                match &self.sidecar {
                    Some((path, m)) => write_sidecar(path, m),
                    None => Ok(()),
                }
            }
            Sink::Parquet(p) => p.finish(),
        }
    }
}

impl<W: Write> Drop for LogWriter<W> {
    fn drop(&mut self) {
        // A Parquet file without its footer is unreadable: finish it even
        // when the caller forgot to flush (an error here has nowhere to go;
        // `flush` is the way to see it).
        if let Sink::Parquet(p) = &mut self.sink {
            let _ = p.finish();
        }
    }
}

/// Write `v` with the shortest digits that parse back to the same bits: plain
/// decimals in [1e-5, 1e16), scientific outside (both forms are Rust's
/// shortest round-trip), nothing for NaN.
pub fn format_value(out: &mut String, v: f64) {
    if v.is_nan() {
        return;
    }
    let a = v.abs();
    // Writing to a String cannot fail.
    let _ = if a == 0.0 || (1e-5..1e16).contains(&a) {
        write!(out, "{v}")
    } else {
        write!(out, "{v:e}")
    };
}

/// Header rules shared with in-memory logs: not empty, `t` first, unique,
/// no blank names.
pub(crate) fn check_names(file: &str, names: &[&str]) -> Result<(), LogError> {
    if names.first() != Some(&leanest_core::columns::T) {
        return Err(LogError::MissingTime {
            file: file.to_string(),
            columns: names.iter().map(|s| s.to_string()).collect(),
        });
    }
    for (i, name) in names.iter().enumerate() {
        if name.trim().is_empty() {
            return Err(LogError::BlankColumnName {
                file: file.to_string(),
                position: i + 1,
            });
        }
        if let Some(j) = names[..i].iter().position(|h| h == name) {
            return Err(LogError::DuplicateColumn {
                file: file.to_string(),
                name: name.to_string(),
                first: j + 1,
                second: i + 1,
            });
        }
    }
    Ok(())
}

/// Time rules shared with in-memory logs: finite, strictly after `prev`
/// (NaN `prev`: first row).
pub(crate) fn check_time(file: &str, row: u64, t: f64, prev: f64) -> Result<(), LogError> {
    let line = row + 1;
    if t.is_nan() {
        return Err(LogError::EmptyTime {
            file: file.to_string(),
            row,
            line,
        });
    }
    if t.is_infinite() {
        return Err(LogError::NonFinite {
            file: file.to_string(),
            row,
            line,
            column: leanest_core::columns::T.to_string(),
            text: t.to_string(),
        });
    }
    if !prev.is_nan() && t <= prev {
        return Err(LogError::TimeNotIncreasing {
            file: file.to_string(),
            row,
            line,
            t,
            prev_row: row - 1,
            prev_t: prev,
        });
    }
    Ok(())
}

fn csv_error(file: &str, e: &csv::Error) -> LogError {
    LogError::Csv {
        file: file.to_string(),
        line: None,
        message: e.to_string(),
    }
}
