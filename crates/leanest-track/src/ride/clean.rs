//! Cleaning raw records: drop what cannot be a fix, keep time strictly
//! increasing, remove receiver faults (stale fixes, position jumps,
//! altitude spikes: [`super::faults`]), and report gaps. Each rule reports
//! a [`Repair`].

use super::{faults, Repair, RideRecord};
use leanest_core::geodesy::{Geodetic, LocalNed};

/// Thresholds of [`clean`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CleanConfig {
    /// A time step longer than this (s) between fixes is a gap.
    pub gap: f64,
    /// A gap over which the rider moved less than this (m) is a pause, else a dropout.
    pub pause_distance: f64,
    /// Fastest a vehicle can go, m/s: a fix farther from the last one than
    /// this speed covers is not where the vehicle was.
    pub max_speed: f64,
    /// Strongest acceleration a vehicle can have, m/s^2: only a stronger one
    /// puts a fix this far off its neighbours' chord.
    pub max_accel: f64,
    /// A fix within this distance (m) of where the vehicle could be is
    /// never a jump: receiver noise, which the estimator copes with.
    pub jump_tolerance: f64,
    /// Fixes off the track are outliers when the track comes back within
    /// this time (s); if it does not, the track moved (a jump, kept).
    pub outlier_window: f64,
    /// Repeats of one position are stale when the logged speed over them
    /// adds up to more than this distance, m.
    pub stale_distance: f64,
    /// Fastest climb or descent, m/s.
    pub max_vertical_speed: f64,
    /// An altitude change within this (m) is never a spike: receiver noise.
    pub altitude_tolerance: f64,
}

impl Default for CleanConfig {
    fn default() -> Self {
        // 1 Hz loggers and "smart recording" (up to ~8 s between points on a
        // straight) are normal; beyond 10 s the track between fixes is unknown.
        CleanConfig {
            gap: 10.0,
            pause_distance: 10.0,
            // 360 km/h: road motorcycles top out near 90 m/s, the real
            // track session in the shared data at 61 m/s, cyclists at 25.
            max_speed: 100.0,
            // 3 g: no road tyre grips past about 1.5 g (a motorcycle's 47
            // degrees of lean is 1.07 g), so twice that is never riding.
            max_accel: 30.0,
            // Consumer receivers stray a few metres (sigma 2-5 m), slowly;
            // 20 m is 4 sigma of a poor one, and a 200 m spike is far past it.
            jump_tolerance: 20.0,
            // At 1 Hz, five fixes: a multipath excursion; a "jump" longer
            // than this is where the track is.
            outlier_window: 5.0,
            // Ten times the 0.1-1 m coordinate resolution of ride files, so
            // a slow vehicle whose fix rounds to the same value is moving.
            stale_distance: 2.0,
            // 30 m/s up a 30 % grade is 9 m/s; steeper is not a road.
            max_vertical_speed: 10.0,
            // GNSS height noise is about twice the horizontal (sigma 3-10 m)
            // but slow: 10 m from one fix to the next is a fault.
            altitude_tolerance: 10.0,
        }
    }
}

/// Clean `raw` (times in any origin, records in file order): drop invalid and
/// zero fixes, drop records repeating a timestamp or going back in time,
/// shift time so the first kept fix is `t = 0`, drop stale fixes and
/// position outliers, clear spiked altitudes, and report gaps. Records are
/// never reordered: a device clock that jumps back is a fault, and sorting
/// would splice two parts of the ride together.
pub fn clean(raw: Vec<RideRecord>, cfg: &CleanConfig) -> (Vec<RideRecord>, Vec<Repair>) {
    let (records, repairs, _) = clean_with_origin(raw, cfg);
    (records, repairs)
}

/// [`clean`], also returning the time origin it subtracted: the first kept
/// fix's time in the file's own clock (0 when nothing was kept).
pub fn clean_with_origin(
    raw: Vec<RideRecord>,
    cfg: &CleanConfig,
) -> (Vec<RideRecord>, Vec<Repair>, f64) {
    let mut repairs = Vec::new();
    let (mut zero, mut invalid) = (0, 0);
    let mut dup = (0usize, f64::NAN);
    let mut back = (0usize, f64::NAN);
    let mut out: Vec<RideRecord> = Vec::with_capacity(raw.len());
    for r in raw {
        let valid = r.t.is_finite()
            && r.lat_deg.is_finite()
            && r.lon_deg.is_finite()
            && r.lat_deg.abs() <= 90.0
            && r.lon_deg.abs() <= 180.0;
        if !valid {
            invalid += 1;
            continue;
        }
        if r.lat_deg == 0.0 && r.lon_deg == 0.0 {
            zero += 1;
            continue;
        }
        if let Some(last) = out.last() {
            if r.t == last.t {
                if dup.0 == 0 {
                    dup.1 = r.t;
                }
                dup.0 += 1;
                continue;
            }
            if r.t < last.t {
                if back.0 == 0 {
                    back.1 = r.t;
                }
                back.0 += 1;
                continue;
            }
        }
        let mut r = r;
        for v in [
            &mut r.alt,
            &mut r.speed,
            &mut r.distance,
            &mut r.power,
            &mut r.cadence,
            &mut r.heart_rate,
            &mut r.course,
            &mut r.roll_ref,
        ] {
            if v.is_some_and(|x| !x.is_finite()) {
                *v = None;
            }
        }
        out.push(r);
    }
    let t0 = out.first().map_or(0.0, |r| r.t);
    for r in &mut out {
        r.t -= t0;
    }
    if invalid > 0 {
        repairs.push(Repair::InvalidFix { count: invalid });
    }
    if zero > 0 {
        repairs.push(Repair::ZeroFix { count: zero });
    }
    if dup.0 > 0 {
        repairs.push(Repair::DuplicateTime {
            count: dup.0,
            first_t: dup.1 - t0,
        });
    }
    if back.0 > 0 {
        repairs.push(Repair::TimeWentBack {
            count: back.0,
            first_t: back.1 - t0,
        });
    }
    let (mut out, stale) = faults::drop_stale(out, cfg);
    repairs.extend(stale);
    if let Some(first) = out.first() {
        let plane = LocalNed::new(Geodetic {
            lat_deg: first.lat_deg,
            lon_deg: first.lon_deg,
            alt: 0.0,
        });
        let xy = |r: &RideRecord| {
            let p = plane.to_ned(Geodetic {
                lat_deg: r.lat_deg,
                lon_deg: r.lon_deg,
                alt: 0.0,
            });
            (p.n, p.e)
        };
        let ne: Vec<(f64, f64)> = out.iter().map(xy).collect();
        let (kept, jumps) = faults::drop_jumps(out, &ne, cfg);
        out = kept;
        repairs.extend(jumps);
        repairs.extend(faults::clear_altitude_spikes(&mut out, cfg));
        let ne: Vec<(f64, f64)> = out.iter().map(xy).collect();
        repairs.extend(faults::check_speed_scale(&mut out, &ne));
        for w in out.windows(2) {
            let dt = w[1].t - w[0].t;
            if dt > cfg.gap {
                let (a, b) = (xy(&w[0]), xy(&w[1]));
                let d = (b.0 - a.0).hypot(b.1 - a.1);
                repairs.push(if d < cfg.pause_distance {
                    Repair::Pause {
                        t: w[0].t,
                        duration: dt,
                    }
                } else {
                    Repair::Dropout {
                        t: w[0].t,
                        duration: dt,
                        distance: d,
                    }
                });
            }
        }
    }
    (out, repairs, t0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec(t: f64, lat: f64, lon: f64) -> RideRecord {
        RideRecord::at(t, lat, lon)
    }

    #[test]
    fn every_rule_reports() {
        let raw = vec![
            rec(100.0, 0.0, 0.0),  // zero fix
            rec(101.0, 45.0, 7.0), // first kept: t = 0
            rec(101.0, 45.0, 7.0), // duplicate
            rec(102.0, 45.0001, 7.0),
            rec(101.5, 45.0, 7.0),    // back in time
            rec(130.0, 45.0001, 7.0), // pause 28 s, no movement
            rec(160.0, 45.01, 7.0),   // dropout 30 s, ~1.1 km
            rec(161.0, f64::NAN, 7.0),
        ];
        let (out, rep) = clean(raw, &CleanConfig::default());
        let ts: Vec<f64> = out.iter().map(|r| r.t).collect();
        assert_eq!(ts, vec![0.0, 1.0, 29.0, 59.0]);
        assert!(rep.contains(&Repair::ZeroFix { count: 1 }));
        assert!(rep.contains(&Repair::InvalidFix { count: 1 }));
        assert!(rep.contains(&Repair::DuplicateTime {
            count: 1,
            first_t: 0.0
        }));
        assert!(rep.contains(&Repair::TimeWentBack {
            count: 1,
            first_t: 0.5
        }));
        assert!(rep.contains(&Repair::Pause {
            t: 1.0,
            duration: 28.0
        }));
        let drop = rep.iter().find_map(|r| match r {
            Repair::Dropout { distance, .. } => Some(*distance),
            _ => None,
        });
        // 0.0099 deg of latitude at 45 deg is about 1100 m.
        assert!(drop.is_some_and(|d| (d - 1100.0).abs() < 10.0), "{drop:?}");
    }
}
