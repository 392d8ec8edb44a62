//! Real-world GNSS faults injected into simulated rides (a spike 200 m off
//! and back, a receiver holding its fix, an altitude spike): the cleaner
//! reports and removes each, and the steady estimate's error against the
//! simulator's truth on the repaired ride stays within a fraction of a
//! degree of its error on the clean ride, while on the faulty ride left as
//! it is it grows. Also the fault counts of every real ride file.
//!
//! Why the error and not the estimates themselves: a repaired ride lacks
//! the faulty fixes, and at 1 Hz on a criterium one fix fewer in a corner
//! moves the fitted curvature there by itself (1.4 deg RMS over the ride
//! for one fix a minute, 2.6 deg for 3 s held each minute), which is the
//! cost of the fault, not of the repair. The error against the truth is
//! what a user sees.

use leanest_io::ride::{clean_with_origin, read_ride, CleanConfig, Repair, Ride, RideRecord};
use leanest_track::clothoid::FitMethod;
use leanest_track::ocp::pipeline::{estimate, Estimate, GpsMethod};
use leanest_track::ocp::Params;
use std::collections::HashMap;

/// Metres to degrees of latitude (and of longitude at `lat`).
fn deg_per_m(lat: f64) -> (f64, f64) {
    let m = 1.0 / 111_132.0;
    (m, m / lat.to_radians().cos())
}

fn key(t: f64) -> i64 {
    (t * 1000.0).round() as i64
}

/// The raw fixes of a simulated ride, GNSS at `rate` Hz, and the truth
/// (roll, slope) at the instant each fix describes (its time minus the
/// receiver latency), by fix time from the first fix.
#[allow(clippy::type_complexity)]
fn sim_fixes(name: &str, rate: f64) -> (Vec<RideRecord>, HashMap<i64, (f64, f64)>) {
    let scn = leanest_sim::scenario::find(name).expect("scenario");
    let cfg = leanest_sim::config::SimConfig::for_scenario(scn);
    let lag = (cfg.sensors.gnss.latency * rate).round() as usize;
    let sim = leanest_sim::ride::simulate(scn, &cfg, 7, rate, &mut |_| {}).expect("simulate");
    let c = |n: &str| sim.column(n).expect("column");
    let (t, lat, lon, alt, gs) = (c("t"), c("lat"), c("lon"), c("alt"), c("gnss_speed"));
    let (roll, slope) = (c("roll_ref"), c("slope_ref"));
    let rows: Vec<usize> = (lag..t.len()).filter(|&i| lat[i].is_finite()).collect();
    let t0 = t[rows[0]];
    let truth = rows
        .iter()
        .map(|&i| (key(t[i] - t0), (roll[i - lag], slope[i - lag])))
        .collect();
    let raw = rows
        .iter()
        .map(|&i| RideRecord {
            alt: Some(alt[i]),
            speed: Some(gs[i]),
            ..RideRecord::at(t[i], lat[i], lon[i])
        })
        .collect();
    (raw, truth)
}

fn steady(ride: &Ride) -> Estimate {
    estimate(
        ride,
        GpsMethod::Steady,
        FitMethod::default(),
        0.5,
        &Params::default(),
        &mut |_, _| {},
    )
    .expect("estimate")
}

/// Which estimate and which truth to score.
#[derive(Clone, Copy)]
enum Score {
    Roll,
    Slope,
}

/// RMSE of an estimate against the truth over its fixes, deg.
fn rmse(e: &Estimate, truth: &HashMap<i64, (f64, f64)>, what: Score) -> f64 {
    let (mut sum, mut n) = (0.0, 0);
    for (i, &t) in e.t.iter().enumerate() {
        let Some(&(roll, slope)) = truth.get(&key(t)) else {
            continue;
        };
        let (x, y) = match what {
            Score::Roll => (e.roll[i], roll),
            Score::Slope => (e.slope[i], slope),
        };
        sum += (x - y).powi(2);
        n += 1;
    }
    assert!(n > e.t.len() / 2, "too few fixes with a truth");
    (sum / n as f64).sqrt().to_degrees()
}

/// The ride `raw` makes with the fault rules switched off: what an
/// estimate would see without them.
fn unrepaired(raw: Vec<RideRecord>) -> Ride {
    let cfg = CleanConfig {
        max_speed: f64::INFINITY,
        max_accel: f64::INFINITY,
        stale_distance: f64::INFINITY,
        max_vertical_speed: f64::INFINITY,
        ..CleanConfig::default()
    };
    let (records, repairs, time_origin) = clean_with_origin(raw, &cfg);
    Ride {
        source: "unrepaired".into(),
        records,
        time_origin,
        repairs,
    }
}

/// Half a degree: the integer-degree resolution of a real logger's lean,
/// and under a tenth of the steady method's own error on these rides. For
/// a fault that takes away fixes the repaired ride lacks them.
const TOL: f64 = 0.5;

/// Inject a fault every 30 s with `inject(raw, i)`, then score the
/// steady estimate on the clean, repaired and unrepaired rides.
fn check_fault(
    label: &str,
    (name, rate): (&str, f64),
    inject: impl Fn(&mut Vec<RideRecord>, usize),
    found: impl Fn(&Repair) -> Option<usize>,
    (what, tol): (Score, f64),
) {
    let (clean_raw, truth) = sim_fixes(name, rate);
    let n = clean_raw.len();
    let clean = Ride::from_records(name, clean_raw.clone(), vec![]).expect("ride");
    assert_eq!(
        clean.records.len(),
        n,
        "the clean ride lost fixes: {:?}",
        clean.repairs
    );
    let mut raw = clean_raw;
    let period = (30.0 * rate) as usize;
    let mut injected = 0;
    for i in (period / 2..n - period / 2).step_by(period) {
        inject(&mut raw, i);
        injected += 1;
    }
    let repaired = Ride::from_records(name, raw.clone(), vec![]).expect("ride");
    let counted: usize = repaired.repairs.iter().filter_map(&found).sum();
    let base = rmse(&steady(&clean), &truth, what);
    let fixed = rmse(&steady(&repaired), &truth, what);
    let broken = rmse(&steady(&unrepaired(raw)), &truth, what);
    eprintln!(
        "{name} at {rate} Hz, {label}: {injected} injected, {counted} repaired; \
         RMSE {base:.3} deg clean, {fixed:.3} repaired, {broken:.3} unrepaired"
    );
    assert!(counted >= injected, "{:?}", repaired.repairs);
    assert!((fixed - base).abs() < tol, "{fixed} vs {base}");
    assert!(
        broken > fixed + 0.5,
        "the fault should matter: {broken} vs {fixed}"
    );
}

const RIDES: [(&str, f64); 3] = [
    ("bicycle-criterium", 1.0),
    ("bicycle-descent", 1.0),
    ("motorcycle-track", 1.0),
];

#[test]
fn a_position_spike_is_dropped_and_the_roll_stays() {
    for ride in RIDES {
        check_fault(
            "200 m spike",
            ride,
            |raw, i| raw[i].lon_deg += 200.0 * deg_per_m(raw[i].lat_deg).1,
            |r| match r {
                Repair::PositionJump { count, .. } => Some(*count),
                _ => None,
            },
            (Score::Roll, TOL),
        );
    }
}

#[test]
fn a_held_fix_is_dropped_and_the_roll_stays() {
    for ride in RIDES {
        // Held for 3 s: as many fixes as the rate gives.
        let hold = (3.0 * ride.1) as usize;
        check_fault(
            "fix held 3 s",
            ride,
            move |raw, i| {
                let (lat, lon) = (raw[i].lat_deg, raw[i].lon_deg);
                for r in &mut raw[i + 1..=i + hold] {
                    (r.lat_deg, r.lon_deg) = (lat, lon);
                }
            },
            move |r| match r {
                Repair::StaleFix { count, .. } => Some(*count / hold),
                _ => None,
            },
            // A tenth of the fixes is gone (3 s of every 30): at 1 Hz on
            // the motorcycle track the fit bridges 120 m unseen, which
            // costs 0.55 deg; twice the spike's tolerance.
            (Score::Roll, 2.0 * TOL),
        );
    }
}

#[test]
fn an_altitude_spike_is_cleared_and_the_slope_stays() {
    for ride in RIDES {
        check_fault(
            "300 m altitude spike",
            ride,
            |raw, i| raw[i].alt = raw[i].alt.map(|h| h + 300.0),
            |r| match r {
                Repair::AltitudeSpike { count, .. } => Some(*count),
                _ => None,
            },
            (Score::Slope, TOL),
        );
    }
}

/// The fault counts of every real ride file (printed for the record): none
/// of the fault rules fires on the motorcycle session, the stale rule does
/// on two files.
#[test]
fn fault_counts_of_the_real_files() {
    let data = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data"));
    if !data.is_dir() {
        eprintln!("skipping: {} is absent", data.display());
        return;
    }
    let mut files: Vec<_> = ["rides", "moto"]
        .iter()
        .flat_map(|d| std::fs::read_dir(data.join(d)).into_iter().flatten())
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    files.sort();
    for p in files {
        let name = p
            .file_name()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned();
        let ride = match read_ride(&p) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("{name}: not read ({e})");
                continue;
            }
        };
        let count =
            |f: fn(&Repair) -> Option<usize>| ride.repairs.iter().filter_map(f).sum::<usize>();
        let stale = count(|r| match r {
            Repair::StaleFix { count, .. } => Some(*count),
            _ => None,
        });
        let jumps = count(|r| match r {
            Repair::PositionJump { count, .. } => Some(*count),
            _ => None,
        });
        let alt = count(|r| match r {
            Repair::AltitudeSpike { count, .. } => Some(*count),
            _ => None,
        });
        let dropouts = count(|r| matches!(r, Repair::Dropout { .. }).then_some(1));
        eprintln!(
            "{name}: {} fixes; stale {stale}, position jumps {jumps}, altitude spikes {alt}, dropouts {dropouts}",
            ride.records.len()
        );
        if name.ends_with(".sa") || name.ends_with(".vbo") {
            assert_eq!((stale, jumps, alt), (0, 0, 0), "{name}: {:?}", ride.repairs);
        }
        // The Wahoo holds its fix for up to 40 s at a time while its speed
        // reads 1-4 m/s (slow riding with stops in town), and the record
        // dump forward-fills 9 positions the FIT file lacks.
        if name.starts_with("2019-02-17") {
            assert!(stale > 100, "{name}: {stale}");
        }
        if name == "garmin-edge-500-activity-records.csv" {
            assert_eq!(stale, 9, "{name}");
        }
    }
}
