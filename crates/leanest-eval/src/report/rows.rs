//! The rows the interactive plots draw: every row of the estimate up to
//! [`MAX_ROWS`], else per time bucket the first row and the rows of each
//! drawn channel's minimum and maximum (so peaks survive), all channels on
//! the same rows so one cursor index means one moment everywhere.
//!
//! Drawing only: every number of the report (tables, histograms, laps) is
//! computed from all the rows.

use super::{axis, reference, ReportInput};
use crate::evaluate::align;
use leanest_io::log::Log;

/// Largest number of rows sent to the browser.
pub const MAX_ROWS: usize = 12_000;

/// Indices of `n` rows to draw, given the channels `chans` (each of
/// length `n`; NaN skipped): all rows when `n <= max`, else per bucket the
/// first row and each channel's extreme rows, sorted and unique. With `c`
/// channels a bucket gives at most `1 + 2c` rows, so `max / (1 + 2c)`
/// buckets keep the result within `max`.
pub fn decimate(n: usize, chans: &[&[f64]], max: usize) -> Vec<usize> {
    if n <= max {
        return (0..n).collect();
    }
    let per = 1 + 2 * chans.len();
    let buckets = (max / per).max(1);
    let width = n.div_ceil(buckets);
    let mut idx = Vec::with_capacity(max);
    let mut pick = Vec::with_capacity(per);
    for start in (0..n).step_by(width) {
        let end = (start + width).min(n);
        pick.clear();
        pick.push(start);
        for c in chans {
            let (mut lo, mut hi) = (None::<usize>, None::<usize>);
            for (i, &v) in c.iter().enumerate().take(end).skip(start) {
                if v.is_nan() {
                    continue;
                }
                if lo.is_none_or(|l| v < c[l]) {
                    lo = Some(i);
                }
                if hi.is_none_or(|h| v > c[h]) {
                    hi = Some(i);
                }
            }
            pick.extend(lo.into_iter().chain(hi));
        }
        pick.sort_unstable();
        pick.dedup();
        idx.extend_from_slice(&pick);
    }
    idx
}

/// `y` of `(t, y)` at the times `at`, linearly interpolated (NaN outside
/// or across a gap).
pub fn resample(t: &[f64], y: &[f64], at: &[f64]) -> Vec<f64> {
    let a = align(
        at,
        &vec![0.0; at.len()],
        t,
        y,
        f64::NEG_INFINITY,
        f64::INFINITY,
        false,
    );
    let mut out = vec![f64::NAN; at.len()];
    let mut j = 0;
    for (k, &ti) in at.iter().enumerate() {
        while j < a.t.len() && a.t[j] < ti {
            j += 1;
        }
        if j < a.t.len() && a.t[j] == ti {
            out[k] = -a.err[j];
        }
    }
    out
}

/// The report's log of record (the estimate, else the truth) and its axis.
pub fn main_log<'a>(input: &ReportInput<'a>) -> Option<(&'a Log, &'a [f64])> {
    let log = input.est.or(input.truth)?;
    Some((log, axis(input, log)))
}

/// The column `name` of the report on the main log's rows: the main log's
/// own, else the other log's resampled on its time.
pub fn channel(input: &ReportInput, name: &str) -> Option<Vec<f64>> {
    let (log, t) = main_log(input)?;
    if let Some(c) = log.column(name) {
        return Some(c.to_vec());
    }
    for other in [input.truth, input.est].into_iter().flatten() {
        if let Some(c) = other.column(name) {
            return Some(resample(axis(input, other), c, t));
        }
    }
    None
}

/// The roll reference on the main log's rows, from wherever it is.
pub fn roll_reference(input: &ReportInput) -> Option<Vec<f64>> {
    let (_, t) = main_log(input)?;
    let (rt, r) = reference(input, "roll")?;
    Some(if rt.len() == t.len() && rt == t {
        r.to_vec()
    } else {
        resample(rt, r, t)
    })
}

/// The best roll on the main log's rows: the estimate's, else the reference.
pub fn roll_any(input: &ReportInput) -> Option<Vec<f64>> {
    input
        .est
        .and_then(|e| e.column("roll"))
        .map(<[f64]>::to_vec)
        .or_else(|| roll_reference(input))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn few_rows_are_all_kept() {
        assert_eq!(decimate(5, &[&[1.0; 5]], 10), vec![0, 1, 2, 3, 4]);
    }

    #[test]
    fn many_rows_keep_every_spike_and_stay_within_the_limit() {
        let n = 100_000;
        let mut a = vec![0.0; n];
        let mut b = vec![0.0; n];
        a[12_345] = 9.0;
        b[77_777] = -9.0;
        b[50] = f64::NAN;
        let idx = decimate(n, &[&a, &b], 3000);
        assert!(idx.len() <= 3000, "{}", idx.len());
        assert!(idx.contains(&12_345) && idx.contains(&77_777));
        assert!(idx.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(idx[0], 0);
    }
}
