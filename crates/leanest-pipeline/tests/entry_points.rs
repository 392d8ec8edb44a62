//! The three entry points: their options check themselves, and each gives
//! what the layer below it gives for the same input (the IMU estimate in
//! memory equals the streaming run; the GPS estimate takes the course fit
//! exactly when the ride logged its course; the car estimate is the
//! observer run).

use leanest_io::log::{ColumnMapping, Log, LogReader, LogWriter};
use leanest_pipeline::car::{self, CarError, CarOptions};
use leanest_pipeline::gps::{self, GpsError, GpsMethod, GpsOptions};
use leanest_pipeline::imu::{self, ImuMethod, ImuOptions, ImuOptionsError, OUTPUT_COLUMNS};
use leanest_track::clothoid::FitMethod;
use leanest_track::ocp::pipeline::{estimate as track_estimate, estimate_with_courses, Courses};
use leanest_track::ride::{Ride, RideRecord};

fn sim_log(name: &str, seed: u64) -> Log {
    let sc = leanest_sim::scenario::find(name).unwrap();
    let cfg = leanest_sim::config::SimConfig::for_scenario(sc);
    let ride = leanest_sim::ride::simulate(sc, &cfg, seed, 100.0, &mut |_| {}).unwrap();
    Log::from_columns(name, ride.names, ride.columns).unwrap()
}

#[test]
fn options_default_and_validate() {
    ImuOptions::default().validate().unwrap();
    GpsOptions::default().validate().unwrap();
    CarOptions::default().validate().unwrap();
    let bad = ImuOptions {
        fc_hz: 0.0,
        ..ImuOptions::default()
    };
    assert_eq!(bad.validate(), Err(ImuOptionsError::Cutoff(0.0)));
    let bad = ImuOptions {
        gyro_delay: 0.6,
        ..ImuOptions::default()
    };
    assert_eq!(bad.validate(), Err(ImuOptionsError::GyroDelay(0.6)));
    // The estimator configurations the options build are checked too,
    // for the split methods and the blend alike.
    for method in [ImuMethod::Speed, ImuMethod::Blend] {
        let bad = ImuOptions {
            method,
            lean_lead: leanest_core::roll::LeanLeadMode::Fixed(-0.1),
            ..ImuOptions::default()
        };
        match bad.validate() {
            Err(ImuOptionsError::Config(e)) => assert_eq!(e.field, "lean_lead", "{e}"),
            other => panic!("{method:?}: {other:?}"),
        }
    }
    let mut gps = GpsOptions::default();
    gps.params.mass = -1.0;
    assert!(matches!(gps.validate(), Err(GpsError::Params(_))));
    let mut car = CarOptions::default();
    car.vehicle.mass = -1.0;
    assert!(matches!(car.validate(), Err(CarError::Model)));
}

#[test]
fn imu_estimate_equals_the_streaming_run() {
    let log = sim_log("motorcycle-slalom", 3);
    let opts = ImuOptions {
        method: ImuMethod::Blend,
        ..ImuOptions::default()
    };
    let est = imu::estimate(&log, &opts).unwrap();
    let mut csv = Vec::new();
    log.write_to(&mut csv).unwrap();
    let mut reader = LogReader::new(csv.as_slice(), "slalom", &ColumnMapping::identity()).unwrap();
    let mut out = Vec::new();
    let mut writer = LogWriter::new(&mut out, &OUTPUT_COLUMNS).unwrap();
    let summary = imu::run_stream(&mut reader, &mut writer, opts, &mut |_| {}).unwrap();
    drop(writer);
    let streamed = Log::from_reader(out.as_slice(), "out", &ColumnMapping::identity()).unwrap();
    assert_eq!(est.summary, summary);
    for name in ["t", "roll", "roll_std", "valid"] {
        let (a, b) = (
            est.log.column(name).unwrap(),
            streamed.column(name).unwrap(),
        );
        assert_eq!(a.len(), b.len());
        // The CSV round trip keeps every digit (shortest round-trip form).
        for (x, y) in a.iter().zip(b) {
            assert!(x == y || (x.is_nan() && y.is_nan()), "{name}: {x} vs {y}");
        }
    }
}

/// A 30 m circle at 8 m/s, one fix a second, with or without the course.
fn circle(with_course: bool) -> Ride {
    let (r, v) = (30.0_f64, 8.0);
    let raw = (0..90)
        .map(|k| {
            let t = k as f64;
            let a = v * t / r;
            let (north, east) = (r * a.sin(), r * (1.0 - a.cos()));
            let lat = 45.0 + (north / 6_371_000.0).to_degrees();
            let lon = 7.0 + (east / (6_371_000.0 * 45f64.to_radians().cos())).to_degrees();
            RideRecord {
                speed: Some(v),
                course: with_course.then_some(a),
                ..RideRecord::at(t, lat, lon)
            }
        })
        .collect();
    Ride::from_records("circle", raw, vec![]).unwrap()
}

#[test]
fn gps_estimate_chooses_the_course_fit_when_the_ride_has_a_course() {
    let opts = GpsOptions {
        method: GpsMethod::Steady,
        ..GpsOptions::default()
    };
    let with = circle(true);
    let course = with.courses();
    let direct = estimate_with_courses(
        &with,
        Courses {
            course: &course,
            config: opts.course_fit,
        },
        GpsMethod::Steady,
        FitMethod::default(),
        opts.mesh,
        &opts.params,
        &mut |_, _| {},
    )
    .unwrap();
    assert_eq!(gps::estimate(&with, &opts).unwrap().roll, direct.roll);
    let without = circle(false);
    let direct = track_estimate(
        &without,
        GpsMethod::Steady,
        FitMethod::default(),
        opts.mesh,
        &opts.params,
        &mut |_, _| {},
    )
    .unwrap();
    assert_eq!(gps::estimate(&without, &opts).unwrap().roll, direct.roll);
}

#[test]
fn car_estimate_is_the_observer_run() {
    let ride = leanest_sim::car::simulate_named("car-hills", None, 1, 100.0, &mut |_| {}).unwrap();
    let log = Log::from_columns("hills", ride.names.clone(), ride.columns.clone()).unwrap();
    let opts = CarOptions::default();
    let est = car::estimate(&log, &opts).unwrap();
    assert!(!est.torque_substituted);
    let get = |n: &str| log.column(n);
    let direct =
        car::run_observer(&get, opts.vehicle.model(), opts.method, opts.tuning, false).unwrap();
    assert_eq!(est.trace.slope, direct.slope);
    assert_eq!(est.trace.bank, direct.bank);
    // Without the torque it is substituted from acc_x, and said so.
    let names: Vec<String> = log
        .names()
        .iter()
        .filter(|n| *n != "drive_torque")
        .cloned()
        .collect();
    let cols = names
        .iter()
        .map(|n| log.column(n).unwrap().to_vec())
        .collect();
    let no_torque = Log::from_columns("hills", names, cols).unwrap();
    assert!(car::estimate(&no_torque, &opts).unwrap().torque_substituted);
}
