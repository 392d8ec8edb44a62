//! The pipeline's speed-departure fallback (`ocp::departure`): a fix keeps
//! the tracker's roll exactly when the tracker's speed there is within
//! `speed_departure` of the GPS speed; the others take the steady balance,
//! reported as fallbacks.

use leanest_track::clothoid::FitMethod;
use leanest_track::ocp::pipeline::{estimate, Estimate, GpsMethod, SOURCE_OCP, SOURCE_STEADY};
use leanest_track::ocp::Params;
use leanest_track::ride::{Ride, RideRecord};

/// The first 150 s of a 1 Hz positions-only criterium ride.
fn ride() -> Ride {
    let scn = leanest_sim::scenario::find("bicycle-criterium").expect("scenario");
    let mut cfg = leanest_sim::config::SimConfig::for_scenario(scn);
    cfg.sensors.gnss.rate = 1.0;
    cfg.sensors.gnss.doppler = false;
    let sim = leanest_sim::ride::simulate(scn, &cfg, 3, 10.0, &mut |_| {}).expect("simulate");
    let c = |n: &str| sim.column(n).expect("column");
    let (t, lat, lon, alt) = (c("t"), c("lat"), c("lon"), c("alt"));
    let recs = (0..t.len())
        .filter(|&i| lat[i].is_finite() && t[i] <= 150.0)
        .map(|i| RideRecord {
            alt: Some(alt[i]),
            ..RideRecord::at(t[i], lat[i], lon[i])
        })
        .collect();
    Ride::from_records("departure", recs, vec![]).expect("ride")
}

fn run(ride: &Ride, method: GpsMethod, departure: f64) -> Estimate {
    let p = Params {
        speed_departure: departure,
        ..Params::default()
    };
    estimate(ride, method, FitMethod::default(), 0.5, &p, &mut |_, _| {}).expect("estimate")
}

#[test]
fn departed_fixes_take_the_steady_roll_and_are_reported() {
    let ride = ride();
    let off = run(&ride, GpsMethod::Ocp, 0.0);
    let gps = run(&ride, GpsMethod::Steady, 0.0).speed;
    let ocp: Vec<usize> = (0..off.t.len())
        .filter(|&i| off.source[i] == SOURCE_OCP)
        .collect();
    assert!(ocp.len() > 100, "{} OCP fixes", ocp.len());
    // The limit at the median departure splits the tracker's fixes.
    let mut dv: Vec<f64> = ocp.iter().map(|&i| (off.speed[i] - gps[i]).abs()).collect();
    dv.sort_by(f64::total_cmp);
    let limit = dv[dv.len() / 2];
    assert!(limit > 0.0);
    let mid = run(&ride, GpsMethod::Ocp, limit);
    let mut fell = 0;
    for &i in &ocp {
        if (off.speed[i] - gps[i]).abs() > limit {
            fell += 1;
            assert_eq!(mid.source[i], SOURCE_STEADY, "fix {i}");
            assert_eq!(mid.roll[i], mid.roll_steady[i], "fix {i}");
        } else {
            assert_eq!(mid.source[i], SOURCE_OCP, "fix {i}");
            assert_eq!(mid.roll[i], off.roll[i], "fix {i}");
        }
    }
    assert!(fell > 0);
    assert!(mid.summary.fallbacks > off.summary.fallbacks);
    assert!(
        mid.warnings.iter().any(|w| w.contains("off the GPS speed")),
        "{:?}",
        mid.warnings
    );
    // A limit no fix reaches changes nothing.
    let far = run(&ride, GpsMethod::Ocp, 1e6);
    assert_eq!(far.roll, off.roll);
    assert_eq!(far.source, off.source);
}
