//! What a log holds, column by column: how many samples, at what mean rate,
//! over which range. The CLI prints it; the numbers are also plain data.

use std::fmt;

use leanest_core::columns::quantity_of;

use super::Log;

/// Summary of one column.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ColumnSummary {
    /// Column name.
    pub name: String,
    /// SI unit of the column's quantity (empty when unknown).
    pub unit: &'static str,
    /// Rows that hold a sample (not NaN).
    pub samples: usize,
    /// Mean sample rate, Hz: `(samples - 1) / (t_last - t_first)` over the
    /// rows that hold a sample; `None` with fewer than two samples.
    pub mean_rate: Option<f64>,
    /// Smallest sample, `None` without samples.
    pub min: Option<f64>,
    /// Largest sample, `None` without samples.
    pub max: Option<f64>,
}

/// Summary of a whole log.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LogSummary {
    /// Where the log came from.
    pub source: String,
    /// Number of rows.
    pub rows: usize,
    /// Last minus first time, seconds.
    pub duration: f64,
    /// One entry per column, `t` first.
    pub columns: Vec<ColumnSummary>,
}

impl LogSummary {
    /// Summarise `log`.
    pub fn of(log: &Log) -> Self {
        let t = log.t();
        let columns = log
            .names()
            .iter()
            .zip(log.columns())
            .map(|(name, values)| {
                let mut samples = 0usize;
                let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
                let (mut first_t, mut last_t) = (f64::NAN, f64::NAN);
                for (&ti, &v) in t.iter().zip(values) {
                    if v.is_nan() {
                        continue;
                    }
                    if samples == 0 {
                        first_t = ti;
                    }
                    last_t = ti;
                    samples += 1;
                    min = min.min(v);
                    max = max.max(v);
                }
                let span = last_t - first_t;
                ColumnSummary {
                    name: name.clone(),
                    unit: quantity_of(name).unit(),
                    samples,
                    mean_rate: (samples > 1 && span > 0.0).then(|| (samples - 1) as f64 / span),
                    min: (samples > 0).then_some(min),
                    max: (samples > 0).then_some(max),
                }
            })
            .collect();
        Self {
            source: log.source().to_string(),
            rows: log.len(),
            duration: log.duration(),
            columns,
        }
    }
}

impl fmt::Display for LogSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{}: {} rows over {:.3} s",
            self.source, self.rows, self.duration
        )?;
        let width = self
            .columns
            .iter()
            .map(|c| c.name.len())
            .max()
            .unwrap_or(0)
            .max(6);
        writeln!(
            f,
            "{:<width$}  {:>8}  {:>10}  {:>14}  {:>14}  unit",
            "column", "samples", "rate_hz", "min", "max"
        )?;
        let opt = |x: Option<f64>, p: usize| x.map_or("-".to_string(), |v| format!("{v:.p$}"));
        for c in &self.columns {
            writeln!(
                f,
                "{:<width$}  {:>8}  {:>10}  {:>14}  {:>14}  {}",
                c.name,
                c.samples,
                opt(c.mean_rate, 2),
                opt(c.min, 6),
                opt(c.max, 6),
                c.unit
            )?;
        }
        Ok(())
    }
}
