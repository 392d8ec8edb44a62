//! [`run_stream`]: a [`Pipeline`] from a log reader into a log writer, row
//! by row.

use std::io::{Read, Write};

use leanest_io::log::{LogReader, LogWriter, Metadata, Row};

use super::calibration::WindowReport;
use super::error::ImuError;
use super::method::EstimatorOptions;
use super::pipeline::{Pipeline, OUTPUT_COLUMNS};

/// What a run did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// Rows read.
    pub rows_in: u64,
    /// Estimate rows written.
    pub rows_out: u64,
    /// Rows flagged `saturated` (speed method past its sensitivity).
    pub saturated: u64,
    /// Rows flagged not `valid` (no usable information yet).
    pub invalid: u64,
    /// The calibration used.
    pub window: Option<WindowReport>,
}

/// Estimate roll over every row of `reader`, writing [`OUTPUT_COLUMNS`] rows
/// to `writer` (whose header must be those columns). `progress` gets the
/// rows read so far, every 4096 rows.
pub fn run_stream<R: Read, W: Write>(
    reader: &mut LogReader<R>,
    writer: &mut LogWriter<W>,
    opts: EstimatorOptions,
    progress: &mut dyn FnMut(u64),
) -> Result<RunSummary, ImuError> {
    debug_assert_eq!(writer.names(), OUTPUT_COLUMNS);
    let mut pipe = Pipeline::new(opts, reader.names(), reader.file())?;
    let mut row = Row::new();
    let (mut saturated, mut invalid) = (0u64, 0u64);
    let mut write = |r: &[f64; 12]| -> Result<(), ImuError> {
        invalid += u64::from(r[9] == 0.0);
        saturated += u64::from(r[10] == 1.0);
        writer.write_row(r)?;
        Ok(())
    };
    while reader.next_row(&mut row)? {
        pipe.push(row.t(), &row.values, &mut write)?;
        if reader.rows_read().is_multiple_of(4096) {
            progress(reader.rows_read());
        }
    }
    pipe.finish(&mut write)?;
    if let Some(w) = pipe.window() {
        // The footer is written at the flush, so what was chosen only once
        // the rows were seen still travels with them.
        writer.add_metadata(&Metadata::new().param("calibration_used", w));
    }
    writer.flush()?;
    Ok(RunSummary {
        rows_in: reader.rows_read(),
        rows_out: writer.rows_written(),
        saturated,
        invalid,
        window: pipe.window().cloned(),
    })
}
