//! Laps of a closed circuit: the times at which the track crosses a timing
//! line, interpolated between fixes, and a lap between two successive
//! crossings of one line.
//!
//! A fix `p_i` at `t_i` and the next `p_{i+1}` form a step; the timing line
//! runs from `a` to `b`. With `d = p_{i+1} - p_i`, `e = b - a` and the 2-D
//! cross product `×`, the step meets the line where
//!
//! ```text
//! s = ((a - p_i) × e) / (d × e),   u = ((a - p_i) × d) / (d × e)
//! ```
//!
//! with `0 <= s < 1` on the step and `0 <= u <= 1` on the line; the crossing
//! time is `t_i + s (t_{i+1} - t_i)`, exact for a rider going straight at a
//! constant speed between two fixes. Only crossings in one direction count
//! (the sign of `d × e` of the first), and after one the track must go
//! `min_away` metres from the line before the next counts, so GPS jitter
//! near the line or a rider stopped on it does not make a lap.
//!
//! Without a track plan, [`auto_line`] puts a line across the track at the
//! fastest fix of the ride's middle third (on a circuit, the main straight),
//! perpendicular to the heading there.

use leanest_core::geodesy::{Geodetic, LocalNed};

/// A timing line on the local plane: east, north in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    /// One end (east, north), m.
    pub a: (f64, f64),
    /// The other end, m.
    pub b: (f64, f64),
}

impl Line {
    fn mid(&self) -> (f64, f64) {
        (0.5 * (self.a.0 + self.b.0), 0.5 * (self.a.1 + self.b.1))
    }
    fn length(&self) -> f64 {
        (self.b.0 - self.a.0).hypot(self.b.1 - self.a.1)
    }
}

/// One lap: from one crossing of the line to the next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lap {
    /// Start time (on the time axis given), s.
    pub start: f64,
    /// End time, s.
    pub end: f64,
}

impl Lap {
    /// Lap time, s.
    pub fn time(&self) -> f64 {
        self.end - self.start
    }
}

fn cross(a: (f64, f64), b: (f64, f64)) -> f64 {
    a.0 * b.1 - a.1 * b.0
}

/// Times at which the track `(t, x, y)` (east, north in m; non-finite fixes
/// skipped) crosses `line` in the direction of its first crossing, at least
/// `min_away` m from the line's middle between two of them (see the module
/// doc for the equation).
pub fn crossings(t: &[f64], x: &[f64], y: &[f64], line: &Line, min_away: f64) -> Vec<f64> {
    let e = (line.b.0 - line.a.0, line.b.1 - line.a.1);
    let mid = line.mid();
    let mut out = Vec::new();
    let mut direction = 0.0;
    // Armed: far enough from the line since the last crossing.
    let mut armed = true;
    let mut prev: Option<usize> = None;
    for i in 0..t.len().min(x.len()).min(y.len()) {
        if !(t[i].is_finite() && x[i].is_finite() && y[i].is_finite()) {
            continue;
        }
        if (x[i] - mid.0).hypot(y[i] - mid.1) > min_away {
            armed = true;
        }
        let Some(j) = prev.replace(i) else { continue };
        let d = (x[i] - x[j], y[i] - y[j]);
        let den = cross(d, e);
        if den == 0.0 || !armed {
            continue;
        }
        let ap = (line.a.0 - x[j], line.a.1 - y[j]);
        let s = cross(ap, e) / den;
        let u = cross(ap, d) / den;
        if !((0.0..1.0).contains(&s) && (0.0..=1.0).contains(&u)) {
            continue;
        }
        if direction == 0.0 {
            direction = den.signum();
        }
        if den.signum() == direction {
            out.push(t[j] + s * (t[i] - t[j]));
            armed = false;
        }
    }
    out
}

/// Laps between successive `crossings` of one line.
pub fn laps(crossings: &[f64]) -> Vec<Lap> {
    crossings
        .windows(2)
        .map(|w| Lap {
            start: w[0],
            end: w[1],
        })
        .collect()
}

/// The distance the track must go from a line before its next crossing
/// counts: well beyond GPS noise and the line's own length.
pub fn default_min_away(line: &Line) -> f64 {
    (2.0 * line.length()).max(100.0)
}

/// A line `half_width` m either side of the fastest fix in the middle third
/// of the ride, across the heading there (from the fixes either side);
/// `None` with fewer than 3 finite fixes or no motion.
pub fn auto_line(x: &[f64], y: &[f64], speed: &[f64], half_width: f64) -> Option<Line> {
    let n = x.len().min(y.len()).min(speed.len());
    let ok = |i: usize| x[i].is_finite() && y[i].is_finite();
    let k = (n / 3..(2 * n).div_ceil(3).min(n))
        .filter(|&i| ok(i) && speed[i].is_finite() && i > 0 && i + 1 < n && ok(i - 1) && ok(i + 1))
        .max_by(|&a, &b| speed[a].total_cmp(&speed[b]))?;
    let (hx, hy) = (x[k + 1] - x[k - 1], y[k + 1] - y[k - 1]);
    let h = hx.hypot(hy);
    if h == 0.0 {
        return None;
    }
    // The unit normal to the heading, scaled to the half width.
    let (nx, ny) = (-hy / h * half_width, hx / h * half_width);
    Some(Line {
        a: (x[k] - nx, y[k] - ny),
        b: (x[k] + nx, y[k] + ny),
    })
}

/// A line given by its ends in degrees `(lat, lon)` on the plane of `ned`.
pub fn line_on(ned: &LocalNed, a: (f64, f64), b: (f64, f64)) -> Line {
    let p = |(lat, lon): (f64, f64)| {
        let q = ned.to_ned(Geodetic {
            lat_deg: lat,
            lon_deg: lon,
            alt: 0.0,
        });
        (q.e, q.n)
    };
    Line { a: p(a), b: p(b) }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 200 m x 100 m rectangle, anticlockwise from (0, 0), at 20 m/s
    /// sampled every `dt` s from `t0`: one lap is 600 m, 30 s.
    fn rectangle(laps: f64, dt: f64, t0: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let at = |s: f64| {
            let s = s.rem_euclid(600.0);
            match s {
                s if s < 200.0 => (s, 0.0),
                s if s < 300.0 => (200.0, s - 200.0),
                s if s < 500.0 => (500.0 - s, 100.0),
                s => (0.0, 600.0 - s),
            }
        };
        let n = (laps * 30.0 / dt) as usize;
        let t: Vec<f64> = (0..n).map(|k| t0 + k as f64 * dt).collect();
        let (x, y) = t.iter().map(|&ti| at(20.0 * (ti - t0) + 10.0)).unzip();
        (t, x, y)
    }

    #[test]
    fn crossings_are_interpolated_exactly_on_a_straight() {
        let (t, x, y) = rectangle(3.2, 1.0, 0.37);
        // Across the bottom side at x = 50: reached at s = 50, i.e. 40 m
        // after the start at s = 10, 2 s after t0, then every 30 s.
        let line = Line {
            a: (50.0, -10.0),
            b: (50.0, 10.0),
        };
        let c = crossings(&t, &x, &y, &line, default_min_away(&line));
        assert_eq!(c.len(), 4, "{c:?}");
        for (k, ck) in c.iter().enumerate() {
            assert!((ck - (0.37 + 2.0 + 30.0 * k as f64)).abs() < 1e-9, "{c:?}");
        }
        for lap in laps(&c) {
            assert!((lap.time() - 30.0).abs() < 1e-9);
        }
    }

    #[test]
    fn jitter_on_the_line_and_the_other_direction_do_not_count() {
        // Crosses at t = 1.5 eastwards, jitters back and forth, goes away,
        // comes back westwards (not counted) and again eastwards.
        let x = [
            -5.0, -1.0, 1.0, -0.5, 0.5, 60.0, 150.0, 60.0, -1.0, -150.0, -60.0, -1.0, 1.0,
        ];
        let t: Vec<f64> = (0..x.len()).map(|k| k as f64).collect();
        let y = vec![0.0; x.len()];
        let line = Line {
            a: (0.0, -10.0),
            b: (0.0, 10.0),
        };
        let c = crossings(&t, &x, &y, &line, 100.0);
        assert_eq!(c.len(), 2, "{c:?}");
        assert!(
            (c[0] - 1.5).abs() < 1e-12 && (c[1] - 11.5).abs() < 1e-12,
            "{c:?}"
        );
    }

    #[test]
    fn a_line_found_from_the_track_gives_the_same_laps() {
        let (t, x, y) = rectangle(4.0, 0.2, 3.0);
        // The bottom side is faster, most in its middle: the line goes there.
        let speed: Vec<f64> = x
            .iter()
            .zip(&y)
            .map(|(&a, &b)| {
                if b == 0.0 {
                    25.0 - 0.01 * (a - 100.0).abs()
                } else {
                    20.0
                }
            })
            .collect();
        let line = auto_line(&x, &y, &speed, 15.0).unwrap();
        assert!((line.length() - 30.0).abs() < 1e-9);
        let c = crossings(&t, &x, &y, &line, default_min_away(&line));
        assert!(c.len() >= 3, "{c:?}");
        for lap in laps(&c) {
            assert!((lap.time() - 30.0).abs() < 1e-9, "{}", lap.time());
        }
    }

    #[test]
    fn a_track_that_never_reaches_the_line_has_no_laps() {
        let (t, x, y) = rectangle(2.0, 1.0, 0.0);
        let line = Line {
            a: (1000.0, 0.0),
            b: (1000.0, 10.0),
        };
        assert!(crossings(&t, &x, &y, &line, 100.0).is_empty());
        assert!(laps(&[5.0]).is_empty());
        assert!(auto_line(&[0.0], &[0.0], &[1.0], 10.0).is_none());
    }
}
