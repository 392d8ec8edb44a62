//! The GPS pipeline on rides that stop, pause and lose their fix: every
//! fix gets an estimate and a source, the moving stretches are solved by
//! the tracker, the standing ones are upright.

use leanest_track::clothoid::FitMethod;
use leanest_track::ocp::pipeline::{
    estimate, GpsMethod, SOURCE_OCP, SOURCE_STANDING, SOURCE_STEADY,
};
use leanest_track::ocp::segments::SegmentEnd;
use leanest_track::ocp::Params;
use leanest_track::ride::{Ride, RideRecord};

const LAT0: f64 = 46.0;
const M_PER_DEG: f64 = 111_320.0;

/// One stretch of a ride: `secs` seconds at `speed` m/s turning at
/// `curvature` 1/m (a stop when the speed is 0).
struct Leg {
    secs: usize,
    speed: f64,
    curvature: f64,
}

/// Fixes at 1 Hz along the legs, with a receiver's few-decimetre jitter
/// at a stop (deterministic, so the test is repeatable).
fn ride(legs: &[Leg]) -> Vec<RideRecord> {
    let (mut n, mut e, mut heading) = (0.0f64, 0.0f64, 0.0f64);
    let mut out = Vec::new();
    let mut t = 0.0;
    for leg in legs {
        for i in 0..leg.secs {
            // Ten substeps a second for the heading's integration.
            for _ in 0..10 {
                let ds = leg.speed * 0.1;
                heading += leg.curvature * ds;
                n += ds * heading.cos();
                e += ds * heading.sin();
            }
            let jitter = if leg.speed == 0.0 {
                0.3 * ((i * 7 % 5) as f64 - 2.0) / 2.0
            } else {
                0.0
            };
            let lat = LAT0 + (n + jitter) / M_PER_DEG;
            let lon = 7.0 + (e - jitter) / (M_PER_DEG * LAT0.to_radians().cos());
            let mut r = RideRecord::at(t, lat, lon);
            r.speed = Some(leg.speed);
            r.alt = Some(500.0);
            out.push(r);
            t += 1.0;
        }
    }
    out
}

fn legs_with_a_stop() -> Vec<Leg> {
    let go = |secs, curvature| Leg {
        secs,
        speed: 8.0,
        curvature,
    };
    vec![
        go(30, 0.0),
        go(10, 1.0 / 40.0),
        go(30, 0.0),
        Leg {
            secs: 40,
            speed: 0.0,
            curvature: 0.0,
        },
        go(30, 0.0),
        go(10, -1.0 / 40.0),
        go(30, 0.0),
    ]
}

fn estimated(
    records: Vec<RideRecord>,
    method: GpsMethod,
) -> leanest_track::ocp::pipeline::Estimate {
    let ride = Ride::from_records("test", records, Vec::new()).expect("ride");
    estimate(
        &ride,
        method,
        FitMethod::default(),
        0.5,
        &Params::default(),
        &mut |_, _| {},
    )
    .expect("estimate")
}

/// A 40 s stop at a traffic light splits the ride: the stop's fixes are
/// standing with no lean, the two moving stretches are each solved from
/// upright, and their corners lean the right way by about the balance
/// `atan(v^2 k / g)` = 9.3 deg.
#[test]
fn a_stop_is_standing_and_both_sides_are_solved() {
    let est = estimated(ride(&legs_with_a_stop()), GpsMethod::Ocp);
    let sum = &est.summary;
    assert_eq!(sum.segments.len(), 2, "{sum:?}");
    assert_eq!(sum.segments[0].end, SegmentEnd::Slow);
    assert_eq!(sum.fallbacks, 0);
    assert!(sum.ocp_coverage > 0.95, "{}", sum.line());
    for i in 0..est.t.len() {
        let stopped = (70.0..110.0).contains(&est.t[i]);
        if stopped {
            assert_eq!(est.source[i], SOURCE_STANDING, "t = {}", est.t[i]);
            assert_eq!(est.roll[i], 0.0);
            assert_eq!(est.acc_lat[i], 0.0);
        } else {
            assert_ne!(est.source[i], SOURCE_STANDING, "t = {}", est.t[i]);
        }
        assert!(est.roll[i].is_finite() && est.acc_long[i].is_finite());
    }
    let balance = (64.0f64 / 40.0 / 9.81).atan();
    let peak = |range: std::ops::Range<f64>| {
        (0..est.t.len())
            .filter(|&i| range.contains(&est.t[i]))
            .map(|i| est.roll[i])
            .fold(0.0, |a: f64, r| if r.abs() > a.abs() { r } else { a })
    };
    let (right, left) = (peak(30.0..42.0), peak(140.0..152.0));
    assert!(
        (right - balance).abs() < 0.3 * balance,
        "right {right} vs {balance}"
    );
    assert!(
        (left + balance).abs() < 0.3 * balance,
        "left {left} vs {balance}"
    );
    // The steady method marks the same standing fixes.
    let steady = estimated(ride(&legs_with_a_stop()), GpsMethod::Steady);
    for i in 0..est.t.len() {
        assert_eq!(
            steady.source[i] == SOURCE_STANDING,
            est.source[i] == SOURCE_STANDING
        );
        if steady.source[i] != SOURCE_STANDING {
            assert_eq!(steady.source[i], SOURCE_STEADY);
        }
    }
    assert_eq!(steady.summary.ocp_coverage, 0.0);
}

/// An auto-pause (no fix for 60 s while the rider stands, then the ride
/// resumes a few metres on) ends a segment at a gap; both sides are
/// solved.
#[test]
fn a_gap_splits_and_both_sides_are_solved() {
    let mut records = ride(&legs_with_a_stop());
    // Drop the stop's fixes: the device paused.
    records.retain(|r| !(70.0..110.0).contains(&r.t));
    for r in records.iter_mut().filter(|r| r.t >= 110.0) {
        r.t += 19.0;
    }
    let est = estimated(records, GpsMethod::Ocp);
    let sum = &est.summary;
    assert_eq!(sum.segments.len(), 2, "{sum:?}");
    assert_eq!(sum.segments[0].end, SegmentEnd::Gap);
    assert!(sum.ocp_coverage > 0.95, "{}", sum.line());
    let ocp = est.source.iter().filter(|&&s| s == SOURCE_OCP).count();
    assert!(
        ocp as f64 > 0.95 * est.t.len() as f64,
        "{ocp} of {}",
        est.t.len()
    );
}

/// A ride that never reaches walking pace has no moving segment: every
/// fix is standing, nothing fails.
#[test]
fn a_ride_at_walking_pace_is_all_standing() {
    let legs = [Leg {
        secs: 60,
        speed: 1.2,
        curvature: 1.0 / 30.0,
    }];
    let est = estimated(ride(&legs), GpsMethod::Ocp);
    assert!(est.source.iter().all(|&s| s == SOURCE_STANDING));
    assert!(est.roll.iter().all(|&r| r == 0.0));
    assert!(est.convergence.is_none() && est.summary.segments.is_empty());
}

/// The progress callback's share of the moving distance never goes back
/// and ends at 1, across segments (a progress bar that follows the ride).
#[test]
fn progress_follows_the_distance_to_the_end() {
    let ride = Ride::from_records("test", ride(&legs_with_a_stop()), Vec::new()).expect("ride");
    let mut shares = Vec::new();
    estimate(
        &ride,
        GpsMethod::Ocp,
        FitMethod::default(),
        0.5,
        &Params::default(),
        &mut |_, share| shares.push(share),
    )
    .expect("estimate");
    assert!(!shares.is_empty());
    assert!(shares.windows(2).all(|w| w[1] >= w[0]), "{shares:?}");
    let last = *shares.last().expect("a share");
    assert!((last - 1.0).abs() < 1e-12, "{last}");
}
