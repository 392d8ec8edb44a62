//! Receiver faults the cleaner removes once time is strictly increasing:
//! stale fixes, position jumps and altitude spikes ([`super::clean`] runs
//! them in that order and reports each with its own [`Repair`]).
//!
//! - **Stale fixes.** A receiver that loses the sky often repeats its last
//!   fix with fresh time stamps. A run of fixes at one position is stale
//!   when the logged speeds over the repeats add up to more than
//!   `stale_distance` (steps longer than `gap` not counted): the device
//!   says it moved, the position says not. The
//!   first fix of the run (the real one) is kept, the repeats dropped. A
//!   stop (speed about 0) or a file without speed keeps its repeats. This
//!   runs first: a held fix followed by a fresh one looks like a jump.
//! - **Position jumps.** From the last kept fix `a`, a fix `b` farther than
//!   `jump_tolerance` and faster than `max_speed` cannot be where the
//!   vehicle was. If a later fix within `outlier_window` is reachable from
//!   `a` again, the track came back: the fixes between are outliers and
//!   dropped. If none is, the track resumed at the new place (a tunnel, a
//!   receiver restart): `b` is kept and the jump reported as a
//!   [`Repair::Dropout`], since where the vehicle went in between is
//!   unknown. A fix within reach of both neighbours but off their chord by
//!   more than `jump_tolerance`, which only an acceleration over `max_accel`
//!   could put there (a vehicle under constant acceleration `acc` strays
//!   `acc * dt1 * dt2 / 2` from the chord of its neighbours, `dt1`, `dt2`
//!   the times to them), is an out-and-back spike and dropped too.
//! - **Altitude spikes.** The same walk on the altitudes, a change beyond
//!   `altitude_tolerance + max_vertical_speed * dt` being unreachable; a
//!   spiked altitude is set to `None` (the fix stays: its position is
//!   fine, and the slope fit bridges missing altitudes). A step that
//!   persists (a barometer re-zeroed) is kept.

use super::{CleanConfig, Repair, RideRecord, STILL_DEG};

/// How many and the first time of a kind of fault.
#[derive(Default)]
struct Tally {
    count: usize,
    first_t: f64,
}

impl Tally {
    fn add(&mut self, t: f64) {
        if self.count == 0 {
            self.first_t = t;
        }
        self.count += 1;
    }
}

/// Drop stale repeats of a held fix.
pub(super) fn drop_stale(
    recs: Vec<RideRecord>,
    cfg: &CleanConfig,
) -> (Vec<RideRecord>, Option<Repair>) {
    let same = |a: &RideRecord, b: &RideRecord| {
        (a.lat_deg - b.lat_deg).abs() < STILL_DEG && (a.lon_deg - b.lon_deg).abs() < STILL_DEG
    };
    let mut keep = vec![true; recs.len()];
    let mut tally = Tally::default();
    let mut i = 0;
    while i < recs.len() {
        let mut j = i + 1;
        while j < recs.len() && same(&recs[i], &recs[j]) {
            j += 1;
        }
        // Across a gap the speed of one instant says nothing of the distance.
        let claimed: f64 = (i + 1..j)
            .map(|k| {
                (
                    recs[k].speed.unwrap_or(0.0).max(0.0),
                    recs[k].t - recs[k - 1].t,
                )
            })
            .filter(|&(_, dt)| dt <= cfg.gap)
            .map(|(v, dt)| v * dt)
            .sum();
        if claimed > cfg.stale_distance {
            for k in i + 1..j {
                keep[k] = false;
                tally.add(recs[k].t);
            }
        }
        i = j;
    }
    let out = recs
        .into_iter()
        .zip(keep)
        .filter_map(|(r, k)| k.then_some(r))
        .collect();
    let rep = (tally.count > 0).then_some(Repair::StaleFix {
        count: tally.count,
        first_t: tally.first_t,
    });
    (out, rep)
}

/// What [`walk`] found: which of its indices are outliers, and the jumps
/// it accepted as `(last kept before, first after)`.
struct Walk {
    outlier: Vec<bool>,
    jumps: Vec<(usize, usize)>,
}

/// Walk the samples `0..t.len()` keeping a reference (the last good one):
/// `reach(a, b)` says sample `b` is possible after `a`, `spike(a, b, c)`
/// that `b` lies off its neighbours' path. After an unreachable sample
/// `i`, the track has come back at the first later `j` (within `window`)
/// that the reference reaches and `i` does not: `i` was off both ways.
/// A `j` that both reach is no evidence (over a long enough time anything
/// is reachable), so a step that persists is a jump, not outliers. The
/// first sample is taken as good (there is nothing to judge it by).
fn walk(
    t: &[f64],
    window: f64,
    reach: impl Fn(usize, usize) -> bool,
    spike: impl Fn(usize, usize, usize) -> bool,
) -> Walk {
    let n = t.len();
    let mut w = Walk {
        outlier: vec![false; n],
        jumps: Vec::new(),
    };
    let (mut a, mut i) = (0, 1);
    while i < n {
        if !reach(a, i) {
            let back = (i + 1..n)
                .take_while(|&j| t[j] - t[i] <= window)
                .find(|&j| reach(a, j) && !reach(i, j));
            match back {
                Some(j) => {
                    w.outlier[i..j].iter_mut().for_each(|o| *o = true);
                    a = j;
                    i = j + 1;
                }
                None => {
                    w.jumps.push((a, i));
                    a = i;
                    i += 1;
                }
            }
            continue;
        }
        if i + 1 < n && spike(a, i, i + 1) {
            w.outlier[i] = true;
        } else {
            a = i;
        }
        i += 1;
    }
    w
}

/// Drop position outliers; `xy` are the fixes' local (north, east), m.
pub(super) fn drop_jumps(
    recs: Vec<RideRecord>,
    xy: &[(f64, f64)],
    cfg: &CleanConfig,
) -> (Vec<RideRecord>, Vec<Repair>) {
    let t: Vec<f64> = recs.iter().map(|r| r.t).collect();
    let dist = |a: (f64, f64), b: (f64, f64)| (b.0 - a.0).hypot(b.1 - a.1);
    let reach = |a: usize, b: usize| {
        let d = dist(xy[a], xy[b]);
        d <= cfg.jump_tolerance || d <= cfg.max_speed * (t[b] - t[a])
    };
    // How far `b` lies off the chord from `a` to `c`, m.
    let off = |a: usize, b: usize, c: usize| {
        let f = (t[b] - t[a]) / (t[c] - t[a]);
        let on_chord = (
            xy[a].0 + f * (xy[c].0 - xy[a].0),
            xy[a].1 + f * (xy[c].1 - xy[a].1),
        );
        dist(xy[b], on_chord)
    };
    // When `c` is the spike, `b` lies off the chord to it too (half as
    // far at 1 Hz): `c` off the chord from `a` to the fix after it by more
    // than `b` is the one to drop, at its turn.
    let spike = |a: usize, b: usize, c: usize| {
        let o = off(a, b, c);
        reach(a, c)
            && o > cfg.jump_tolerance
            && 2.0 * o / ((t[b] - t[a]) * (t[c] - t[b])) > cfg.max_accel
            && (c + 1 >= t.len() || off(a, c, c + 1) < o)
    };
    let w = walk(&t, cfg.outlier_window, reach, spike);
    let mut repairs: Vec<Repair> = w
        .jumps
        .iter()
        .map(|&(a, b)| Repair::Dropout {
            t: t[a],
            duration: t[b] - t[a],
            distance: dist(xy[a], xy[b]),
        })
        .collect();
    let mut tally = Tally::default();
    let mut out = Vec::with_capacity(recs.len());
    for (r, bad) in recs.into_iter().zip(&w.outlier) {
        if *bad {
            tally.add(r.t);
        } else {
            out.push(r);
        }
    }
    if tally.count > 0 {
        repairs.insert(
            0,
            Repair::PositionJump {
                count: tally.count,
                first_t: tally.first_t,
            },
        );
    }
    (out, repairs)
}

/// Set spiked altitudes to `None`.
pub(super) fn clear_altitude_spikes(recs: &mut [RideRecord], cfg: &CleanConfig) -> Option<Repair> {
    let idx: Vec<usize> = (0..recs.len()).filter(|&i| recs[i].alt.is_some()).collect();
    let t: Vec<f64> = idx.iter().map(|&i| recs[i].t).collect();
    let h: Vec<f64> = idx
        .iter()
        .map(|&i| recs[i].alt.unwrap_or(f64::NAN))
        .collect();
    let reach = |a: usize, b: usize| {
        (h[b] - h[a]).abs() <= cfg.altitude_tolerance + cfg.max_vertical_speed * (t[b] - t[a])
    };
    let w = walk(&t, cfg.outlier_window, reach, |_, _, _| false);
    let mut tally = Tally::default();
    for (k, &i) in idx.iter().enumerate() {
        if w.outlier[k] {
            recs[i].alt = None;
            tally.add(recs[i].t);
        }
    }
    (tally.count > 0).then_some(Repair::AltitudeSpike {
        count: tally.count,
        first_t: tally.first_t,
    })
}

/// Fewest fix pairs [`check_speed_scale`] judges a speed channel by.
const SPEED_PAIRS: usize = 20;

/// Largest factor between the logged speed and the fixes' own before the
/// logged speed is called wrong: the chord between 1 Hz fixes in a 20 m
/// radius at 8 m/s is 1 % short of the arc, a receiver's Doppler speed
/// agrees with the positions to a few per cent, and the unit errors this
/// catches are 1.609 (mph / km/h), 3.6 (km/h / m/s) or 2.237 (mph / m/s).
const SPEED_TOLERANCE: f64 = 1.2;

/// Compare the logged speed with the speed between consecutive fixes (at
/// most 3 s apart, both logged speeds at least 3 m/s, positions `ne`): if
/// their median ratio is off by more than [`SPEED_TOLERANCE`], the logged
/// speed is removed from every record and reported (the pipeline then
/// takes `ds/dt` of the fixes).
pub(super) fn check_speed_scale(out: &mut [RideRecord], ne: &[(f64, f64)]) -> Option<Repair> {
    let mut ratios: Vec<f64> = out
        .windows(2)
        .zip(ne.windows(2))
        .filter_map(|(w, p)| {
            let dt = w[1].t - w[0].t;
            let (a, b) = (w[0].speed?, w[1].speed?);
            let d = (p[1].0 - p[0].0).hypot(p[1].1 - p[0].1);
            (dt > 0.0 && dt <= 3.0 && a >= 3.0 && b >= 3.0 && d > 0.0)
                .then(|| 0.5 * (a + b) / (d / dt))
        })
        .collect();
    if ratios.len() < SPEED_PAIRS {
        return None;
    }
    let mid = ratios.len() / 2;
    let ratio = *ratios.select_nth_unstable_by(mid, f64::total_cmp).1;
    if (1.0 / SPEED_TOLERANCE..=SPEED_TOLERANCE).contains(&ratio) {
        return None;
    }
    for r in out.iter_mut() {
        r.speed = None;
    }
    Some(Repair::SpeedMismatch {
        ratio,
        pairs: ratios.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::super::clean;
    use super::*;

    /// A ride north at `v` m/s, `n` fixes at `rate` Hz, from 45 N 7 E.
    fn north(n: usize, v: f64, rate: f64) -> Vec<RideRecord> {
        (0..n)
            .map(|k| {
                let t = k as f64 / rate;
                let mut r = RideRecord::at(t, 45.0 + v * t / 111_132.0, 7.0);
                r.speed = Some(v);
                r.alt = Some(100.0 + 0.1 * t);
                r
            })
            .collect()
    }

    /// Metres to degrees of latitude near 45 N.
    const M: f64 = 1.0 / 111_132.0;

    #[test]
    fn a_spike_out_and_back_is_dropped() {
        for (rate, off) in [(1.0, 200.0), (10.0, 200.0), (1.0, 40.0)] {
            let mut raw = north(30, 10.0, rate);
            raw[10].lon_deg += off * M / 0.707;
            let (out, rep) = clean(raw, &CleanConfig::default());
            assert_eq!(out.len(), 29, "{rate} Hz, {off} m: {rep:?}");
            assert!(out.iter().all(|r| r.lon_deg == 7.0));
            let first_t = 10.0 / rate;
            assert_eq!(rep, vec![Repair::PositionJump { count: 1, first_t }]);
        }
    }

    #[test]
    fn a_run_off_the_track_is_dropped() {
        let mut raw = north(30, 10.0, 1.0);
        for r in &mut raw[10..13] {
            r.lon_deg += 500.0 * M;
        }
        let (out, rep) = clean(raw, &CleanConfig::default());
        assert_eq!(out.len(), 27, "{rep:?}");
        assert_eq!(
            rep,
            vec![Repair::PositionJump {
                count: 3,
                first_t: 10.0
            }]
        );
    }

    #[test]
    fn a_jump_that_stays_is_a_dropout() {
        let mut raw = north(30, 10.0, 1.0);
        for r in &mut raw[10..] {
            r.lat_deg += 2000.0 * M;
        }
        let (out, rep) = clean(raw, &CleanConfig::default());
        assert_eq!(out.len(), 30, "{rep:?}");
        assert!(
            matches!(&rep[..], [Repair::Dropout { t, duration, distance }]
                if *t == 9.0 && *duration == 1.0 && (distance - 2010.0).abs() < 1.0),
            "{rep:?}"
        );
    }

    #[test]
    fn noise_and_hard_riding_are_not_faults() {
        // 60 m/s at 10 Hz, 1 m jitter, turning at 1.5 g: nothing dropped.
        let raw: Vec<RideRecord> = (0..600)
            .map(|k| {
                let t = k as f64 * 0.1;
                let (radius, v) = (250.0, 60.0);
                let th = v * t / radius;
                let jitter = if k % 2 == 0 { 1.0 } else { -1.0 };
                let mut r = RideRecord::at(
                    t,
                    45.0 + (radius * th.sin() + jitter) * M,
                    7.0 + radius * (1.0 - th.cos()) * M / 0.707,
                );
                r.speed = Some(v);
                r
            })
            .collect();
        let (out, rep) = clean(raw, &CleanConfig::default());
        assert_eq!((out.len(), rep), (600, vec![]));
    }

    #[test]
    fn a_held_fix_is_stale_but_a_stop_is_not() {
        let mut raw = north(30, 10.0, 1.0);
        for k in 11..14 {
            raw[k].lat_deg = raw[10].lat_deg;
        }
        let (out, rep) = clean(raw, &CleanConfig::default());
        assert_eq!(out.len(), 27, "{rep:?}");
        assert_eq!(
            rep,
            vec![Repair::StaleFix {
                count: 3,
                first_t: 11.0
            }]
        );
        // A stop: the same repeats with speed 0, or without speed.
        for speed in [Some(0.0), None] {
            let mut raw = north(30, 10.0, 1.0);
            for k in 10..30 {
                raw[k].lat_deg = raw[10].lat_deg
                    + if k > 14 {
                        (k - 14) as f64 * 10.0 * M
                    } else {
                        0.0
                    };
                if k <= 14 {
                    raw[k].speed = speed;
                }
            }
            let (out, rep) = clean(raw, &CleanConfig::default());
            assert_eq!((out.len(), rep), (30, vec![]), "{speed:?}");
        }
    }

    #[test]
    fn an_altitude_spike_is_cleared() {
        let mut raw = north(30, 10.0, 1.0);
        raw[10].alt = Some(400.0);
        raw[20].alt = Some(110.0);
        let (out, rep) = clean(raw, &CleanConfig::default());
        assert_eq!(out.len(), 30);
        assert_eq!(out[10].alt, None);
        assert_eq!(out[20].alt, Some(110.0), "within tolerance");
        assert_eq!(
            rep,
            vec![Repair::AltitudeSpike {
                count: 1,
                first_t: 10.0
            }]
        );
        // A step that stays is kept.
        let mut raw = north(30, 10.0, 1.0);
        for r in &mut raw[10..] {
            r.alt = r.alt.map(|h| h + 50.0);
        }
        let (out, rep) = clean(raw, &CleanConfig::default());
        assert!(
            out.iter().all(|r| r.alt.is_some()) && rep.is_empty(),
            "{rep:?}"
        );
    }

    /// A speed logged in mph under a km/h label reads 1.609 times too
    /// slow: it is set aside and reported; a right one is kept.
    #[test]
    fn a_mislabelled_speed_unit_is_set_aside() {
        let mut recs = north(100, 20.0, 10.0);
        for r in recs.iter_mut() {
            r.speed = Some(20.0 / 1.609);
        }
        let (out, rep) = clean(recs, &CleanConfig::default());
        let ratio = rep.iter().find_map(|r| match r {
            Repair::SpeedMismatch { ratio, .. } => Some(*ratio),
            _ => None,
        });
        assert!(
            ratio.is_some_and(|q| (q - 1.0 / 1.609).abs() < 1e-3),
            "{rep:?}"
        );
        assert!(out.iter().all(|r| r.speed.is_none()));
        let (out, rep) = clean(north(100, 20.0, 10.0), &CleanConfig::default());
        assert!(rep
            .iter()
            .all(|r| !matches!(r, Repair::SpeedMismatch { .. })));
        assert!(out.iter().all(|r| r.speed == Some(20.0)));
    }
}
