//! The state of a streaming `ImuRoll` between calls, and how rows go
//! through it: one at a time (`update`), or a whole batch checked first
//! and then fed without per-row checks (`update_batch`).
//!
//! Both paths build each sample with the CLI's `ImuColumns::sample` and
//! write the CLI's `output_row`, so they give the CLI's numbers bit for bit;
//! they differ only in when the input is checked. A batch is checked in
//! full before its first row is fed, so a refused batch leaves the state
//! as it was.

use std::mem::MaybeUninit;

use leanest::core::roll::RollEstimator;
use leanest::imu::{ImuMethod, OUTPUT_COLUMNS};
use leanest::io::log::LogError;
use leanest_pipeline::imu_pipeline::{output_row, ImuColumns};

use crate::errors::Failure;

/// The channels an IMU sample can carry, in `ImuRoll.update`'s order.
pub const CHANNELS: [&str; 9] = [
    "gyro_x", "gyro_y", "gyro_z", "gyro_y45", "gyro_z45", "acc_x", "acc_y", "acc_z", "speed",
];

/// Output columns per row.
pub const OUT: usize = OUTPUT_COLUMNS.len();

/// Where a row `[t, CHANNELS...]` holds each channel, as
/// `ImuColumns::from_names` finds them there. A constant, so that the
/// per-row `ImuColumns::sample` folds into plain loads (the parity tests
/// feed every channel and compare with the CLI bit for bit).
const COLUMNS: ImuColumns = ImuColumns {
    gyro_x: Some(1),
    gyro_y: Some(2),
    gyro_z: Some(3),
    gyro_y45: Some(4),
    gyro_z45: Some(5),
    acc: [Some(6), Some(7), Some(8)],
    speed: Some(9),
};

/// The name errors give the stream (where the CLI names the file).
const FILE: &str = "ImuRoll";

/// A channel given to `update_batch`: its index in `[t, CHANNELS...]`
/// and its values.
pub type Channel<'a> = (usize, &'a [f64]);

/// The estimator state between calls: the CLI's `Pipeline` once running,
/// with `dt` since the previous row that carried an IMU channel.
pub struct Stream {
    est: Box<dyn RollEstimator + Send>,
    last_imu_t: Option<f64>,
    last_t: f64,
    /// Rows fed so far (with a channel or not): the row numbers of errors.
    rows: u64,
    /// The channel set last checked against the method (bit i: CHANNELS[i]).
    checked: Option<u16>,
    method: ImuMethod,
}

/// The CLI's error for a time `t` at 1-based row `row` that is not finite
/// or does not come after `prev` (the previous row's time, if any).
fn time_error(t: f64, row: u64, prev: Option<f64>) -> Failure {
    let line = row + 1;
    let file = FILE.to_string();
    if t.is_nan() {
        LogError::EmptyTime { file, row, line }
    } else if t.is_infinite() {
        LogError::NonFinite {
            file,
            row,
            line,
            column: "t".into(),
            text: t.to_string(),
        }
    } else {
        // A finite first time is never refused, so `prev` is there.
        LogError::TimeNotIncreasing {
            file,
            row,
            line,
            t,
            prev_row: row - 1,
            prev_t: prev.unwrap_or(f64::NAN),
        }
    }
    .into()
}

/// The CLI's error for an infinite value of `column` at 1-based row `row`
/// (NaN is no sample; an infinity is refused, as in a file).
fn value_error(column: &str, value: f64, row: u64) -> Failure {
    LogError::NonFinite {
        file: FILE.into(),
        row,
        line: row + 1,
        column: column.into(),
        text: value.to_string(),
    }
    .into()
}

impl Stream {
    /// A stream of `est` (running `method`) with no row yet.
    pub fn new(est: Box<dyn RollEstimator + Send>, method: ImuMethod) -> Self {
        Stream {
            est,
            last_imu_t: None,
            last_t: f64::NAN,
            rows: 0,
            checked: None,
            method,
        }
    }

    /// Check that the channels in `mask` (bit i: CHANNELS[i]) feed the
    /// method (the CLI's missing-column error otherwise).
    pub fn check_channels(&mut self, mask: u16) -> Result<(), Failure> {
        // A row without any channel (a GNSS-only row) is no sample at all.
        if mask == 0 || self.checked == Some(mask) {
            return Ok(());
        }
        let names: Vec<&str> = CHANNELS
            .iter()
            .enumerate()
            .filter(|(i, _)| mask & (1 << i) != 0)
            .map(|(_, n)| *n)
            .collect();
        ImuColumns::check(&names, self.method, FILE)?;
        self.checked = Some(mask);
        Ok(())
    }

    /// The previous row's time, if a row was fed.
    fn prev_t(&self) -> Option<f64> {
        (self.rows > 0).then_some(self.last_t)
    }

    /// One row: `v` = `[t, CHANNELS...]`, NaN for no sample, checked as
    /// the CLI checks a row of a file (a refused row changes nothing).
    /// `None` for a row without any channel (the CLI writes no row for it).
    pub fn push(&mut self, v: &[f64; 10]) -> Result<Option<[f64; OUT]>, Failure> {
        let row = self.rows + 1;
        let t = v[0];
        if !(t.is_finite() && self.prev_t().is_none_or(|p| t > p)) {
            return Err(time_error(t, row, self.prev_t()));
        }
        if let Some(i) = (1..v.len()).find(|&i| v[i].is_infinite()) {
            return Err(value_error(CHANNELS[i - 1], v[i], row));
        }
        Ok(self.step(v))
    }

    /// One checked row through the estimator.
    #[inline]
    fn step(&mut self, v: &[f64; 10]) -> Option<[f64; OUT]> {
        let t = v[0];
        self.rows += 1;
        self.last_t = t;
        let dt = self.last_imu_t.map_or(0.0, |p| t - p);
        let s = COLUMNS.sample(v, dt)?;
        self.last_imu_t = Some(t);
        Some(output_row(t, &self.est.update(&s)))
    }

    /// Check a whole batch as [`Stream::push`] checks each row (times
    /// finite and increasing from the stream's last, no infinite value),
    /// before any row is fed. The error names the first bad time, else the
    /// first row with an infinite value (feeding row by row would name
    /// whichever of the two comes first). Every channel has `ts.len()`
    /// values.
    pub fn check_batch(&self, ts: &[f64], channels: &[Channel<'_>]) -> Result<(), Failure> {
        let first = self.rows + 1;
        // `t > prev` fails for NaN and, with `t < inf`, for both infinities.
        let mut prev = self.prev_t().unwrap_or(f64::NEG_INFINITY);
        for (k, &t) in ts.iter().enumerate() {
            if !(t > prev && t < f64::INFINITY) {
                let prev = if k == 0 { self.prev_t() } else { Some(prev) };
                return Err(time_error(t, first + k as u64, prev));
            }
            prev = t;
        }
        // The earliest row with an infinity, over every channel.
        let bad = channels
            .iter()
            .filter_map(|&(i, c)| c.iter().position(|x| x.is_infinite()).map(|k| (k, i, c[k])))
            .min_by_key(|&(k, i, _)| (k, i));
        if let Some((k, i, x)) = bad {
            return Err(value_error(CHANNELS[i - 1], x, first + k as u64));
        }
        Ok(())
    }

    /// Feed a batch checked by [`Stream::check_batch`] and return its
    /// outputs as one block of `OUT` columns of `ts.len()` rows each: a row
    /// without a channel gives NaN with valid and saturated 0, so the
    /// outputs line up with the inputs.
    pub fn run_batch(&mut self, ts: &[f64], channels: &[Channel<'_>]) -> Vec<f64> {
        let n = ts.len();
        let mut block = Vec::with_capacity(OUT * n);
        {
            // Written once, in place: no zeroing pass first.
            let spare = &mut block.spare_capacity_mut()[..OUT * n];
            let mut cols: Vec<&mut [MaybeUninit<f64>]> = spare.chunks_exact_mut(n.max(1)).collect();
            let mut v = [f64::NAN; 10];
            for (k, &t) in ts.iter().enumerate() {
                v[0] = t;
                for &(i, c) in channels {
                    v[i] = c[k];
                }
                let r = self.step(&v).unwrap_or_else(|| {
                    let mut empty = [f64::NAN; OUT];
                    empty[0] = t;
                    empty[9] = 0.0;
                    empty[10] = 0.0;
                    empty
                });
                for (col, x) in cols.iter_mut().zip(r) {
                    col[k].write(x);
                }
            }
        }
        // SAFETY: the loop wrote all OUT * n values (every row k of every
        // column), and the capacity is OUT * n.
        unsafe { block.set_len(OUT * n) };
        block
    }
}
