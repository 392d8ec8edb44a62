//! A ride split into the stretches that can be one trajectory.
//!
//! The tracker models a rider in motion: it divides by the speed, its
//! pendulum is unstable below walking pace, and its state is carried from
//! one fix to the next. Real ride files hold what breaks that: stops at
//! traffic lights, walking a bike, auto-pause gaps, receivers that lose the
//! fix in a tunnel and pick it up 500 m on. One such stretch inside an OCP
//! window makes the warm start impossible to roll out, and the window's
//! failure used to abort the ride.
//!
//! So the fixes are split first, and each moving segment is solved on its
//! own, starting on the path in the steady turn at its first fix (the
//! warm start's first node: the balance `phi = v^2 k / g`, upright after a
//! stop, [`super::solver`]):
//!
//! * **Slow**: a fix whose speed is below [`SegmentSettings::min_speed`]
//!   (about 2 m/s for a bicycle: walking pace, where nobody balances by
//!   leaning) is standing; its roll is 0.
//! * **Gap**: a time step longer than [`SegmentSettings::gap_intervals`]
//!   median fix intervals, and at least [`SegmentSettings::min_gap`], ends a
//!   segment: the path between the fixes is unknown (1 Hz: 5 s; a 3 s
//!   smart-recording log: 15 s; 10 Hz: 3 s).
//! * **Jump**: two fixes farther apart than the distance the vehicle could
//!   cover between them plus the receiver's error, `d > dt (2 max(v_i,
//!   v_{i+1}) + 5 m/s) + 20 m` with the logged speeds, end a segment: one
//!   of them is not where the rider was. (Without the 20 m a 25 Hz log's
//!   metre of noise between fixes 0.04 s apart reads as a jump.)
//!
//! A moving run shorter than [`SegmentSettings::min_length`] (or of fewer
//! than three fixes) is too short for the tracker's mesh and windows; its
//! fixes take the steady estimate and are reported as such.

use serde::{Deserialize, Serialize};

use crate::error::{check, Allowed, ParamError};

/// Position error allowed between two fixes before they are a jump, m:
/// several standard deviations of a fix's error, below the tens to
/// hundreds of metres of a receiver that lost its fix.
const JUMP_NOISE: f64 = 20.0;

/// Where a ride is split ([module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SegmentSettings {
    /// Slowest speed ridden as a moving vehicle, m/s: slower fixes are
    /// standing (roll 0). 2 m/s for a bicycle, walking pace.
    pub min_speed: f64,
    /// A time step longer than this many median fix intervals is a gap.
    pub gap_intervals: f64,
    /// Shortest time step that counts as a gap, s (whatever the fix rate:
    /// a 10 Hz logger's missed fix or two is no gap).
    pub min_gap: f64,
    /// Shortest moving run solved by the tracker, m.
    pub min_length: f64,
}

impl Default for SegmentSettings {
    fn default() -> Self {
        SegmentSettings {
            min_speed: 2.0,
            gap_intervals: 5.0,
            min_gap: 3.0,
            min_length: 20.0,
        }
    }
}

impl SegmentSettings {
    /// Check every value is usable.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, v) in [
            ("segments.min_speed", self.min_speed),
            ("segments.gap_intervals", self.gap_intervals),
            ("segments.min_gap", self.min_gap),
            ("segments.min_length", self.min_length),
        ] {
            check(name, v, Allowed::NonNegative)?;
        }
        Ok(())
    }
}

/// Why a segment ended where it did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SegmentEnd {
    /// The ride's last fix.
    RideEnd,
    /// The next fix is slower than `min_speed`.
    Slow,
    /// No fix for longer than the gap threshold.
    Gap,
    /// The next fix is farther than the vehicle could have gone.
    Jump,
}

/// A run of consecutive moving fixes, `first..=last`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Segment {
    /// Index of its first fix.
    pub first: usize,
    /// Index of its last fix.
    pub last: usize,
    /// Why it ended.
    pub end: SegmentEnd,
}

impl Segment {
    /// Number of fixes.
    pub fn fixes(&self) -> usize {
        self.last + 1 - self.first
    }
}

/// Median of the positive time steps of `t`, s
/// ([`leanest_core::series::median_positive_step`]; 1 when no step is
/// positive, fewer than two fixes included).
pub fn median_interval(t: &[f64]) -> f64 {
    leanest_core::series::median_positive_step(t, &mut vec![0.0; t.len()]).unwrap_or(1.0)
}

/// The time step beyond which fixes `t` are split ([`SegmentSettings`]).
pub fn gap_threshold(t: &[f64], cfg: &SegmentSettings) -> f64 {
    (cfg.gap_intervals * median_interval(t)).max(cfg.min_gap)
}

/// Split fixes at times `t`, positions `xy` (local plane, m) and speeds `v`
/// (m/s) into moving segments ([module docs](self)), in order. Fixes in no
/// segment are standing.
pub fn split(t: &[f64], xy: &[[f64; 2]], v: &[f64], cfg: &SegmentSettings) -> Vec<Segment> {
    let n = t.len().min(xy.len()).min(v.len());
    let gap = gap_threshold(&t[..n], cfg);
    let moving = |i: usize| v[i].is_finite() && v[i] >= cfg.min_speed;
    // Why the step from fix i to i + 1 cannot be ridden through, if it
    // cannot.
    let broken = |i: usize| -> Option<SegmentEnd> {
        let dt = t[i + 1] - t[i];
        if dt > gap {
            return Some(SegmentEnd::Gap);
        }
        let d = (xy[i + 1][0] - xy[i][0]).hypot(xy[i + 1][1] - xy[i][1]);
        let vmax = v[i].max(v[i + 1]);
        if d > dt * (2.0 * vmax + 5.0) + JUMP_NOISE {
            return Some(SegmentEnd::Jump);
        }
        None
    };
    let mut out = Vec::new();
    let mut start: Option<usize> = None;
    for i in 0..n {
        if !moving(i) {
            if let Some(a) = start.take() {
                out.push(Segment {
                    first: a,
                    last: i - 1,
                    end: SegmentEnd::Slow,
                });
            }
            continue;
        }
        if start.is_none() {
            start = Some(i);
        }
        if i + 1 == n {
            break;
        }
        if let Some(end) = broken(i) {
            if let Some(a) = start.take() {
                out.push(Segment {
                    first: a,
                    last: i,
                    end,
                });
            }
        }
    }
    if let Some(a) = start {
        out.push(Segment {
            first: a,
            last: n - 1,
            end: SegmentEnd::RideEnd,
        });
    }
    out
}

/// Speed up to which a segment is meshed at the `mesh` given, m/s: the
/// criterium's, on which the 0.5 m default was chosen.
pub const MESH_REFERENCE_SPEED: f64 = 12.5;

/// The mesh of a segment whose fixes have speeds `speeds`: `mesh`, or at
/// a median speed `v` above [`MESH_REFERENCE_SPEED`] `mesh v / 12.5`, so
/// the time step `h / v` stays the one the mesh has at 12.5 m/s (0.04 s
/// for 0.5 m). The dynamics' fastest mode, the pendulum's `1/T` = 3.4
/// rad/s, is then sampled at `omega dt` = 0.14 whatever the speed, where
/// RK4's local error is `(omega dt)^5 / 120` = 4e-7; a finer mesh at
/// motorcycle speeds only adds nodes (a 10 Hz fix at 26 m/s is 2.6 m
/// long).
pub(super) fn segment_mesh(mesh: f64, speeds: &[f64]) -> f64 {
    let mut v: Vec<f64> = speeds.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return mesh;
    }
    let mid = v.len() / 2;
    let (_, median, _) = v.select_nth_unstable_by(mid, f64::total_cmp);
    mesh * (*median / MESH_REFERENCE_SPEED).max(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The mesh keeps its time step above the reference speed and its
    /// length below it; a segment with no usable speed keeps the mesh.
    #[test]
    fn segment_mesh_holds_the_time_step() {
        assert_eq!(segment_mesh(0.5, &[3.0, 8.0, 12.0]), 0.5);
        let fast = segment_mesh(0.5, &[20.0, 25.0, 30.0, f64::NAN]);
        assert!(
            (fast / 25.0 - 0.5 / MESH_REFERENCE_SPEED).abs() < 1e-15,
            "{fast}"
        );
        assert_eq!(segment_mesh(0.5, &[f64::NAN]), 0.5);
        assert_eq!(segment_mesh(0.5, &[]), 0.5);
    }

    /// A straight ride along north at speeds `v`, one fix a second.
    fn ride(v: &[f64]) -> (Vec<f64>, Vec<[f64; 2]>) {
        let t: Vec<f64> = (0..v.len()).map(|i| i as f64).collect();
        let mut x = 0.0;
        let xy = v
            .iter()
            .map(|vi| {
                x += vi;
                [x, 0.0]
            })
            .collect();
        (t, xy)
    }

    #[test]
    fn a_stop_splits_the_ride() {
        let v = [5.0, 5.0, 5.0, 1.0, 0.0, 0.0, 3.0, 6.0, 6.0];
        let (t, xy) = ride(&v);
        let s = split(&t, &xy, &v, &SegmentSettings::default());
        assert_eq!(
            s,
            vec![
                Segment {
                    first: 0,
                    last: 2,
                    end: SegmentEnd::Slow
                },
                Segment {
                    first: 6,
                    last: 8,
                    end: SegmentEnd::RideEnd
                },
            ]
        );
    }

    #[test]
    fn a_gap_splits_the_ride() {
        let v = [5.0; 8];
        let (mut t, xy) = ride(&v);
        // 59 s without a fix after the fourth (an auto-pause): 5 median
        // intervals is 5 s.
        for ti in t.iter_mut().skip(4) {
            *ti += 59.0;
        }
        let s = split(&t, &xy, &v, &SegmentSettings::default());
        assert_eq!(s.len(), 2);
        assert_eq!((s[0].last, s[0].end), (3, SegmentEnd::Gap));
        assert_eq!(s[1].first, 4);
        // 4.9 s is no gap at 1 Hz (5 intervals), 5.1 s is.
        let shifted = |extra: f64| -> Vec<f64> {
            (0..8)
                .map(|i| i as f64 + if i >= 4 { extra } else { 0.0 })
                .collect()
        };
        let cfg = SegmentSettings::default();
        assert_eq!(split(&shifted(3.9), &xy, &v, &cfg).len(), 1);
        assert_eq!(split(&shifted(4.1), &xy, &v, &cfg).len(), 2);
        // At 10 Hz five intervals are 0.5 s, but the floor is 3 s: a
        // 2.9 s hole is no gap, 3.1 s is.
        let ten: Vec<f64> = (0..60).map(|i| i as f64 * 0.1).collect();
        let ten_xy: Vec<[f64; 2]> = ten.iter().map(|&ti| [5.0 * ti, 0.0]).collect();
        let hole = |h: f64| -> Vec<f64> {
            ten.iter()
                .map(|&ti| if ti >= 3.0 { ti + h } else { ti })
                .collect()
        };
        let fast = [5.0; 60];
        assert_eq!(split(&hole(2.8), &ten_xy, &fast, &cfg).len(), 1);
        assert_eq!(split(&hole(3.1), &ten_xy, &fast, &cfg).len(), 2);
    }

    #[test]
    fn a_position_jump_splits_the_ride() {
        let v = [5.0; 6];
        let (t, mut xy) = ride(&v);
        // 500 m in one second at 5 m/s.
        for p in xy.iter_mut().skip(3) {
            p[1] += 500.0;
        }
        let s = split(&t, &xy, &v, &SegmentSettings::default());
        assert_eq!(s.len(), 2);
        assert_eq!((s[0].last, s[0].end), (2, SegmentEnd::Jump));
    }

    /// A 25 Hz log at 40 m/s with 2 m of noise alternating between fixes
    /// (4 m from one fix to the next, more than the 3.4 m the vehicle
    /// covers in 0.04 s) is one segment: the receiver's error is no jump.
    #[test]
    fn fix_noise_at_25_hz_is_no_jump() {
        let t: Vec<f64> = (0..500).map(|i| i as f64 * 0.04).collect();
        let xy: Vec<[f64; 2]> = t
            .iter()
            .enumerate()
            .map(|(i, &ti)| [40.0 * ti, if i % 2 == 0 { 2.0 } else { -2.0 }])
            .collect();
        let v = vec![40.0; t.len()];
        assert_eq!(split(&t, &xy, &v, &SegmentSettings::default()).len(), 1);
    }

    #[test]
    fn slow_start_and_nan_speeds_are_standing() {
        let v = [0.0, f64::NAN, 4.0, 4.0, 4.0];
        let (t, xy) = ride(&v);
        let s = split(&t, &xy, &v, &SegmentSettings::default());
        assert_eq!(s.len(), 1);
        assert_eq!((s[0].first, s[0].last), (2, 4));
        assert!(split(&t, &xy, &[0.0; 5], &SegmentSettings::default()).is_empty());
        assert!(split(&[], &[], &[], &SegmentSettings::default()).is_empty());
    }
}
