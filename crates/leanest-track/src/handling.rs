//! Bike-handling figures from a fitted track (issue items 6 and 7): road
//! slope from altitude, road-plane accelerations, corners, and friction use.
//!
//! Conventions: slope positive uphill (rad), curvature positive turning right
//! (1/m), `acc_lat` positive to the right (m/s²), roll positive leaning right.

use crate::error::{check, Allowed, ParamError};
use leanest_core::series::interp_clamped;

/// Why a handling figure could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HandlingError {
    /// Input series of different lengths.
    #[error("series lengths differ: {names} ({lengths:?})")]
    Length {
        /// The series, comma-separated.
        names: &'static str,
        /// Their lengths, in that order.
        lengths: Vec<usize>,
    },
    /// Too few usable samples.
    #[error("need at least {needed} finite samples, got {got}")]
    TooFew {
        /// Minimum.
        needed: usize,
        /// Available.
        got: usize,
    },
    /// A parameter is out of range.
    #[error("invalid parameter: {0}")]
    Config(#[from] ParamError),
}

/// Road slope as a function of arc length, from altitude samples by local
/// linear regression: at each grid station `s_g` the altitude within
/// `± window/2` is fitted by `h ≈ h0 + m (s - s_g)` with tricube weights
/// `(1 - |2(s - s_g)/window|³)³`, and the slope is `atan(m)`. A straight-line
/// fit through a window averages GPS altitude noise (σ of a few metres) down
/// to `σ / (window √n / √12)` in `m`; 100 m windows give about 0.5 % slope
/// noise at 1 Hz and 8 m/s.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadSlope {
    grid: Vec<f64>,
    slope: Vec<f64>,
}

impl RoadSlope {
    /// Fit from `(s_i, altitude_i)` (non-finite altitudes skipped), regression
    /// window `window` m, output grid every `window / 4` m.
    pub fn fit(s: &[f64], alt: &[f64], window: f64) -> Result<RoadSlope, HandlingError> {
        if s.len() != alt.len() {
            return Err(HandlingError::Length {
                names: "s, alt",
                lengths: vec![s.len(), alt.len()],
            });
        }
        check("window", window, Allowed::Positive)?;
        let pts: Vec<(f64, f64)> = s
            .iter()
            .zip(alt)
            .filter(|(a, b)| a.is_finite() && b.is_finite())
            .map(|(a, b)| (*a, *b))
            .collect();
        if pts.len() < 3 {
            return Err(HandlingError::TooFew {
                needed: 3,
                got: pts.len(),
            });
        }
        let (lo, hi) = pts
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.0), b.max(p.0))
            });
        let step = window / 4.0;
        let n = ((hi - lo) / step).ceil() as usize + 1;
        let mut sorted = pts;
        sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut grid = Vec::with_capacity(n);
        let mut slope = Vec::with_capacity(n);
        let half = 0.5 * window;
        for g in 0..n {
            let sg = lo + g as f64 * step;
            let a = sorted.partition_point(|p| p.0 < sg - half);
            let b = sorted.partition_point(|p| p.0 <= sg + half);
            let (mut sw, mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for &(x, y) in &sorted[a..b] {
                let d = x - sg;
                let w = (1.0 - (d / half).abs().powi(3)).max(0.0).powi(3);
                sw += w;
                sx += w * d;
                sy += w * y;
                sxx += w * d * d;
                sxy += w * d * y;
            }
            let det = sw * sxx - sx * sx;
            // Too few points in the window to define a slope: left out of the grid.
            if b - a >= 3 && det > 1e-9 * sw * sxx.max(1e-300) {
                grid.push(sg);
                slope.push(((sw * sxy - sx * sy) / det).atan());
            }
        }
        if grid.is_empty() {
            return Err(HandlingError::TooFew { needed: 3, got: 0 });
        }
        Ok(RoadSlope { grid, slope })
    }
    /// Slope at arc length `s`, rad (positive uphill), linear between grid
    /// stations and constant beyond the ends.
    pub fn slope(&self, s: f64) -> f64 {
        interp_clamped(&self.grid, &self.slope, s)
    }
}

/// Longitudinal acceleration `a = v dv/ds = d(v²/2)/ds` at each station,
/// m/s², by central differences of `v²/2` in `s` (one-sided at the ends).
/// Stations repeating an arc length get the neighbouring value.
pub fn acc_long(s: &[f64], v: &[f64]) -> Result<Vec<f64>, HandlingError> {
    if s.len() != v.len() {
        return Err(HandlingError::Length {
            names: "s, v",
            lengths: vec![s.len(), v.len()],
        });
    }
    let n = s.len();
    if n < 2 {
        return Err(HandlingError::TooFew { needed: 2, got: n });
    }
    let e = |i: usize| 0.5 * v[i] * v[i];
    Ok((0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            let ds = s[b] - s[a];
            if ds > 1e-9 {
                (e(b) - e(a)) / ds
            } else {
                0.0
            }
        })
        .collect())
}

/// Lateral (centripetal) acceleration `v² κ`, m/s², positive to the right.
pub fn acc_lat(v: f64, curvature: f64) -> f64 {
    v * v * curvature
}

/// Thresholds of [`corners`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct CornerConfig {
    /// A corner starts where |κ| rises above this, 1/m (radius 1/enter).
    pub enter: f64,
    /// ... and ends where |κ| falls below this (hysteresis: `exit < enter`), 1/m.
    pub exit: f64,
    /// Corners shorter than this are dropped, m.
    pub min_length: f64,
}

impl Default for CornerConfig {
    fn default() -> Self {
        // Radius under 100 m starts a corner, over 200 m ends it.
        CornerConfig {
            enter: 0.01,
            exit: 0.005,
            min_length: 5.0,
        }
    }
}

/// One corner: a contiguous stretch of |curvature| above the thresholds.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Corner {
    /// First and last sample index.
    pub start: usize,
    /// Last sample index (inclusive).
    pub end: usize,
    /// Arc length at entry and exit, m.
    pub s_start: f64,
    /// Arc length at exit, m.
    pub s_end: f64,
    /// +1 right-hand, -1 left-hand.
    pub direction: i8,
    /// Speed at entry, m/s.
    pub entry_speed: f64,
    /// Speed at exit, m/s.
    pub exit_speed: f64,
    /// Lowest speed inside, m/s.
    pub min_speed: f64,
    /// Smallest radius `1 / max |κ|`, m.
    pub radius: f64,
    /// Largest |acc_lat| = v² |κ|, m/s².
    pub peak_acc_lat: f64,
    /// Largest |roll| (rad) if a roll series was given.
    pub peak_lean: Option<f64>,
}

/// Segment corners from per-sample arc length, curvature and speed (and
/// optionally roll, rad): a corner is entered when |κ| exceeds `enter` and
/// left when it drops below `exit` or changes sign (an S-bend is two corners).
pub fn corners(
    s: &[f64],
    curvature: &[f64],
    speed: &[f64],
    roll: Option<&[f64]>,
    cfg: &CornerConfig,
) -> Result<Vec<Corner>, HandlingError> {
    let n = s.len();
    if curvature.len() != n || speed.len() != n || roll.is_some_and(|r| r.len() != n) {
        let mut lengths = vec![n, curvature.len(), speed.len()];
        lengths.extend(roll.map(<[f64]>::len));
        return Err(HandlingError::Length {
            names: "s, curvature, speed, roll",
            lengths,
        });
    }
    check("exit", cfg.exit, Allowed::NonNegative)?;
    check("min_length", cfg.min_length, Allowed::NonNegative)?;
    if cfg.enter.is_nan() || cfg.enter <= cfg.exit {
        return Err(ParamError::NotSmaller {
            name: "exit",
            value: cfg.exit,
            other: "enter",
            limit: cfg.enter,
        }
        .into());
    }
    let mut out = Vec::new();
    let mut i = 0;
    while i < n {
        if curvature[i].is_nan() || curvature[i].abs() <= cfg.enter {
            i += 1;
            continue;
        }
        let sign = curvature[i].signum();
        // Back up to where |κ| first exceeded `exit` on the way in.
        let mut a = i;
        while a > 0 && curvature[a - 1] * sign > cfg.exit {
            a -= 1;
        }
        let mut b = i;
        while b + 1 < n && curvature[b + 1] * sign > cfg.exit {
            b += 1;
        }
        if s[b] - s[a] >= cfg.min_length {
            let idx = a..=b;
            let kmax = idx.clone().map(|k| curvature[k].abs()).fold(0.0, f64::max);
            out.push(Corner {
                start: a,
                end: b,
                s_start: s[a],
                s_end: s[b],
                direction: sign as i8,
                entry_speed: speed[a],
                exit_speed: speed[b],
                min_speed: idx.clone().map(|k| speed[k]).fold(f64::INFINITY, f64::min),
                radius: 1.0 / kmax,
                peak_acc_lat: idx
                    .clone()
                    .map(|k| acc_lat(speed[k], curvature[k]).abs())
                    .fold(0.0, f64::max),
                peak_lean: roll.map(|r| idx.clone().map(|k| r[k].abs()).fold(0.0, f64::max)),
            });
        }
        i = b + 1;
    }
    Ok(out)
}

/// Time share spent above fractions of the friction ellipse.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FrictionUse {
    /// Friction-ellipse use `u = sqrt((ax/(μx g))² + (ay/(μy g))²)` per sample.
    pub usage: Vec<f64>,
    /// `(fraction, share of time with u > fraction)` for each requested fraction.
    pub above: Vec<(f64, f64)>,
    /// Largest `u`.
    pub peak: f64,
}

/// Friction use of the g-g points `(acc_long, acc_lat)` (m/s²) sampled at
/// times `t` (s), with longitudinal and lateral friction coefficients
/// `mu_x`, `mu_y`. Each sample weighs half the time to each neighbour, so
/// uneven sampling (smart recording, dropouts) does not bias the shares.
pub fn friction_use(
    t: &[f64],
    acc_long: &[f64],
    acc_lat: &[f64],
    mu_x: f64,
    mu_y: f64,
    fractions: &[f64],
) -> Result<FrictionUse, HandlingError> {
    let n = t.len();
    if acc_long.len() != n || acc_lat.len() != n {
        return Err(HandlingError::Length {
            names: "t, acc_long, acc_lat",
            lengths: vec![n, acc_long.len(), acc_lat.len()],
        });
    }
    check("mu_x", mu_x, Allowed::Positive)?;
    check("mu_y", mu_y, Allowed::Positive)?;
    if n < 2 {
        return Err(HandlingError::TooFew { needed: 2, got: n });
    }
    let g = leanest_core::G;
    let usage: Vec<f64> = acc_long
        .iter()
        .zip(acc_lat)
        .map(|(ax, ay)| ((ax / (mu_x * g)).powi(2) + (ay / (mu_y * g)).powi(2)).sqrt())
        .collect();
    let w: Vec<f64> = (0..n)
        .map(|i| 0.5 * (t[(i + 1).min(n - 1)] - t[i.saturating_sub(1)]).max(0.0))
        .collect();
    let total: f64 = w
        .iter()
        .zip(&usage)
        .filter(|(_, u)| u.is_finite())
        .map(|(w, _)| w)
        .sum();
    let above = fractions
        .iter()
        .map(|&f| {
            let t_above: f64 = w
                .iter()
                .zip(&usage)
                .filter(|(_, &u)| u > f)
                .map(|(w, _)| w)
                .sum();
            (f, if total > 0.0 { t_above / total } else { 0.0 })
        })
        .collect();
    let peak = usage
        .iter()
        .copied()
        .filter(|u| u.is_finite())
        .fold(0.0, f64::max);
    Ok(FrictionUse { usage, above, peak })
}
