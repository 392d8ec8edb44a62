//! Line-oriented text shared by the SA and VBO readers: each line with its
//! 1-based number, byte offset and whether it ended (a file cut mid-row
//! leaves a last line without its line end), and number cells whose errors
//! name file, line and column.

use super::RideError;
use std::path::Path;

/// One line of a text file, without its `\n` or `\r\n`.
pub(super) struct Line<'a> {
    /// 1-based line number.
    pub no: usize,
    /// Byte offset of its first character.
    pub offset: usize,
    /// The text.
    pub text: &'a str,
    /// False for a last line the file broke off in.
    pub ended: bool,
}

/// The lines of `text`, numbered.
pub(super) fn lines(text: &str) -> impl Iterator<Item = Line<'_>> {
    let mut offset = 0;
    text.split_inclusive('\n').enumerate().map(move |(i, raw)| {
        let line = Line {
            no: i + 1,
            offset,
            text: raw.trim_end_matches(['\n', '\r']),
            ended: raw.ends_with('\n'),
        };
        offset += raw.len();
        line
    })
}

/// A parse error for `path`.
pub(super) fn error(path: &Path, reason: String) -> RideError {
    RideError::Parse {
        file: path.to_path_buf(),
        reason,
    }
}

/// `bytes` as UTF-8, else an error naming the byte where it stops being text.
pub(super) fn utf8<'a>(path: &Path, bytes: &'a [u8], format: &str) -> Result<&'a str, RideError> {
    std::str::from_utf8(bytes).map_err(|e| {
        error(
            path,
            format!(
                "{format}: not text at byte {} (a binary or damaged file?)",
                e.valid_up_to()
            ),
        )
    })
}

/// The number in `cell`, finite, or an error naming the format, line,
/// 1-based column and the column's name.
pub(super) fn number(
    path: &Path,
    format: &str,
    line: usize,
    column: usize,
    name: &str,
    cell: &str,
) -> Result<f64, RideError> {
    match cell.trim().parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(error(
            path,
            format!("{format} line {line}, column {column} ({name}): '{cell}' is not a number"),
        )),
    }
}
