//! Streaming reader: the header is parsed, mapped and validated once, then
//! rows come one at a time into a buffer the caller owns, so an estimator can
//! run over a log of any length in constant memory.
//!
//! Every cell is checked: an empty cell is "no sample" (NaN), text and
//! non-finite numbers are errors, `t` must be present and strictly increase.

use std::fs::File;
use std::io::{BufReader, Read};
use std::path::Path;

use super::error::LogError;
use super::lines::LineTracked;
use super::mapping::{ColumnMapping, OutputColumn};

/// One row of a log: the values in the reader's column order (NaN: no
/// sample), and where the row is in its file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Row {
    /// Values, one per column of [`LogReader::names`]; `values[0]` is `t`.
    pub values: Vec<f64>,
    /// 1-based data row.
    pub row: u64,
    /// Line in the file where the row starts.
    pub line: u64,
}

impl Row {
    /// An empty buffer for [`LogReader::next_row`].
    pub fn new() -> Self {
        Self::default()
    }

    /// Sample time, seconds (NaN before the first row is read).
    pub fn t(&self) -> f64 {
        self.values.first().copied().unwrap_or(f64::NAN)
    }

    /// Value of column `index` (see [`LogReader::index_of`]); NaN when out of
    /// range or when the row has no sample there.
    pub fn get(&self, index: usize) -> f64 {
        self.values.get(index).copied().unwrap_or(f64::NAN)
    }
}

/// Reads a canonical (or mapped foreign) CSV log row by row.
pub struct LogReader<R: Read> {
    file: String,
    csv: csv::Reader<LineTracked<R>>,
    record: csv::StringRecord,
    width: usize,
    header: Vec<String>,
    columns: Vec<OutputColumn>,
    names: Vec<String>,
    rows: u64,
    prev_t: f64,
}

impl LogReader<BufReader<File>> {
    /// Open `path` and read its header through `mapping`.
    pub fn open(path: impl AsRef<Path>, mapping: &ColumnMapping) -> Result<Self, LogError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let f = File::open(path).map_err(|error| LogError::Io {
            file: file.clone(),
            action: "open",
            error,
        })?;
        LogReader::new(BufReader::new(f), &file, mapping)
    }
}

impl<R: Read> LogReader<R> {
    /// Read and validate the header from `reader`; `file` names the input in
    /// every error.
    pub fn new(reader: R, file: &str, mapping: &ColumnMapping) -> Result<Self, LogError> {
        let mut csv = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .trim(csv::Trim::All)
            .from_reader(LineTracked::new(reader));
        let mut record = csv::StringRecord::new();
        let got = csv
            .read_record(&mut record)
            .map_err(|e| csv_error(file, &mut csv, &e))?;
        if !got {
            return Err(LogError::Empty {
                file: file.to_string(),
            });
        }
        let header: Vec<String> = record.iter().map(str::to_string).collect();
        for (i, name) in header.iter().enumerate() {
            if name.is_empty() {
                return Err(LogError::BlankColumnName {
                    file: file.to_string(),
                    position: i + 1,
                });
            }
            if let Some(j) = header[..i].iter().position(|h| h == name) {
                return Err(LogError::DuplicateColumn {
                    file: file.to_string(),
                    name: name.clone(),
                    first: j + 1,
                    second: i + 1,
                });
            }
        }
        let columns = mapping.resolve(&header, file)?;
        let names = columns.iter().map(|c| c.name.clone()).collect();
        Ok(Self {
            file: file.to_string(),
            csv,
            record,
            width: header.len(),
            header,
            columns,
            names,
            rows: 0,
            prev_t: f64::NAN,
        })
    }

    /// Name of the input, as used in errors.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// Column names of the log (after mapping), `t` first.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Position of column `name` in each row's values.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Data rows read so far.
    pub fn rows_read(&self) -> u64 {
        self.rows
    }

    /// Read the next row into `row` (its buffer is reused). `Ok(false)` at the
    /// end of the input; a file whose header is followed by no row at all is
    /// [`LogError::NoSamples`].
    pub fn next_row(&mut self, row: &mut Row) -> Result<bool, LogError> {
        let got = match self.csv.read_record(&mut self.record) {
            Ok(got) => got,
            Err(e) => return Err(csv_error(&self.file, &mut self.csv, &e)),
        };
        if !got {
            if self.rows == 0 {
                return Err(LogError::NoSamples {
                    file: self.file.clone(),
                });
            }
            return Ok(false);
        }
        self.rows += 1;
        let line = record_line(&mut self.csv, self.record.position());
        if self.record.len() != self.width {
            return Err(LogError::Ragged {
                file: self.file.clone(),
                row: self.rows,
                line,
                expected: self.width,
                found: self.record.len(),
            });
        }
        row.values.clear();
        row.row = self.rows;
        row.line = line;
        for col in &self.columns {
            let text = self.record.get(col.field).unwrap_or("");
            let value = self.parse_cell(text, col, line)?;
            row.values.push(value);
        }
        let t = row.values[0];
        if t.is_nan() {
            return Err(LogError::EmptyTime {
                file: self.file.clone(),
                row: self.rows,
                line,
            });
        }
        // `t` is not NaN here and `prev_t` is set from row 1 on, so `<=`
        // catches both equal and backward times.
        if self.rows > 1 && t <= self.prev_t {
            return Err(LogError::TimeNotIncreasing {
                file: self.file.clone(),
                row: self.rows,
                line,
                t,
                prev_row: self.rows - 1,
                prev_t: self.prev_t,
            });
        }
        self.prev_t = t;
        Ok(true)
    }

    fn parse_cell(&self, text: &str, col: &OutputColumn, line: u64) -> Result<f64, LogError> {
        if text.is_empty() {
            return Ok(f64::NAN);
        }
        let column = || self.header[col.field].clone();
        let raw: f64 = text.parse().map_err(|_| LogError::NotANumber {
            file: self.file.clone(),
            row: self.rows,
            line,
            column: column(),
            text: text.to_string(),
        })?;
        let value = col.source.as_ref().map_or(raw, |s| s.convert(raw));
        // Rust parses "NaN" and "inf"; both are refused, as is a finite
        // value that a unit conversion pushes out of range.
        if !value.is_finite() {
            return Err(LogError::NonFinite {
                file: self.file.clone(),
                row: self.rows,
                line,
                column: column(),
                text: text.to_string(),
            });
        }
        Ok(value)
    }
}

/// The file's line of a record at csv position `pos` (see [`LineTracked`]).
fn record_line<R: Read>(csv: &mut csv::Reader<LineTracked<R>>, pos: Option<&csv::Position>) -> u64 {
    pos.map_or(0, |p| csv.get_mut().line_at(p.byte()).unwrap_or(p.line()))
}

fn csv_error<R: Read>(
    file: &str,
    csv: &mut csv::Reader<LineTracked<R>>,
    e: &csv::Error,
) -> LogError {
    let line = e.position().map(|p| record_line(csv, Some(p)));
    // The parser's own message repeats its (miscounted) position; keep the
    // cause only.
    let message = match e.kind() {
        csv::ErrorKind::Utf8 { err, .. } => format!("invalid UTF-8 in field {}", err.field() + 1),
        csv::ErrorKind::Io(io) => io.to_string(),
        _ => e.to_string(),
    };
    LogError::Csv {
        file: file.to_string(),
        line,
        message,
    }
}
