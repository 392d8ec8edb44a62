//! The Parquet side of [`LogWriter`](super::LogWriter): rows are buffered
//! column-wise and written as one row group every
//! [`PARQUET_ROW_GROUP_ROWS`] rows, so memory stays bounded however long the
//! log is; the footer (schema, key-value metadata) is written on finish.
//!
//! Schema: one DOUBLE column per log column, `t` REQUIRED, every other one
//! OPTIONAL with "no sample" (NaN in a [`Log`](super::Log)) written as null.
//! Null rather than NaN because that is what "no sample" means to pandas
//! (NaN either way), polars and DuckDB (null is skipped by `mean`, NaN
//! poisons it), and because it mirrors the empty CSV cell; since NaN means
//! nothing else in a log, the round trip is exact.

use std::fs::File;
use std::io::BufWriter;
use std::sync::Arc;

use parquet::basic::{Compression, Repetition, Type as PhysicalType};
use parquet::data_type::DoubleType;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

use super::error::LogError;
use super::metadata::Metadata;

/// Rows per Parquet row group: 64 Ki rows of 8-byte values keep the buffer
/// near 0.5 MiB per column while giving readers row groups large enough to
/// scan efficiently.
pub const PARQUET_ROW_GROUP_ROWS: usize = 65_536;

/// Streaming Parquet output of one log.
pub(crate) struct ParquetSink {
    file: String,
    writer: Option<SerializedFileWriter<BufWriter<File>>>,
    /// Pending rows, one buffer per column.
    columns: Vec<Vec<f64>>,
    group_rows: usize,
    metadata: Metadata,
}

impl ParquetSink {
    /// Start the file: magic bytes now, row groups as rows come.
    pub(crate) fn new<S: AsRef<str>>(
        out: BufWriter<File>,
        file: &str,
        names: &[S],
    ) -> Result<Self, LogError> {
        let fields = names
            .iter()
            .enumerate()
            .map(|(i, name)| {
                let repetition = if i == 0 {
                    Repetition::REQUIRED
                } else {
                    Repetition::OPTIONAL
                };
                Type::primitive_type_builder(name.as_ref(), PhysicalType::DOUBLE)
                    .with_repetition(repetition)
                    .build()
                    .map(Arc::new)
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| parquet_error(file, &e))?;
        let schema = Type::group_type_builder("leanest_log")
            .with_fields(fields)
            .build()
            .map_err(|e| parquet_error(file, &e))?;
        let props = WriterProperties::builder()
            .set_created_by(format!("leanest {}", env!("CARGO_PKG_VERSION")))
            .set_compression(Compression::SNAPPY)
            // Measured doubles rarely repeat: a dictionary would be built
            // and thrown away for every page.
            .set_dictionary_enabled(false)
            .build();
        let writer = SerializedFileWriter::new(out, Arc::new(schema), Arc::new(props))
            .map_err(|e| parquet_error(file, &e))?;
        Ok(Self {
            file: file.to_string(),
            writer: Some(writer),
            columns: vec![Vec::new(); names.len()],
            group_rows: PARQUET_ROW_GROUP_ROWS,
            metadata: Metadata::standard(names),
        })
    }

    /// Rows per row group from now on (at least 1).
    pub(crate) fn set_group_rows(&mut self, rows: usize) {
        self.group_rows = rows.max(1);
    }

    /// Add footer metadata (kept until the footer is written).
    pub(crate) fn metadata_mut(&mut self) -> &mut Metadata {
        &mut self.metadata
    }

    /// Buffer one already-validated row; write a row group when full.
    pub(crate) fn push(&mut self, values: &[f64]) -> Result<(), LogError> {
        if self.writer.is_none() {
            return Err(LogError::Parquet {
                file: self.file.clone(),
                message: "the file is already finished (footer written by flush); \
                          write every row before flushing a Parquet log"
                    .to_string(),
            });
        }
        for (col, &v) in self.columns.iter_mut().zip(values) {
            col.push(v);
        }
        if self.columns[0].len() >= self.group_rows {
            self.write_group()?;
        }
        Ok(())
    }

    fn write_group(&mut self) -> Result<(), LogError> {
        let file = self.file.clone();
        let err = |e: parquet::errors::ParquetError| parquet_error(&file, &e);
        let Some(writer) = self.writer.as_mut() else {
            return Ok(());
        };
        if self.columns[0].is_empty() {
            return Ok(());
        }
        let mut group = writer.next_row_group().map_err(err)?;
        let mut present = Vec::new();
        let mut levels = Vec::new();
        for (i, col) in self.columns.iter_mut().enumerate() {
            let Some(mut cw) = group.next_column().map_err(err)? else {
                break;
            };
            let typed = cw.typed::<DoubleType>();
            if i == 0 {
                typed.write_batch(col, None, None).map_err(err)?;
            } else {
                present.clear();
                levels.clear();
                for &v in col.iter() {
                    levels.push(i16::from(!v.is_nan()));
                    if !v.is_nan() {
                        present.push(v);
                    }
                }
                typed
                    .write_batch(&present, Some(&levels), None)
                    .map_err(err)?;
            }
            cw.close().map_err(err)?;
            col.clear();
        }
        group.close().map_err(err)?;
        Ok(())
    }

    /// Write pending rows and the footer. Idempotent: later calls do nothing.
    pub(crate) fn finish(&mut self) -> Result<(), LogError> {
        if self.writer.is_none() {
            return Ok(());
        }
        self.write_group()?;
        let Some(mut writer) = self.writer.take() else {
            return Ok(());
        };
        for (k, v) in self.metadata.iter() {
            writer.append_key_value_metadata(KeyValue::new(k.to_string(), v.to_string()));
        }
        writer.close().map_err(|e| parquet_error(&self.file, &e))?;
        Ok(())
    }
}

pub(crate) fn parquet_error(file: &str, e: &parquet::errors::ParquetError) -> LogError {
    LogError::Parquet {
        file: file.to_string(),
        message: e.to_string(),
    }
}
