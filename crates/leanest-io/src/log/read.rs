//! Streaming reader: the header is parsed, mapped and validated once, then
//! rows come one at a time into a buffer the caller owns, so an estimator can
//! run over a log of any length in constant memory.
//!
//! Every cell is checked: an empty cell is "no sample" (NaN), text and
//! non-finite numbers are errors, `t` must be present and strictly increase.
//!
//! [`LogReader::open`] reads Parquet instead when the path ends in
//! `.parquet` (see [`super::parquet_read`]); the same mapping and checks
//! apply, and a row's `line` is then `row + 1`, as for a log in memory.

use std::fs::File;
use std::io::{BufReader, Read};
use std::path::Path;

use super::error::LogError;
use super::lines::LineTracked;
use super::mapping::{ColumnMapping, OutputColumn};
use super::parquet_read::ParquetSource;
use super::write::LogFormat;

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

enum Source<R: Read> {
    Csv {
        csv: csv::Reader<LineTracked<R>>,
        record: csv::StringRecord,
        width: usize,
    },
    // Only `open` makes one, on a file of its own: not generic.
    Parquet {
        source: Box<ParquetSource>,
        raw: Vec<f64>,
    },
}

/// Reads a canonical (or mapped foreign) log row by row: CSV from any
/// reader, or Parquet from a `.parquet` file through [`LogReader::open`].
pub struct LogReader<R: Read> {
    file: String,
    src: Source<R>,
    header: Vec<String>,
    columns: Vec<OutputColumn>,
    names: Vec<String>,
    rows: u64,
    prev_t: f64,
}

impl LogReader<BufReader<File>> {
    /// Open `path` and read its header through `mapping`; Parquet when
    /// `path` ends in `.parquet` ([`LogFormat::of_path`]), CSV otherwise.
    pub fn open(path: impl AsRef<Path>, mapping: &ColumnMapping) -> Result<Self, LogError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let f = File::open(path).map_err(|error| LogError::Io {
            file: file.clone(),
            action: "open",
            error,
        })?;
        if LogFormat::of_path(path) == LogFormat::Parquet {
            let (source, header) = ParquetSource::open(f, &file)?;
            let src = Source::Parquet {
                source: Box::new(source),
                raw: Vec::with_capacity(header.len()),
            };
            return Self::with_header(src, header, &file, mapping);
        }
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
        let width = header.len();
        let src = Source::Csv { csv, record, width };
        Self::with_header(src, header, file, mapping)
    }

    /// Check the header's names and resolve the mapping over them.
    fn with_header(
        src: Source<R>,
        header: Vec<String>,
        file: &str,
        mapping: &ColumnMapping,
    ) -> Result<Self, LogError> {
        if header.is_empty() {
            return Err(LogError::Empty {
                file: file.to_string(),
            });
        }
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
            src,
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
        let got = match &mut self.src {
            Source::Csv { csv, record, .. } => match csv.read_record(record) {
                Ok(got) => got,
                Err(e) => return Err(csv_error(&self.file, csv, &e)),
            },
            Source::Parquet { source, raw } => source.next(raw)?,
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
        row.values.clear();
        row.row = self.rows;
        let line = match &mut self.src {
            Source::Csv { csv, record, width } => {
                let line = record_line(csv, record.position());
                if record.len() != *width {
                    return Err(LogError::Ragged {
                        file: self.file.clone(),
                        row: self.rows,
                        line,
                        expected: *width,
                        found: record.len(),
                    });
                }
                for col in &self.columns {
                    let text = record.get(col.field).unwrap_or("");
                    let value = parse_cell(&self.file, &self.header, self.rows, text, col, line)?;
                    row.values.push(value);
                }
                line
            }
            Source::Parquet { raw, .. } => {
                let line = self.rows + 1;
                for col in &self.columns {
                    let raw = raw.get(col.field).copied().unwrap_or(f64::NAN);
                    let value =
                        convert_number(&self.file, &self.header, self.rows, raw, col, line)?;
                    row.values.push(value);
                }
                line
            }
        };
        row.line = line;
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
}

/// A CSV cell: empty is "no sample" (NaN), text is an error, the number
/// goes through the column's conversion.
fn parse_cell(
    file: &str,
    header: &[String],
    row: u64,
    text: &str,
    col: &OutputColumn,
    line: u64,
) -> Result<f64, LogError> {
    if text.is_empty() {
        return Ok(f64::NAN);
    }
    let raw: f64 = text.parse().map_err(|_| LogError::NotANumber {
        file: file.to_string(),
        row,
        line,
        column: header[col.field].clone(),
        text: text.to_string(),
    })?;
    convert_checked(file, header, row, raw, col, line, text)
}

/// A number read from a binary file: NaN (or null) is "no sample".
fn convert_number(
    file: &str,
    header: &[String],
    row: u64,
    raw: f64,
    col: &OutputColumn,
    line: u64,
) -> Result<f64, LogError> {
    if raw.is_nan() {
        return Ok(f64::NAN);
    }
    convert_checked(file, header, row, raw, col, line, &raw.to_string())
}

fn convert_checked(
    file: &str,
    header: &[String],
    row: u64,
    raw: f64,
    col: &OutputColumn,
    line: u64,
    text: &str,
) -> Result<f64, LogError> {
    let value = col.source.as_ref().map_or(raw, |s| s.convert(raw));
    // Rust parses "NaN" and "inf"; both are refused, as is a finite
    // value that a unit conversion pushes out of range.
    if !value.is_finite() {
        return Err(LogError::NonFinite {
            file: file.to_string(),
            row,
            line,
            column: header[col.field].clone(),
            text: text.to_string(),
        });
    }
    Ok(value)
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
