//! Streaming writer for canonical logs.
//!
//! Floats are written with Rust's shortest round-trip formatting, so writing
//! and reading back gives the same bits; NaN ("no sample") is an empty cell.
//! The writer refuses what the reader would refuse (non-increasing time,
//! infinities), so every file it writes reads back.

use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use super::error::LogError;

/// Writes a canonical CSV log row by row.
pub struct LogWriter<W: Write> {
    file: String,
    csv: csv::Writer<W>,
    names: Vec<String>,
    rows: u64,
    prev_t: f64,
    cell: String,
}

impl LogWriter<BufWriter<File>> {
    /// Create (truncate) `path` and write the header.
    pub fn create<S: AsRef<str>>(path: impl AsRef<Path>, names: &[S]) -> Result<Self, LogError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let f = File::create(path).map_err(|error| LogError::Io {
            file: file.clone(),
            action: "create",
            error,
        })?;
        Self::with_name(BufWriter::new(f), &file, names)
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
            csv,
            names: names.iter().map(|s| s.to_string()).collect(),
            rows: 0,
            prev_t: f64::NAN,
            cell: String::with_capacity(32),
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
        for &v in values {
            self.cell.clear();
            format_value(&mut self.cell, v);
            self.csv
                .write_field(&self.cell)
                .map_err(|e| csv_error(&self.file, &e))?;
        }
        self.csv
            .write_record(None::<&[u8]>)
            .map_err(|e| csv_error(&self.file, &e))?;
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

    /// Flush buffered output to the destination.
    pub fn flush(&mut self) -> Result<(), LogError> {
        self.csv.flush().map_err(|error| LogError::Io {
            file: self.file.clone(),
            action: "write",
            error,
        })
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
