//! A NumPy `.npy` reader for the one kind of array logs hold: a
//! little-endian float64 (or float32) array of one or two dimensions, in C
//! (row-major) or Fortran (column-major, as comma2k19 writes its 2-D
//! arrays) order; a Fortran array is transposed into rows on reading.
//!
//! The format (NumPy's `format.py`, versions 1-3): the magic `\x93NUMPY`,
//! a major and minor version byte, the header length (`u16` LE in version 1,
//! `u32` LE in 2 and 3), then an ASCII Python dict such as
//! `{'descr': '<f8', 'fortran_order': False, 'shape': (6256, 3), }`, padded
//! so the data starts on a 16- or 64-byte boundary, then the raw values. The
//! file must hold exactly `prod(shape) * itemsize` bytes after the header:
//! a shorter one was cut off, a longer one is not what its header says, and
//! both are refused rather than read in part.

use super::PresetError;
use std::path::Path;

/// A 1-D or 2-D float array, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Npy {
    /// Rows.
    pub rows: usize,
    /// Columns (1 for a 1-D array).
    pub cols: usize,
    /// `rows * cols` values, row after row.
    pub data: Vec<f64>,
}

impl Npy {
    /// Column `j` (empty when out of range).
    pub fn column(&self, j: usize) -> Vec<f64> {
        if j >= self.cols {
            return Vec::new();
        }
        self.data
            .iter()
            .skip(j)
            .step_by(self.cols)
            .copied()
            .collect()
    }
}

/// Read `path` as `.npy` (the name need not end in `.npy`).
pub fn read(path: &Path) -> Result<Npy, PresetError> {
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|error| PresetError::Io {
        file: file.clone(),
        error,
    })?;
    parse(&bytes).map_err(|reason| PresetError::Npy { file, reason })
}

/// What is wrong with an `.npy` array (or with arrays read together).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum NpyError {
    /// The file does not start with the NumPy magic.
    #[error("not a NumPy .npy file (no \\x93NUMPY magic)")]
    Magic,
    /// A format version other than 1, 2 or 3.
    #[error("unsupported .npy version {0}")]
    Version(u8),
    /// The header is cut off.
    #[error("truncated header ({got} of {len} bytes)")]
    TruncatedHeader {
        /// Header bytes present.
        got: usize,
        /// Header length the file announces.
        len: usize,
    },
    /// The header is not UTF-8 text.
    #[error("header is not text")]
    HeaderNotText,
    /// The header dict lacks a key.
    #[error("header has no '{0}'")]
    MissingKey(&'static str),
    /// A dtype other than little-endian `f8` or `f4`.
    #[error("dtype {dtype} is not a little-endian float (only <f8 and <f4 are read)")]
    Dtype {
        /// The dtype, as written in the header.
        dtype: String,
    },
    /// `fortran_order` is neither `True` nor `False`.
    #[error("'fortran_order' is {value}, not True or False")]
    FortranOrder {
        /// The value, as written in the header.
        value: String,
    },
    /// The shape does not parse.
    #[error("bad shape {shape}")]
    Shape {
        /// The shape, as written in the header.
        shape: String,
    },
    /// More than two dimensions.
    #[error("shape {shape}: only 1-D and 2-D arrays are read")]
    Dimensions {
        /// The shape, as written in the header.
        shape: String,
    },
    /// The shape's byte count overflows.
    #[error("shape {shape} is too large")]
    TooLarge {
        /// The shape, as written in the header.
        shape: String,
    },
    /// The data is shorter or longer than the shape says.
    #[error("shape {shape} needs {want} data bytes, the file has {got} ({})", if got < want { "truncated" } else { "trailing bytes" })]
    DataLength {
        /// The shape, as written in the header.
        shape: String,
        /// Bytes the shape needs.
        want: usize,
        /// Bytes present.
        got: usize,
    },
    /// An array with another number of columns than the stream has.
    #[error("expected {expected} column(s), found {found}")]
    Columns {
        /// Columns the stream has.
        expected: usize,
        /// Columns in the file.
        found: usize,
    },
    /// Arrays read together (times, values, ...) differ in rows.
    #[error("{what}: {rows:?} rows")]
    Rows {
        /// The arrays, in order (`"times, values"`).
        what: &'static str,
        /// Their row counts, in that order.
        rows: Vec<usize>,
    },
}

/// The value of `key` in the header dict, as its raw text up to the next
/// top-level comma or the closing brace.
fn field<'a>(header: &'a str, key: &str) -> Option<&'a str> {
    let at = header.find(&format!("'{key}'"))? + key.len() + 2;
    let rest = header[at..].trim_start().strip_prefix(':')?.trim_start();
    let end = if rest.starts_with('(') {
        rest.find(')')? + 1
    } else {
        rest.find([',', '}'])?
    };
    Some(rest[..end].trim())
}

/// Parse the bytes of an `.npy` file; the error says what is wrong.
pub fn parse(bytes: &[u8]) -> Result<Npy, NpyError> {
    const MAGIC: &[u8] = b"\x93NUMPY";
    if bytes.len() < 10 || !bytes.starts_with(MAGIC) {
        return Err(NpyError::Magic);
    }
    let (len, start) = match bytes[6] {
        1 => (usize::from(u16::from_le_bytes([bytes[8], bytes[9]])), 10),
        2 | 3 if bytes.len() >= 12 => (
            u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize,
            12,
        ),
        v => return Err(NpyError::Version(v)),
    };
    let header = bytes
        .get(start..start + len)
        .ok_or(NpyError::TruncatedHeader {
            got: bytes.len() - start,
            len,
        })?;
    let header = std::str::from_utf8(header).map_err(|_| NpyError::HeaderNotText)?;
    let descr = field(header, "descr").ok_or(NpyError::MissingKey("descr"))?;
    let size = match descr.trim_matches(['\'', '"']) {
        "<f8" | "float64" => 8,
        "<f4" | "float32" => 4,
        other => {
            return Err(NpyError::Dtype {
                dtype: other.to_string(),
            })
        }
    };
    let fortran = match field(header, "fortran_order") {
        Some("False") => false,
        Some("True") => true,
        Some(other) => {
            return Err(NpyError::FortranOrder {
                value: other.to_string(),
            })
        }
        None => return Err(NpyError::MissingKey("fortran_order")),
    };
    let shape = field(header, "shape").ok_or(NpyError::MissingKey("shape"))?;
    let dims: Vec<usize> = shape
        .trim_matches(['(', ')'])
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            s.parse::<usize>().map_err(|_| NpyError::Shape {
                shape: shape.to_string(),
            })
        })
        .collect::<Result<_, _>>()?;
    let (rows, cols) = match dims[..] {
        [n] => (n, 1),
        [n, k] => (n, k),
        _ => {
            return Err(NpyError::Dimensions {
                shape: shape.to_string(),
            })
        }
    };
    let body = &bytes[start + len..];
    let want = rows
        .checked_mul(cols)
        .and_then(|n| n.checked_mul(size))
        .ok_or_else(|| NpyError::TooLarge {
            shape: shape.to_string(),
        })?;
    if body.len() != want {
        return Err(NpyError::DataLength {
            shape: shape.to_string(),
            want,
            got: body.len(),
        });
    }
    let raw: Vec<f64> = if size == 8 {
        body.chunks_exact(8)
            .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
            .collect()
    } else {
        body.chunks_exact(4)
            .map(|c| f64::from(f32::from_le_bytes([c[0], c[1], c[2], c[3]])))
            .collect()
    };
    let data = if fortran && cols > 1 {
        (0..rows * cols)
            .map(|k| raw[(k % cols) * rows + k / cols])
            .collect()
    } else {
        raw
    };
    Ok(Npy { rows, cols, data })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn npy(header: &str, values: &[f64]) -> Vec<u8> {
        let mut h = header.to_string();
        while !(10 + h.len() + 1).is_multiple_of(16) {
            h.push(' ');
        }
        h.push('\n');
        let mut b = b"\x93NUMPY\x01\x00".to_vec();
        b.extend_from_slice(&(h.len() as u16).to_le_bytes());
        b.extend_from_slice(h.as_bytes());
        for v in values {
            b.extend_from_slice(&v.to_le_bytes());
        }
        b
    }

    #[test]
    fn reads_1d_and_2d() {
        let a = parse(&npy(
            "{'descr': '<f8', 'fortran_order': False, 'shape': (3,), }",
            &[1.0, 2.0, 3.0],
        ))
        .expect("1-D");
        assert_eq!((a.rows, a.cols, a.data), (3, 1, vec![1.0, 2.0, 3.0]));
        let b = parse(&npy(
            "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2), }",
            &[1.0, 2.0, 3.0, 4.0],
        ))
        .expect("2-D");
        assert_eq!(b.column(1), vec![2.0, 4.0]);
        let f = parse(&npy(
            "{'descr': '<f8', 'fortran_order': True, 'shape': (2, 3), }",
            &[1.0, 4.0, 2.0, 5.0, 3.0, 6.0],
        ))
        .expect("Fortran 2-D");
        assert_eq!(f.data, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    }

    #[test]
    fn refuses_short_long_and_foreign() {
        let h = "{'descr': '<f8', 'fortran_order': False, 'shape': (3,), }";
        let mut short = npy(h, &[1.0, 2.0, 3.0]);
        short.truncate(short.len() - 3);
        assert!(parse(&short).unwrap_err().to_string().contains("truncated"));
        let mut long = npy(h, &[1.0, 2.0, 3.0]);
        long.push(0);
        assert!(parse(&long).unwrap_err().to_string().contains("trailing"));
        let ints = npy(
            "{'descr': '<i8', 'fortran_order': False, 'shape': (1,), }",
            &[0.0],
        );
        assert!(parse(&ints).unwrap_err().to_string().contains("<i8"));
        let odd = npy(
            "{'descr': '<f8', 'fortran_order': Maybe, 'shape': (1,), }",
            &[0.0],
        );
        assert!(parse(&odd).is_err());
        assert!(parse(b"PK\x03\x04 not numpy").is_err());
        assert!(parse(&npy(h, &[1.0, 2.0, 3.0])[..20]).is_err());
    }
}
