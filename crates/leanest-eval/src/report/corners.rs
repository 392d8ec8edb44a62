//! Corners found from the lean: a corner is a stretch where |roll| stays
//! above a threshold for at least a minimum time, extended to where |roll|
//! falls below half the threshold (hysteresis, so rider oscillation does not
//! split a corner in two).

use leanest_io::log::Log;

/// One corner.
#[derive(Debug, Clone, PartialEq)]
pub struct Corner {
    /// Start time, s.
    pub start: f64,
    /// End time, s.
    pub end: f64,
    /// Roll of largest magnitude, rad (sign gives the side).
    pub peak_roll: f64,
    /// Row of the log at the largest roll (the apex as the lean sees it).
    pub peak_index: usize,
    /// Largest |acc_lat| in the corner, m/s² (if the log has `acc_lat`).
    pub max_acc_lat: Option<f64>,
    /// Speed at the start, m/s (if the log has a speed).
    pub entry_speed: Option<f64>,
    /// Speed at the end, m/s.
    pub exit_speed: Option<f64>,
    /// Lowest speed in the corner, m/s.
    pub min_speed: Option<f64>,
}

/// Corners of `log` on its column `roll` (rad): |roll| above `threshold` for
/// at least `min_duration` s, timed on `t` (the log's `t`, or the axis the
/// report plots it on, e.g. [`Log::time_axis`]); a `t` of another length
/// than the log finds nothing.
pub fn find_corners(
    log: &Log,
    t: &[f64],
    roll: &str,
    threshold: f64,
    min_duration: f64,
) -> Vec<Corner> {
    let Some(r) = log.column(roll).filter(|r| r.len() == t.len()) else {
        return Vec::new();
    };
    let speed = ["speed", "speed_ref", "gnss_speed"]
        .iter()
        .find_map(|n| log.column(n));
    let mut out = Vec::new();
    let mut k = 0;
    while k < r.len() {
        if r[k].is_nan() || r[k].abs() <= threshold {
            k += 1;
            continue;
        }
        let side = r[k].signum();
        let (mut a, mut b) = (k, k);
        while a > 0 && r[a - 1].is_finite() && r[a - 1] * side > 0.5 * threshold {
            a -= 1;
        }
        while b + 1 < r.len() && r[b + 1].is_finite() && r[b + 1] * side > 0.5 * threshold {
            b += 1;
        }
        if t[b] - t[a] >= min_duration {
            let peak_index = (a..=b)
                .max_by(|&i, &j| r[i].abs().total_cmp(&r[j].abs()))
                .unwrap_or(a);
            let max_acc_lat = log.column("acc_lat").and_then(|c| {
                c[a..=b]
                    .iter()
                    .filter(|v| v.is_finite())
                    .map(|v| v.abs())
                    .reduce(f64::max)
            });
            let sp = |i: usize| speed.map(|s| s[i]).filter(|v| v.is_finite());
            let min_speed = speed.and_then(|s| {
                s[a..=b]
                    .iter()
                    .copied()
                    .filter(|v| v.is_finite())
                    .reduce(f64::min)
            });
            out.push(Corner {
                start: t[a],
                end: t[b],
                peak_roll: r[peak_index],
                peak_index,
                max_acc_lat,
                entry_speed: sp(a),
                exit_speed: sp(b),
                min_speed,
            });
        }
        k = b + 1;
    }
    out
}
