//! Columns between Python and Rust: a `dict[str, numpy.ndarray]` into a
//! [`Log`], an estimate's columns out as numpy arrays (moved, not copied),
//! and the metadata the CLI writes into a Parquet footer as a dict.

use leanest::core::columns::quantity_of;
use leanest::io::log::{
    Log, Metadata, KEY_METHOD, KEY_SOURCE, KEY_VERSION, PARAM_PREFIX, UNIT_PREFIX,
};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{fail, Failure};

/// A float64 column of `dict` named `name`, borrowed (numpy's own buffer).
pub fn float_column<'py>(
    name: &str,
    value: &Bound<'py, PyAny>,
) -> Result<PyReadonlyArray1<'py, f64>, Failure> {
    match value.extract::<PyReadonlyArray1<'py, f64>>() {
        Ok(a) => Ok(a),
        Err(_) => {
            let dtype = value
                .getattr("dtype")
                .map(|d| d.to_string())
                .unwrap_or_else(|_| {
                    value
                        .get_type()
                        .name()
                        .map_or("?".into(), |n| n.to_string())
                });
            fail(format!(
                "column '{name}': {dtype} values, expected a 1-D float64 array (numbers in SI units; convert with .astype(numpy.float64))"
            ))
        }
    }
}

/// A contiguous slice of a float64 column (`update_batch` reads it in place).
pub fn slice_of<'a>(name: &str, a: &'a PyReadonlyArray1<'_, f64>) -> Result<&'a [f64], Failure> {
    a.as_slice().or_else(|_| {
        fail(format!(
            "column '{name}': a strided view, expected a contiguous array (numpy.ascontiguousarray)"
        ))
    })
}

/// The columns of `dict` as a log named `source` (`t` first, the others
/// in the dict's order), checked as the CLI checks a file: `t` finite and
/// strictly increasing, the other values finite or NaN (no sample).
pub fn log_from_dict(source: &str, dict: &Bound<'_, PyDict>) -> Result<Log, Failure> {
    let mut names = Vec::with_capacity(dict.len());
    let mut columns = Vec::with_capacity(dict.len());
    for (k, v) in dict.iter() {
        let name: String = k
            .extract()
            .or_else(|_| fail(format!("column name {k}: expected a string")))?;
        let a = float_column(&name, &v)?;
        let values = a.as_array().to_vec();
        if name == "t" {
            names.insert(0, name);
            columns.insert(0, values);
        } else {
            names.push(name);
            columns.push(values);
        }
    }
    Ok(Log::from_columns(source, names, columns)?)
}

/// Columns out: the names and one numpy array per column (the vectors are
/// handed to numpy, not copied).
pub type Frame<'py> = (
    Vec<String>,
    Vec<Bound<'py, PyArray1<f64>>>,
    Bound<'py, PyDict>,
);

/// `names` and `columns` as a frame for Python with `attrs`.
pub fn frame<'py>(
    py: Python<'py>,
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
    attrs: Bound<'py, PyDict>,
) -> Frame<'py> {
    let arrays = columns
        .into_iter()
        .map(|c| PyArray1::from_vec(py, c))
        .collect();
    (names, arrays, attrs)
}

/// A log as a frame (its columns moved out).
pub fn log_frame<'py>(py: Python<'py>, log: Log, attrs: Bound<'py, PyDict>) -> Frame<'py> {
    let names = log.names().to_vec();
    let columns = log.columns().to_vec();
    frame(py, names, columns, attrs)
}

/// What the CLI would write into the Parquet footer of a log with columns
/// `names` and metadata `meta`, as `.attrs`: `method`, `source`, `params`
/// (`leanest.param.*` without the prefix), `units` (SI unit of every
/// column of a known quantity), and `metadata`, every footer key as the
/// CLI writes it (version and units included).
pub fn attrs<'py, S: AsRef<str>>(
    py: Python<'py>,
    meta: &Metadata,
    names: &[S],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let params = PyDict::new(py);
    let units = PyDict::new(py);
    let footer = PyDict::new(py);
    footer.set_item(KEY_VERSION, env!("CARGO_PKG_VERSION"))?;
    for n in names {
        let unit = quantity_of(n.as_ref()).unit();
        if !unit.is_empty() {
            units.set_item(n.as_ref(), unit)?;
            footer.set_item(format!("{UNIT_PREFIX}{}", n.as_ref()), unit)?;
        }
    }
    for (k, v) in meta.iter() {
        footer.set_item(k, v)?;
        if let Some(p) = k.strip_prefix(PARAM_PREFIX) {
            params.set_item(p, v)?;
        }
    }
    d.set_item("method", meta.get(KEY_METHOD))?;
    d.set_item("source", meta.get(KEY_SOURCE))?;
    d.set_item("params", params)?;
    d.set_item("units", units)?;
    d.set_item("metadata", footer)?;
    Ok(d)
}
