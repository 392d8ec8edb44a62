//! A foreign CSV held as text cells, with columns found by name and parsed
//! into numbers on demand (each parse error names file, line and column).

use super::PresetError;
use std::path::Path;

/// A CSV file as header names and text rows.
#[derive(Debug, Clone)]
pub(crate) struct Table {
    /// File name, for errors.
    pub file: String,
    /// Lines of the file before the header row (a preamble cut off).
    line0: u64,
    headers: Vec<String>,
    rows: Vec<csv::StringRecord>,
}

/// `"Acceleration x (m/s^2)"` -> `"acceleration x"`: column names compared
/// without case, surrounding blanks and a trailing unit in brackets, so the
/// headers of different app versions (`locationSpeed` / `locationSpeed(m/s)`)
/// match one spelling.
pub(crate) fn key(name: &str) -> String {
    let s = name.trim().trim_start_matches('\u{feff}');
    let s = match s.rfind('(') {
        Some(i) if s.ends_with(')') && i > 0 => &s[..i],
        _ => s,
    };
    s.trim().to_ascii_lowercase()
}

impl Table {
    /// Parse `bytes` (a whole CSV file with one header row). A `sep` of
    /// `None` sniffs comma, semicolon or tab from the header line.
    pub fn parse(file: &str, bytes: &[u8], sep: Option<u8>) -> Result<Self, PresetError> {
        Self::parse_at(file, bytes, sep, 0)
    }

    /// [`Table::parse`] of the part of a file after its first `line0` lines
    /// (a preamble), line numbers in errors counted in the whole file.
    pub fn parse_at(
        file: &str,
        bytes: &[u8],
        sep: Option<u8>,
        line0: u64,
    ) -> Result<Self, PresetError> {
        let sep = sep.unwrap_or_else(|| sniff(bytes));
        let mut rd = csv::ReaderBuilder::new()
            .delimiter(sep)
            .flexible(true)
            .has_headers(true)
            .from_reader(bytes);
        let err = |e: csv::Error| PresetError::Csv {
            file: file.to_string(),
            line: line0 + e.position().map_or(1, |p| p.line()),
            message: e.to_string(),
        };
        let headers = rd
            .headers()
            .map_err(err)?
            .iter()
            .map(str::to_string)
            .collect::<Vec<_>>();
        let mut rows = Vec::new();
        for r in rd.records() {
            rows.push(r.map_err(err)?);
        }
        Ok(Self {
            file: file.to_string(),
            line0,
            headers,
            rows,
        })
    }

    /// Read and parse the file at `path`.
    pub fn read(path: &Path, sep: Option<u8>) -> Result<Self, PresetError> {
        let file = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|error| PresetError::Io {
            file: file.clone(),
            error,
        })?;
        Self::parse(&file, &bytes, sep)
    }

    /// Text of column `col` at data row `row`, trimmed ("" when missing).
    pub fn cell(&self, row: usize, col: usize) -> &str {
        self.rows
            .get(row)
            .and_then(|r| r.get(col))
            .map_or("", str::trim)
    }

    /// Drop the first `n` data rows (rows of a header block that come
    /// after the names: units, sources).
    pub fn skip_rows(&mut self, n: usize) {
        self.rows.drain(..n.min(self.rows.len()));
    }

    /// Number of columns in the header.
    pub fn width(&self) -> usize {
        self.headers.len()
    }

    /// Number of data rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Index of the column whose [`key`] is `name`'s.
    pub fn find(&self, name: &str) -> Option<usize> {
        let k = key(name);
        self.headers.iter().position(|h| key(h) == k)
    }

    /// Index of the column whose key starts with `prefix` (phyphox spells
    /// the same column slightly differently across experiments).
    pub fn find_prefix(&self, prefix: &str) -> Option<usize> {
        let k = key(prefix);
        self.headers.iter().position(|h| key(h).starts_with(&k))
    }

    /// Header text of column `col`.
    pub fn header(&self, col: usize) -> &str {
        self.headers.get(col).map_or("?", String::as_str)
    }

    /// Column `col` at data row `row` as a number: `None` for a blank or
    /// missing cell, an error for text that is not a number.
    pub fn number(&self, row: usize, col: usize) -> Result<Option<f64>, PresetError> {
        let cell = self.rows[row].get(col).map_or("", str::trim);
        if cell.is_empty() {
            return Ok(None);
        }
        match cell.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(Some(v)),
            Ok(v) if v.is_nan() => Ok(None),
            _ => Err(PresetError::Number {
                file: self.file.clone(),
                line: self.line0
                    + self.rows[row]
                        .position()
                        .map_or(row as u64 + 2, |p| p.line()),
                column: self.header(col).to_string(),
                text: cell.to_string(),
            }),
        }
    }

    /// Every row where column `time` and all of `cols` hold numbers, as
    /// `(time, values)`; rows blank in `time` are skipped (no new sample of
    /// that sensor), rows with `time` but a blank value are skipped too.
    pub fn samples(&self, time: usize, cols: &[usize]) -> Result<Sampled, PresetError> {
        let mut out = Sampled::default();
        'rows: for i in 0..self.len() {
            let Some(t) = self.number(i, time)? else {
                continue;
            };
            let mut v = Vec::with_capacity(cols.len());
            for &c in cols {
                match self.number(i, c)? {
                    Some(x) => v.push(x),
                    None => continue 'rows,
                }
            }
            out.row.push(i);
            out.t.push(t);
            out.v.push(v);
        }
        Ok(out)
    }
}

/// Samples of one sensor: data row index, time, values.
#[derive(Debug, Clone, Default)]
pub(crate) struct Sampled {
    /// Data row each sample came from.
    pub row: Vec<usize>,
    /// Sample times in the sensor's own clock.
    pub t: Vec<f64>,
    /// Values, one Vec per sample.
    pub v: Vec<Vec<f64>>,
}

fn sniff(bytes: &[u8]) -> u8 {
    let line = bytes.split(|&b| b == b'\n').next().unwrap_or_default();
    let count = |c: u8| line.iter().filter(|&&b| b == c).count();
    [b',', b';', b'\t']
        .into_iter()
        .max_by_key(|&c| count(c))
        .unwrap_or(b',')
}
