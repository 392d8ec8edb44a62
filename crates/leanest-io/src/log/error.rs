//! Everything that can be wrong with a log or a column mapping, each error
//! saying what was wrong, where (file, data row, line, column) and what to do.
//!
//! Rows are counted from 1 at the first data row; lines are the file's own
//! line numbers (the header is line 1), so `row 3, line 4` is the third
//! sample of a file with one header line. For logs built in memory, the line
//! is the one the row would have once written (`row + 1`).

use thiserror::Error;

/// An error reading, building or writing a canonical log.
#[derive(Debug, Error)]
pub enum LogError {
    /// The file could not be opened, created, read or written.
    #[error("{file}: cannot {action}: {error}")]
    Io {
        /// File (or stream) name.
        file: String,
        /// What was being attempted ("open", "create", "write").
        action: &'static str,
        /// The operating system's error.
        #[source]
        error: std::io::Error,
    },

    /// The Parquet library rejected the file or the data (not a Parquet
    /// file, a column that is not a number, a truncated file...).
    #[error("{file}: Parquet: {message}")]
    Parquet {
        /// File name.
        file: String,
        /// What was wrong.
        message: String,
    },

    /// A CSV log's metadata sidecar (`EST.csv.json`) is not a JSON object of strings.
    #[error("{file}, line {line}: not a metadata sidecar: {message}")]
    Sidecar {
        /// Sidecar file name.
        file: String,
        /// Line where the JSON parser stopped.
        line: u64,
        /// The parser's message.
        message: String,
    },

    /// The csv parser rejected the input (for instance invalid UTF-8).
    #[error("{file}{}: not a readable CSV: {message}", line.map_or(String::new(), |l| format!(", line {l}")))]
    Csv {
        /// File name.
        file: String,
        /// Line where the parser stopped, when it knows.
        line: Option<u64>,
        /// The parser's message.
        message: String,
    },

    /// The file has no header row at all.
    #[error("{file}: the file is empty; a log needs a header row naming its columns (first `t`, time in seconds) and at least one data row")]
    Empty {
        /// File name.
        file: String,
    },

    /// The file has a header but no data rows.
    #[error("{file}: no samples: the header is there but no data row follows it")]
    NoSamples {
        /// File name.
        file: String,
    },

    /// A header field is blank.
    #[error("{file}, header: field {position} has no name; name every column (pandas writes a blank index column unless `to_csv(index=False)`)")]
    BlankColumnName {
        /// File name.
        file: String,
        /// 1-based field position in the header.
        position: usize,
    },

    /// No time column after mapping.
    #[error("{file}: no `t` column (time in seconds); the columns are: {}; map one with `--map t=COLUMN:UNIT` (e.g. `t=time:ms`)", columns.join(", "))]
    MissingTime {
        /// File name.
        file: String,
        /// The columns the file (after mapping) has.
        columns: Vec<String>,
    },

    /// Two columns share a name.
    #[error("{file}: column `{name}` appears twice (fields {first} and {second}); every column name must be unique")]
    DuplicateColumn {
        /// File name.
        file: String,
        /// The repeated name.
        name: String,
        /// 1-based position of the first occurrence.
        first: usize,
        /// 1-based position of the second occurrence.
        second: usize,
    },

    /// A mapped source column is not in the file.
    #[error("{file}: the mapping asks for column `{from}` (to make `{target}`) but the file has no such column; its columns are: {}", available.join(", "))]
    UnknownSourceColumn {
        /// File name.
        file: String,
        /// Canonical name the mapping was to produce.
        target: String,
        /// Source column it named.
        from: String,
        /// The file's columns.
        available: Vec<String>,
    },

    /// A mapping target has the name of a column the file already has.
    #[error("{file}: the mapping makes `{target}` from `{from}`, but the file already has its own column `{target}`; map that one to another name too (e.g. `--map {target}_file={target}`)")]
    TargetShadowsColumn {
        /// File name.
        file: String,
        /// The clashing name.
        target: String,
        /// Source of the mapped column.
        from: String,
    },

    /// A row has the wrong number of fields.
    #[error("{file}, row {row} (line {line}): {found} fields where the header has {expected}; every row needs one field per column (leave a field empty for no sample)")]
    Ragged {
        /// File name.
        file: String,
        /// 1-based data row.
        row: u64,
        /// Line in the file.
        line: u64,
        /// Header width.
        expected: usize,
        /// Fields in this row.
        found: usize,
    },

    /// A cell holds text that is not a number.
    #[error("{file}, row {row} (line {line}), column `{column}`: `{text}` is not a number; write a decimal number, or leave the cell empty for no sample")]
    NotANumber {
        /// File name.
        file: String,
        /// 1-based data row.
        row: u64,
        /// Line in the file.
        line: u64,
        /// Column name (as in the file).
        column: String,
        /// The offending text.
        text: String,
    },

    /// A cell holds NaN or an infinity (or converts to one).
    #[error("{file}, row {row} (line {line}), column `{column}`: `{text}` is not a finite number; leave the cell empty for no sample")]
    NonFinite {
        /// File name.
        file: String,
        /// 1-based data row.
        row: u64,
        /// Line in the file.
        line: u64,
        /// Column name.
        column: String,
        /// The offending text (or value).
        text: String,
    },

    /// The time cell is empty.
    #[error("{file}, row {row} (line {line}): the time `t` is empty; every row needs a time")]
    EmptyTime {
        /// File name.
        file: String,
        /// 1-based data row.
        row: u64,
        /// Line in the file.
        line: u64,
    },

    /// Time does not strictly increase.
    #[error("{file}, row {row} (line {line}): time t = {t} s does not come after t = {prev_t} s of row {prev_row}; times must strictly increase (sort the rows, drop duplicates)")]
    TimeNotIncreasing {
        /// File name.
        file: String,
        /// 1-based data row of the offending time.
        row: u64,
        /// Its line in the file.
        line: u64,
        /// Its time, seconds.
        t: f64,
        /// 1-based data row of the previous time.
        prev_row: u64,
        /// The previous time, seconds.
        prev_t: f64,
    },

    /// A row passed to a writer, or a column pushed to a log, has the wrong
    /// length.
    #[error("{file}: column `{column}` has {found} values where the log has {expected}")]
    LengthMismatch {
        /// File (or log source) name.
        file: String,
        /// The column (or `row` for a writer row).
        column: String,
        /// Expected length.
        expected: usize,
        /// Actual length.
        found: usize,
    },
}

/// An error in a column mapping (TOML file or `--map` flag).
#[derive(Debug, Error)]
pub enum MappingError {
    /// The mapping file could not be read.
    #[error("{file}: cannot read the column mapping: {error}")]
    Io {
        /// File name.
        file: String,
        /// The operating system's error.
        #[source]
        error: std::io::Error,
    },

    /// The mapping file is not valid TOML.
    #[error("{file}: not valid TOML: {message}")]
    Toml {
        /// File name.
        file: String,
        /// The TOML parser's message.
        message: String,
    },

    /// The TOML is valid but not a mapping.
    #[error("{file}: `{key}`: {message}")]
    Schema {
        /// File name.
        file: String,
        /// Key path where the problem is.
        key: String,
        /// What was expected.
        message: String,
    },

    /// A unit the converter does not know.
    #[error("column `{target}`: unknown unit `{unit}`; known units: {}", crate::log::units::KNOWN_UNITS.join(", "))]
    UnknownUnit {
        /// Target column.
        target: String,
        /// The unit text.
        unit: String,
    },

    /// A unit that does not measure the target column's quantity.
    #[error("column `{target}` holds {expected} but the mapping gives unit `{unit}` ({unit_measures}); pick a unit of {expected}, or `1` for no conversion")]
    IncompatibleUnit {
        /// Target column.
        target: String,
        /// What the target measures, with its SI unit.
        expected: String,
        /// The unit given.
        unit: String,
        /// What that unit measures.
        unit_measures: String,
    },

    /// One target named twice with different sources.
    #[error("column `{target}` is mapped from both `{first}` and `{second}`; map each canonical column from one source only")]
    TwoSources {
        /// Target column.
        target: String,
        /// First source.
        first: String,
        /// Second source.
        second: String,
    },

    /// A `--map` flag that does not parse.
    #[error("--map `{flag}`: {reason}; expected `TARGET=SOURCE[:UNIT[:SCALE[:OFFSET]]]`, e.g. `gyro_x=wx:deg/s` or `acc_y=ay:g:-1`")]
    BadFlag {
        /// The flag text.
        flag: String,
        /// What is wrong with it.
        reason: String,
    },

    /// A scale that is zero or not finite, or an offset that is not finite.
    #[error("column `{target}`: {name} = {value} is not allowed; a scale must be finite and non-zero, an offset finite")]
    BadParameter {
        /// Target column.
        target: String,
        /// `scale` or `offset`.
        name: &'static str,
        /// The value given.
        value: f64,
    },
}
