//! The Parquet side of [`LogReader`](super::LogReader): one row group at a
//! time is decoded into column buffers and served row by row, so memory is
//! bounded by the largest row group, not the file.
//!
//! Accepted: a flat schema of DOUBLE, FLOAT, INT32 or INT64 columns,
//! required or optional (null is "no sample", as is NaN). The logs
//! [`LogWriter`](super::LogWriter) writes are of this form; so are most
//! exports of numeric tables from pandas, polars or DuckDB.

use std::fs::File;

use parquet::basic::Type as PhysicalType;
use parquet::column::reader::{ColumnReader, ColumnReaderImpl};
use parquet::data_type::DataType;
use parquet::file::reader::{FileReader, SerializedFileReader};

use super::error::LogError;
use super::parquet_write::parquet_error;

/// Rows of a Parquet log, one row group in memory at a time.
pub(crate) struct ParquetSource {
    file: String,
    reader: SerializedFileReader<File>,
    next_group: usize,
    /// Current row group, one buffer per file column (NaN: null).
    group: Vec<Vec<f64>>,
    pos: usize,
    /// Per file column: may hold nulls (has definition levels).
    optional: Vec<bool>,
}

impl ParquetSource {
    /// Read the footer and check the schema; returns the column names.
    pub(crate) fn open(f: File, file: &str) -> Result<(Self, Vec<String>), LogError> {
        let reader = SerializedFileReader::new(f).map_err(|e| parquet_error(file, &e))?;
        let schema = reader.metadata().file_metadata().schema_descr_ptr();
        let mut header = Vec::with_capacity(schema.num_columns());
        let mut optional = Vec::with_capacity(schema.num_columns());
        for col in schema.columns() {
            let name = col.path().string();
            let flat = col.max_rep_level() == 0 && col.path().parts().len() == 1;
            let numeric = matches!(
                col.physical_type(),
                PhysicalType::DOUBLE
                    | PhysicalType::FLOAT
                    | PhysicalType::INT32
                    | PhysicalType::INT64
            );
            if !flat || !numeric {
                let what = if flat {
                    format!("of type {}", col.physical_type())
                } else {
                    "nested or repeated".to_string()
                };
                return Err(LogError::Parquet {
                    file: file.to_string(),
                    message: format!(
                        "column `{name}` is {what}; a log needs flat numeric columns \
                         (DOUBLE, FLOAT, INT32 or INT64): drop or convert it first"
                    ),
                });
            }
            header.push(name);
            optional.push(col.max_def_level() > 0);
        }
        let source = Self {
            file: file.to_string(),
            reader,
            next_group: 0,
            group: Vec::new(),
            pos: 0,
            optional,
        };
        Ok((source, header))
    }

    /// Next row into `out` (one value per file column); `Ok(false)` at end.
    pub(crate) fn next(&mut self, out: &mut Vec<f64>) -> Result<bool, LogError> {
        while self.group.first().is_none_or(|c| self.pos >= c.len()) {
            if self.next_group >= self.reader.num_row_groups() {
                return Ok(false);
            }
            self.load_group(self.next_group)?;
            self.next_group += 1;
        }
        out.clear();
        out.extend(self.group.iter().map(|c| c[self.pos]));
        self.pos += 1;
        Ok(true)
    }

    fn load_group(&mut self, i: usize) -> Result<(), LogError> {
        let file = self.file.clone();
        let err = |e: parquet::errors::ParquetError| parquet_error(&file, &e);
        let group = self.reader.get_row_group(i).map_err(err)?;
        let rows = usize::try_from(group.metadata().num_rows()).unwrap_or(0);
        let columns = group.num_columns();
        let mut buffers = Vec::with_capacity(columns);
        for j in 0..columns {
            let mut out = Vec::with_capacity(rows);
            let opt = self.optional.get(j).copied().unwrap_or(true);
            match group.get_column_reader(j).map_err(err)? {
                ColumnReader::DoubleColumnReader(mut r) => {
                    read_column(&mut r, opt, rows, &mut out, |v| v)
                }
                ColumnReader::FloatColumnReader(mut r) => {
                    read_column(&mut r, opt, rows, &mut out, f64::from)
                }
                ColumnReader::Int32ColumnReader(mut r) => {
                    read_column(&mut r, opt, rows, &mut out, f64::from)
                }
                // Integers beyond 2^53 round to the nearest double: a log
                // column is a measurement, not an identifier.
                ColumnReader::Int64ColumnReader(mut r) => {
                    read_column(&mut r, opt, rows, &mut out, |v| v as f64)
                }
                _ => Err(parquet::errors::ParquetError::General(format!(
                    "column {} is not numeric",
                    j + 1
                ))),
            }
            .map_err(err)?;
            if out.len() != rows {
                return Err(LogError::Parquet {
                    file: self.file.clone(),
                    message: format!(
                        "row group {}: column {} has {} values for {rows} rows",
                        i + 1,
                        j + 1,
                        out.len()
                    ),
                });
            }
            buffers.push(out);
        }
        self.group = buffers;
        self.pos = 0;
        Ok(())
    }
}

/// Decode `rows` records of one column chunk into `out`, nulls as NaN.
fn read_column<T: DataType>(
    r: &mut ColumnReaderImpl<T>,
    optional: bool,
    rows: usize,
    out: &mut Vec<f64>,
    to_f64: impl Fn(T::T) -> f64,
) -> parquet::errors::Result<()>
where
    T::T: Copy,
{
    let mut values: Vec<T::T> = Vec::new();
    let mut defs: Vec<i16> = Vec::new();
    while out.len() < rows {
        values.clear();
        defs.clear();
        let want = rows - out.len();
        let (records, _, _) = if optional {
            r.read_records(want, Some(&mut defs), None, &mut values)?
        } else {
            r.read_records(want, None, None, &mut values)?
        };
        if records == 0 {
            break;
        }
        if optional {
            let mut it = values.iter();
            for &d in &defs {
                let v = if d > 0 {
                    it.next().copied().map(&to_f64)
                } else {
                    None
                };
                out.push(v.unwrap_or(f64::NAN));
            }
        } else {
            out.extend(values.iter().copied().map(&to_f64));
        }
    }
    Ok(())
}
