//! Joining sensors sampled on their own clocks onto one time base: linear
//! interpolation between neighbouring samples, never extrapolation, and no
//! bridging of gaps (a gap stays "no sample" and is reported).

use super::table::Sampled;

/// A step between two samples of one sensor longer than its gap threshold.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Gap {
    /// Sensor name.
    pub sensor: String,
    /// Time (log seconds) of the last sample before the gap.
    pub after_t: f64,
    /// Length of the gap, s.
    pub seconds: f64,
}

/// Median of all the steps of `t`, zero and negative ones included
/// ([`leanest_core::series::median_step`]; 0 for fewer than two samples).
pub(crate) fn median_step_or_zero(t: &[f64]) -> f64 {
    leanest_core::series::median_step(t, &mut vec![0.0; t.len()]).unwrap_or(0.0)
}

/// Drop samples whose time does not increase past the last kept one (a
/// repeated or backwards timestamp); returns how many were dropped.
pub(crate) fn keep_increasing(s: &mut Sampled) -> usize {
    let mut keep = Vec::with_capacity(s.t.len());
    let mut last = f64::NEG_INFINITY;
    for (i, &t) in s.t.iter().enumerate() {
        if t > last {
            keep.push(i);
            last = t;
        }
    }
    let dropped = s.t.len() - keep.len();
    if dropped > 0 {
        s.row = keep.iter().map(|&i| s.row[i]).collect();
        s.t = keep.iter().map(|&i| s.t[i]).collect();
        s.v = keep.iter().map(|&i| s.v[i].clone()).collect();
    }
    dropped
}

/// Steps of `t` longer than `max_step`, as gaps of `sensor`.
pub fn gaps(sensor: &str, t: &[f64], max_step: f64) -> Vec<Gap> {
    t.windows(2)
        .filter(|w| w[1] - w[0] > max_step)
        .map(|w| Gap {
            sensor: sensor.to_string(),
            after_t: w[0],
            seconds: w[1] - w[0],
        })
        .collect()
}

/// `y(src_t)` at each of `dst_t` (both increasing) by linear interpolation,
///
/// `y(t) = y_i + (y_{i+1} - y_i) (t - t_i) / (t_{i+1} - t_i)`, `t_i <= t <= t_{i+1}`,
///
/// NaN outside `[src_t[0], src_t[last]]` (no extrapolation) and between two
/// samples more than `max_gap` apart (no bridging of gaps).
pub fn interpolate(src_t: &[f64], y: &[f64], dst_t: &[f64], max_gap: f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(dst_t.len());
    let mut i = 0usize;
    for &t in dst_t {
        while i + 1 < src_t.len() && src_t[i + 1] < t {
            i += 1;
        }
        let v = match (src_t.get(i), src_t.get(i + 1)) {
            (Some(&a), _) if a == t => y[i],
            // A sample exactly at `t` right after a gap is a sample, not a bridge.
            (_, Some(&b)) if b == t => y[i + 1],
            (Some(&a), Some(&b)) if a <= t && t <= b && b - a <= max_gap => {
                y[i] + (y[i + 1] - y[i]) * (t - a) / (b - a)
            }
            _ => f64::NAN,
        };
        out.push(v);
    }
    out
}

/// Degrees on a circle (course, heading) made continuous, so interpolating
/// 359 -> 1 passes through 0 rather than 180: each step is taken modulo 360
/// into (-180, 180].
pub fn unwrap_deg(a: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(a.len());
    let mut acc = 0.0;
    for (k, &x) in a.iter().enumerate() {
        if k == 0 {
            acc = x;
        } else {
            let d = (x - a[k - 1] + 180.0).rem_euclid(360.0) - 180.0;
            acc += d;
        }
        out.push(acc);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_inside_never_outside_nor_across_gaps() {
        let t = [1.0, 2.0, 3.0, 10.0];
        let y = [10.0, 20.0, 40.0, 0.0];
        let out = interpolate(&t, &y, &[0.5, 1.0, 1.25, 2.5, 3.0, 5.0, 10.0, 11.0], 2.0);
        assert!(out[0].is_nan());
        assert_eq!(out[1], 10.0);
        assert!((out[2] - 12.5).abs() < 1e-12);
        assert!((out[3] - 30.0).abs() < 1e-12);
        assert_eq!(out[4], 40.0);
        assert!(out[5].is_nan(), "3 -> 10 is a 7 s gap");
        assert_eq!(out[6], 0.0);
        assert!(out[7].is_nan());
    }

    #[test]
    fn unwraps_across_north() {
        let u = unwrap_deg(&[350.0, 355.0, 5.0, 15.0, 5.0, 350.0]);
        assert_eq!(u, vec![350.0, 355.0, 365.0, 375.0, 365.0, 350.0]);
    }

    #[test]
    fn backwards_and_repeated_times_are_dropped() {
        let mut s = Sampled {
            row: vec![0, 1, 2, 3, 4],
            t: vec![0.0, 1.0, 1.0, 0.5, 2.0],
            v: vec![vec![0.0], vec![1.0], vec![2.0], vec![3.0], vec![4.0]],
        };
        assert_eq!(keep_increasing(&mut s), 2);
        assert_eq!(s.t, vec![0.0, 1.0, 2.0]);
        assert_eq!(s.row, vec![0, 1, 4]);
    }
}
